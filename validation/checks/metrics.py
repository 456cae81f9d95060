"""Statistics of a run the checks compare: the tip response's std, peak, 1P amplitude, spectral
peak and band stds; correlation of two series; a device's reduction."""
from __future__ import annotations

import math

import numpy as np

from turbine.constants import RPM_TO_RAD_S
from turbine.vibration import vibration_stats

__all__ = ["BANDS_HZ", "PEAK_RANGES_HZ", "amplitude_spectrum", "bands_for", "peak_frequency", "response_metrics",
           "reduction_percent", "correlation"]

BANDS_HZ = {"1p": (0.15, 0.25), "flap": (0.6, 0.85), "edge": (0.85, 1.3)}
"""Frequency bands [Hz] of the in-plane tip response at 12.1 rpm: 1P (0.2 Hz, gravity), the
flap mode seen through the flap-edge coupling (0.74 Hz rotating), the edgewise mode (1.1 Hz)."""
PEAK_RANGES_HZ = {"in_plane": (0.8, 1.4), "out_of_plane": (0.55, 0.95)}
"""Where the spectral peak of the in-plane / out-of-plane tip response is sought (NREL 5 MW)."""


def amplitude_spectrum(x, dt: float):
    """Single-sided Hann-windowed amplitude spectrum: (frequencies [Hz], amplitudes), scaled so a
    sinusoid on a bin shows its amplitude."""
    x = np.asarray(x, float) - np.mean(x)
    n = x.size
    w = np.hanning(n)
    X = np.fft.rfft(x * w)
    f = np.fft.rfftfreq(n, dt)
    amp = 2 * np.abs(X) / np.sum(w)
    return f, amp


def bands_for(turbine, rpm: float) -> dict:
    """The bands and peak ranges for a turbine: the NREL 5 MW's above at 12.1 rpm; for another
    turbine (or speed) the same ratios to its 1P and its reduced model's rotating flap and edge
    frequencies (NREL: 1P 0.202, flap 0.742, edge 1.102 Hz)."""
    if getattr(turbine.operating, "name", "") == "NREL 5 MW" and abs(rpm - 12.1) < 1e-9:
        return {"bands": dict(BANDS_HZ), "peaks": dict(PEAK_RANGES_HZ)}
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    f = natural_frequencies(system_for(Case(turbine, make_devices("none", turbine), rpm=rpm)))
    f1p, ff, fe = rpm / 60.0, f["blade_out_of_plane_hz"], f["blade_in_plane_hz"]
    ref = {"1p": 12.1 / 60, "flap": 0.742, "edge": 1.102}
    scale = {"1p": f1p / ref["1p"], "flap": ff / ref["flap"], "edge": fe / ref["edge"]}
    bands = {k: (lo * scale[k], hi * scale[k]) for k, (lo, hi) in BANDS_HZ.items()}
    peaks = {"in_plane": tuple(v * scale["edge"] for v in PEAK_RANGES_HZ["in_plane"]),
             "out_of_plane": tuple(v * scale["flap"] for v in PEAK_RANGES_HZ["out_of_plane"])}
    return {"bands": bands, "peaks": peaks}


def peak_frequency(x, dt: float, f_lo: float, f_hi: float) -> float:
    """Frequency [Hz] of the largest spectral peak of x in [f_lo, f_hi]: zero-padded Hann spectrum
    refined by a parabola through the log amplitudes (the raw bin of a 60 s record is 17 mHz, 1.5 %
    of 1.1 Hz); the same estimator as the multibody whirl fit."""
    from multibody_model.frequencies import whirl_frequency
    return whirl_frequency(x, dt, f_lo, f_hi)


def response_metrics(res, rpm: float, blade: int = 1, bands: dict | None = None) -> dict:
    """Statistics of blade `blade`'s tip (in- and out-of-plane): std, peak, p2p, mean, the 1P
    amplitude, the spectral peak frequency in the peak ranges and the std in the bands of `bands`
    (bands_for; default the NREL 5 MW's: in-plane peak 0.8-1.4 Hz), high-frequency std (> 2 Hz),
    the periodic part's and the vibration's std and p2p (turbine/vibration.py); with a damper in
    the blade, its stroke's p2p, the periodic part's p2p and the vibration's std."""
    dt = float(res.t[1] - res.t[0])
    out = {}
    ranges = bands or {"bands": BANDS_HZ, "peaks": PEAK_RANGES_HZ}
    f1p = rpm * RPM_TO_RAD_S / (2 * np.pi)
    for key, name in (("in_plane", f"q{blade}_in"), ("out_of_plane", f"q{blade}_out")):
        x = res.dof(name)
        f, a = amplitude_spectrum(x, dt)
        k1 = np.argmin(np.abs(f - f1p))
        pk = peak_frequency(x, dt, *ranges["peaks"][key])
        X = np.fft.rfft(x - x.mean())
        fx = np.fft.rfftfreq(x.size, dt)
        above_2hz = np.fft.irfft(X * (fx > 2.0), x.size)
        band_std = {band: float(np.std(np.fft.irfft(X * ((fx >= lo) & (fx < hi)), x.size)))
                    for band, (lo, hi) in ranges["bands"].items()}
        out[key] = {"std": float(np.std(x)), "peak": float(np.max(np.abs(x))), "p2p": float(np.ptp(x)),
                    "mean": float(np.mean(x)), "amp_1p": float(np.max(a[max(k1 - 2, 0):k1 + 3])),
                    "mode_peak_hz": float(pk), "std_above_2hz": float(np.std(above_2hz)),
                    "band_std": band_std, **vibration_stats(x, res.t, rpm)}
    d = f"d{blade}"
    if d in res.dof_names:      # the stroke the periodic part uses, and what is left for the vibration
        sv = vibration_stats(res.dof(d), res.t, rpm)
        out["in_plane"].update(stroke_p2p=float(np.ptp(res.dof(d))), stroke_periodic_p2p=sv["periodic_p2p"],
                               stroke_vibration_std=sv["vibration_std"])
    return out


def reduction_percent(controlled: dict, uncontrolled: dict, stat: str) -> float:
    """How much a device lowers the in-plane statistic `stat` [%] (response_metrics of both runs)."""
    return 100.0 * (1.0 - controlled["in_plane"][stat] / uncontrolled["in_plane"][stat])


def correlation(a, b) -> float:
    """Pearson correlation of two equally long series."""
    a = a - a.mean()
    b = b - b.mean()
    return float(np.dot(a, b) / math.sqrt(np.dot(a, a) * np.dot(b, b)))
