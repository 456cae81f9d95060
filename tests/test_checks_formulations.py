"""Formulation against formulation on synthetic runs: a floating-frame blade identical to the
geometrically exact one passes (and could be the default); 0.2 % off in one frequency fails."""
import numpy as np
import pytest

from validation.checks.formulations import fidelity_goal, formulation_checks

T = np.arange(0.0, 20.0, 0.01)
F = {"blade_in_plane_hz": 1.06, "blade_out_of_plane_hz": 0.68}


def _mb_out(make_result, ffrf_in_plane_hz, wall_ge=30.0, wall_ffrf=10.0):
    tip = 0.3 * np.sin(2 * np.pi * 0.2 * T) + 0.05 * np.sin(2 * np.pi * 1.1 * T)
    ten = 1e5 * (1 + 0.05 * np.sin(2 * np.pi * 0.2 * T)) * np.ones((3, 1))
    run = lambda wall: make_result(T, model="multibody", q1_in=tip, q1_out=0.5 * tip, cable_tension=ten,
                                   meta={"wall_s": wall})
    ff = dict(F, blade_in_plane_hz=ffrf_in_plane_hz)
    return {("run", "ccatmd200"): run(wall_ge), ("run_ffrf", "ccatmd200"): run(wall_ffrf),
            ("frequencies_ffrf", 0.0): ff, ("frequencies_ffrf", 12.1): ff}


def test_identical_formulations_pass_and_the_faster_could_be_the_default(make_result):
    freqs = {"multibody": {"parked": F, "rotating": F}}
    checks, finding, detail = formulation_checks(12.1, freqs, _mb_out(make_result, 1.06), ["ccatmd200"])
    by = {c.name: c for c in checks}
    assert all(c.passed for c in checks)
    assert by["response.ffrf_vs_ge.ccatmd200.in_plane_correlation"].value == pytest.approx(1.0, abs=1e-12)
    assert by["cable.ffrf_vs_ge.ccatmd200.tension_correlation"].value == pytest.approx(1.0, abs=1e-12)
    assert detail["default"] == "ffrf" and finding["value"] == pytest.approx(0.0, abs=1e-15)
    assert "3.0x faster" in finding["text"] and f"meets its fidelity goal ({fidelity_goal()})" in finding["text"]
    assert fidelity_goal() == "0.1 % on the frequencies, 0.999 correlation, 0.5 % on the std"


@pytest.mark.parametrize("rel, passes", [(0.00099, True), (0.002, False)])
def test_a_frequency_at_the_0_1_percent_goal(rel, passes, make_result):
    freqs = {"multibody": {"parked": F, "rotating": F}}
    checks, finding, detail = formulation_checks(12.1, freqs, _mb_out(make_result, 1.06 * (1 + rel)), ["ccatmd200"])
    by = {c.name: c for c in checks}
    assert by["frequency.ffrf_vs_ge.parked.blade_in_plane"].passed is passes
    assert by["frequency.ffrf_vs_ge.rotating.blade_in_plane"].passed is passes
    assert detail["default"] == ("ffrf" if passes else "ge")
    assert finding["value"] == pytest.approx(rel)
    assert "issue" not in finding["text"]
