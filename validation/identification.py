"""Modal identification from a free decay: frequencies and damping ratios of a sum of damped
sinusoids by the matrix pencil method (Hua & Sarkar, IEEE Trans. ASSP 38(5), 1990).

Used on either model's free response (a pulsed run minus the same run unpulsed), where heavily
damped modes (the aerodynamically damped flap mode, zeta ~ 0.5) decay within a cycle and a
spectral peak no longer names them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Pole", "matrix_pencil", "damped_mode_near", "modal_amplitudes"]


@dataclass(frozen=True)
class Pole:
    frequency_hz: float      # damped frequency
    damping_ratio: float
    amplitude: float         # of the fitted component at the first sample

    @property
    def natural_hz(self) -> float:
        return self.frequency_hz / math.sqrt(max(1e-300, 1.0 - self.damping_ratio**2))

    @property
    def s(self) -> complex:
        """The pole s = -zeta omega_n + i omega_d [1/s]."""
        wn = 2 * math.pi * self.natural_hz
        return complex(-self.damping_ratio * wn, 2 * math.pi * self.frequency_hz)


def matrix_pencil(x: np.ndarray, dt: float, order: int = 16, samples_per_s: float = 20.0) -> list[Pole]:
    """The poles of x (sampled every dt [s]) as a sum of `order` complex exponentials; x is first
    decimated (moving mean) to about samples_per_s. Returns the oscillatory poles (f > 0),
    largest amplitude first."""
    x = np.asarray(x, dtype=float)
    m = max(1, int(round(1.0 / (samples_per_s * dt))))
    n = x.size // m
    y = x[: n * m].reshape(n, m).mean(axis=1)
    h = dt * m
    L = n // 3
    if n < 3 * order or L <= order:
        raise ValueError(f"a free decay of {n} samples is too short for model order {order}")
    Y = np.lib.stride_tricks.sliding_window_view(y, L + 1)          # (n - L, L + 1) Hankel
    _, sv, Vh = np.linalg.svd(Y, full_matrices=False)
    V = Vh[:order].conj().T                                         # (L + 1, order)
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])
    # amplitudes by least squares on the Vandermonde matrix (with the moving mean's gain)
    k = np.arange(n)[:, None]
    Z = z[None, :] ** k
    with np.errstate(over="ignore"):    # a spurious, fast-growing pole's norm overflows: its column drops out
        scale = np.linalg.norm(Z, axis=0)             # growing and decaying columns on one scale
    a = np.linalg.lstsq(Z / scale, y.astype(complex), rcond=None)[0] / scale
    s = np.log(z.astype(complex)) / h
    out = []
    for sk, ak in zip(s, a):
        w = abs(sk)
        if sk.imag > 1e-9 and w > 0:
            out.append(Pole(float(sk.imag / (2 * np.pi)), float(-sk.real / w), float(2 * abs(ak))))
    return sorted(out, key=lambda p: -p.amplitude)


def damped_mode_near(x: np.ndarray, dt: float, natural_hz: float, rel_band: float = 0.35, **kw) -> Pole:
    """The largest pole of x whose natural frequency is within rel_band of natural_hz (poles under
    1e-4 of the largest amplitude are the fit's noise, not modes)."""
    all_ = matrix_pencil(x, dt, **kw)
    floor = 1e-4 * max((p.amplitude for p in all_), default=0.0)
    poles = [p for p in all_ if abs(p.natural_hz / natural_hz - 1.0) <= rel_band
             and 0.0 < p.damping_ratio < 1.0 and p.amplitude >= floor]
    if not poles:
        raise ValueError(f"no damped mode within {100 * rel_band:.0f} % of {natural_hz:.3f} Hz in the free decay")
    return poles[0]


def modal_amplitudes(signals: np.ndarray, dt: float, poles: list[Pole]) -> np.ndarray:
    """Complex amplitudes (n_signal, n_pole) of the poles in each signal (rows of signals, sampled
    every dt [s]): least squares on exp(s t) and its conjugate, x = sum 2 Re(a exp(s t))."""
    x = np.atleast_2d(np.asarray(signals, dtype=float))
    t = np.arange(x.shape[1]) * dt
    s = np.array([p.s for p in poles])
    E = np.exp(np.outer(t, s))
    B = np.hstack([E, E.conj()])
    a = np.linalg.lstsq(B, x.T.astype(complex), rcond=None)[0]
    return a[: s.size].T
