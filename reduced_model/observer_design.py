"""Output feedback on the reduced model: the blade's signals (turbine/sensors.py) as matrices of
its state, the steady Kalman filter (turbine/kalman.py) on the azimuth-averaged design model,
and the LQG loop's closed-loop Floquet multipliers and gain margins.

The loop (docs/vibration.md, "Output feedback"): u = -G_col (x - x_ref) - G_est e^, where
G_col holds each actuator's gain on its own damper's stroke and rate (signals the damper
measures) and G_est the rest of the LQR gain, applied to the filter's estimate e^ of the
deviation e = x - x_ref from the reference (the orbit or the static point)."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from turbine.case import Case, StateFeedback
from turbine.errors import ModelInputError
from turbine.kalman import Estimator, zero_order_hold
from turbine.sensors import SENSOR_NAMES, collocated_split, noise_std, sensor_matrices, signals_of
from turbine.vibration import azimuth_synchronous_mean

from .dofs import ALL_DOFS
from .model import system_for
from .stability import two_way_damping

__all__ = ["design_plant", "design_estimator", "lqg_feedback", "lqg_floquet"]

NOMINAL_LOAD_STD_N = 1e3
"""Process noise of a case without loads (free decay): 1 kN on every load DOF for 1 s."""


def design_plant(case: Case, n_avg: int = 72):
    """(A (24, 24), B (24, 4), Minv (12, 12)) averaged over a revolution, with the two-way
    aerodynamic damping when the case has it (the flap modes' largest damping)."""
    s = system_for(case)
    if s.n != 12:
        raise ModelInputError("an estimator needs the full 12-DOF system (dampers in every blade)")
    ts = np.arange(n_avg) * s.period_s / n_avg if s.omega > 0 else np.zeros(1)
    Ca = two_way_damping(case, s) if case.aero == "two-way" else None
    A = np.zeros((24, 24))
    B = np.zeros((24, 4))
    Minv = np.zeros((12, 12))
    for t in ts:
        a = s.state_matrix(t)
        M, _, _ = s.mck(t)
        Mi = np.linalg.inv(M)
        if Ca is not None:
            a[12:, 12:] -= Mi @ Ca(t)
        A += a / ts.size
        B += s.input_state_matrix(t) / ts.size
        Minv += Mi / ts.size
    return A, B, Minv


def _load_intensity(case: Case) -> tuple[list, np.ndarray, np.ndarray]:
    """(load DOF names, W diagonal [N^2 s], variance [N^2]): each generalized load's turbulent
    part (less its azimuth-synchronous mean) as white noise of the same low-frequency content,
    W = 2 sigma^2 tau with tau its integral time scale (the autocorrelation integrated to its
    first zero)."""
    if case.loads is None or not case.loads.values:
        names = [n for n in ALL_DOFS if n.startswith("q")]
        return names, np.full(len(names), 2 * NOMINAL_LOAD_STD_N**2 * 1.0), np.full(len(names), NOMINAL_LOAD_STD_N**2)
    t = case.loads.time_s
    psi = case.rpm * 2 * np.pi / 60 * t
    names, w, variance = [], [], []
    for name, v in case.loads.values.items():
        x = np.asarray(v, dtype=float)
        x = x - (azimuth_synchronous_mean(x, psi) if case.rpm > 0 else x.mean())
        var = float(np.mean(x**2))
        if var <= 0:
            continue
        f = np.fft.rfft(x, 2 * x.size)
        ac = np.fft.irfft(f * np.conj(f))[:x.size] / (var * x.size)
        first_zero = int(np.argmax(ac <= 0)) or x.size
        tau = float(np.sum(ac[:first_zero]) * (t[1] - t[0]))
        names.append(name)
        w.append(2 * var * tau)
        variance.append(var)
    return names, np.array(w), np.array(variance)


def design_estimator(case: Case, G_col: np.ndarray, noise_scale: float = 1.0, seed: int = 0) -> Estimator:
    """The steady Kalman filter's design model: the averaged plant with the collocated loop
    closed (u = -G_col x acts continuously through each damper; the filter's input is the rest
    of the force, held over each sample), the loads' turbulent part as process noise on their
    DOFs, the sensors' noise (turbine/sensors.py) plus what the load puts on the accelerometers
    directly (its feed-through, as measurement noise)."""
    A, B, Minv = design_plant(case)
    A = A - B @ G_col
    Sx, Sv = sensor_matrices(case)
    names, W, var = _load_intensity(case)
    E = np.zeros((12, len(names)))
    for j, n in enumerate(names):
        E[ALL_DOFS.index(n), j] = 1.0
    G = np.vstack([np.zeros((12, len(names))), Minv @ E])
    std = noise_std(noise_scale)
    H = Sv[:, 12:] @ Minv @ E                      # the load's direct share of each signal
    V = np.diag(std**2) + H @ np.diag(var) @ H.T
    return Estimator(A, B, G, np.diag(W), Sx, Sv, 0.5 * (V + V.T), SENSOR_NAMES, std, seed,
                     f"steady Kalman filter on the averaged plant, sensor noise x {noise_scale:g}")


def lqg_feedback(case: Case, fb: StateFeedback, noise_scale: float = 1.0, seed: int = 0) -> StateFeedback:
    """The state feedback fb run from the sensors through a steady Kalman filter (LQG)."""
    if fb.gain_table is not None:
        raise ModelInputError("the LQG loop runs a constant gain; this controller has a periodic gain table")
    est = design_estimator(case, collocated_split(fb.gain)[0], noise_scale, seed)
    return replace(fb, estimator=est, design=fb.design + f", LQG ({est.design})")


def lqg_floquet(case: Case, fb: StateFeedback, gain_factors=(1.0,), h: float | None = None) -> dict:
    """The LQG loop's multipliers over one revolution on the periodic plant (the averaged
    design's filter; the true A(t), B(t) and sensors; the collocated loop continuous, the
    estimate's force held over each sample h = the case's dt), for that force scaled by each
    factor; the gain margin: the factors between which
    every multiplier stays inside the unit circle (bisection, 1/8 .. 8)."""
    if fb.estimator is None:
        raise ModelInputError("the controller has no estimator")
    s = system_for(case)
    h = case.dt_s if h is None else h
    de = fb.estimator.discrete(h)
    G_col, G_est = collocated_split(fb.gain)
    Sx, Sv = sensor_matrices(case)
    Ca = two_way_damping(case, s) if case.aero == "two-way" else None
    N = max(1, int(round(s.period_s / h))) if s.omega > 0 else 1

    def plant(t):
        """A(t) with the collocated loop closed (and the two-way damping), B(t)."""
        a, b = s.state_matrix(t), s.input_state_matrix(t)
        if Ca is not None:
            M, _, _ = s.mck(t)
            a[12:, 12:] -= np.linalg.solve(M, Ca(t))
        return a - b @ G_col, b

    steps = []
    for k in range(N):
        steps.append(zero_order_hold(*plant((k + 0.5) * h), h))

    X0 = np.hstack([np.eye(24), np.zeros((24, 24))])

    def monodromy(g):
        Z = np.eye(48)
        Ku = g * np.hstack([np.zeros((4, 24)), -G_est])      # the held force -g G_est e^
        for Phi, Gam in steps:
            Xn = np.hstack([Phi, np.zeros((24, 24))]) + Gam @ Ku
            y = signals_of(Sx, Sv, Xn.T, X0.T, h).T       # each column: a state's signals
            En = np.hstack([np.zeros((24, 24)), de.Ao]) + de.Bo @ Ku + de.M @ y
            Z = np.vstack([Xn, En]) @ Z
        return np.linalg.eigvals(Z)

    def stable(g):
        return bool(np.max(np.abs(monodromy(g))) < 1.0)

    def boundary(inside, outside):
        """The factor where the loop turns unstable, between a stable and an unstable one."""
        for _ in range(12):
            mid = np.sqrt(inside * outside)
            inside, outside = (mid, outside) if stable(mid) else (inside, mid)
        return inside

    rows = {float(g): float(np.max(np.abs(monodromy(g)))) for g in gain_factors}
    ok = stable(1.0)
    upper = lower = None
    if ok:
        upper = 8.0 if stable(8.0) else boundary(1.0, 8.0)
        lower = 1.0 / 8 if stable(1.0 / 8) else boundary(1.0, 1.0 / 8)
    return {"max_multiplier": rows, "stable": ok, "gain_margin_upper": upper, "gain_margin_lower": lower,
            "steps": N, "sample_s": h, "estimator_max_multiplier_per_step": float(np.max(np.abs(de.error_eigs)))}
