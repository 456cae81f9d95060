"""Floquet stability of the improved model, open or closed loop, as reduced_model/stability.py:
x' = (A(t) - B(t) G) x with the cables' tangent at rest and, two-way, the aerodynamic damping at
the loads' mean winds; stable when every multiplier over one rotor period is inside the unit circle."""
from __future__ import annotations

import numpy as np

from turbine.case import Case

from ..modal import monodromy
from ..stability import STABLE_TOL
from .model import _cable_tangent, _gains, system_for

__all__ = ["floquet_stability"]


def floquet_stability(case: Case, include_cable: bool = True, steps: int = 200) -> dict:
    s = system_for(case)
    Gq, Gv = _gains(case, s)
    J0 = _cable_tangent(s) if include_cable else np.zeros((s.n, s.n))
    two_way = case.aero == "two-way"
    if two_way:
        from .aero import mean_wind_damping
        extra = mean_wind_damping(s, case)

    def A(t):
        M, C, K = s.mck(t)
        if two_way:
            C = C + extra(t)
        n = s.n
        out = np.zeros((2 * n, 2 * n))
        out[:n, n:] = np.eye(n)
        out[n:, :n] = -np.linalg.solve(M, K - J0 + s.B @ Gq)
        out[n:, n:] = -np.linalg.solve(M, C + s.B @ Gv)
        return out
    if s.omega == 0:
        mu, period = np.exp(np.linalg.eigvals(A(0.0))), 1.0
    else:
        mu, period = np.linalg.eigvals(monodromy(A, s.period_s, 2 * s.n, steps)), s.period_s
    m = float(np.max(np.abs(mu)))
    return {"stable": bool(m < 1.0 - STABLE_TOL), "max_floquet_multiplier": m, "period_s": period, "multipliers": mu,
            "n_states": 2 * s.n, "max_floquet_exponent_real_1_s": float(np.log(m) / period)}
