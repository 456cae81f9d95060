"""The Coleman (multi-blade coordinate) transform of the reduced system (turbine/multiblade.py):
per blade trio q_i = z0 + zc cos(Psi_i) + zs sin(Psi_i), Psi_i = Omega t + Psi_0 + 2 pi i / 3."""
from __future__ import annotations

import numpy as np

from turbine.multiblade import mbc_state_matrix as _mbc
from turbine.multiblade import state_transform, trio_transform

from .statespace import ReducedSystem

__all__ = ["coleman_matrix", "mbc_state_matrix", "state_transform_of", "blade_trios", "actuator_transform"]


def blade_trios(system: ReducedSystem) -> list:
    """The displacement index trios (in-plane tips, blade dampers, out-of-plane tips) present."""
    names = system.dof_names
    return [[names.index(n) for n in trio]
            for trio in (("q1_in", "q2_in", "q3_in"), ("d1", "d2", "d3"), ("q1_out", "q2_out", "q3_out"))
            if all(n in names for n in trio)]


def _azimuth(system: ReducedSystem, t: float) -> float:
    return system.omega * t + system.p[2]


def coleman_matrix(system: ReducedSystem, t: float):
    """T(t), dT/dt with q = T z: per blade trio q_i = z0 + zc cos(Psi_i) + zs sin(Psi_i)."""
    n = system.n
    P, Pd = state_transform(n, blade_trios(system), {}, _azimuth(system, t), system.omega)
    return P, Pd


def state_transform_of(system: ReducedSystem, t: float):
    """(P, dP/dt) of the first-order state [q; q'] = P z (the velocities carry T')."""
    n = system.n
    trios = blade_trios(system)
    return state_transform(2 * n, trios, {tuple(r + n for r in g): g for g in trios}, _azimuth(system, t),
                           system.omega)


def actuator_transform(system: ReducedSystem, t: float) -> np.ndarray:
    """Tu with u = Tu w: the three blade actuators as a trio, the nacelle's as it is."""
    return trio_transform(4, [[0, 1, 2]], _azimuth(system, t))


def mbc_state_matrix(system: ReducedSystem, t: float, A: np.ndarray | None = None) -> np.ndarray:
    """The first-order system in multi-blade coordinates: z' = A_mbc z with x = P z. For an
    isotropic rotor without gravity A_mbc does not depend on t. A: the state matrix at t
    (default the system's own)."""
    P, Pd = state_transform_of(system, t)
    return _mbc(system.state_matrix(t) if A is None else A, P, Pd)
