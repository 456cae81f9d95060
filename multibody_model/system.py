"""The built Exudyn system (Assembly): the indices that drive and read it, and what the
floating-frame blades set before every step (multibody_model/ffrf.py). Built by
multibody_model/assembly.py build_assembly."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import block_diag

from .ffrf import matrix_container, rotation_x
from .sections import BladeBeamSections

__all__ = ["Assembly"]


@dataclass
class Assembly:
    """The built system and the indices needed to drive and read it."""
    mbs: object
    sc: object
    sections: BladeBeamSections
    psi_start: float
    hub_node: int
    hub_coord: np.ndarray                 # ODE2 indices of the hub's 6 coordinates
    blade_nodes: list                     # per blade: node numbers root..tip
    blade_coord: np.ndarray               # (3, n_nodes, 3) ODE2 indices of nodal displacements
    blade_ref: np.ndarray                 # (3, n_nodes, 3) reference positions [m]
    damper_node_index: int                # index along the blade of the node at x0
    damper_nodes: list = field(default_factory=list)
    damper_coord: np.ndarray | None = None    # (3, 3) ODE2 indices of damper displacements
    damper_ref: np.ndarray | None = None      # (3, 3)
    damper_springs: list = field(default_factory=list)   # RigidBodySpringDamper object numbers
    element_damping_object: int = -1         # the blades' structural damping (ELEMENT_DAMPING 'matrix')
    nacelle_damper_coord: int = -1            # ODE2 index of the nacelle damper's Y
    nacelle_damper_spring: int = -1
    cables: list = field(default_factory=list)
    cable_stiffness_n_m: np.ndarray | None = None
    hub_drive: int = -1                       # the constraint prescribing the hub rotation
    preroll_dashpots: list = field(default_factory=list)   # tip dashpots used before t = 0
    preroll_damping: float = 0.0              # their damping [N s/m]
    preroll_hub_dashpots: list = field(default_factory=list)
    preroll_hub_damping: list = field(default_factory=list)
    load_object: int = -1                     # ObjectGenericODE2 carrying the nodal loads
    load_coord: np.ndarray | None = None      # (3, n_nodes, 3) positions in its force vector
    n_load: int = 0
    load_weights: np.ndarray | None = None    # (n_nodes, n_station) [m]
    damper_k: np.ndarray | None = None        # (4,) passive stiffness, blades then nacelle
    damper_c: np.ndarray | None = None
    blade: str = "ge"                         # formulation (BLADE_FORMULATIONS)
    floating: list = field(default_factory=list)   # ffrf: a FloatingBlade per blade
    modal_coord: np.ndarray | None = None     # ffrf: (3, nm) ODE2 indices of the modal coordinates
    carrier_size: int = 0                     # ffrf: size of the load carrier's force vector
    gravity_m_s2: float = 0.0
    _extra_size: int = 0
    extra_index: np.ndarray | None = None     # ffrf: ODE2 indices of the modal_extra object's coordinates
    _psi_all: np.ndarray | None = None        # ffrf: (3, n_nodes, 3, nm) mode shapes of the axis nodes
    _cable_index: list | None = None          # ffrf: per blade, its cable's coordinates in the extra object
    modal_extra: int = -1                     # ffrf: ObjectGenericODE2 on the modal (+ hub, damper) coordinates
                                              # carrying the geometric stiffness, the cable terms, the pre-roll dashpots

    def blade_positions(self, qv: np.ndarray, vv: np.ndarray):
        """Absolute positions (3, n_nodes, 3) [m] and velocities [m/s] of the blade axis nodes."""
        if self.blade == "ge":
            return self.blade_ref + qv[self.blade_coord], vv[self.blade_coord]
        h = self.hub_coord
        A = rotation_x(qv[h[3]])
        w = vv[h[3]]
        mc = self.modal_coord
        r = np.einsum("bnjm,bm->bnj", self._psi_all, qv[mc])
        r += self.blade_ref
        r = r @ A.T
        u = np.einsum("bnjm,bm->bnj", self._psi_all, vv[mc]) @ A.T
        u[..., 1] -= w * r[..., 2]          # + (w X) x r
        u[..., 2] += w * r[..., 1]
        return r + qv[h[:3]], u + vv[h[:3]]

    def node_displacements(self, v: np.ndarray) -> np.ndarray:
        """(3, n_nodes, 3) blade node displacements of a (small) coordinate vector v about the
        reference configuration, e.g. an eigenvector."""
        if self.blade == "ge":
            return v[self.blade_coord]
        return np.array([fb.node_psi @ v[self.modal_coord[i]] for i, fb in enumerate(self.floating)]) + v[self.hub_coord[:3]]

    def carrier_force(self, f: np.ndarray, turned: float) -> np.ndarray:
        """The load carrier's force vector for nodal forces f (n_load, at load_coord, global
        components) with the hub turned by `turned` [rad] (ffrf: generalized forces)."""
        if self.blade == "ge":
            return f
        A = rotation_x(-turned)
        F = f[self.load_coord]                                   # (3, nn, 3) global
        Q = np.zeros(self.carrier_size)
        Q[:3] = F.sum(axis=(0, 1))     # hub translation; its rotations are all prescribed or locked
        nm = self.modal_coord.shape[1]
        for i, fb in enumerate(self.floating):
            Q[6 + i * nm: 6 + (i + 1) * nm] = np.einsum("kim,ki->m", fb.node_psi, F[i] @ A)
        return Q

    def set_floating_terms(self, qv: np.ndarray, omega: float, psi: float, tension_n=None,
                           hub_angle_end: float | None = None):
        """ffrf, before a step: the geometric stiffness of each blade's axial forces at rotor speed
        omega [rad/s] and blade-1 azimuth psi [rad] (centrifugal, gravity's radial component),
        and what the linear blade misses of each cable (tension_n (3,) [N] now): the outer
        blade's foreshortening c(q) = -q^T g_outer q / 2 in the cable's length. The cable's
        energy k (L + c - L_ref)^2 / 2 (T c for a constant tension) minus the connector's (whose
        reference length carries c at the step's start, cable_length_offset) is applied
        linearized on the coordinates of the blade's modes, the hub and the damper: force
        -T grad c, stiffness T hess c + k (g g^T + l g^T + g l^T), g = grad c, l = grad L
        (implicit within the step). The linearization point is the state at the step's start
        turned rigidly to the hub's angle at its end (hub_angle_end [rad], the drive's): the
        rotor turns 1.5 deg a step, which a linearization in the raw coordinates would read as
        a change of length (the damper's coordinates move on a chord, not an arc)."""
        if self.blade != "ffrf":
            return
        a = -self.gravity_m_s2 * np.cos(psi + 2 * np.pi * np.arange(3) / 3)     # outward radial acceleration
        nm = self.modal_coord.shape[1]
        n = self._extra_size
        K = np.zeros((n, n))
        for i, fb in enumerate(self.floating):
            K[i * nm:(i + 1) * nm, i * nm:(i + 1) * nm] = omega**2 * fb.k_centrifugal + a[i] * fb.k_gravity
        f = np.zeros(n)
        if self.cables and tension_n is not None:
            h = self.hub_coord
            z = qv.copy()
            if hub_angle_end is not None:
                # the rigid rotation of the step: hub angle to its end value, dampers carried along
                Rd = rotation_x(hub_angle_end - qv[h[3]])
                ph = qv[h[:3]]
                for i in range(3):
                    dc = self.damper_coord[i]
                    z[dc] = ph + Rd @ (self.damper_ref[i] + qv[dc] - ph) - self.damper_ref[i]
                z[h[3]] = hub_angle_end
            A = rotation_x(z[h[3]])
            kc = self.cable_stiffness_n_m
            for i, fb in enumerate(self.floating):
                q = z[self.modal_coord[i]]
                r_tip = A @ (fb.node_ref[-1] + fb.node_psi[-1] @ q)          # from the hub centre
                span = z[h[:3]] + r_tip - (self.damper_ref[i] + z[self.damper_coord[i]])
                e = span / np.linalg.norm(span)
                # on this blade's coordinates within the extra object: its modes, the hub's
                # translations and angle, its damper's translations
                idx = self._cable_index[i]
                g = np.zeros(idx.size)
                lg = np.zeros(idx.size)
                g[:nm] = -fb.g_outer @ q
                lg[:nm] = fb.node_psi[-1].T @ (A.T @ e)
                lg[nm:nm + 3] = e                                # the hub carries the tip
                lg[nm + 3] = e[2] * r_tip[1] - e[1] * r_tip[2]   # and turns it: e . (X x r_tip)
                lg[nm + 4:] = -e
                T = float(tension_n[i])
                Kb = np.zeros((idx.size, idx.size))
                Kb[:nm, :nm] = -T * fb.g_outer
                if kc[i] > 0:
                    gl = np.outer(g, lg + 0.5 * g)
                    Kb += kc[i] * (gl + gl.T)
                K[np.ix_(idx, idx)] += Kb
                f[idx] += -T * g + Kb @ z[self.extra_index[idx]]
        self.mbs.SetObjectParameter(self.modal_extra, "stiffnessMatrix", matrix_container(K))
        self.mbs.SetObjectParameter(self.modal_extra, "forceVector", f)

    def cable_length_offset(self, qv: np.ndarray) -> np.ndarray:
        """(3,) [m] what the linear floating-frame blade misses in each cable's length: the outer
        blade's foreshortening, -q^T g_outer q / 2 (the tip comes toward the damper as the blade
        bends). Zero for the geometrically exact blade."""
        if self.blade != "ffrf":
            return np.zeros(3)
        return np.array([-0.5 * qv[self.modal_coord[i]] @ fb.g_outer @ qv[self.modal_coord[i]]
                         for i, fb in enumerate(self.floating)])

    def set_tip_damping(self, c: float):
        """ffrf: the pre-roll tip dashpots [N s/m] (isotropic, on the modes)."""
        D = np.zeros((self._extra_size, self._extra_size))
        nm = self.modal_coord.shape[1]
        D[:3 * nm, :3 * nm] = block_diag(*(c * fb.d_tip for fb in self.floating))
        self.mbs.SetObjectParameter(self.modal_extra, "dampingMatrix", matrix_container(D))
