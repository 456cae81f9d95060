"""LQR for a time-periodic system x' = A(t) x + B(t) u (period T): the periodic Riccati solution
over one revolution, its gain table K(t) and the closed loop's Floquet multipliers.

python-control and slycot have no periodic Riccati solver, so it is written here. The period is
cut into N steps; on each, A and B are held at the step's midpoint and the input is held (zero-
order hold, as a digital controller applies it). Van Loan's matrix exponential gives the step's
exact transition Phi_k, input matrix Gamma_k and the exact cost of the step, x'Qd x + 2 x'Nd u +
u'Rd u, of the continuous cost int x'Qx + u'Ru dt. The periodic discrete Riccati equation

    P_k = Qd_k + Phi_k' P_k+1 Phi_k - (Phi_k' P_k+1 Gamma_k + Nd_k) K_k,
    K_k = (Rd_k + Gamma_k' P_k+1 Gamma_k)^-1 (Gamma_k' P_k+1 Phi_k + Nd_k')

is swept backward over whole periods from P = 0 until P at t = 0 repeats (Bittanti, Colaneri &
De Nicolao, "The periodic Riccati equation", 1991: for a stabilizable and detectable periodic
pair the sweep converges to the unique periodic stabilizing solution). For a time-invariant
system it is the sampled-data LQR (control.dlqr of the same discretization), which tends to
control.lqr's gain as the step shrinks."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .errors import ModelInputError

__all__ = ["PeriodicLQR", "discretize_step", "periodic_lqr"]


@dataclass(frozen=True)
class PeriodicLQR:
    t_s: np.ndarray            # (N,) start of each step [s]; the gain K[k] holds on [t_k, t_k + h)
    gain: np.ndarray           # (N, m, n) K(t_k): u = -K x
    riccati: np.ndarray        # (N, n, n) P(t_k)
    floquet_multipliers: np.ndarray   # closed loop over one period
    periods_swept: int
    period_s: float

    def gain_at(self, t: float) -> np.ndarray:
        """K at time t (periodic; the step's gain)."""
        h = self.period_s / len(self.t_s)
        return self.gain[int((t % self.period_s) // h) % len(self.t_s)]


def discretize_step(A, B, Q, R, h: float):
    """(Phi, Gamma, Qd, Nd, Rd) of one step h with the input held: Van Loan (1978), the
    exponential of [[-F', W], [0, F]] h with F = [[A, B], [0, 0]], W = blkdiag(Q, R)."""
    n, m = B.shape
    F = np.zeros((n + m, n + m))
    F[:n, :n], F[:n, n:] = A, B
    W = np.zeros((n + m, n + m))
    W[:n, :n], W[n:, n:] = Q, R
    C = np.zeros((2 * (n + m), 2 * (n + m)))
    C[:n + m, :n + m], C[:n + m, n + m:], C[n + m:, n + m:] = -F.T, W, F
    E = expm(C * h)
    Fd = E[n + m:, n + m:]
    Wd = Fd.T @ E[:n + m, n + m:]
    Wd = 0.5 * (Wd + Wd.T)
    return Fd[:n, :n], Fd[:n, n:], Wd[:n, :n], Wd[:n, n:], Wd[n:, n:]


def _riccati_sweep(disc, P, K, Ps):
    """One backward period of the periodic Riccati recursion from P at the period's end; fills
    K, Ps in place and returns P at its start."""
    for k in range(len(disc) - 1, -1, -1):
        Phi, G, Qd, Nd, Rd = disc[k]
        PG = P @ G
        K[k] = np.linalg.solve(Rd + G.T @ PG, PG.T @ Phi + Nd.T)
        P = Qd + Phi.T @ P @ Phi - (Phi.T @ PG + Nd) @ K[k]
        P = 0.5 * (P + P.T)
        Ps[k] = P
    return P


def _closed_loop_monodromy(disc, K):
    M = np.eye(disc[0][0].shape[0])
    for (Phi, G, *_), Kk in zip(disc, K):
        M = (Phi - G @ Kk) @ M
    return M


def _newton_step(disc, K, Ps):
    """Kleinman's step for the periodic problem: the cost-to-go of the present gains (a periodic
    Lyapunov equation: one sweep from P = 0, then one Stein equation with the closed-loop
    monodromy for the periodic start) and the gains that minimise it step by step. Fills Ps with
    the present gains' cost-to-go, returns the new gains."""
    from scipy.linalg import solve_discrete_lyapunov
    n = disc[0][0].shape[0]
    X = np.zeros((n, n))
    Mcl = np.eye(n)
    for k in range(len(disc) - 1, -1, -1):
        Phi, G, Qd, Nd, Rd = disc[k]
        Fc = Phi - G @ K[k]
        X = Qd - Nd @ K[k] - K[k].T @ Nd.T + K[k].T @ Rd @ K[k] + Fc.T @ X @ Fc
        Mcl = Mcl @ Fc
    P = solve_discrete_lyapunov(Mcl.T, 0.5 * (X + X.T))      # P0 = Mcl' P0 Mcl + X0
    K_new = np.empty_like(K)
    for k in range(len(disc) - 1, -1, -1):
        Phi, G, Qd, Nd, Rd = disc[k]
        PG = P @ G
        K_new[k] = np.linalg.solve(Rd + G.T @ PG, PG.T @ Phi + Nd.T)
        Fc = Phi - G @ K[k]
        P = Qd - Nd @ K[k] - K[k].T @ Nd.T + K[k].T @ Rd @ K[k] + Fc.T @ P @ Fc
        Ps[k] = 0.5 * (P + P.T)
    return K_new


def periodic_lqr(A_of_t, B_of_t, Q, R, period_s: float, steps: int = 200, tol: float = 1e-10,
                 max_periods: int = 500) -> PeriodicLQR:
    """The periodic LQR of x' = A(t) x + B(t) u with cost int x'Qx + u'Ru dt (A_of_t, B_of_t:
    callables of t [s]); steps per period. The Riccati recursion is swept backward from P = 0
    until its gains stabilize the period, then Kleinman's iteration (a periodic Lyapunov
    equation per step, quadratic convergence) takes over: a lightly controlled mode, which
    slows the plain sweep to its multiplier squared per period, costs it nothing. Stops when
    P(0) changes by less than tol relative."""
    if steps < 2 or not 0 < period_s < np.inf:
        raise ModelInputError(f"periodic LQR: steps = {steps} must be >= 2 and the period = {period_s:g} s finite "
                              "and > 0 (a turning rotor)")
    h = period_s / steps
    Q, R = np.asarray(Q, dtype=float), np.asarray(R, dtype=float)
    disc = [discretize_step(np.asarray(A_of_t((k + 0.5) * h)), np.asarray(B_of_t((k + 0.5) * h)), Q, R, h)
            for k in range(steps)]
    n, m = disc[0][1].shape
    P = np.zeros((n, n))
    K = np.zeros((steps, m, n))
    Ps = np.zeros((steps, n, n))
    sweeps, converged = 0, False
    while sweeps < max_periods:
        P_start = P
        P = _riccati_sweep(disc, P, K, Ps)
        sweeps += 1
        if sweeps > 1 and np.linalg.norm(P - P_start) <= tol * np.linalg.norm(P):
            converged = True
            break
        if np.max(np.abs(np.linalg.eigvals(_closed_loop_monodromy(disc, K)))) < 1.0:
            break
    while not converged and sweeps < max_periods:
        P_start = Ps[0].copy() if sweeps else P
        K = _newton_step(disc, K, Ps)
        sweeps += 2
        converged = np.linalg.norm(Ps[0] - P_start) <= tol * np.linalg.norm(Ps[0])
    if not converged:
        raise ModelInputError(f"periodic LQR: the Riccati solution did not converge in {max_periods} periods "
                              "(is the periodic pair stabilizable and detectable?)")
    M = _closed_loop_monodromy(disc, K)
    return PeriodicLQR(np.arange(steps) * h, K.copy(), Ps.copy(), np.linalg.eigvals(M), sweeps, period_s)
