"""The reduced model's coordinates measured on the multibody state (docs/model.md §2).

With the hub at p_h, blade i's unit vectors e_i, e_j at its azimuth psi_i (the rotating frame)
and the tip at p_tip:  q_i,in = (p_tip - p_h) . e_j,  q_i,out = (p_tip - p_h) . X,
d_i = (p_damper - p_x0) . e_j (the damper relative to the blade at x0), qn_in / qn_out the hub's
Y / X, dn_in the nacelle damper's Y relative to the hub. Velocities are the time derivatives of
these rotating-frame coordinates (de_j/dt = -psi' e_i).

For feedback, the blade coordinates are instead the mass-weighted projections of the whole
deflection onto the reduced model's mode shapes, q = sum_k m_k phi(x_k) v_k / sum_k m_k phi(x_k)^2
(a modal filter): the tip alone also carries the higher blade modes, and the LQR's tip-velocity
feedback, applied at x0, destabilises them (spillover) - the reduced model has no such modes.
"""
from __future__ import annotations

import numpy as np

from .system import Assembly

__all__ = ["Observer"]

_TWO_PI_3 = 2 * np.pi / 3


class Observer:
    def __init__(self, asm: Assembly):
        self.asm = asm
        self.h = asm.hub_coord
        self.has_d = asm.damper_coord is not None
        self.k0 = asm.damper_node_index
        if self.has_d:
            self.dmp = asm.damper_coord
            self.dmp_ref = asm.damper_ref
            self.nd = asm.nacelle_damper_coord
        self.pv = None          # (positions, velocities) of the blade nodes at the last state()
        self.offsets = np.arange(3) * _TWO_PI_3
        self.w_in = self.w_out = None
        self._psi_cached = None
        self._frames_cached = None

    def set_modal_filter(self, x_nodes, node_mass, phi_in, phi_out):
        """Weights of the modal projection (node positions from the root, lumped node masses)."""
        pi, po = phi_in(x_nodes), phi_out(x_nodes)
        self.w_in = node_mass * pi / np.sum(node_mass * pi**2)
        self.w_out = node_mass * po / np.sum(node_mass * po**2)

    def modal_state(self, qv, vv, base=None):
        """Like state(), with the blade coordinates from the modal projection; base = the
        (x, psi, psi_dot) state() already gave for this qv, vv."""
        x, psi, psi_dot = base if base is not None else self.state(qv, vv)
        x = x.copy()
        ei, ej = self.frames(psi)
        ph = qv[self.h[:3]]
        vh = vv[self.h[:3]]
        P, V = self.pv if base is not None else self.asm.blade_positions(qv, vv)
        r = P - ph                                           # (3, n, 3)
        v = V - vh
        rin = np.einsum("bnj,bj->bn", r, ej)
        vin = np.einsum("bnj,bj->bn", v, ej) - psi_dot * np.einsum("bnj,bj->bn", r, ei)
        x[[0, 2, 4]] = rin @ self.w_in
        x[[12, 14, 16]] = vin @ self.w_in
        x[[8, 9, 10]] = r[:, :, 0] @ self.w_out
        x[[20, 21, 22]] = v[:, :, 0] @ self.w_out
        return x, psi, psi_dot

    def azimuth(self, qv, vv):
        return self.asm.psi_start - qv[self.h[3]], -vv[self.h[3]]

    def frames(self, psi):
        """(e_i, e_j) of the three blades (3, 3) at hub azimuth psi (cached for the last psi)."""
        if psi == self._psi_cached:
            return self._frames_cached
        ps = psi + self.offsets
        s, c = np.sin(ps), np.cos(ps)
        ei = np.zeros((3, 3))
        ej = np.zeros((3, 3))
        ei[:, 1], ei[:, 2] = s, c
        ej[:, 1], ej[:, 2] = c, -s
        self._psi_cached, self._frames_cached = psi, (ei, ej)
        return ei, ej

    def state(self, qv, vv):
        """x = [q; q'] (24,) in ALL_DOFS order, the azimuth psi [rad] and its rate [rad/s]."""
        psi, psi_dot = self.azimuth(qv, vv)
        ei, ej = self.frames(psi)
        ph = qv[self.h[:3]]
        vh = vv[self.h[:3]]
        P, V = self.pv = self.asm.blade_positions(qv, vv)
        rt = P[:, -1] - ph
        vt = V[:, -1] - vh
        x = np.zeros(24)
        q_in = np.einsum("ij,ij->i", rt, ej)
        v_in = np.einsum("ij,ij->i", vt, ej) - psi_dot * np.einsum("ij,ij->i", rt, ei)
        x[[0, 2, 4]] = q_in
        x[[12, 14, 16]] = v_in
        x[[8, 9, 10]] = rt[:, 0]
        x[[20, 21, 22]] = vt[:, 0]
        x[6], x[11] = ph[1], ph[0]
        x[18], x[23] = vh[1], vh[0]
        if self.has_d:
            rd = self.dmp_ref + qv[self.dmp] - P[:, self.k0]
            vd = vv[self.dmp] - V[:, self.k0]
            x[[1, 3, 5]] = np.einsum("ij,ij->i", rd, ej)
            x[[13, 15, 17]] = np.einsum("ij,ij->i", vd, ej) - psi_dot * np.einsum("ij,ij->i", rd, ei)
            x[7] = qv[self.nd] - ph[1]
            x[19] = vv[self.nd] - vh[1]
        return x, psi, psi_dot

    def cables(self, qv, len_ref, t_cab, kind, length_offset=None):
        """Tension (3,) [N] and the cable's force on each damper along -d (3,) [N], from the blade
        positions of the last state() (which must be of this qv); length_offset (3,) [m]: added to
        the straight-line lengths (Assembly.cable_length_offset)."""
        if not self.has_d or not self.asm.cables:
            return np.zeros(3), np.zeros(3)
        psi = self.asm.psi_start - qv[self.h[3]]
        _, ej = self.frames(psi)
        P = self.pv[0]
        span = P[:, -1] - self.dmp_ref - qv[self.dmp]
        length = np.linalg.norm(span, axis=1)
        if kind == "steel":
            off = 0.0 if length_offset is None else length_offset
            tension = self.asm.cable_stiffness_n_m * (length + off - len_ref)
        else:
            tension = np.asarray(t_cab, dtype=float).copy()
        fc = -tension * np.einsum("ij,ij->i", span / length[:, None], ej)
        return tension, fc
