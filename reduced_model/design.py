"""Controller design on the reduced model (paper Section 4.4): the LQR gain both models use.

The plant is periodic, so the design model is a choice (docs/model.md §6):
- 'frozen'   : A(t0), B(t0) at a given time (t0 = 0, the paper's default);
- 'averaged' : A and B averaged over one rotor revolution.
The cable force is not in the design model, as in the paper; it enters as a disturbance.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from turbine.case import Case, StateFeedback
from turbine.errors import ModelInputError
from turbine.lqr import LQRDesign, lqr_design

from .dofs import ALL_DOFS
from .model import _external_forces, static_equilibrium, system_for

__all__ = ["DESIGN_MODELS", "REFERENCES", "design_lqr", "design_matrices", "mean_static_reference",
           "stroke_aware_lqr", "vibration_lqr", "vibration_weights", "h2_tuned_devices", "periodic_orbit", "VIBRATION_WEIGHT_BETA"]

DESIGN_MODELS = ("frozen", "averaged")


def design_matrices(case: Case, design: str = "frozen", t0: float = 0.0, n_avg: int = 72):
    s = system_for(case)
    if not case.devices.has_dampers:
        raise ModelInputError(f"device = {case.devices.kind!r} has no actuators to design a controller for")
    if design == "frozen":
        return s, s.state_matrix(t0), s.input_state_matrix(t0)
    if design == "averaged":
        ts = np.arange(n_avg) * s.period_s / n_avg if s.omega > 0 else np.zeros(1)
        A = np.mean([s.state_matrix(t) for t in ts], axis=0)
        B = np.mean([s.input_state_matrix(t) for t in ts], axis=0)
        return s, A, B
    raise ModelInputError(f"design = {design!r} is not one of {', '.join(DESIGN_MODELS)}")


REFERENCES = ("mean_static", "zero", "periodic")

ORBIT_SAMPLES = 200
"""Samples of the orbit over a revolution (1.8 deg): linear interpolation between them is within
1e-4 of the 1P part and 1e-3 of a 6P one."""


def mean_static_reference(case: Case) -> np.ndarray:
    """The passive structure's static deflection under the time-mean external loads (no
    gravity, which averages out over a revolution): the operating point the controller
    regulates about. (24,) = [q; 0]."""
    s = system_for(case)
    F = _external_forces(case, case.time_s).mean(axis=0) if case.loads is not None else np.zeros(12)
    q = static_equilibrium(s.p, s.active, 0.0, F, with_forcing=False)
    return np.concatenate([q, np.zeros(12)])


def periodic_orbit(case: Case, samples: int = ORBIT_SAMPLES, max_iterations: int = 5,
                   tol: float = 1e-8) -> np.ndarray:
    """The passive system's periodic response to gravity and the mean loads, [q; q'] (samples,
    24) over one revolution from the case's t = 0: the case with no controller (the dampers on
    their passive springs and dashpots) in steady wind at the case's mean wind and shear (the
    loads' azimuth-synchronous part). Found by shooting, not by running it out: an active damper
    has little or no passive damping of its own, so a run from rest would ring forever. The map
    x(0) -> x(T) over one turn (x(T) interpolated between the two steps around T) is linear but
    for the cable; its fixed point is found by Newton's method with the map's Jacobian from the
    unit responses, to tol relative. The controller regulates the deviation from this orbit
    (what turbulence adds); its feed-forward part is zero, since the orbit is what the structure
    does with no actuator force."""
    from dataclasses import replace as dc_replace

    from turbine.loads import DEFAULT_SHEAR_EXPONENT, make_loads

    from .model import simulate
    s = system_for(case)
    if not s.omega > 0:
        raise ModelInputError("a periodic reference needs a turning rotor (rpm > 0)")
    T = s.period_s
    meta = case.meta or {}
    steps = int(np.ceil(T / case.dt_s - 1e-9))
    wind = float(meta.get("wind_m_s", 0.0) or 0.0)
    loads = None
    if wind > 0 and case.loads is not None:
        loads = make_loads(case.turbine, wind, 0.0, 0, steps * case.dt_s, case.dt_s, case.rpm, meta.get("pitch_deg"),
                           shear_exponent=float(meta.get("shear_exponent", DEFAULT_SHEAR_EXPONENT)),
                           azimuth0_rad=case.azimuth0_rad, allow_beyond_cut_out=True).as_case_loads()
    one_turn = dc_replace(case, controller=None, duration_s=steps * case.dt_s, loads=loads,
                          aero=case.aero if loads is not None else "one-way")
    n = s.n

    def at_T(r):
        return np.concatenate([[np.interp(T, r.t, row) for row in r.q], [np.interp(T, r.t, row) for row in r.qd]])

    def turn(x0):
        r = simulate(one_turn, q0=x0[:n], v0=x0[n:])
        if r.failed:
            raise ModelInputError(f"the passive periodic orbit could not be found: {r.message}")
        return r, at_T(r)
    x0 = np.zeros(2 * n)
    for _ in range(max_iterations):
        r, xT = turn(x0)
        if np.linalg.norm(xT - x0) <= tol * max(1.0, np.linalg.norm(x0)):
            break
        J = np.empty((2 * n, 2 * n))
        for i in range(2 * n):
            h = 1e-3 * max(1.0, abs(x0[i]))
            e = x0.copy()
            e[i] += h
            J[:, i] = (turn(e)[1] - xT) / h
        x0 = x0 + np.linalg.solve(J - np.eye(2 * n), -(xT - x0))
    else:
        r, xT = turn(x0)
        if np.linalg.norm(xT - x0) > 1e3 * tol * max(1.0, np.linalg.norm(x0)):
            raise ModelInputError("the passive periodic orbit did not converge (the one-turn map has no fixed point "
                                  "near rest: is a damper tuned to 1P?)")
    ts = np.arange(samples) * T / samples
    x = np.zeros((samples, 24))
    for j, name in enumerate(r.dof_names):
        full = ALL_DOFS.index(name)
        x[:, full] = np.interp(ts, r.t, r.q[j])
        x[:, 12 + full] = np.interp(ts, r.t, r.qd[j])
    return x


def design_lqr(case: Case, design: str = "frozen", t0: float = 0.0, alpha: float = 1.0,
               beta: float = 1e-10, q_weights: np.ndarray | None = None,
               reference: str = "mean_static", orbit: np.ndarray | None = None) -> tuple[StateFeedback, LQRDesign]:
    """LQR on the design model: Q = alpha I(2n) (or diag(q_weights)), R = beta I(4) (Eq. 50).

    reference: 'mean_static' regulates deviations from the static deflection under the mean
    loads (an internal actuator cannot change a static deflection; fighting it only costs
    stroke), 'zero' regulates the absolute state as written in Eq. 35, 'periodic' the deviation
    from the passive periodic orbit (periodic_orbit; `orbit` gives one already found).
    """
    if reference not in REFERENCES:
        raise ModelInputError(f"reference = {reference!r} is not one of {', '.join(REFERENCES)}")
    s, A, B = design_matrices(case, design, t0)
    Q = alpha * np.eye(A.shape[0]) if q_weights is None else np.diag(q_weights)
    try:
        d = lqr_design(A, B, Q, beta * np.eye(B.shape[1]))
    except (ValueError, np.linalg.LinAlgError) as e:
        raise ModelInputError(f"LQR weights (alpha = {alpha:g}, beta = {beta:g}) give an ill-conditioned "
                              f"Riccati equation: {e}") from None
    ref = mean_static_reference(case) if reference == "mean_static" else None
    if reference == "periodic" and orbit is None:
        orbit = periodic_orbit(case)
    return StateFeedback(s.embed_gain(d.gain), f"LQR {design}" + (f" t0={t0:g} s" if design == "frozen" else "")
                         + f", alpha={alpha:g}, beta={beta:g}, about {reference}", ref, orbit,
                         s.period_s if orbit is not None else 0.0), d


def stroke_aware_lqr(case: Case, stroke_fraction: float = 0.9, design: str = "frozen",
                     beta: float = 1e-10, max_iter: int = 14, reference: str = "mean_static") -> tuple[StateFeedback, dict]:
    """Raise the damper-displacement weights of Q (Eq. 50: Q = I) until the largest damper
    stroke of this case's run is at stroke_fraction of its limit (log bisection on the weight).

    The search runs the case itself (the loads are known in a validation harness); the result
    records the weight and the stroke reached.
    """
    from dataclasses import replace

    from .model import simulate
    limit = min(b.stroke_limit_m for b in case.devices.blade)
    target = stroke_fraction * limit
    orbit = periodic_orbit(case) if reference == "periodic" else None     # found once, not per trial
    d_idx = [i for i, n in enumerate(system_for(case).dof_names) if n in ("d1", "d2", "d3", "dn_in")]

    def run(log_w):
        n = system_for(case).n
        q = np.ones(2 * n)
        q[d_idx] = 10.0**log_w
        fb, _ = design_lqr(case, design, q_weights=q, beta=beta, reference=reference, orbit=orbit)
        r = simulate(replace(case, controller=fb))
        return fb, (np.inf if r.failed else r.stats()["stroke_max_m"])

    lo, hi = 0.0, 8.0
    fb, s = run(lo)
    if s <= target:
        return fb, {"weight": 1.0, "stroke_m": s, "target_m": target}
    fb_hi, s_hi = run(hi)
    if s_hi > target:
        raise ModelInputError(f"stroke limit {limit:g} m cannot be met even with damper weight 1e{hi:g}")
    best = (fb_hi, s_hi, hi)
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        fbm, sm = run(mid)
        if sm > target:
            lo = mid
        else:
            hi = mid
            best = (fbm, sm, mid)
        if hi - lo < 0.02:
            break
    fb, s, lw = best
    return (StateFeedback(fb.gain, fb.design + f", stroke-aware damper weight {10**lw:.3g}", fb.reference, fb.orbit,
                          fb.orbit_period_s),
            {"weight": 10**lw, "stroke_m": s, "target_m": target})


VIBRATION_WEIGHT_BETA = 1e-8
"""R = beta I of the vibration-targeted LQR [1/N^2, with Q in 1/m^2]: measured on the reduced
ATMD (12 m/s, TI 10 %, two-way, seed 7, docs/vibration.md): 1e-9 / 1e-8 / 1e-7 leave an edgewise-
band std of 0.0094 / 0.0095 / 0.0101 m (TMD 0.0103) with 5.0 / 0.7 / 0.09 kN peak force: 1e-8
takes nearly all the gain for a seventh of 1e-9's force."""

VIBRATION_WEIGHT_OTHER = 1e-4
"""Q's weight on every state but the blades' in-plane tips [1/m^2, 1/(m/s)^2]: small, so the
damper strokes are free to move as a damper's must (a weight on them locks the damper)."""


def vibration_weights(case: Case) -> np.ndarray:
    """Q's diagonal (24,) of vibration_lqr over [q; q'] in ALL_DOFS order."""
    from .modal import natural_frequencies
    w_edge = 2 * np.pi * natural_frequencies(system_for(case))["blade_in_plane_hz"]
    q = np.full(24, VIBRATION_WEIGHT_OTHER)
    for name in ("q1_in", "q2_in", "q3_in"):
        i = ALL_DOFS.index(name)
        q[i], q[12 + i] = 1.0, 1.0 / w_edge**2
    return q


def vibration_lqr(case: Case, design: str = "frozen", beta: float = VIBRATION_WEIGHT_BETA,
                  reference: str = "periodic", orbit: np.ndarray | None = None) -> tuple[StateFeedback, LQRDesign]:
    """The LQR weighted on what a blade damper can act on: Q on the blades' in-plane tip
    displacement (1 /m^2) and velocity (1 / (omega_edge^2 m^2/s^2), so the edgewise mode's two
    states weigh alike), VIBRATION_WEIGHT_OTHER elsewhere, R = beta I. Q = I (Eq. 50) with the
    stroke-aware damper weights instead penalizes the strokes a damper works with: measured, it
    leaves the edgewise band 1.9 times the passive TMD's (docs/vibration.md)."""
    s = system_for(case)
    q = vibration_weights(case)
    fb, d = design_lqr(case, design, beta=beta, q_weights=q[np.concatenate([s.active, 12 + s.active])],
                       reference=reference, orbit=orbit)
    return replace(fb, design=fb.design.replace(f"alpha=1, beta={beta:g}", f"vibration weights, beta={beta:g}")), d


def h2_tuned_devices(turbine, kind: str = "tmd", rpm: float = 12.1, **device_kw):
    """Blade dampers tuned numerically for the least H2 norm of the blades' in-plane tip response
    to white-noise in-plane tip forces, on the azimuth-averaged reduced model (gravity and
    cables left out). Returns (DeviceSet, (frequency ratio, zeta) relative to 6.67 rad/s)."""
    from scipy.linalg import solve_continuous_lyapunov
    from scipy.optimize import minimize

    from turbine.devices import make_devices

    def devices(x):
        return make_devices(kind, turbine, tuning_ratio=float(np.exp(x[0])),
                            damping_ratio=float(np.exp(x[1])), rpm=rpm, **device_kw)

    def h2(x):
        c = Case(turbine, devices(x), rpm=rpm, gravity=False)
        s, A, _ = design_matrices(c, "averaged")
        M, _, _ = s.mck(0.0)
        n = s.n
        Bw = np.zeros((2 * n, 3))
        for k, name in enumerate(("q1_in", "q2_in", "q3_in")):
            Bw[n:, k] = np.linalg.solve(M, np.eye(n)[s.dof_names.index(name)])
        if np.max(np.linalg.eigvals(A).real) >= 0:
            return 1e30
        P = solve_continuous_lyapunov(A, -Bw @ Bw.T)
        return float(sum(P[s.dof_names.index(nm), s.dof_names.index(nm)] for nm in ("q1_in", "q2_in", "q3_in")))

    r = minimize(h2, [0.0, np.log(0.1)], method="Nelder-Mead", options=dict(xatol=1e-6, fatol=1e-14))
    return devices(r.x), (float(np.exp(r.x[0])), float(np.exp(r.x[1])))
