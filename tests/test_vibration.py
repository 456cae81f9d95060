"""The azimuth-synchronous split (turbine/vibration.py) on synthetic signals whose parts are known."""
import math

import numpy as np
import pytest

from turbine.vibration import vibration_stats


def test_the_split_recovers_a_periodic_part_and_a_vibration_of_known_size():
    """x = 0.5 sin psi + 0.1 cos 3 psi (periodic, std sqrt(0.5^2/2 + 0.1^2/2)) + a 1.1 Hz ring of
    random phase and slowly varying amplitude (std 0.05): 600 s at 12.1 rpm."""
    rpm = 12.1
    t = np.arange(0, 600.0, 0.01)
    psi = rpm * 2 * math.pi / 60 * t + 0.7                    # the azimuth's origin plays no part
    rng = np.random.default_rng(4)
    env = 1.0 + 0.3 * np.sin(2 * math.pi * 0.013 * t + rng.uniform(0, 6))
    ring = env * np.sin(2 * math.pi * 1.1 * t + rng.uniform(0, 6))
    ring *= 0.05 / np.std(ring)
    periodic = 0.5 * np.sin(psi) + 0.1 * np.cos(3 * psi)
    s = vibration_stats(periodic + ring, t, rpm)
    assert s["periodic_std"] == pytest.approx(math.sqrt(0.5**2 / 2 + 0.1**2 / 2), rel=0.01)
    assert s["vibration_std"] == pytest.approx(0.05, rel=0.02)
    # a series with no periodic part keeps all of it; a parked rotor has none to remove
    assert vibration_stats(ring, t, rpm)["vibration_std"] == pytest.approx(0.05, rel=0.02)
    assert vibration_stats(periodic, t, 0.0)["vibration_std"] == pytest.approx(np.std(periodic))
