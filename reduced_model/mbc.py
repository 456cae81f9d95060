"""The Coleman (multi-blade coordinate) transform that makes an isotropic rotor time invariant.

Per blade trio q_i = z0 + zc cos(Psi_i) + zs sin(Psi_i), Psi_i = Omega t + Psi_0 + 2 pi i / 3
(Bir 2008, "Multi-blade coordinate transformation and its application to wind turbine analysis").
"""
from __future__ import annotations

import numpy as np

from .statespace import ReducedSystem

__all__ = ["coleman_matrix", "mbc_state_matrix"]


def _blade_groups(system: ReducedSystem):
    names = system.dof_names
    groups = []
    for trio in (("q1_in", "q2_in", "q3_in"), ("d1", "d2", "d3"), ("q1_out", "q2_out", "q3_out")):
        if all(n in names for n in trio):
            groups.append([names.index(n) for n in trio])
    return groups


def coleman_matrix(system: ReducedSystem, t: float):
    """T(t), dT/dt with q = T z: per blade trio q_i = z0 + zc cos(Psi_i) + zs sin(Psi_i)."""
    n = system.n
    T = np.eye(n)
    Td = np.zeros((n, n))
    om = system.omega
    psi0 = system.p[2]
    for g in _blade_groups(system):
        for i, row in enumerate(g):
            psi = om * t + psi0 + 2 * np.pi * i / 3
            T[row, g[0]] = 1.0
            T[row, g[1]] = np.cos(psi)
            T[row, g[2]] = np.sin(psi)
            Td[row, g[0]] = 0.0
            Td[row, g[1]] = -om * np.sin(psi)
            Td[row, g[2]] = om * np.cos(psi)
    return T, Td


def mbc_state_matrix(system: ReducedSystem, t: float, A: np.ndarray | None = None) -> np.ndarray:
    """The first-order system in multi-blade coordinates: z' = A_mbc z with x = blkdiag(T, T) z.

    x' = A x and x = P z give z' = P^-1 (A P - P') z. For an isotropic rotor without gravity
    A_mbc does not depend on t. A: the state matrix at t (default the system's own).
    """
    T, Td = coleman_matrix(system, t)
    n = system.n
    P = np.zeros((2 * n, 2 * n))
    P[:n, :n] = T
    P[n:, n:] = T
    Pd = np.zeros((2 * n, 2 * n))
    Pd[:n, :n] = Td
    Pd[n:, n:] = Td
    # q' = T z_q' + T' z_q must equal the velocity state: v = T w + T' z_q
    P[n:, :n] = Td
    Tdd = np.zeros((n, n))
    for g in _blade_groups(system):
        for i, row in enumerate(g):
            psi = system.omega * t + system.p[2] + 2 * np.pi * i / 3
            Tdd[row, g[1]] = -system.omega**2 * np.cos(psi)
            Tdd[row, g[2]] = -system.omega**2 * np.sin(psi)
    Pd[n:, :n] = Tdd
    A = system.state_matrix(t) if A is None else A
    return np.linalg.solve(P, A @ P - Pd)

