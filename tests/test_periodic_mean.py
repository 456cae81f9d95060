"""The command's learned azimuth-synchronous mean (turbine/sensors.py) against its closed form.

Sampled once per bin, the table is a first-order filter per bin over revolutions: with
z = exp(2 pi i f T) the shift by one revolution, out / in = (1 - 1/z) / (1 - (1 - lambda)/z).
A harmonic of 1P (z = 1) is removed as (1 - lambda)^n after n revolutions; a frequency midway
between two harmonics (z = -1) passes amplified by 2 / (2 - lambda)."""
import numpy as np
import pytest

from turbine.sensors import PERIODIC_MEAN_FORGETTING, deviation_from_periodic_mean

N_BINS = 50


def _filter(signal, positions, lam):
    mean = np.zeros((N_BINS + 1, 1))
    out, res = np.zeros(1), np.empty(signal.size)
    for k, (y, p) in enumerate(zip(signal, positions)):
        deviation_from_periodic_mean(mean, p, np.array([y]), lam, out)
        res[k] = out[0]
    return res


def test_harmonic_is_removed_geometrically():
    lam = PERIODIC_MEAN_FORGETTING
    n_rev = 30
    k = np.arange(n_rev * N_BINS)
    y = np.sin(2 * np.pi * 3 * (k % N_BINS) / N_BINS) + 0.5     # exactly periodic
    e = _filter(y, (k % N_BINS).astype(float), lam)
    for n in (0, 5, 29):
        rev = slice(n * N_BINS, (n + 1) * N_BINS)
        assert np.allclose(e[rev], (1 - lam) ** n * y[rev], rtol=1e-9, atol=1e-15)


@pytest.mark.parametrize("lam", [0.1, 0.2])
def test_midway_frequency_passes_with_the_closed_form_gain(lam):
    n_rev = 200
    k = np.arange(n_rev * N_BINS)
    y = np.cos(2 * np.pi * 5.5 * k / N_BINS)
    e = _filter(y, (k % N_BINS).astype(float), lam)
    last = slice((n_rev - 4) * N_BINS, n_rev * N_BINS)
    gain = np.max(np.abs(e[last])) / np.max(np.abs(y[last]))
    assert gain == pytest.approx(2 / (2 - lam), rel=1e-9)


def test_interpolated_positions_learn_a_smooth_periodic_signal():
    """Positions between bins (a rotor period that is not a whole number of samples): the mean
    still converges to the signal, to the interpolation error of a smooth 1P signal."""
    lam = PERIODIC_MEAN_FORGETTING
    steps_per_rev = N_BINS + 0.37
    k = np.arange(int(120 * steps_per_rev))
    pos = np.mod(k / steps_per_rev, 1.0) * N_BINS
    y = np.cos(2 * np.pi * pos / N_BINS)
    e = _filter(y, pos, lam)
    assert np.max(np.abs(e[-N_BINS:])) < 0.5 * (2 * np.pi / N_BINS) ** 2     # linear interpolation of cos


def test_parked_rotor_and_spin_up_learn_nothing():
    """A parked rotor has no revolutions to average over (one bin updated every sample would be
    a high-pass filter through the edgewise band), a spin-up before t = 0 no azimuth t / T: the
    weight is zero there and the command passes whole."""
    from turbine import load_turbine
    from turbine.case import Case
    from turbine.devices import make_devices
    from turbine.sensors import periodic_mean_forgetting
    tb = load_turbine()
    dev = make_devices("atmd", tb)
    assert periodic_mean_forgetting(Case(tb, dev, rpm=0.0)) == 0.0
    turning = Case(tb, dev, rpm=12.1)
    assert periodic_mean_forgetting(turning, -1.0) == 0.0
    assert periodic_mean_forgetting(turning, 0.0) == PERIODIC_MEAN_FORGETTING
    mean, out = np.zeros((2, 3)), np.zeros(3)
    for k in range(100):
        y = np.array([np.sin(0.3 * k), 1.0, -2.0])
        deviation_from_periodic_mean(mean, 0.0, y, 0.0, out)
        assert np.array_equal(out, y)
