"""The signals a blade with a damper can carry, their order and their noise (docs/vibration.md,
"Output feedback").

Per blade i (1..3), at the damper and at the root:
- ``d{i}``, ``d{i}_rate``: the damper's stroke [m] and its rate [m/s] relative to its guide (a
  draw-wire or magnetostrictive position sensor; the rate by its analogue differentiator);
- ``a{i}_in``, ``a{i}_out``: an accelerometer on the guide at the damper, in-plane and out of
  plane [m/s^2], as the acceleration of its host point relative to the hub in the blade's frame
  (the rigid rotation's centripetal and gravity terms, known from the azimuth and rotor speed,
  removed; the hub's own acceleration from the nacelle accelerometer);
- ``m{i}_edge``, ``m{i}_flap``: the root's edgewise and flapwise bending moments [N m], from
  strain gauges at the root: the root's curvature times its bending stiffness.
And the nacelle: ``dn``, ``dn_rate`` (its damper's stroke and rate), ``an_side``, ``an_fore``
(accelerometer, side-to-side and fore-aft, absolute).
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .case import Case
from .errors import ModelInputError
from .result import DOF_NAMES

__all__ = ["SENSOR_NAMES", "SENSOR_KINDS", "DEFAULT_NOISE_STD", "noise_std", "sensor_noise", "COLLOCATED_DOF",
           "collocated_split", "sensor_matrices", "signals_of", "PERIODIC_MEAN_FORGETTING",
           "periodic_mean_forgetting", "azimuth_bins", "azimuth_position", "deviation_from_periodic_mean"]

_BLADE = ("d{i}", "d{i}_rate", "a{i}_in", "a{i}_out", "m{i}_edge", "m{i}_flap")
SENSOR_NAMES = tuple(s.format(i=i) for i in (1, 2, 3) for s in _BLADE) + ("dn", "dn_rate", "an_side", "an_fore")
SENSOR_KINDS = tuple(("stroke", "stroke_rate", "acceleration", "acceleration", "moment", "moment")[k]
                     for _ in range(3) for k in range(6)) + ("stroke", "stroke_rate", "acceleration", "acceleration")

DEFAULT_NOISE_STD = {
    "stroke": 1e-3,          # [m] 1 mm: a draw-wire sensor's resolution over a 3 m range
    "stroke_rate": 5e-3,     # [m/s] its differentiated signal, band-limited at the 100 Hz sample rate
    "acceleration": 0.02,    # [m/s^2] about 2 mg: a MEMS accelerometer's noise over 50 Hz
    "moment": 20e3,          # [N m] 0.3 % of the NREL 5 MW's 1P edgewise root moment (about 6 MN m)
}
"""White noise of each kind of signal, standard deviation per sample at the controller's rate."""


def noise_std(scale: float = 1.0, overrides: dict | None = None) -> np.ndarray:
    """(n_sensor,) noise std of every signal in SENSOR_NAMES order: DEFAULT_NOISE_STD x scale,
    kinds replaced by overrides {kind: std}."""
    if not scale > 0:
        raise ModelInputError(f"sensor noise scale = {scale:g} must be > 0")
    std = dict(DEFAULT_NOISE_STD)
    for k, v in (overrides or {}).items():
        if k not in std:
            raise ModelInputError(f"sensor kind {k!r} is not one of {', '.join(std)}")
        if not v > 0:
            raise ModelInputError(f"sensor noise of {k!r} = {v:g} must be > 0")
        std[k] = v
    return scale * np.array([std[k] for k in SENSOR_KINDS])


def sensor_noise(std: np.ndarray, seed: int, out: np.ndarray) -> np.ndarray:
    """out (n_samples, n_sensor) filled in place with Gaussian white noise of the given std,
    reproducible by seed."""
    np.random.default_rng(seed).standard_normal(out=out)
    out *= np.asarray(std)[None, :]
    return out


COLLOCATED_DOF = np.array([1, 3, 5, 7])
"""d1, d2, d3, dn_in in DOF_NAMES: actuator k's own damper."""

def collocated_split(G: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(G_col, G_est) with G = G_col + G_est: G_col only each actuator's own stroke and rate."""
    G = np.asarray(G, dtype=float)
    G_col = np.zeros_like(G)
    k = np.arange(4)
    G_col[k, COLLOCATED_DOF] = G[k, COLLOCATED_DOF]
    G_col[k, 12 + COLLOCATED_DOF] = G[k, 12 + COLLOCATED_DOF]
    return G_col, G - G_col


def sensor_matrices(case: Case) -> tuple[np.ndarray, np.ndarray]:
    """(Sx, Sv), each (ny, 24) on x = [q; q'] over the 12 DOFs in DOF_NAMES order: at sample k the
    signals are y_k = Sx x_k + Sv (x_k - x_{k-1}) / h, a value or its change over the sample
    (a rate or an acceleration as its anti-alias filter averages it over the sample).

    Stroke rate: the stroke's change; accelerometer at x0: phi(x0) times the tip DOF's velocity
    change (the host point relative to the hub); root moments: the root's curvature phi''(0) q
    times the root section's bending stiffness (EI_in, EI_out and the product EI_inout)."""
    if not case.devices.has_dampers:
        raise ModelInputError(f"device = {case.devices.kind!r} has no dampers to carry the sensors")
    tb = case.turbine
    b, sec = tb.blade, tb.sections
    x0 = case.devices.blade[0].location_m
    ei = [float(np.interp(0.0, sec.x_m, e)) for e in (sec.ei_in, sec.ei_out, sec.ei_inout)]
    k_in, k_out = float(b.phi_in.curvature(0.0)), float(b.phi_out.curvature(0.0))
    ny = len(SENSOR_NAMES)
    Sx, Sv = np.zeros((ny, 24)), np.zeros((ny, 24))
    for i in range(3):
        qi, di, qo = DOF_NAMES.index(f"q{i + 1}_in"), DOF_NAMES.index(f"d{i + 1}"), DOF_NAMES.index(f"q{i + 1}_out")
        r = 6 * i
        Sx[r, di] = 1.0
        Sv[r + 1, di] = 1.0
        Sv[r + 2, 12 + qi] = float(b.phi_in(x0))
        Sv[r + 3, 12 + qo] = float(b.phi_out(x0))
        Sx[r + 4, qi], Sx[r + 4, qo] = ei[0] * k_in, ei[2] * k_out
        Sx[r + 5, qo], Sx[r + 5, qi] = ei[1] * k_out, ei[2] * k_in
    dn, qn_in, qn_out = (DOF_NAMES.index(n) for n in ("dn_in", "qn_in", "qn_out"))
    Sx[18, dn] = 1.0
    Sv[19, dn] = 1.0
    Sv[20, 12 + qn_in] = 1.0
    Sv[21, 12 + qn_out] = 1.0
    return Sx, Sv


def signals_of(Sx: np.ndarray, Sv: np.ndarray, x: np.ndarray, x_before: np.ndarray, h: float,
               out: np.ndarray | None = None, work: np.ndarray | None = None) -> np.ndarray:
    """The signals of states x (rows, or one state) with x_before a sample h earlier, as
    sensor_matrices defines them: Sx x + Sv (x - x_before) / h. out, work: buffers of its shape
    (for a whole run's signals, no temporaries)."""
    out = np.matmul(x, (Sx + Sv / h).T, out=out)
    out -= np.matmul(x_before, (Sv / h).T, out=work)
    return out


PERIODIC_MEAN_FORGETTING = 0.2
"""Weight of each new revolution in the command's learned azimuth-synchronous mean: a memory of
about 5 revolutions (25 s at 12.1 rpm). As a comb filter its notches at k x 1P are about
lambda / (pi T) = 0.013 Hz wide, far from the edgewise mode between 5P and 6P."""


def periodic_mean_forgetting(case: Case, t: float = 0.0) -> float:
    """The learned mean's weight at time t: PERIODIC_MEAN_FORGETTING on a turning rotor from
    t = 0 on; 0 (no learning: the command passes whole) when parked, where one bin updated every
    sample would be a high-pass filter cutting the edgewise band, and in a spin-up before t = 0,
    where the rotor's azimuth is not t / T."""
    return PERIODIC_MEAN_FORGETTING if case.rpm > 0 and t >= 0.0 else 0.0


def azimuth_bins(case: Case, h: float) -> int:
    """Bins of a learned periodic mean over one revolution: one a sample (1 if parked)."""
    return max(1, int(round(60.0 / case.rpm / h))) if case.rpm > 0 else 1


def azimuth_position(case: Case, t, n_bins: int):
    """Position in a periodic-mean table of n_bins at time t: n_bins x (t / T mod 1)."""
    return np.mod(np.asarray(t, dtype=float) / (60.0 / case.rpm), 1.0) * n_bins if case.rpm > 0 else 0.0 * t


@nb.njit(cache=True)
def deviation_from_periodic_mean(mean, position, y, forgetting, out):
    """out = y - mean(position), then the mean moves toward y: mean(position) is the table
    (n_bins + 1, n) interpolated at position in [0, n_bins) (the last row is the first again,
    2 pi on), its two rows moved by forgetting x their interpolation weight (one revolution's
    sample counts `forgetting`, spread over the two nearest bins)."""
    n = mean.shape[0] - 1
    b = int(position) % n
    w = position - np.floor(position)
    for r in range(y.shape[0]):
        e = y[r] - ((1.0 - w) * mean[b, r] + w * mean[b + 1, r])
        out[r] = e
        mean[b, r] += forgetting * (1.0 - w) * e
        mean[b + 1, r] += forgetting * w * e
    if b == 0:
        mean[n] = mean[0]
    elif b + 1 == n:
        mean[0] = mean[n]
