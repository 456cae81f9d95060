"""The azimuth-synchronous split (turbine/vibration.py) on synthetic signals whose parts are known."""
import math

import numpy as np
import pytest

from turbine.constants import PAPER_ROTOR_SPEED_RPM, RPM_TO_RAD_S
from turbine.vibration import vibration_stats


def test_the_split_recovers_a_periodic_part_and_a_vibration_of_known_size():
    """x = 0.5 sin psi + 0.1 cos 3 psi (periodic, std sqrt(0.5^2/2 + 0.1^2/2)) + a 1.1 Hz ring of
    random phase and slowly varying amplitude (std 0.05): 600 s at 12.1 rpm."""
    rpm = 12.1
    t = np.arange(0, 600.0, 0.01)
    psi = rpm * RPM_TO_RAD_S * t + 0.7                    # the azimuth's origin plays no part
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


def test_the_lqr_about_the_periodic_orbit_spends_no_force_in_steady_wind(nrel):
    """In steady wind the passive periodic orbit is the whole response: a controller regulating
    about it has nothing left to act on (the force is what the one-turn map's half-step mismatch
    leaves), where the one about the static deflection fights the 1P sag."""
    from reduced_model import simulate
    from turbine.vibration import harmonic_1p
    from validation.runs import RunOptions, build_case
    amp = {}
    for ref in ("mean_static", "periodic"):
        o = RunOptions(device="atmd", wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=120.0, aero="two-way",
                       cable="consistent", weights="paper", lqr_reference=ref)
        case, _, _ = build_case(nrel, o)
        r = simulate(case)
        k = r.t >= 40.0
        amp[ref] = harmonic_1p(r.u[0][k], PAPER_ROTOR_SPEED_RPM * RPM_TO_RAD_S * r.t[k])[1]
    assert amp["mean_static"] > 5e3
    assert amp["periodic"] < 0.01 * amp["mean_static"]


def test_a_record_too_short_to_split_gets_no_split():
    t = np.arange(0, 30.0, 0.01)         # 6 revolutions at 12.1 rpm
    s = vibration_stats(np.sin(t), t, 12.1)
    assert s["vibration_std"] is None and s["periodic_std"] is None
