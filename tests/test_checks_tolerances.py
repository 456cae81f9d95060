"""Verdicts against their tolerances: a value just inside passes, just outside fails; every
tolerance names its reason and source; short records make the statistics indicative."""
import math

import pytest

from validation.checks import FULL_RECORD_S, STATISTICAL_PREFIXES, TOLERANCES, ValidationPlan
from validation.checks.plan import mark_indicative
from validation.checks.tolerances import at_least, at_most, relative, relative_with_floor


def test_every_tolerance_has_a_reason_and_a_source_named_for_what_it_is():
    for key, (value, reason, source) in TOLERANCES.items():
        assert math.isfinite(value) and reason and source, key
        assert "issue" not in (reason + source).lower(), key


@pytest.mark.parametrize("eps, passes", [(-1e-9, True), (1e-9, False)])
def test_relative_just_inside_and_outside(eps, passes):
    tol = TOLERANCES["std_in_plane"][0]
    assert relative("x", 2.0 * (1 + tol + eps), 2.0, "std_in_plane").passed is passes
    assert relative("x", 2.0 * (1 - tol - eps), 2.0, "std_in_plane").passed is passes


def test_relative_with_floor_uses_the_larger_of_the_relative_bound_and_the_floor():
    tol = TOLERANCES["reduction_relative"][0]            # 20 %, floor 2 points
    assert relative_with_floor("r", 41.9, 40.0, "reduction_relative", 2.0).passed        # floor: 2 points
    assert relative_with_floor("r", 47.9, 40.0, "reduction_relative", 2.0).passed        # 20 % of 40: 8 points
    assert not relative_with_floor("r", 48.1, 40.0, "reduction_relative", 2.0).passed
    assert relative_with_floor("r", 1.9, 0.0, "reduction_relative", 2.0).passed          # near zero: the floor
    assert not relative_with_floor("r", 2.1, 0.0, "reduction_relative", 2.0).passed
    assert tol == 0.2


def test_at_least_and_at_most_at_their_bounds():
    c = TOLERANCES["correlation"][0]
    assert at_least("c", c, "correlation").passed and not at_least("c", c - 1e-12, "correlation").passed
    assert at_most("s", 1.0, "stroke_margin").passed and not at_most("s", 1.0 + 1e-12, "stroke_margin").passed
    assert not at_least("c", float("nan"), "correlation").passed       # a NaN never passes


def test_a_short_record_makes_the_statistical_checks_indicative():
    checks = [relative(n, 1.0, 1.0, "std_in_plane") for n in ("response.none.in_plane_std", "frequency.x",
                                                              "control.tmd.in_plane_std_reduction")]
    mark_indicative(checks, ValidationPlan(duration_s=FULL_RECORD_S))
    assert not any(c.indicative for c in checks)
    mark_indicative(checks, ValidationPlan(duration_s=60.0))
    assert [c.indicative for c in checks] == [c.name.startswith(STATISTICAL_PREFIXES) for c in checks] == [True, False, True]
