"""The reduced model as matrices: M, C, K at a time, and first-order state-space forms.

x = [q; q'] over the active DOFs; x' = A(t) x + Bu(t) u + (forcing). The cable is not in A
(as in the paper's design model, Section 4.4); cable_stiffness() gives its linearisation.
"""
from __future__ import annotations

import numpy as np

from . import matrices as mx
from .dofs import ACTUATORS, ALL_DOFS, D, DN_IN, active_dofs

__all__ = ["ReducedSystem"]


class ReducedSystem:
    """M(t), C(t), K(t) of one configuration (parameter vector p) on its active DOFs."""

    def __init__(self, p: np.ndarray, with_dampers: bool, hold: tuple = ()):
        """hold: names of DOFs held at zero (e.g. ('qn_in', 'qn_out') for a rigid nacelle)."""
        self.p = np.array(p, dtype=float)
        self.hold = tuple(hold)
        self.active = np.array([i for i in active_dofs(with_dampers) if ALL_DOFS[i] not in self.hold],
                               dtype=np.int64)
        self.dof_names = tuple(ALL_DOFS[i] for i in self.active)
        self.n = len(self.active)
        self.omega = float(p[mx.P_OMEGA])
        self.with_dampers = with_dampers

    @property
    def period_s(self) -> float:
        """Rotor period 2 pi / Omega [s] (inf when parked)."""
        return np.inf if self.omega == 0 else 2 * np.pi / self.omega

    def mck(self, t: float):
        M, C, K = (np.zeros((12, 12)) for _ in range(3))
        mx.assemble(float(t), self.p, M, C, K)
        ix = np.ix_(self.active, self.active)
        return M[ix], C[ix], K[ix]

    def forcing(self, t: float) -> np.ndarray:
        f = np.zeros(12)
        mx.forcing(float(t), self.p, f)
        return f[self.active]

    def input_matrix(self) -> np.ndarray:
        """Bu (n x 4): actuator k pushes its damper (Eq. 27); the reaction on the blade does no
        work in the relative coordinate d, so only the damper rows carry it."""
        B = np.zeros((12, 4))
        for k, i in enumerate([*D, DN_IN]):
            B[i, k] = 1.0
        return B[self.active] if self.with_dampers else np.zeros((self.n, 4))

    def cable_stiffness(self, q: np.ndarray | None = None) -> np.ndarray:
        """-d(f_cable)/dq at q (default rest): the cables' tangent stiffness (n x n)."""
        qf = np.zeros(12)
        if q is not None:
            qf[self.active] = q
        f = np.zeros(12)
        J = np.zeros((12, 12))
        mx.cable_forces(qf, self.p, f, J, True)
        return -J[np.ix_(self.active, self.active)]

    def state_matrix(self, t: float, include_cable: bool = False) -> np.ndarray:
        M, C, K = self.mck(t)
        if include_cable:
            K = K + self.cable_stiffness()
        Minv = np.linalg.inv(M)
        n = self.n
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -Minv @ K
        A[n:, n:] = -Minv @ C
        return A

    def input_state_matrix(self, t: float) -> np.ndarray:
        M, _, _ = self.mck(t)
        B = np.zeros((2 * self.n, 4))
        B[self.n:] = np.linalg.solve(M, self.input_matrix())
        return B

    def gyroscopic_only(self) -> "ReducedSystem":
        """The same system with structural and damper damping removed (the rotation terms stay)."""
        p = self.p.copy()
        p[[mx.P_SBI, mx.P_SBO, mx.P_CNS, mx.P_CNF, mx.P_CND]] = 0.0
        for i in range(3):
            p[mx.P_BLADE0 + mx.P_BLADE_STRIDE * i + mx.B_CBD] = 0.0
        return ReducedSystem(p, self.with_dampers, self.hold)

    def embed_gain(self, gain_active: np.ndarray) -> np.ndarray:
        """A (4, 2n) gain on the active states as the (4, 24) gain on all 12 DOFs."""
        G = np.zeros((4, 24))
        G[:, self.active] = gain_active[:, :self.n]
        G[:, 12 + self.active] = gain_active[:, self.n:]
        return G

    actuator_names = ACTUATORS
