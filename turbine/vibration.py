"""The split of a rotor response into its periodic part and the vibration a damper can act on.

On a turning rotor, gravity, shear and the mean wind repeat every revolution: their response is
azimuth-synchronous (at 12 m/s, pitch 0, 96 % of the uncontrolled in-plane tip variance is the
1P gravity sag). A damper's weight moves that part, its spring and damping cannot; what they act
on is the rest. The periodic part is the mean over the revolutions at each azimuth, taken as the
response's Fourier series in the azimuth to N_HARMONICS x 1P, fitted by least squares (the
revolution average without a binning error); the vibration is the response less it."""
from __future__ import annotations

import math

import numpy as np

from .constants import RPM_TO_RAD_S

__all__ = ["N_HARMONICS", "MIN_REVOLUTIONS", "harmonic_1p", "azimuth_synchronous_mean", "vibration_stats"]

N_HARMONICS = 12
"""Harmonics of the periodic part: to 12P (2.4 Hz at 12.1 rpm), above the edgewise mode's 1.1 Hz
and the 3P and 6P of the rotor's loads."""

MIN_REVOLUTIONS = 10
"""The shortest record split [revolutions]: the fit's 2 N_HARMONICS + 1 = 25 terms also take a
share of a broadband vibration's variance below 12P of about 25 / (2 x 12P x D), D the record
[s]: 1 % at 600 s, 10 % at 10 revolutions (50 s at 12.1 rpm; a narrow 1.1 Hz ring loses 1 % of
its std there, 44 % at 1.2 revolutions). Shorter records get no split (None)."""


def harmonic_1p(x: np.ndarray, psi: np.ndarray) -> tuple[float, float, float]:
    """Least-squares x = c0 + a cos psi + b sin psi over the record: (mean c0, amplitude, phase
    [deg] = atan2(b, a)). psi is blade 1's azimuth (0 up): the gravity sag of an in-plane tip,
    + toward the leading edge, is + sin psi (turbine/frames.py)."""
    A = np.column_stack([np.ones_like(psi), np.cos(psi), np.sin(psi)])
    c0, a, b = np.linalg.lstsq(A, np.asarray(x, float), rcond=None)[0]
    return float(c0), float(math.hypot(a, b)), float(math.degrees(math.atan2(b, a)))


def azimuth_synchronous_mean(x: np.ndarray, psi: np.ndarray, n_harmonics: int = N_HARMONICS) -> np.ndarray:
    """The mean of x over the revolutions at each azimuth, at every sample (its Fourier series in
    psi to n_harmonics x 1P, least squares); x less it is the vibration."""
    k = np.arange(1, n_harmonics + 1)
    A = np.column_stack([np.ones_like(psi), np.cos(np.outer(psi, k)), np.sin(np.outer(psi, k))])
    c = np.linalg.lstsq(A, np.asarray(x, float), rcond=None)[0]
    return A @ c


def vibration_stats(x: np.ndarray, t: np.ndarray, rpm: float) -> dict:
    """{'periodic_std', 'periodic_p2p', 'vibration_std', 'vibration_p2p'} of a series [its unit]:
    the azimuth-synchronous part (about its mean) and the rest. The azimuth's origin plays no
    part (the Fourier series spans the same functions for any). A parked rotor (rpm 0) has no
    periodic part: all of it is vibration; a record shorter than MIN_REVOLUTIONS: all None."""
    x = np.asarray(x, float)
    t = np.asarray(t, float)
    if rpm > 0 and (x.size < 2 or (t[-1] - t[0]) * rpm / 60.0 < MIN_REVOLUTIONS):
        return {"periodic_std": None, "periodic_p2p": None, "vibration_std": None, "vibration_p2p": None}
    if rpm <= 0:
        periodic = np.full_like(x, x.mean() if x.size else 0.0)
    else:
        periodic = azimuth_synchronous_mean(x, rpm * RPM_TO_RAD_S * t)
    vib = x - periodic
    return {"periodic_std": float(np.std(periodic)), "periodic_p2p": float(np.ptp(periodic)) if x.size else 0.0,
            "vibration_std": float(np.std(vib)), "vibration_p2p": float(np.ptp(vib)) if x.size else 0.0}
