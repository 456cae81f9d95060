"""The multi-blade coordinate (Coleman) transform of a three-bladed rotor (Bir 2008,
"Multi-blade coordinate transformation and its application to wind turbine analysis").

Per blade trio q_i = z0 + zc cos(psi_i) + zs sin(psi_i), psi_i = psi + 2 pi i / 3 (blade 1 at
psi, the next a third of a turn on). For a first-order state x = P z whose velocity states are
those of a displacement trio, q_i' = T z' + T' z: the velocity rows of P carry T' on the
displacement columns, and dP/dt carries T'' there. x' = A x becomes z' = P^-1 (A P - P') z.
Both models' linear systems and OpenFAST's linearizations are transformed here."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["state_transform", "trio_transform", "mbc_state_matrix"]


def _rows(psi: float, omega: float, i: int):
    a = psi + 2.0 * math.pi * i / 3.0
    c, s = math.cos(a), math.sin(a)
    return (np.array([1.0, c, s]), np.array([0.0, -omega * s, omega * c]),
            np.array([0.0, -omega**2 * c, -omega**2 * s]))


def trio_transform(n: int, trios, psi: float) -> np.ndarray:
    """T (n x n) with y = T w for quantities without dynamics (outputs, actuator forces): each
    trio of indices (blades 1, 2, 3) in multi-blade coordinates, the rest as they are."""
    T = np.eye(n)
    for trio in trios:
        for i, r in enumerate(trio):
            T[r, list(trio)] = _rows(psi, 0.0, i)[0]
    return T


def state_transform(n: int, displacement_trios, velocity_of: dict, psi: float, omega: float):
    """(P, dP/dt) (n x n) with x = P z at blade 1's azimuth psi [rad] and rotor speed omega
    [rad/s]; velocity_of maps each velocity trio (a tuple of indices) to its displacement trio."""
    P, Pd = np.eye(n), np.zeros((n, n))
    for trio in displacement_trios:
        for i, r in enumerate(trio):
            t, td, _ = _rows(psi, omega, i)
            P[r, list(trio)], Pd[r, list(trio)] = t, td
    for vtrio, dtrio in velocity_of.items():
        for i, r in enumerate(vtrio):
            t, td, tdd = _rows(psi, omega, i)
            P[r, list(vtrio)], P[r, list(dtrio)] = t, td
            Pd[r, list(vtrio)], Pd[r, list(dtrio)] = td, tdd
    return P, Pd


def mbc_state_matrix(A: np.ndarray, P: np.ndarray, Pd: np.ndarray) -> np.ndarray:
    """P^-1 (A P - dP/dt): the state matrix in multi-blade coordinates."""
    return np.linalg.solve(P, A @ P - Pd)
