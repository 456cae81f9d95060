"""The frequency family on made-up frequency tables: against the paper's Table 1 (1.0606 Hz
in-plane, 0.6767 Hz out-of-plane), model against model, stiffening, calibrations, the gap finding."""
import pytest

from validation.checks.frequencies import frequency_checks, frequency_gap_finding

TOWERS = {"tower_side_side_hz": 0.312, "tower_fore_aft_hz": 0.324}


def _table(f_in, f_out, f_in_rot, f_out_rot):
    state = lambda fi, fo: {"blade_in_plane_hz": fi, "blade_out_of_plane_hz": fo, **TOWERS}
    return {"parked": state(f_in, f_out), "rotating": state(f_in_rot, f_out_rot)}


def _mbc(f):
    return {d: {m: {"rotating_hz": f[d]} for m in ("collective", "backward_whirl", "forward_whirl")} for d in f}


def _run(reduced, multibody, mbc_reduced, mbc_multibody, paper_blade=True):
    freqs = {"reduced": reduced, "multibody": multibody}
    checks, cal = frequency_checks(freqs, {"reduced": _mbc(mbc_reduced), "multibody": _mbc(mbc_multibody)}, 12.1,
                                   TOWERS, paper_blade)
    return {c.name: c for c in checks}, {c["name"]: c for c in cal}


def test_the_papers_table_1_frequencies_pass_and_models_that_agree_pass():
    t = _table(1.0606, 0.6767, 1.0700, 0.7200)
    by, cal = _run(t, t, {"in": 1.07, "out": 0.72}, {"in": 1.07, "out": 0.72})
    assert all(c.passed for c in by.values()), [n for n, c in by.items() if not c.passed]
    assert by["frequency.reduced.parked.blade_in_plane"].reference == 1.0606
    assert by["frequency.multibody.parked.blade_out_of_plane"].reference == 0.6767
    # the rotating flap frequency is not the paper's parked 0.6767 Hz: no check against it
    assert "frequency.reduced.rotating.blade_out_of_plane" not in by
    # the towers are calibration targets (kn solved for them), never checks
    assert cal["frequency.reduced.parked.tower_side_side"]["target"] == 0.312
    assert not any(n.startswith("frequency.reduced.") and "tower" in n for n in by)
    # the stiffening: identical percentages
    assert by["frequency.stiffening_0_to_12.1rpm.blade_in_plane"].value == pytest.approx(100 * (1.07 / 1.0606 - 1))


@pytest.mark.parametrize("rel, passes", [(0.0499, True), (0.0501, False)])
def test_five_percent_from_table_1(rel, passes):
    t = _table(1.0606 * (1 + rel), 0.6767, 1.07, 0.72)
    by, _ = _run(t, t, {"in": 1.07, "out": 0.72}, {"in": 1.07, "out": 0.72})
    assert by["frequency.reduced.parked.blade_in_plane"].passed is passes


@pytest.mark.parametrize("rel, passes", [(0.0099, True), (0.0101, False)])
def test_the_models_in_plane_within_1_percent_each_multiblade_mode_with_its_own(rel, passes):
    r = _table(1.0606 * (1 + rel), 0.6767, 1.07, 0.72)
    m = _table(1.0606, 0.6767, 1.07, 0.72)
    by, _ = _run(r, m, {"in": 1.07 * (1 + rel), "out": 0.72}, {"in": 1.07, "out": 0.72})
    assert by["frequency.models_agree.parked.blade_in_plane"].passed is passes
    for mode in ("collective", "backward_whirl", "forward_whirl"):
        assert by[f"frequency.models_agree.rotating.blade_in_plane.{mode}"].passed is passes


def test_another_blade_is_not_checked_against_table_1():
    t = _table(0.55, 0.42, 0.56, 0.45)
    by, _ = _run(t, t, {"in": 0.56, "out": 0.45}, {"in": 0.56, "out": 0.45}, paper_blade=False)
    assert not any(n.startswith(("frequency.reduced.", "frequency.multibody.")) for n in by)
    assert all(c.passed for c in by.values())


def test_stiffening_near_zero_falls_back_to_the_floor():
    # 0.05 % against 0.0 %: relative error infinite, inside the 0.1-point floor
    r = _table(1.0, 0.7, 1.0005, 0.7)
    m = _table(1.0, 0.7, 1.0, 0.7)
    by, _ = _run(r, m, {"in": 1.0, "out": 0.7}, {"in": 1.0, "out": 0.7}, paper_blade=False)
    assert by["frequency.stiffening_0_to_12.1rpm.blade_in_plane"].passed


def test_the_gap_finding_compares_the_gap_with_the_half_power_bandwidth():
    # bandwidth 2 zeta f = 2 * 0.0048 * 1.1 = 10.56 mHz
    rot = lambda f: {"rotating": {"blade_in_plane_hz": f}}
    wide = frequency_gap_finding({"reduced": rot(1.112), "multibody": rot(1.1)}, 12.1, 0.0048)
    assert wide["value"] == pytest.approx(0.012) and "larger than the half-power bandwidth 10.6 mHz" in wide["text"]
    assert "higher" in wide["text"]
    narrow = frequency_gap_finding({"reduced": rot(1.095), "multibody": rot(1.1)}, 12.1, 0.0048)
    assert "within the half-power bandwidth" in narrow["text"] and "lower" in narrow["text"]
