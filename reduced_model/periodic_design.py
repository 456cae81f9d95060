"""LQR designs for the periodic rotor beside each other, judged by the closed loop's Floquet
multipliers: frozen (A, B at t = 0), averaged over a revolution, in multi-blade coordinates on
the averaged system (mapped back to the blades: a periodic gain), and the periodic LQR
(turbine/periodic_lqr.py). Stol, Moll, Bir & Namik (AIAA 2009) found the direct periodic LQR
and the multi-blade one almost identical for a three-bladed rotor; compare_designs measures it
for ours."""
from __future__ import annotations

import numpy as np

from turbine.case import Case
from turbine.lqr import lqr_design
from turbine.periodic_lqr import periodic_lqr

from .mbc import actuator_transform, state_transform_of
from .modal import monodromy
from .model import system_for

__all__ = ["mbc_transform", "mbc_lqr_gain", "compare_designs", "periodic_feedback"]


def mbc_transform(s, t: float):
    """(P, P', Tu) at time t: states x = P z (blade trios in multi-blade coordinates, their
    velocities carrying T'), inputs u = Tu w (the three blade actuators as a trio, the nacelle's
    as it is)."""
    P, Pd = state_transform_of(s, t)
    return P, Pd, actuator_transform(s, t)


def mbc_lqr_gain(s, Q, R, n_avg: int = 72):
    """The LQR of the azimuth-averaged system in multi-blade coordinates, (K_mbc, K(t) callable):
    z' = P^-1 (A P - P') z + P^-1 B Tu w, cost weights P'QP and Tu'RTu averaged too; on the
    blades u = -Tu(t) K_mbc P(t)^-1 x."""
    ts = np.arange(n_avg) * s.period_s / n_avg
    Am = Bm = Qm = Rm = 0.0
    for t in ts:
        P, Pd, Tu = mbc_transform(s, t)
        Pi = np.linalg.inv(P)
        Am = Am + Pi @ (s.state_matrix(t) @ P - Pd) / n_avg
        Bm = Bm + Pi @ s.input_state_matrix(t) @ Tu / n_avg
        Qm = Qm + P.T @ Q @ P / n_avg
        Rm = Rm + Tu.T @ R @ Tu / n_avg
    d = lqr_design(Am, Bm, 0.5 * (Qm + Qm.T), 0.5 * (Rm + Rm.T))

    def gain(t):
        P, _, Tu = mbc_transform(s, t)
        return Tu @ d.gain @ np.linalg.inv(P)
    return d.gain, gain


def _max_multiplier(s, K_of_t, steps: int) -> float:
    mu = np.linalg.eigvals(monodromy(lambda t: s.state_matrix(t) - s.input_state_matrix(t) @ K_of_t(t),
                                     s.period_s, 2 * s.n, steps))
    return float(np.max(np.abs(mu)))


def compare_designs(case: Case, alpha: float = 1.0, beta: float = 1e-10, steps: int = 200) -> dict:
    """{design: {'max_floquet_multiplier', 'gain_norm' (the 1P mean of ||K(t)||), 'gain_variation'
    (its largest relative departure from the mean gain over the turn)}} for frozen, averaged,
    mbc and periodic, with Q = alpha I and R = beta I (the paper's Eq. 50); 'periodic_vs_mbc':
    the largest relative difference of their gains over the turn."""
    s = system_for(case)
    n, m = 2 * s.n, 4
    Q, R = alpha * np.eye(n), beta * np.eye(m)
    ts = np.arange(steps) * s.period_s / steps
    avg_A = np.mean([s.state_matrix(t) for t in ts], axis=0)
    avg_B = np.mean([s.input_state_matrix(t) for t in ts], axis=0)
    K_frozen = lqr_design(s.state_matrix(0.0), s.input_state_matrix(0.0), Q, R).gain
    K_avg = lqr_design(avg_A, avg_B, Q, R).gain
    _, K_mbc = mbc_lqr_gain(s, Q, R)
    per = periodic_lqr(s.state_matrix, s.input_state_matrix, Q, R, s.period_s, steps=steps)
    gains = {"frozen": lambda t: K_frozen, "averaged": lambda t: K_avg, "mbc": K_mbc, "periodic": per.gain_at}
    out = {}
    for name, K in gains.items():
        table = np.array([K(t) for t in ts])
        mean = table.mean(axis=0)
        out[name] = {"max_floquet_multiplier": _max_multiplier(s, K, steps),
                     "gain_norm": float(np.mean([np.linalg.norm(k) for k in table])),
                     "gain_variation": float(max(np.linalg.norm(k - mean) for k in table) / np.linalg.norm(mean))}
    tm = np.array([K_mbc(t) for t in ts])
    tp = np.array([per.gain_at(t) for t in ts])
    out["periodic_vs_mbc"] = float(max(np.linalg.norm(a - b) / np.linalg.norm(b) for a, b in zip(tm, tp)))
    out["periodic_sweeps"] = per.periods_swept
    return out


def periodic_feedback(case: Case, kind: str, alpha: float = 1.0, beta: float = 1e-10, steps: int = 200,
                      q_weights: np.ndarray | None = None, orbit: np.ndarray | None = None):
    """A StateFeedback with a periodic gain: kind 'mbc' (the multi-blade LQR mapped back to the
    blades) or 'periodic' (the periodic LQR), tabulated at `steps` a turn, its mean as the
    implicit gain and its departure held over each model step (turbine/case.py); about `orbit`
    if given (reduced_model/design.py::periodic_orbit)."""
    from turbine.case import StateFeedback
    from turbine.errors import ModelInputError
    s = system_for(case)
    n = 2 * s.n
    Q = np.diag(q_weights) if q_weights is not None else alpha * np.eye(n)
    R = beta * np.eye(4)
    ts = np.arange(steps) * s.period_s / steps
    if kind == "mbc":
        _, K = mbc_lqr_gain(s, Q, R)
        table = np.array([s.embed_gain(K(t)) for t in ts])
    elif kind == "periodic":
        per = periodic_lqr(s.state_matrix, s.input_state_matrix, Q, R, s.period_s, steps=steps)
        table = np.array([s.embed_gain(k) for k in per.gain])
    else:
        raise ModelInputError(f"periodic gain kind = {kind!r} is not one of mbc, periodic")
    return StateFeedback(table.mean(axis=0), f"LQR {kind} (periodic gain), alpha={alpha:g}, beta={beta:g}",
                         None, orbit, s.period_s if orbit is not None else 0.0, table, s.period_s)
