"""A steady Kalman filter for output feedback: the estimator an LQG loop runs beside its LQR.

The design model is continuous, x' = A x + B u + G w, with w white of power spectral density W.
The controller samples at h and its signals are y_k = Sx x_k + Sv (x_k - x_{k-1}) / h + v_k: a
state's value, or its change over the sample (an accelerometer's reading averaged over the
sample by its anti-alias filter: the velocity's change), with v sampled white noise of
covariance V. The model is held over each step (zero-order hold, x_k = Phi x_{k-1} + Gamma
u_{k-1}, Phi = e^{Ah}), so the signals are y_k = C x_k + D u_{k-1} + v_k with C = Sx + Sv (I -
Phi^-1) / h, D = Sv Phi^-1 Gamma / h; the process noise's covariance over a step is Van Loan's
integral Qd = int_0^h e^{As} G W G' e^{A's} ds, and the steady filter is python-control's
discrete Kalman design (control.dlqe) of (Phi, Qd, C, V). It runs as a current estimator:

    x^-_k = Phi x_{k-1} + Gamma u_{k-1},   x_k = x^-_k + M (y_k - C x^-_k - D u_{k-1}),

M = P C' (C P C' + V)^-1 with P the filter's a-priori covariance (control.dlqe's P). As h -> 0
with V = Vc / h, C -> Sx + Sv A and the filter tends to the continuous Kalman-Bucy filter of
(A, G, Sx + Sv A, W, Vc): M / h -> control.lqe's gain (tests/test_kalman.py)."""
from __future__ import annotations

from dataclasses import dataclass, field

import control as ct
import numpy as np
from scipy.linalg import expm

from .errors import ModelInputError

__all__ = ["Estimator", "DiscreteEstimator", "zero_order_hold", "process_noise_covariance"]


def zero_order_hold(A: np.ndarray, B: np.ndarray, h: float):
    """(Phi, Gamma) of x' = A x + B u with u held over a step h."""
    n, m = B.shape
    F = np.zeros((n + m, n + m))
    F[:n, :n], F[:n, n:] = A, B
    E = expm(F * h)
    return E[:n, :n], E[:n, n:]


def process_noise_covariance(A: np.ndarray, GWG: np.ndarray, h: float) -> np.ndarray:
    """Van Loan (1978): the covariance a white input of intensity G W G' adds over one step h."""
    n = A.shape[0]
    F = np.zeros((2 * n, 2 * n))
    F[:n, :n], F[:n, n:], F[n:, n:] = -A, GWG, A.T
    E = expm(F * h)
    Q = E[n:, n:].T @ E[:n, n:]
    return 0.5 * (Q + Q.T)


@dataclass(frozen=True)
class DiscreteEstimator:
    """The filter at one sample time: x_k = Ao x_{k-1} + Bo u_{k-1} + M y_k (Ao = (I - M C) Phi,
    Bo = (I - M C) Gamma - M D)."""
    h: float
    Phi: np.ndarray
    Gamma: np.ndarray
    C: np.ndarray
    D: np.ndarray
    M: np.ndarray
    P: np.ndarray
    Ao: np.ndarray
    Bo: np.ndarray
    error_eigs: np.ndarray       # eig((I - M C) Phi): the estimation error's multipliers per step


@dataclass(frozen=True)
class Estimator:
    """The continuous design model of a steady Kalman filter and its sensors' noise.

    A (n, n), B (n, m), G (n, p), W (p, p) [input units^2 s], Sx, Sv (ny, n) the signals' maps,
    V (ny, ny) the measurement noise covariance per sample (its diagonal the sensors' noise std
    squared, plus what the disturbance adds to a signal directly, e.g. an accelerometer's share
    of the load);
    noise_std (ny,) the noise the models add to their signals; noise_seed its seed."""
    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    W: np.ndarray
    Sx: np.ndarray
    Sv: np.ndarray
    V: np.ndarray
    sensor_names: tuple = ()
    noise_std: np.ndarray | None = None
    noise_seed: int = 0
    design: str = ""
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        n = self.A.shape[0]
        ny = self.Sx.shape[0]
        shapes = dict(A=(n, n), B=(n, self.B.shape[1]), G=(n, self.G.shape[1]), W=(self.G.shape[1],) * 2,
                      Sx=(ny, n), Sv=(ny, n), V=(ny, ny))
        for k, s in shapes.items():
            a = np.asarray(getattr(self, k))
            if a.shape != s or not np.all(np.isfinite(a)):
                raise ModelInputError(f"estimator {k} has shape {a.shape}, expected {s}, finite")
        if self.noise_std is not None and np.asarray(self.noise_std).shape != (ny,):
            raise ModelInputError(f"estimator noise_std must have shape ({ny},)")

    @property
    def n_sensors(self) -> int:
        return self.Sx.shape[0]

    @property
    def continuous_output(self) -> tuple[np.ndarray, np.ndarray]:
        """(C, D) of the signals in the limit h -> 0: y = (Sx + Sv A) x + Sv B u."""
        return self.Sx + self.Sv @ self.A, self.Sv @ self.B

    def discrete(self, h: float) -> DiscreteEstimator:
        """The steady filter sampled at h [s] (computed once per h)."""
        if not h > 0:
            raise ModelInputError(f"estimator sample time = {h:g} s must be > 0")
        key = round(float(h), 12)
        if key not in self._cache:
            Phi, Gam = zero_order_hold(self.A, self.B, h)
            Qd = process_noise_covariance(self.A, self.G @ self.W @ self.G.T, h)
            n = self.A.shape[0]
            Pinv = np.linalg.inv(Phi)
            C = self.Sx + self.Sv @ (np.eye(n) - Pinv) / h
            D = self.Sv @ Pinv @ Gam / h
            try:
                _, P, _ = ct.dlqe(Phi, np.eye(n), C, Qd, self.V, method="scipy")
            except Exception as e:        # the Riccati solver's own message names the cause
                raise ModelInputError(f"the Kalman filter design failed: {e}") from None
            P = np.asarray(P)
            M = np.linalg.solve(C @ P @ C.T + self.V, C @ P).T
            IMC = np.eye(n) - M @ C
            Ao = IMC @ Phi
            self._cache[key] = DiscreteEstimator(h, Phi, Gam, C, D, M, P, Ao, IMC @ Gam - M @ D, np.linalg.eigvals(Ao))
        return self._cache[key]
