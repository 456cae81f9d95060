"""The three blades of the Exudyn system, in either formulation (options.BLADE_FORMULATIONS):
geometrically exact beams clamped to the hub, with their structural damping, or floating-frame
reduced-order blades on the hub node (multibody_model/ffrf.py).

Blade i points along e_i = (0, sin psi_i, cos psi_i) and moves in-plane along
e_j = (0, cos psi_i, -sin psi_i), psi_i = psi + 2 pi i / 3 (docs/model.md §1).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.sparse import csr_matrix

import exudyn as exu
import exudyn.itemInterface as ei
from exudyn.rigidBodyUtilities import RotationMatrix2RotationVector

from turbine.devices import DeviceSet

from .blade_fe import axial_force_per_omega2, blade_fe, outboard_mass
from .ffrf import add_floating_blade, blade_modes, rotation_x
from .options import MultibodyOptions
from .sections import section_frame
from .system import Assembly

__all__ = ["blade_unit_vectors", "add_geometrically_exact_blades", "add_floating_frame_blades",
           "element_rotational_damping", "blade_damping_matrix"]


def blade_unit_vectors(psi: float):
    """(e_i, e_j): blade i's radial and in-plane unit vectors at azimuth psi [rad]."""
    e_i = np.array([0.0, math.sin(psi), math.cos(psi)])
    e_j = np.array([0.0, math.cos(psi), -math.sin(psi)])
    return e_i, e_j


def add_geometrically_exact_blades(asm: Assembly, options: MultibodyOptions, hub: int, w0, r_hub: float, g: float):
    """Three blades of geometrically exact beams clamped to the hub; (rigid markers at the
    damper's node, their frames, position markers at the tips)."""
    mbs, sec = asm.mbs, asm.sections
    xn = sec.x_nodes_m
    nn = xn.size
    k_x0 = asm.damper_node_index
    c_pre = asm.preroll_damping
    x0_markers, x0_frames, tip_markers = [], [], []
    elements = []     # (index of the element's first node among all blade nodes, its 6 x 6 damping matrix)
    for i in range(3):
        psi = asm.psi_start + 2 * math.pi * i / 3
        e_i, e_j = blade_unit_vectors(psi)
        nodes, rots = [], []
        for k in range(nn):
            R = section_frame(e_i, e_j, sec.twist_nodes_rad[k])
            pos = (r_hub + xn[k]) * e_i
            vel = np.cross(w0, pos)
            w_loc = R.T @ w0
            nodes.append(mbs.AddNode(ei.NodeRigidBodyRotVecLG(
                referenceCoordinates=[*pos, *RotationMatrix2RotationVector(R)],
                initialVelocities=[*vel, *w_loc])))
            rots.append(R)
            asm.blade_ref[i, k] = pos
        for k in range(nn - 1):
            bs = exu.BeamSection()
            bs.stiffnessMatrix = sec.stiffness[k].tolist()
            bs.massPerLength = float(sec.mass[k])
            bs.inertia = sec.inertia[k].tolist()
            beam = mbs.AddObject(ei.ObjectBeamGeometricallyExact(
                nodeNumbers=[nodes[k], nodes[k + 1]], length=float(xn[k + 1] - xn[k]), sectionData=bs))
            if g:
                mbs.AddLoad(ei.LoadMassProportional(markerNumber=mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=beam)),
                                                    loadVector=[0, 0, -g]))
            # structural damping: Exudyn 1.13's geometrically exact beam ignores BeamSection.dampingMatrix
            # (measured: free-decay damping ~0), so a rotational dashpot across each element carries
            # the stiffness-proportional bending/torsion damping, M = beta EI kappa' ~ (beta EI / le) dw
            le = float(xn[k + 1] - xn[k])
            d_rot = options.damping_scale * np.array([sec.damping_torsion_s * sec.gj[k], sec.damping_flap_s * sec.ei_flap[k],
                                                      sec.damping_edge_s * sec.ei_edge[k]]) / le
            if options.element_damping == "matrix":
                elements.append((i * nn + k, element_rotational_damping(d_rot, rots[k], rots[k + 1])))
            else:
                D = np.zeros((6, 6))
                D[3:, 3:] = np.diag(d_rot)
                mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
                    markerNumbers=[mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[k])),
                                   mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[k + 1]))],
                    damping=D.tolist(), rotationMarker1=(rots[k + 1].T @ rots[k]).tolist()))
        # clamp at the hub radius
        mroot = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=hub, localPosition=list(r_hub * e_i)))
        mbs.AddObject(ei.ObjectJointGeneric(markerNumbers=[mroot, mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[0]))],
                                            constrainedAxes=[1] * 6, rotationMarker0=rots[0].tolist(),
                                            rotationMarker1=np.eye(3).tolist()))
        asm.blade_nodes.append(nodes)
        # pre-roll dashpot: tip relative to the hub (rotating with it), released before t = 0
        mtip_h = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=hub, localPosition=list(asm.blade_ref[i, -1])))
        asm.preroll_dashpots.append(mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[mtip_h, mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[-1]))],
            damping=np.diag([c_pre, c_pre, c_pre, 0, 0, 0]).tolist(), rotationMarker1=rots[-1].T.tolist())))
        if k_x0 >= 0:
            x0_markers.append(mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[k_x0])))
            x0_frames.append(rots[k_x0])
        tip_markers.append(mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nodes[-1])))
    if elements:
        all_nodes = [n for nodes in asm.blade_nodes for n in nodes]
        n_c = 6 * len(all_nodes)
        D = exu.MatrixContainer()
        D.SetWithSparseMatrix(blade_damping_matrix(elements, len(all_nodes)), n_c, n_c, useDenseMatrix=False)
        zero = exu.MatrixContainer()
        zero.Initialize(n_c, n_c, False)
        asm._damping_zero_jacobian = zero
        # the Jacobian is then factor_t x D, added by Exudyn; without the user function it would
        # differentiate the object numerically
        asm.element_damping_object = mbs.AddObject(ei.ObjectGenericODE2(
            nodeNumbers=all_nodes, dampingMatrix=D,
            jacobianUserFunction=lambda mbs_, t, i, q, q_t, f2, f2t: zero))
    return x0_markers, x0_frames, tip_markers


def element_rotational_damping(d_rot: np.ndarray, R0: np.ndarray, R1: np.ndarray) -> np.ndarray:
    """6 x 6 damping matrix [N m s] of one element on its nodes' local angular velocities
    (w0, w1) [rad/s]: the dashpot M = diag(d_rot) dw in node 0's frame, dw = T w1 - w0 the
    relative angular velocity with T = R0^T R1 the nodes' reference relative rotation. From the
    dissipation function F = dw^T D dw / 2, so C = B^T D B with B = [-I, T]: symmetric, positive
    semi-definite, zero for any rigid rotation of the reference configuration."""
    B = np.hstack([-np.eye(3), R0.T @ R1])
    return B.T @ np.diag(d_rot) @ B


def blade_damping_matrix(elements, n_nodes: int):
    """(6 n_nodes)^2 sparse (scipy CSR) damping matrix over consecutive rigid-body nodes (6
    coordinates each, the angular velocity last) from the elements' matrices of
    element_rotational_damping."""
    rows, cols, vals = [], [], []
    for j, c in elements:
        idx = np.concatenate([6 * j + 3 + np.arange(3), 6 * (j + 1) + 3 + np.arange(3)])
        rows.append(np.repeat(idx, 6))
        cols.append(np.tile(idx, 6))
        vals.append(np.asarray(c, dtype=float).ravel())
    n = 6 * n_nodes
    if not rows:
        return csr_matrix((n, n))
    return csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))


def add_floating_frame_blades(asm: Assembly, options: MultibodyOptions, devices: DeviceSet, r_hub: float,
                           g: float, damper_gravity: bool):
    """Three floating-frame blades on the hub node (multibody_model/ffrf.py); the same returns
    as add_geometrically_exact_blades (the rigid markers' frame is the hub's at the start)."""
    mbs, sec = asm.mbs, asm.sections
    k_x0 = asm.damper_node_index
    fe = blade_fe(sec)
    static = (k_x0, fe.n_nodes) if k_x0 > 0 else (fe.n_nodes,)
    modes = blade_modes(fe, options.ffrf_modes, static)
    x0 = float(sec.x_nodes_m[k_x0]) if k_x0 >= 0 else None
    beta = {"flap": options.damping_scale * sec.damping_flap_s, "edge": options.damping_scale * sec.damping_edge_s,
            "torsion": options.damping_scale * sec.damping_torsion_s}
    x0_markers, x0_frames, tip_markers = [], [], []
    for i in range(3):
        psi = asm.psi_start + 2 * math.pi * i / 3
        # this blade's damper rides on it at x0: its centrifugal force (and weight, if it has one) loads the inner blade
        own = [(x0, devices.blade[i].mass_kg)] if x0 is not None else []
        n_w2 = axial_force_per_omega2(sec.x_nodes_m, fe.node_mass_kg, r_hub, own)
        n_acc = outboard_mass(sec.x_nodes_m, fe.node_mass_kg, own if damper_gravity else [])
        fb = add_floating_blade(mbs, asm.hub_node, fe, modes, rotation_x(-psi), r_hub, n_w2, n_acc, beta,
                                k_x0 if k_x0 >= 0 else None, np.array([0.0, 0.0, -g]) if g else None)
        asm.floating.append(fb)
        asm.blade_ref[i] = fb.node_ref
        if fb.x0_rigid_nodes:
            x0_markers.append(mbs.AddMarker(ei.MarkerSuperElementRigid(
                bodyNumber=fb.obj, meshNodeNumbers=list(fb.x0_rigid_nodes), weightingFactors=[0.25] * 4,
                offset=[0.0, 0.0, 0.0])))
            x0_frames.append(np.eye(3))
        tip_markers.append(mbs.AddMarker(ei.MarkerSuperElementPosition(
            bodyNumber=fb.obj, meshNodeNumbers=[fb.tip_mesh_node], weightingFactors=[1.0])))
    return x0_markers, x0_frames, tip_markers
