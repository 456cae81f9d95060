"""The floating-frame blade (`--multibody-blade ffrf`): each blade an Exudyn ObjectFFRFreducedOrder whose
floating frame is the hub's rigid-body node, its elastic motion a few modes of the condensed
finite-element blade (blade_fe.py) in that frame.

Mode basis (Craig-Bampton-like for a clamped root): the lowest `n_eigen` eigenmodes of the
parked blade plus the static deflections under a unit force in X, Y, Z at the damper's node and
at the tip (where the damper's slide and the cable act), made mass-orthonormal together (the
reduced eigenproblem of the combined basis). Exudyn's reduced-order FFRF is linear elastic in
the floating frame and has no geometric stiffening; the geometric stiffness of the centrifugal
axial force (blade_fe.axial_force_per_omega2, this blade's damper mass included), of gravity's
radial component and of the cable's compression, and the outer blade's foreshortening in the
cable's length, are set before every step on the modal coordinates
(assembly.Assembly.set_floating_terms, docs/ffrf.md). Structural damping: stiffness proportional
per part, as the geometrically exact beams' dashpots.

The damper's slide needs a rigid marker on the blade: four massless mesh nodes 1 m off the axis
at the damper's node (along the section's y and z, both signs) move with the node's condensed
rotation (linearised), so a MarkerSuperElementRigid on them has the section's frame.

What this blade does not have (against the geometrically exact one): rotary inertia, torsion
dynamics (condensed), the large-deflection coupling of linear modes about the undeformed blade
(only the cable's foreshortening is added), two-way aerodynamics. `validate` compares the two.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh

import exudyn as exu
import exudyn.itemInterface as ei
from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface
from exudyn.rigidBodyUtilities import RotationMatrixX

from .blade_fe import BladeFE

__all__ = ["blade_modes", "FFRF_EIGEN_MODES", "FloatingBlade", "add_floating_blade", "rotation_x",
           "matrix_container"]

FFRF_EIGEN_MODES = 8
"""Eigenmodes per blade (up to about 12 Hz on the NREL 5 MW), plus six static modes."""

VIRTUAL_OFFSET_M = 1.0
"""Distance of the four massless marker nodes from the axis at the damper's node [m]."""


rotation_x = RotationMatrixX
"""Rotation matrix about X by an angle [rad] (Exudyn's, the rotation of an Rxyz node about X)."""


def matrix_container(a: np.ndarray) -> exu.MatrixContainer:
    """A sparse Exudyn MatrixContainer of a dense matrix."""
    m = exu.MatrixContainer()
    m.SetWithDenseMatrix(np.asarray(a, dtype=float), useDenseMatrix=False)
    return m


def blade_modes(fe: BladeFE, n_eigen: int = FFRF_EIGEN_MODES, static_nodes=()) -> np.ndarray:
    """(3n, nm) mode basis of one blade (azimuth-0 frame, condensed coordinates), mass-
    orthonormal: eigenmodes plus unit-force static modes at the given node indices (1..n, node 0
    clamped)."""
    M = np.diag(fe.M)
    w2, V = eigh(fe.K, M)
    basis = [V[:, :n_eigen]]
    for k in static_nodes:
        F = np.zeros((fe.K.shape[0], 3))
        F[3 * (k - 1): 3 * k] = np.eye(3)
        basis.append(np.linalg.solve(fe.K, F))
    B = np.column_stack(basis)
    # orthonormalise the combined basis: the reduced eigenproblem (drops nothing: the static
    # modes at two nodes are independent of each other and of the eigenmodes)
    Kr, Mr = B.T @ fe.K @ B, B.T @ M @ B
    Kr, Mr = 0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T)
    _, Y = eigh(Kr, Mr)
    return B @ Y


@dataclass
class FloatingBlade:
    """One blade in the system: its Exudyn items and what the driver needs to read it."""
    obj: int                      # ObjectFFRFreducedOrder
    modal_node: int
    node_psi: np.ndarray          # (n + 1, 3, nm) mode basis on the blade's axis nodes 0..n, hub frame at the start
    node_ref: np.ndarray          # (n + 1, 3) reference positions in the hub frame [m]
    k_centrifugal: np.ndarray     # (nm, nm) geometric stiffness per Omega^2 [N s^2 / m]
    k_gravity: np.ndarray         # (nm, nm) geometric stiffness per unit radial acceleration [N s^2/m^2] (gravity)
    g_outer: np.ndarray           # (nm, nm) Psi^T G Psi of a unit axial force from the damper's node to the tip:
                                  # the outer blade's foreshortening is q^T g_outer q / 2 [m], its compression's
                                  # geometric stiffness -T g_outer
    d_tip: np.ndarray             # (nm, nm) a unit isotropic dashpot at the tip, on the modes
    tip_mesh_node: int
    x0_rigid_nodes: tuple         # mesh nodes of the damper's rigid marker (empty without damper)


def _mesh(fe: BladeFE, R_b: np.ndarray, r_hub: float, psi_c: np.ndarray, k_x0: int | None):
    """Mesh node positions (hub frame) and the mode basis on them for the blade turned by R_b."""
    n = fe.n_nodes
    nm = psi_c.shape[1]
    axis = np.zeros((n + 1, 3, nm))
    axis[1:] = psi_c.reshape(n, 3, nm)
    pos = [(r_hub + x) * np.array([0.0, 0.0, 1.0]) for x in fe.x_nodes_m]
    psi = list(axis)
    rigid = ()
    if k_x0 is not None:
        rot = np.zeros((3, nm))
        if k_x0 > 0:
            rot = (fe.rotation_map @ psi_c).reshape(n, 3, nm)[k_x0 - 1]
        F = fe.node_frames[k_x0]
        first = len(pos)
        for d in (F[:, 1], -F[:, 1], F[:, 2], -F[:, 2]):
            dv = VIRTUAL_OFFSET_M * d
            pos.append(pos[k_x0] + dv)
            psi.append(axis[k_x0] + np.cross(rot.T, dv).T)        # u + theta x d, per mode
        rigid = tuple(range(first, first + 4))
    pos = np.array(pos) @ R_b.T
    psi = np.einsum("ij,kjm->kim", R_b, np.array(psi))
    return pos, psi, rigid


def add_floating_blade(mbs, hub_node: int, fe: BladeFE, psi_c: np.ndarray, R_b: np.ndarray, r_hub: float,
                       axial_per_omega2: np.ndarray, axial_per_acceleration: np.ndarray, beta: dict,
                       k_x0: int | None, gravity: np.ndarray | None) -> FloatingBlade:
    """Add one floating-frame blade on the hub's rigid-body node (its floating frame); R_b turns
    the azimuth-0 blade to this one; psi_c the mode basis (blade_modes). Element axial forces per
    Omega^2 and per unit outward acceleration give the geometric stiffnesses; beta:
    stiffness-proportional damping [s] per part."""
    nm = psi_c.shape[1]
    pos, mesh_psi, rigid = _mesh(fe, R_b, r_hub, psi_c, k_x0)
    n_mesh = pos.shape[0]
    mass = np.zeros(n_mesh)
    mass[:fe.n_nodes + 1] = fe.node_mass_kg
    fem = FEMinterface()
    fem.nodes = {"Position": pos}
    fem.massMatrix = sp.csr_matrix(sp.diags(np.repeat(mass, 3)))
    fem.stiffnessMatrix = sp.csr_matrix((3 * n_mesh, 3 * n_mesh))   # the modal stiffness is set below
    fem.modeBasis = {"matrix": mesh_psi.reshape(3 * n_mesh, nm), "type": "NormalModes"}
    cms = ObjectFFRFreducedOrderInterface(fem)
    k_el = psi_c.T @ fe.K @ psi_c
    k_c = psi_c.T @ fe.geometric_stiffness(axial_per_omega2) @ psi_c
    k_g = psi_c.T @ fe.geometric_stiffness(axial_per_acceleration) @ psi_c
    x_mid = 0.5 * (fe.x_nodes_m[:-1] + fe.x_nodes_m[1:])
    outer = (x_mid > fe.x_nodes_m[k_x0]).astype(float) if k_x0 is not None else np.zeros_like(x_mid)
    g_o = psi_c.T @ fe.geometric_stiffness(outer) @ psi_c
    d_s = psi_c.T @ sum(beta[p] * fe.parts[p] for p in beta) @ psi_c
    tip = psi_c[-3:]
    d_tip = tip.T @ tip
    sym = lambda a: 0.5 * (a + a.T)      # noqa: E731
    k_el, k_c, k_g, g_o, d_s = sym(k_el), sym(k_c), sym(k_g), sym(g_o), sym(d_s)
    nmod = mbs.AddNode(ei.NodeGenericODE2(numberOfODE2Coordinates=nm, referenceCoordinates=[0.0] * nm,
                                          initialCoordinates=[0.0] * nm, initialCoordinates_t=[0.0] * nm))
    mc = matrix_container
    obj = mbs.AddObject(ei.ObjectFFRFreducedOrder(
        nodeNumbers=[hub_node, nmod], stiffnessMatrixReduced=mc(k_el),
        massMatrixReduced=mc(cms.massMatrixReduced), dampingMatrixReduced=mc(d_s),
        modeBasis=cms.modeBasis, referencePositions=cms.xRef, mass=cms.totalMass,
        inertia=cms.inertiaLocal, centerOfMass=cms.chiU,
        mPsiTildePsi=cms.mPsiTildePsi, mPsiTildePsiTilde=cms.mPsiTildePsiTilde, mPhitTPsi=cms.mPhitTPsi,
        mPhitTPsiTilde=cms.mPhitTPsiTilde, mXRefTildePsi=cms.mXRefTildePsi,
        mXRefTildePsiTilde=cms.mXRefTildePsiTilde, computeFFRFterms=True))
    if gravity is not None:
        mbs.AddLoad(ei.LoadMassProportional(markerNumber=mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=obj)),
                                            loadVector=list(gravity)))
    n = fe.n_nodes
    return FloatingBlade(obj=obj, modal_node=nmod, node_psi=mesh_psi[:n + 1], node_ref=pos[:n + 1],
                         k_centrifugal=k_c, k_gravity=k_g, g_outer=g_o, d_tip=d_tip, tip_mesh_node=n,
                         x0_rigid_nodes=rigid)
