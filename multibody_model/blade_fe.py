"""A linear finite-element model of one blade, the basis of the floating-frame blade
(multibody_model/ffrf.py).

Two-node Timoshenko beam elements (6 DOF per node) on the geometrically exact beams' grid and
sections (sections.py): each element's principal axes at its mean twist, the same node frames
(sections.section_frame), lumped translational node masses as the geometrically exact beams'
lumped mass, clamped at the root. The rotary inertias are dropped (the geometrically exact beams
keep theirs; the two formulations' parked frequencies stay within 0.2 %, tests/test_ffrf.py) so
the rotations are massless and are condensed statically (Guyan, exact for the stiffness): the mesh a floating frame sees has
translations only, as Exudyn's ObjectFFRFreducedOrder needs.

Built for the blade at azimuth 0 of assembly.py (radial +Z, in-plane +Y, flap +X); other blades
are this one turned about X.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from .sections import BladeBeamSections, section_frame

__all__ = ["BladeFE", "blade_fe", "element_stiffness", "element_geometric_stiffness", "axial_force_per_omega2",
           "outboard_mass"]

_PARTS = ("axial", "torsion", "flap", "edge")


def element_stiffness(le: float, k6: np.ndarray) -> dict[str, np.ndarray]:
    """Local 12 x 12 Timoshenko stiffness, split by part (axial, torsion, flap = bending about
    local y (deflection along z), edge = about local z), DOFs (ux, uy, uz, rx, ry, rz) per node;
    k6 the section's diagonal [EA, GAy, GAz, GJ, EIy, EIz]."""
    ea, ga_y, ga_z, gj, ei_y, ei_z = (float(k6[i, i]) for i in range(6))
    out = {p: np.zeros((12, 12)) for p in _PARTS}
    K = out["axial"]
    K[0, 0] = K[6, 6] = ea / le
    K[0, 6] = K[6, 0] = -ea / le
    K = out["torsion"]
    K[3, 3] = K[9, 9] = gj / le
    K[3, 9] = K[9, 3] = -gj / le
    # edge: bending in the x-y plane (v, rz); flap: in the x-z plane (w, ry), opposite coupling signs
    for part, ei, ga, (u1, r1, u2, r2), s in (("edge", ei_z, ga_y, (1, 5, 7, 11), 1.0),
                                               ("flap", ei_y, ga_z, (2, 4, 8, 10), -1.0)):
        phi = 12.0 * ei / (ga * le**2)
        a = ei / (le**3 * (1.0 + phi))
        B = a * np.array([[12, s * 6 * le, -12, s * 6 * le],
                          [s * 6 * le, (4 + phi) * le**2, -s * 6 * le, (2 - phi) * le**2],
                          [-12, -s * 6 * le, 12, -s * 6 * le],
                          [s * 6 * le, (2 - phi) * le**2, -s * 6 * le, (4 + phi) * le**2]])
        idx = np.array([u1, r1, u2, r2])
        out[part][np.ix_(idx, idx)] = B
    return out


def element_geometric_stiffness(le: float, axial_force_n: float) -> np.ndarray:
    """Local 12 x 12 consistent geometric stiffness of an axial force N (tension > 0) for
    cubic bending in both planes."""
    g = axial_force_n / (30.0 * le)
    G = np.zeros((12, 12))
    for (u1, r1, u2, r2), s in (((1, 5, 7, 11), 1.0), ((2, 4, 8, 10), -1.0)):
        B = g * np.array([[36, s * 3 * le, -36, s * 3 * le],
                          [s * 3 * le, 4 * le**2, -s * 3 * le, -le**2],
                          [-36, -s * 3 * le, 36, -s * 3 * le],
                          [s * 3 * le, -le**2, -s * 3 * le, 4 * le**2]])
        idx = np.array([u1, r1, u2, r2])
        G[np.ix_(idx, idx)] = B
    return G


def axial_force_per_omega2(x_nodes_m: np.ndarray, node_mass_kg: np.ndarray, hub_radius_m: float,
                           point_masses=()) -> np.ndarray:
    """(n_elements,) centrifugal axial force per rotor speed squared [N s^2] of each element:
    the lumped node masses outboard of it (and point masses (x [m], m [kg]) riding on the
    blade, e.g. a damper), times their radius."""
    r = hub_radius_m + x_nodes_m
    outboard = np.cumsum((node_mass_kg * r)[::-1])[::-1]       # sum over nodes k >= j
    N = outboard[1:].copy()
    x_mid = 0.5 * (x_nodes_m[:-1] + x_nodes_m[1:])
    for xp, mp in point_masses:
        N += mp * (hub_radius_m + xp) * (x_mid < xp)
    return N


def outboard_mass(x_nodes_m: np.ndarray, node_mass_kg: np.ndarray, point_masses=()) -> np.ndarray:
    """(n_elements,) mass outboard of each element [kg] (lumped node masses and point masses
    (x [m], m [kg])): the axial force per unit radial acceleration, e.g. of gravity."""
    outboard = np.cumsum(node_mass_kg[::-1])[::-1]
    N = outboard[1:].copy()
    x_mid = 0.5 * (x_nodes_m[:-1] + x_nodes_m[1:])
    for xp, mp in point_masses:
        N += mp * (x_mid < xp)
    return N


@dataclass
class BladeFE:
    """The condensed blade: translations of nodes 1..n (node 0 is clamped), 3 n coordinates in
    the hub frame of the blade at azimuth 0; rotations recovered by `rotation_map`."""
    x_nodes_m: np.ndarray               # (n + 1,)
    node_mass_kg: np.ndarray            # (n + 1,) lumped (node 0's sits on the hub)
    node_frames: np.ndarray             # (n + 1, 3, 3) section frames (columns x, y, z)
    K: np.ndarray                       # (3n, 3n) condensed elastic stiffness [N/m]
    parts: dict                         # condensed stiffness by part (axial, torsion, flap, edge)
    M: np.ndarray                       # (3n,) lumped mass [kg]
    rotation_map: np.ndarray            # (3n, 3n): node rotations (3 per node) from the translations
    _T: np.ndarray = None               # (6n, 3n) all free DOFs from the translations
    _elem_frames: np.ndarray = None     # (n, 3, 3) element principal frames

    @property
    def n_nodes(self) -> int:
        return self.x_nodes_m.size - 1

    def condense(self, K6: np.ndarray) -> np.ndarray:
        """A (6n, 6n) matrix on all free DOFs (same order as the stiffness) projected on the
        condensed coordinates with the stiffness's static condensation, T^T K6 T."""
        return self._T.T @ K6 @ self._T

    def geometric_stiffness(self, axial_force_n: np.ndarray) -> np.ndarray:
        """(3n, 3n) condensed geometric stiffness of element axial forces (n_elements,) [N]."""
        return self.condense(self._assemble_free([element_geometric_stiffness(le, N) for le, N in
                                                  zip(np.diff(self.x_nodes_m), axial_force_n)], self._elem_frames))

    def _assemble_free(self, k_locals, frames) -> np.ndarray:
        n = self.n_nodes
        K = np.zeros((6 * (n + 1), 6 * (n + 1)))
        for e, (kl, R) in enumerate(zip(k_locals, frames)):
            Te = np.kron(np.eye(4), R.T)          # local = R^T global, per 3-vector
            idx = slice(6 * e, 6 * e + 12)
            K[idx, idx] += Te.T @ kl @ Te
        return K[6:, 6:]                           # root clamped


def _element_frames(sec: BladeBeamSections, section_frame) -> np.ndarray:
    e_r, e_in = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
    tw = 0.5 * (sec.twist_nodes_rad[:-1] + sec.twist_nodes_rad[1:])
    return np.array([section_frame(e_r, e_in, float(t)) for t in tw])


def blade_fe(sec: BladeBeamSections) -> BladeFE:
    """The condensed finite-element blade of these sections (the blade at azimuth 0)."""
    x = sec.x_nodes_m
    n = x.size - 1
    le = np.diff(x)
    m_el = sec.mass * le
    node_mass = np.concatenate((m_el, [0.0])) * 0.5 + np.concatenate(([0.0], m_el)) * 0.5
    frames = _element_frames(sec, section_frame)
    e_r, e_in = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
    node_frames = np.array([section_frame(e_r, e_in, float(t)) for t in sec.twist_nodes_rad])
    k_el = [element_stiffness(float(le[e]), sec.stiffness[e]) for e in range(n)]
    fe = BladeFE(x_nodes_m=x, node_mass_kg=node_mass, node_frames=node_frames, K=None, parts={},
                 M=np.repeat(node_mass[1:], 3), rotation_map=None)
    fe._elem_frames = frames
    parts6 = {p: fe._assemble_free([k[p] for k in k_el], frames) for p in _PARTS}
    K6 = sum(parts6.values())
    t_idx = (6 * np.arange(n)[:, None] + np.arange(3)[None, :]).ravel()
    r_idx = (6 * np.arange(n)[:, None] + 3 + np.arange(3)[None, :]).ravel()
    Krr = cho_factor(K6[np.ix_(r_idx, r_idx)])
    R_t = -cho_solve(Krr, K6[np.ix_(r_idx, t_idx)])      # rotations from translations (massless)
    T = np.zeros((6 * n, 3 * n))
    T[t_idx, np.arange(3 * n)] = 1.0
    T[r_idx] = R_t
    fe._T = T
    fe.K = T.T @ K6 @ T
    fe.K = 0.5 * (fe.K + fe.K.T)
    fe.parts = {p: T.T @ parts6[p] @ T for p in _PARTS}
    fe.rotation_map = R_t
    return fe

