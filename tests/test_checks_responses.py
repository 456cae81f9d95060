"""The response family on synthetic tips: identical series correlate 1 and pass, a known std
ratio passes or fails at its tolerance, the mean's sign."""
import numpy as np
import pytest

from validation.checks import TOLERANCES, response_metrics
from validation.checks.responses import mean_checks, response_family

T = np.arange(0.0, 60.0, 0.01)


def _tip(a_1p=0.3, a_edge=0.05, mean=0.4):
    return mean + a_1p * np.sin(2 * np.pi * 0.2 * T) + a_edge * np.sin(2 * np.pi * 1.1 * T + 0.3)


def _metrics(runs):
    return {m: response_metrics(r, 12.0) for m, r in runs.items()}


def test_identical_runs_pass_every_response_check(make_result):
    x, y = _tip(), 0.8 * _tip(0.1, 0.02, 3.0)
    runs = {m: make_result(T, model=m, q1_in=x, q1_out=y) for m in ("reduced", "multibody")}
    metrics = _metrics(runs)
    checks, findings = response_family("tmd", runs, metrics)
    by = {c.name: c for c in checks}
    assert all(c.passed for c in checks) and findings == []
    assert by["response.tmd.in_plane_correlation"].value == pytest.approx(1.0, abs=1e-12)
    assert by["response.tmd.in_plane_1p_amplitude"].value == pytest.approx(0.3, rel=1e-5)
    assert metrics["correlation"]["out_of_plane"] == pytest.approx(1.0, abs=1e-12)
    assert "response.tmd.in_plane_mean" not in by          # the mean is the uncontrolled case's check


@pytest.mark.parametrize("scale, passes", [(1.049, True), (1.051, False)])
def test_the_in_plane_std_at_its_5_percent(scale, passes, make_result):
    assert TOLERANCES["std_in_plane"][0] == 0.05
    x = _tip(mean=0.0)
    runs = {"reduced": make_result(T, q1_in=scale * x, q1_out=x), "multibody": make_result(T, q1_in=x, q1_out=x)}
    by = {c.name: c for c in response_family("tmd", runs, _metrics(runs))[0]}
    assert by["response.tmd.in_plane_std"].value / by["response.tmd.in_plane_std"].reference == pytest.approx(scale)
    assert by["response.tmd.in_plane_std"].passed is passes
    assert by["response.tmd.in_plane_correlation"].passed        # a scaled copy still correlates 1


def test_two_way_runs_get_their_own_checks(make_result):
    x = _tip()
    runs = {m: make_result(T, q1_in=x, q1_out=x) for m in ("reduced", "multibody", "reduced_two_way",
                                                            "multibody_two_way")}
    metrics = _metrics(runs)
    names = {c.name for c in response_family("ccatmd200", runs, metrics)[0]}
    assert {"response.two_way.ccatmd200.in_plane_std", "response.two_way.ccatmd200.in_plane_correlation",
            "response.two_way.ccatmd200.out_of_plane_std"} <= names
    assert metrics["correlation_two_way"]["in_plane"] == pytest.approx(1.0, abs=1e-12)


def test_the_uncontrolled_mean_points_to_the_leading_edge_in_both_models():
    m = lambda mean: {"in_plane": {"mean": mean}}
    ok = {c.name: c.passed for c in mean_checks("response.none", m(0.41), m(0.40))}
    assert all(ok.values())
    wrong = {c.name: c.passed for c in mean_checks("response.none", m(-0.41), m(0.40))}
    assert not wrong["response.none.in_plane_mean_toward_leading_edge.reduced"]
    assert wrong["response.none.in_plane_mean_toward_leading_edge.multibody"]
    assert not wrong["response.none.in_plane_mean"]


def test_the_uncontrolled_case_reports_the_static_split(make_result):
    x = _tip()
    runs = {m: make_result(T, q1_in=x, q1_out=x) for m in ("reduced", "multibody")}
    metrics = _metrics(runs)
    split = {"total_m": 0.4, "tangential_m": 0.3, "coupling_m": 0.1}
    checks, findings = response_family("none", runs, metrics, lambda: split)
    assert findings[0]["name"] == "mean_in_plane.split" and findings[0]["value"] == 0.4
    assert metrics["_static_in_plane_split_m"] is split
    assert {c.name for c in checks} >= {"response.none.in_plane_mean", "response.none.in_plane_mean_toward_leading_edge.reduced"}
