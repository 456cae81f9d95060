"""The cable family on synthetic tensions: a tension varying +-5 % passes the 10 % constancy, +-12 %
fails; the initial tension is recorded as a calibration; the reduced cable model the multibody
follows is the one whose response is its copy."""
import numpy as np
import pytest

from validation.checks import ValidationPlan, response_metrics
from validation.checks.cable import cable_family

T = np.arange(0.0, 60.0, 0.01)
T_CAB = 200e3


def _runs(make_result, swing):
    tip = 0.3 * np.sin(2 * np.pi * 0.2 * T) + 0.05 * np.sin(2 * np.pi * 1.1 * T)
    other = 0.3 * np.sin(2 * np.pi * 0.2 * T) + 0.2 * np.sin(2 * np.pi * 0.9 * T)
    tension = T_CAB * (1 + swing * np.sin(2 * np.pi * 0.2 * T + np.array([[0.0], [2.1], [4.2]])))
    return {"multibody": make_result(T, model="multibody", q1_in=tip, q1_out=other, cable_tension=tension),
            "reduced_paper_cable": make_result(T, q1_in=tip, q1_out=other),
            "reduced": make_result(T, q1_in=other, q1_out=other)}


@pytest.mark.parametrize("swing, passes", [(0.05, True), (0.12, False)])
def test_tension_constancy_at_10_percent(swing, passes, make_result):
    runs = _runs(make_result, swing)
    plan = ValidationPlan(rpm=12.0)
    metrics = {m: response_metrics(r, plan.rpm) for m, r in runs.items()}
    checks, findings, calibrations = cable_family("ccatmd200", T_CAB, runs, metrics, plan)
    assert [c.name for c in checks] == ["cable.ccatmd200.tension_constancy"]
    assert checks[0].value == pytest.approx(swing, rel=1e-3) and checks[0].passed is passes
    assert calibrations[0]["name"] == "cable.ccatmd200.initial_tension"
    assert calibrations[0]["value"] == pytest.approx(T_CAB * (1 + swing * np.mean(np.sin([0.0, 2.1, 4.2]))))
    assert metrics["multibody"]["tension_max_N"] == pytest.approx(T_CAB * (1 + swing), rel=1e-4)
    which = {f["name"]: f for f in findings}["cable.ccatmd200.which_reduced_cable_model"]
    assert which["value"] == "paper"                                  # its response is the multibody's copy
    assert which["detail"]["paper"]["correlation"] == pytest.approx(1.0, abs=1e-12)
    assert which["detail"]["paper"]["std_error"] == pytest.approx(0.0, abs=1e-12)
