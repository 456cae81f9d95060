"""The against-OpenFAST family on synthetic runs whose statistics a closed form gives."""
import math

import numpy as np
import pytest

from validation.checks.openfast import harmonic_1p, openfast_checks

RPM = 12.1
OM = RPM * 2 * math.pi / 60


def test_harmonic_1p_recovers_mean_amplitude_and_phase():
    t = np.arange(0, 60, 0.01)
    psi = OM * t + 0.3
    c0, amp, ph = harmonic_1p(0.4 + 0.2 * np.sin(psi) + 0.01 * np.sin(3 * psi), psi)
    assert c0 == pytest.approx(0.4, abs=1e-3) and amp == pytest.approx(0.2, rel=1e-3)
    assert ph == pytest.approx(90.0, abs=0.2)       # + sin psi: the in-plane gravity sag


def _run(make_result, t, in_mean, in_amp, in_phase_deg, out_mean=3.0, out_amp=0.3, model="reduced", stroke=None):
    psi = OM * t
    ph = math.radians(in_phase_deg)
    series = {}
    for i in (1, 2, 3):
        p = psi + 2 * math.pi * (i - 1) / 3
        series[f"q{i}_in"] = in_mean + in_amp * np.cos(p - ph)
        series[f"q{i}_out"] = out_mean + out_amp * np.cos(p)
    if stroke is not None:
        series["d1"] = stroke * np.sin(psi)
    return make_result(t, model=model, **series)


def test_a_model_within_tolerance_passes_and_one_outside_fails(make_result):
    t = np.arange(0, 60, 0.02)
    runs = {"openfast": _run(make_result, t, 0.5, 0.2, 90.0, model="openfast", stroke=0.1),
            "reduced": _run(make_result, t, 0.52, 0.21, 95.0, stroke=0.105),      # 4 %, 5 %, 5 deg, 5 %
            "multibody": _run(make_result, t, 0.60, 0.2, -90.0, model="multibody", stroke=0.2)}  # 20 %, sign flipped
    checks, metrics = openfast_checks("steady_tmd", runs, RPM)
    by = {c.name: c for c in checks}
    assert by["openfast.steady_tmd.reduced.in_plane_mean"].passed
    assert by["openfast.steady_tmd.reduced.in_plane_1p_amplitude"].passed
    assert by["openfast.steady_tmd.reduced.in_plane_1p_phase"].passed
    assert by["openfast.steady_tmd.reduced.stroke_1p_amplitude"].passed
    assert not by["openfast.steady_tmd.multibody.in_plane_mean"].passed
    assert not by["openfast.steady_tmd.multibody.in_plane_1p_phase"].passed    # 180 deg off: a sign error
    assert by["openfast.steady_tmd.multibody.in_plane_1p_amplitude"].passed    # the amplitude alone cannot see it
    assert not by["openfast.steady_tmd.multibody.stroke_1p_amplitude"].passed
    assert metrics["openfast"]["in_plane"]["mean"] == pytest.approx(0.5, abs=1e-9)


def test_a_missing_openfast_run_is_a_failed_check(make_result):
    checks, _ = openfast_checks("steady_none", {"reduced": None}, RPM)
    assert len(checks) == 1 and not checks[0].passed


def test_the_azimuth_synchronous_mean_takes_out_the_periodic_part_and_leaves_the_vibration():
    from validation.checks.openfast import azimuth_synchronous_mean
    t = np.arange(0, 600, 0.01)
    psi = OM * t
    rng = np.random.default_rng(1)
    vib = 0.05 * np.sin(2 * math.pi * 1.1 * t + rng.uniform(0, 2 * math.pi))   # an edgewise oscillation
    x = 0.5 + 0.4 * np.sin(psi) + 0.1 * np.cos(3 * psi) + vib
    got = x - azimuth_synchronous_mean(x, psi)
    assert np.std(got) == pytest.approx(np.std(vib), rel=0.02)


def test_turbulent_checks_and_the_tmd_ratio(make_result):
    from validation.checks.openfast import tmd_ratio_checks
    t = np.arange(0, 300, 0.02)
    psi = OM * t

    def run(model, vib_amp, f=1.1):
        series = {}
        for i in (1, 2, 3):
            p = psi + 2 * math.pi * (i - 1) / 3
            series[f"q{i}_in"] = 0.5 + 0.4 * np.sin(p) + vib_amp * np.sin(2 * math.pi * f * t + i)
            series[f"q{i}_out"] = 5.0 + 0.7 * np.cos(p) + vib_amp * np.sin(2 * math.pi * 0.7 * t + i)
        return make_result(t, model=model, **series)
    metrics = {}
    for label, amp in (("openfast_turbulent_none", 0.10), ("openfast_turbulent_tmd", 0.08)):
        runs = {"openfast": run("openfast", amp), "reduced": run("reduced", amp * 1.02),
                "multibody": run("multibody", amp * 0.95, f=1.05)}
        checks, metrics[label] = openfast_checks(label, runs, RPM, turbulent=True)
        by = {c.name: c for c in checks}
        assert by[f"openfast.{label}.reduced.in_plane_vibration_std"].passed
        assert by[f"openfast.{label}.reduced.in_plane_vibration_correlation"].value == pytest.approx(1.0, abs=1e-3)
        assert by[f"openfast.{label}.reduced.in_plane_edge_peak"].passed
        assert not by[f"openfast.{label}.multibody.in_plane_edge_peak"].passed        # 1.05 vs 1.1 Hz: 4.5 %
        assert by[f"openfast.{label}.multibody.in_plane_vibration_correlation"].value < 0.5
    ratio = {c.name: c for c in tmd_ratio_checks(metrics, {"openfast_turbulent_tmd": "openfast_turbulent_none"})}
    c = ratio["openfast.turbulent_tmd.reduced.tmd_vibration_ratio"]
    assert c.passed and c.value == pytest.approx(0.8, abs=0.01) and c.reference == pytest.approx(0.8, abs=0.01)
