"""Floquet stability of the periodic open- and closed-loop reduced model. The Coleman
(multi-blade coordinate) transform lives in reduced_model/mbc.py (re-exported here).

Closed loop: x' = (A(t) - B(t) G) x, with the cables linearised about rest (their tangent
stiffness) when include_cable. Stable when every Floquet multiplier is inside the unit circle
(max |mu| < 1 - tol); a multiplier on the circle (a neutral mode) counts as not stable.
"""
from __future__ import annotations

import numpy as np

from turbine.aero_coupling import generalized_damping, modal_weights
from turbine.case import Case
from turbine.errors import ModelInputError

from .mbc import coleman_matrix, mbc_state_matrix
from .modal import monodromy
from .model import system_for
from .statespace import ReducedSystem

__all__ = ["floquet_stability", "coleman_matrix", "mbc_state_matrix", "two_way_damping"]

STABLE_TOL = 1e-9


def two_way_damping(case: Case, system: ReducedSystem | None = None):
    """C(t) [N s/m] on the system's active DOFs: the linearized two-way aerodynamic damping
    (turbine/aero_coupling.py) at each station's time-mean wind (the same at every blade, so an
    isotropic rotor), with the nacelle side-to-side coupling at the blades' azimuths at t."""
    s = system or system_for(case)
    tab = case.loads.derivatives
    wind = np.asarray(case.loads.distributed["wind"], dtype=float).mean(axis=(0, 1))
    w3 = np.tile(wind, (3, 1))
    b = case.turbine.blade
    wts = modal_weights(tab.span_m, b.phi_in, b.phi_out)
    ix = np.ix_(s.active, s.active)

    def C(t):
        psi = s.omega * t + case.azimuth0_rad + 2 * np.pi * np.arange(3) / 3
        return generalized_damping(tab, w3, wts, psi)[ix]
    return C


def _closed_loop(case: Case, include_cable: bool, aero_damping: np.ndarray | None = None):
    s = system_for(case)
    G = None
    if case.controller is not None:
        G = np.concatenate([case.controller.gain[:, s.active], case.controller.gain[:, 12 + s.active]], axis=1)
    Ca = None
    Ca_t = two_way_damping(case, s) if case.aero == "two-way" and aero_damping is None else None
    if aero_damping is not None:
        # the quasi-steady aerodynamic damping (turbine/aero_damping.py) on each blade's (q_in, q_out)
        aero_damping = np.asarray(aero_damping, dtype=float)
        if aero_damping.shape != (2, 2) or not np.all(np.isfinite(aero_damping)):
            raise ModelInputError(f"aero_damping must be a finite 2 x 2 matrix in (q_in, q_out) [N s/m], "
                                  f"got shape {aero_damping.shape}")
        Ca = np.zeros((s.n, s.n))
        names = s.dof_names
        for i in (1, 2, 3):
            ix = [names.index(f"q{i}_in"), names.index(f"q{i}_out")]
            Ca[np.ix_(ix, ix)] += np.asarray(aero_damping, dtype=float)

    def A(t):
        a = s.state_matrix(t, include_cable=include_cable)
        if Ca is not None or Ca_t is not None:
            M, _, _ = s.mck(t)
            a[s.n:, s.n:] -= np.linalg.solve(M, Ca if Ca is not None else Ca_t(t))
        if G is not None:
            a = a - s.input_state_matrix(t) @ G
        return a
    return s, A


def floquet_stability(case: Case, include_cable: bool = True, steps: int = 200,
                      aero_damping: np.ndarray | None = None) -> dict:
    """Monodromy over one rotor period (parked: the eigenvalues of the constant A). aero_damping:
    an optional (2, 2) blade aerodynamic damping matrix in (q_in, q_out) [N s/m], added to every
    blade (quasi-steady, turbine/aero_damping.py); without it a two-way case (case.aero) gets two_way_damping."""
    s, A = _closed_loop(case, include_cable, aero_damping)
    if s.omega == 0:
        lam = np.linalg.eigvals(A(0.0))
        mu = np.exp(lam)          # multipliers over 1 s
        period = 1.0
    else:
        mu = np.linalg.eigvals(monodromy(A, s.period_s, 2 * s.n, steps))
        period = s.period_s
    m = float(np.max(np.abs(mu)))
    return {"stable": bool(m < 1.0 - STABLE_TOL), "max_floquet_multiplier": m,
            "period_s": period, "multipliers": mu, "n_states": 2 * s.n,
            "max_floquet_exponent_real_1_s": float(np.log(m) / period)}
