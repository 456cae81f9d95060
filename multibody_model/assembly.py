"""The Exudyn system: three blades on a hub that spins at a prescribed speed, a nacelle mass on
springs, damper masses on prismatic joints, cables to the blade tips.

Frames as in the reduced model (docs/model.md §1): X downwind, Y side-to-side, Z up. Blade i
points along e_i = (0, sin psi_i, cos psi_i) and moves in-plane along e_j = (0, cos psi_i,
-sin psi_i), psi_i = psi + 2 pi i / 3. The hub is a rigid body (Tait-Bryan node) whose rotation
about X is -psi: the rotor turns from +Z towards +Y, as in the reduced model. Gravity is -Z.

Built once per case in the reference (parked, undeformed) configuration at azimuth psi_start.
The options are in options.py, the built system's class in system.py, the blades in blades.py
(all re-exported here).
"""
from __future__ import annotations

import math

import numpy as np

import exudyn as exu
import exudyn.itemInterface as ei
from exudyn.rigidBodyUtilities import RotationMatrix2RotationVector

from turbine.constants import CABLE_YIELD_STRESS_PA, GRAVITY_M_S2, STEEL_YOUNGS_MODULUS_PA
from turbine.devices import DeviceSet
from turbine.errors import ModelInputError

from .blades import (add_floating_frame_blades, add_geometrically_exact_blades, blade_damping_matrix,
                     blade_unit_vectors, element_rotational_damping)
from .ffrf import matrix_container
from .options import BLADE_FORMULATIONS, CABLE_KINDS, DEFAULT_ELEMENTS, ELEMENT_DAMPING, MultibodyOptions
from .sections import blade_beam_sections, section_frame
from .system import Assembly

__all__ = ["MultibodyOptions", "Assembly", "build_assembly", "load_weights", "DEFAULT_ELEMENTS",
           "BLADE_FORMULATIONS", "CABLE_KINDS", "ELEMENT_DAMPING", "section_frame",
           "element_rotational_damping", "blade_damping_matrix"]


def load_weights(x_nodes: np.ndarray, x_stations: np.ndarray) -> np.ndarray:
    """W (n_nodes, n_stations): nodal force F_k = sum_s W[k, s] p_s for a distributed load p [N/m]
    linear between the stations (constant beyond them) and hat functions on the nodes,
    W[k, s] = int N_k(x) L_s(x) dx (the consistent nodal load)."""
    xf = np.union1d(np.linspace(x_nodes[0], x_nodes[-1], 50 * x_nodes.size), np.union1d(x_nodes, x_stations))
    xf = xf[(xf >= x_nodes[0]) & (xf <= x_nodes[-1])]
    eye_n = np.eye(x_nodes.size)
    eye_s = np.eye(x_stations.size)
    N = np.array([np.interp(xf, x_nodes, eye_n[k]) for k in range(x_nodes.size)])
    Ls = np.array([np.interp(xf, x_stations, eye_s[s]) for s in range(x_stations.size)])
    w = np.concatenate(([0.0], np.diff(xf))) * 0.5
    w[:-1] += np.diff(xf) * 0.5   # trapezoid weights
    return (N * w) @ Ls.T



def build_assembly(turbine, devices: DeviceSet, *, psi_start: float, options: MultibodyOptions,
                   omega0_rad_s: float = 0.0, gravity: bool = True, damper_gravity: bool = True,
                   station_r_m: np.ndarray | None = None, two_way: bool = False) -> Assembly:
    """The system in its reference configuration at azimuth psi_start, rotor speed omega0."""
    exu.special.beams.geometricallyExactLumpedMass = bool(options.lumped_mass)
    b = turbine.blade
    r_hub = turbine.hub_radius_m
    edge_hz = math.sqrt(b.ke_in / b.m2_in) / (2 * math.pi)
    flap_hz = math.sqrt(b.ke_out / b.m2_out) / (2 * math.pi)
    x0s = [d.location_m for d in devices.blade] if devices.has_dampers else []
    if len(set(x0s)) > 1:
        raise ModelInputError("the multibody model needs the three blade dampers at the same location_m")
    sec = blade_beam_sections(turbine, options.n_elements, flap_hz, edge_hz, extra_nodes_m=x0s,
                              source=options.sections)
    nac = turbine.nacelle
    g = GRAVITY_M_S2 if gravity else 0.0

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    nh, hub, mgnd, mh, hub_pre, drive, w0, m_all = _add_hub(mbs, turbine, omega0_rad_s)

    xn = sec.x_nodes_m
    nn = xn.size
    c_pre = 2.0 * math.sqrt(b.ke_in * b.m2_in)    # about critical for the first in-plane mode
    k_x0 = int(np.argmin(np.abs(xn - x0s[0]))) if x0s else -1
    asm = Assembly(mbs=mbs, sc=sc, sections=sec, psi_start=psi_start, hub_node=nh, hub_coord=np.zeros(6, int),
                   blade_nodes=[], blade_coord=np.zeros((3, nn, 3), int), blade_ref=np.zeros((3, nn, 3)),
                   damper_node_index=k_x0, hub_drive=drive, preroll_damping=c_pre,
                   preroll_hub_dashpots=hub_pre,
                   preroll_hub_damping=[2.0 * math.sqrt(nac.k_fore_aft_n_m * m_all),
                                        2.0 * math.sqrt(nac.k_side_side_n_m * m_all)], blade=options.blade)
    asm.gravity_m_s2 = g
    if options.blade == "ge":
        markers = add_geometrically_exact_blades(asm, options, hub, w0, r_hub, g)
    else:
        markers = add_floating_frame_blades(asm, options, devices, r_hub, g, damper_gravity)
    if devices.has_dampers:
        _add_dampers(asm, devices, options, turbine.blade_length_m, markers, mgnd, mh, w0, g, damper_gravity)
    if asm.floating:
        # the floating blades' geometric stiffness, cable corrections and pre-roll dashpots
        extra_nodes = [fb.modal_node for fb in asm.floating] + ([nh] + asm.damper_nodes if asm.cables else [])
        n_x = sum(fb.node_psi.shape[2] for fb in asm.floating) + (6 + 18 if asm.cables else 0)
        asm._extra_size = n_x
        z = matrix_container(np.zeros((n_x, n_x)))
        asm.modal_extra = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=extra_nodes, stiffnessMatrix=z, dampingMatrix=z,
                                                             forceVector=[0.0] * n_x))
    _add_load_carrier(asm, options, two_way)
    if station_r_m is not None:
        asm.load_weights = load_weights(xn, np.asarray(station_r_m, dtype=float))
    mbs.Assemble()
    _read_coordinates(asm, devices, omega0_rad_s)
    return asm


def _add_hub(mbs, turbine, omega0_rad_s: float):
    """Ground, the hub node and body carrying Mn on the nacelle springs, the pre-roll nacelle
    dashpots, the locks and the prescribed drive; (hub node, hub body, ground markers, hub
    markers, pre-roll dashpots, drive constraint, initial angular velocity, Mn + 3 m0)."""
    b = turbine.blade
    nac = turbine.nacelle
    mbs.AddObject(ei.ObjectGround())
    ngnd = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0, 0, 0]))
    mgnd = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ngnd, coordinate=k)) for k in range(3)]

    # hub: all of Mn (hub + nacelle + tower generalized mass) translates with it (docs/model.md §1)
    w0 = np.array([-omega0_rad_s, 0.0, 0.0])
    nh = mbs.AddNode(ei.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6,
                                          initialVelocities=[0, 0, 0, *w0]))
    j_hub = max(turbine.deck.hub_inertia_kg_m2, 1.0)   # HubIner (the drive is prescribed: it only needs to be > 0)
    hub = mbs.AddObject(ei.ObjectRigidBody(nodeNumber=nh, mass=nac.mass_kg,
                                           inertia=[j_hub, j_hub, j_hub, 0, 0, 0]))
    mh = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=nh, coordinate=k)) for k in range(6)]
    mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(markerNumbers=[mgnd[0], mh[0]],
                  stiffness=nac.k_fore_aft_n_m, damping=nac.c_fore_aft_n_s_m))
    mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(markerNumbers=[mgnd[1], mh[1]],
                  stiffness=nac.k_side_side_n_m, damping=nac.c_side_side_n_s_m))
    # pre-roll dashpots on the nacelle (about critical), released before t = 0
    m_all = nac.mass_kg + 3 * b.m0
    hub_pre = [mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(
        markerNumbers=[mgnd[k], mh[k]], damping=2.0 * math.sqrt(kk * m_all)))
        for k, kk in ((0, nac.k_fore_aft_n_m), (1, nac.k_side_side_n_m))]
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[2], mh[2]]))
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[1], mh[4]]))
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[1], mh[5]]))
    # prescribed rotation phi_x = -(angle turned): the offset is set before every step
    drive = mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[0], mh[3]], offset=0.0))
    return nh, hub, mgnd, mh, hub_pre, drive, w0, m_all


def _add_dampers(asm: Assembly, devices: DeviceSet, options: MultibodyOptions, L: float, markers, mgnd, mh,
                 w0, g: float, damper_gravity: bool):
    """The blade dampers on prismatic joints at x0 with their springs and cables to the tips, and
    the nacelle damper, a point mass sliding side-to-side with the hub."""
    mbs = asm.mbs
    x0_markers, x0_frames, tip_markers = markers
    k_x0 = asm.damper_node_index
    asm.damper_coord = np.zeros((3, 3), int)
    asm.damper_ref = np.zeros((3, 3))
    asm.damper_k = np.array([*(d.stiffness_n_m for d in devices.blade), devices.nacelle.stiffness_n_m])
    asm.damper_c = np.array([*(d.damping_n_s_m for d in devices.blade), devices.nacelle.damping_n_s_m])
    ks = []
    for i, dev in enumerate(devices.blade):
        psi = asm.psi_start + 2 * math.pi * i / 3
        e_i, e_j = blade_unit_vectors(psi)
        A_d = np.column_stack([e_j, e_i, np.cross(e_j, e_i)])   # local x along the slide
        pos = asm.blade_ref[i, k_x0]
        nd = mbs.AddNode(ei.NodeRigidBodyRotVecLG(
            referenceCoordinates=[*pos, *RotationMatrix2RotationVector(A_d)],
            initialVelocities=[*np.cross(w0, pos), *(A_d.T @ w0)]))
        jd = 1e-3 * dev.mass_kg   # a point mass; a small inertia keeps the rigid body regular
        body = mbs.AddObject(ei.ObjectRigidBody(nodeNumber=nd, mass=dev.mass_kg, inertia=[jd, jd, jd, 0, 0, 0]))
        if g and damper_gravity:
            mbs.AddLoad(ei.LoadMassProportional(markerNumber=mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=body)),
                                                loadVector=[0, 0, -g]))
        m0 = x0_markers[i]
        m1 = mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nd))
        rm0 = (x0_frames[i].T @ A_d).tolist()
        mbs.AddObject(ei.ObjectJointPrismaticX(markerNumbers=[m0, m1], rotationMarker0=rm0,
                                               rotationMarker1=np.eye(3).tolist()))
        K = np.zeros((6, 6))
        C = np.zeros((6, 6))
        K[0, 0], C[0, 0] = dev.stiffness_n_m, dev.damping_n_s_m
        spring = mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[m0, m1], stiffness=K.tolist(), damping=C.tolist(), rotationMarker0=rm0,
            rotationMarker1=np.eye(3).tolist()))
        asm.damper_nodes.append(nd)
        asm.damper_springs.append(spring)
        asm.damper_ref[i] = pos
        if dev.cable_tension_n > 0:
            l_cab = L - dev.location_m
            if options.cable == "steel":
                area = dev.cable_tension_n / CABLE_YIELD_STRESS_PA
                k_cab = STEEL_YOUNGS_MODULUS_PA * area / l_cab
                cab = mbs.AddObject(ei.ObjectConnectorSpringDamper(
                    markerNumbers=[mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nd)), tip_markers[i]],
                    referenceLength=l_cab - dev.cable_tension_n / k_cab, stiffness=k_cab))
            else:
                k_cab = 0.0
                cab = mbs.AddObject(ei.ObjectConnectorSpringDamper(
                    markerNumbers=[mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nd)), tip_markers[i]],
                    referenceLength=l_cab, stiffness=0.0, force=dev.cable_tension_n))
            asm.cables.append(cab)
            ks.append(k_cab)
    asm.cable_stiffness_n_m = np.array(ks)
    # nacelle damper: a point mass sliding side-to-side with the hub
    nd_dev = devices.nacelle
    ndn = mbs.AddNode(ei.NodePoint(referenceCoordinates=[0.0, 0.0, 0.0]))
    mbs.AddObject(ei.MassPoint(mass=nd_dev.mass_kg, nodeNumber=ndn))
    mn = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ndn, coordinate=k)) for k in range(3)]
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mh[0], mn[0]]))
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[2], mn[2]]))
    asm.nacelle_damper_spring = mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(
        markerNumbers=[mh[1], mn[1]], stiffness=nd_dev.stiffness_n_m, damping=nd_dev.damping_n_s_m))
    asm._nacelle_damper_node = ndn


def _add_load_carrier(asm: Assembly, options: MultibodyOptions, two_way: bool):
    """The nodal loads (aerodynamics; updated every step) through one generic object: over the
    blade nodes (ge), or over the hub node and the modal coordinates (ffrf, generalized forces)."""
    mbs = asm.mbs
    nn = asm.blade_ref.shape[1]
    asm.n_load = 6 * 3 * nn
    asm.load_coord = (np.arange(3)[:, None, None] * nn * 6 + np.arange(nn)[None, :, None] * 6
                      + np.arange(3)[None, None, :])
    if options.blade == "ge":
        carrier_nodes = [n for nodes in asm.blade_nodes for n in nodes]
        asm.carrier_size = asm.n_load
    else:
        carrier_nodes = [asm.hub_node] + [fb.modal_node for fb in asm.floating]
        asm.carrier_size = 6 + sum(fb.node_psi.shape[2] for fb in asm.floating)
    jac = {}
    if options.load_jacobian == "zero":
        # the loads do not depend on the state within a step: declare a zero Jacobian, or
        # Exudyn differentiates this object numerically over all its coordinates
        zero = exu.MatrixContainer()
        zero.Initialize(asm.carrier_size, asm.carrier_size, False)
        asm._zero_jacobian = zero
        jac = {"jacobianUserFunction": lambda mbs_, t, i, q, q_t, f2, f2t: zero}
    if two_way:
        if options.blade != "ge":
            raise ModelInputError("blade = 'ffrf' takes one-way aerodynamics only (two-way: blade = 'ge')")
        # the two-way aerodynamic damping (multibody_model/aero_coupling.py), set every step
        d0 = exu.MatrixContainer()
        d0.Initialize(asm.n_load, asm.n_load, False)
        jac["dampingMatrix"] = d0
    asm.load_object = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=carrier_nodes, forceVector=[0.0] * asm.carrier_size,
                                                         **jac))


def _read_coordinates(asm: Assembly, devices: DeviceSet, omega0_rad_s: float):
    """After mbs.Assemble(): the ODE2 indices of the nodes, and the floating blades' first
    geometric stiffness and pre-roll dashpots."""
    mbs = asm.mbs
    nh = asm.hub_node
    for i in range(3):
        for k, n in enumerate(asm.blade_nodes[i] if asm.blade_nodes else ()):
            asm.blade_coord[i, k] = mbs.GetNodeODE2Index(n) + np.arange(3)
    asm.hub_coord = mbs.GetNodeODE2Index(nh) + np.arange(6)
    for i, n in enumerate(asm.damper_nodes):
        asm.damper_coord[i] = mbs.GetNodeODE2Index(n) + np.arange(3)
    if devices.has_dampers:
        asm.nacelle_damper_coord = mbs.GetNodeODE2Index(asm._nacelle_damper_node) + 1
    if asm.floating:
        asm.modal_coord = np.array([mbs.GetNodeODE2Index(fb.modal_node) + np.arange(fb.node_psi.shape[2])
                                    for fb in asm.floating])
        extra = [asm.modal_coord.ravel()]
        if asm.cables:
            extra += [asm.hub_coord] + [mbs.GetNodeODE2Index(nd) + np.arange(6) for nd in asm.damper_nodes]
        asm.extra_index = np.concatenate(extra)
        asm._psi_all = np.array([fb.node_psi for fb in asm.floating])
        if asm.cables:
            nm = asm.modal_coord.shape[1]
            asm._cable_index = [np.concatenate([np.arange(i * nm, (i + 1) * nm), 3 * nm + np.arange(4),
                                                3 * nm + 6 + 6 * i + np.arange(3)]) for i in range(3)]
        asm.set_floating_terms(mbs.systemData.GetODE2Coordinates(), omega0_rad_s, asm.psi_start, None)
        asm.set_tip_damping(asm.preroll_damping)
