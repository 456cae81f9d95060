"""The control family: reductions of known ratios against each other at the 20 % / 2-point
tolerance, strokes over the limit, both one-way and two-way."""
import numpy as np
import pytest

from validation.checks.control import reduction_checks, stroke_checks


def _m(std, p2p):
    return {"in_plane": {"std": std, "p2p": p2p}}


def test_reductions_of_known_ratios_agree_or_not():
    metrics = {"none": {"reduced": _m(1.0, 4.0), "multibody": _m(1.0, 4.0)},
               # 40 % vs 40 %: pass; p2p 47.5 % vs 40 %: 7.5 points < 20 % of 40 = 8: pass
               "tmd": {"reduced": _m(0.6, 2.1), "multibody": _m(0.6, 2.4)},
               # 50 % vs 40 %: 10 points > 8: fail
               "ccatmd200": {"reduced": _m(0.5, 2.4), "multibody": _m(0.6, 2.4)}}
    by = {c.name: c for c in reduction_checks(metrics)}
    assert by["control.tmd.in_plane_std_reduction"].value == pytest.approx(40.0)
    assert by["control.tmd.in_plane_std_reduction"].passed
    assert by["control.tmd.in_plane_p2p_reduction"].value == pytest.approx(47.5)
    assert by["control.tmd.in_plane_p2p_reduction"].passed
    assert by["control.ccatmd200.in_plane_std_reduction"].value == pytest.approx(50.0)
    assert not by["control.ccatmd200.in_plane_std_reduction"].passed
    assert metrics["tmd"]["reduction_percent"]["std"] == {"reduced": pytest.approx(40.0), "multibody": pytest.approx(40.0)}
    assert not any(n.startswith("control.two_way") for n in by)      # no two-way runs, no two-way checks


def test_small_reductions_are_judged_on_the_2_point_floor():
    metrics = {"none": {"reduced": _m(1.0, 1.0), "multibody": _m(1.0, 1.0)},
               "tmd": {"reduced": _m(0.981, 0.979), "multibody": _m(1.0, 1.0)}}      # 1.9 / 2.1 points vs 0
    by = {c.name: c for c in reduction_checks(metrics)}
    assert by["control.tmd.in_plane_std_reduction"].passed
    assert not by["control.tmd.in_plane_p2p_reduction"].passed


def test_two_way_reductions_are_checked_where_both_models_have_them():
    one, two = _m(1.0, 4.0), _m(0.5, 2.0)
    metrics = {"none": {"reduced": one, "multibody": one, "reduced_two_way": two, "multibody_two_way": two},
               "tmd": {"reduced": _m(0.8, 3.2), "multibody": _m(0.8, 3.2), "reduced_two_way": _m(0.45, 1.8),
                       "multibody_two_way": _m(0.45, 1.8)}}
    by = {c.name: c for c in reduction_checks(metrics)}
    assert by["control.two_way.tmd.in_plane_std_reduction"].value == pytest.approx(10.0)
    assert by["control.tmd.in_plane_std_reduction"].value == pytest.approx(20.0)
    assert all(c.passed for c in by.values())


@pytest.mark.parametrize("amplitude, passes", [(1.2, True), (1.6, False)])
def test_the_stroke_over_its_limit(amplitude, passes, make_result):
    t = np.arange(0.0, 10.0, 0.01)
    d = amplitude * np.sin(2 * np.pi * 1.1 * t)
    runs = {m: make_result(t, model=m, d1=d, d2=0.5 * d, d3=-0.5 * d, meta={"stop_hits": 0})
            for m in ("reduced", "multibody")}
    metrics = {"reduced": {}, "multibody": {}}
    by = {c.name: c for c in stroke_checks("ccatmd200", runs, metrics, 1.5)}
    c = by["stroke.ccatmd200.multibody"]
    assert c.value == pytest.approx(np.max(np.abs(d)) / 1.5) and c.passed is passes
    assert metrics["reduced"]["stroke_max_m"] == pytest.approx(np.max(np.abs(d)))
