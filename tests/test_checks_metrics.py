"""The statistics the checks compare, on series whose answers are known in closed form."""
import numpy as np
import pytest

from validation.checks import BANDS_HZ, peak_frequency, reduction_percent, response_metrics
from validation.checks.metrics import correlation

DT = 0.01
T = np.arange(0.0, 60.0, DT)          # 60 s: bins every 1/60 Hz


def test_a_sinusoid_at_1p_gives_its_amplitude_and_std(make_result):
    # 12 rpm: 1P = 0.2 Hz, on a bin of the 60 s record; Hann scaling 2 / sum(w) shows the amplitude
    a = 0.3
    res = make_result(T, q1_in=a * np.sin(2 * np.pi * 0.2 * T), q1_out=2.0 + 0.1 * np.sin(2 * np.pi * 0.7 * T))
    m = response_metrics(res, 12.0)
    assert m["in_plane"]["amp_1p"] == pytest.approx(a, rel=1e-5)
    assert m["in_plane"]["std"] == pytest.approx(a / np.sqrt(2), rel=1e-9)
    assert m["in_plane"]["p2p"] == pytest.approx(2 * a, rel=1e-4)
    assert m["in_plane"]["mean"] == pytest.approx(0.0, abs=1e-12)
    # all its variance is in the 1P band, none above 2 Hz
    assert m["in_plane"]["band_std"]["1p"] == pytest.approx(a / np.sqrt(2), rel=1e-9)
    assert m["in_plane"]["band_std"]["edge"] == pytest.approx(0.0, abs=1e-12)
    assert m["in_plane"]["std_above_2hz"] == pytest.approx(0.0, abs=1e-12)
    assert m["out_of_plane"]["mean"] == pytest.approx(2.0, rel=1e-12)
    assert m["out_of_plane"]["std"] == pytest.approx(0.1 / np.sqrt(2), rel=1e-9)


def test_an_edgewise_sinusoid_sits_in_the_edge_band_and_sets_the_peak(make_result):
    f = 1.1
    res = make_result(T, q1_in=0.05 * np.sin(2 * np.pi * f * T), q1_out=0.1 * np.sin(2 * np.pi * 0.7 * T))
    m = response_metrics(res, 12.1)
    assert BANDS_HZ["edge"][0] < f < BANDS_HZ["edge"][1]
    assert m["in_plane"]["band_std"]["edge"] == pytest.approx(0.05 / np.sqrt(2), rel=1e-9)
    assert m["in_plane"]["mode_peak_hz"] == pytest.approx(f, rel=1e-6)
    assert m["out_of_plane"]["mode_peak_hz"] == pytest.approx(0.7, rel=1e-6)
    assert peak_frequency(res.dof("q1_in"), DT, 0.8, 1.4) == pytest.approx(f, rel=1e-6)


def test_correlation_of_identical_opposite_and_orthogonal_series():
    x = np.sin(2 * np.pi * 0.3 * T) + 0.2
    assert correlation(x, x) == pytest.approx(1.0, abs=1e-12)
    assert correlation(x, 3 * x + 1) == pytest.approx(1.0, abs=1e-12)       # offset and scale do not count
    assert correlation(x, -x) == pytest.approx(-1.0, abs=1e-12)
    assert correlation(np.sin(2 * np.pi * 0.2 * T), np.cos(2 * np.pi * 0.2 * T)) == pytest.approx(0.0, abs=1e-9)


def test_a_reduction_of_a_known_ratio():
    none = {"in_plane": {"std": 0.5, "p2p": 2.0}}
    dev = {"in_plane": {"std": 0.3, "p2p": 2.5}}
    assert reduction_percent(dev, none, "std") == pytest.approx(40.0, rel=1e-12)
    assert reduction_percent(dev, none, "p2p") == pytest.approx(-25.0, rel=1e-12)     # a rise is negative
