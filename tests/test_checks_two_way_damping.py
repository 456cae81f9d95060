"""The two-way damping family: each decay's damping ratio against the prediction at 10 %."""
import pytest

from validation.checks import ValidationPlan
from validation.checks.two_way_damping import damping_checks, damping_finding


def _damping(edge_ratio_of_prediction):
    pred = {"edge": {"damping_ratio": 0.0143, "structural_damping_ratio": 0.0048},
            "flap": {"damping_ratio": 0.48, "structural_damping_ratio": 0.0048}}
    decay = lambda k: {"edge": {"damping_ratio": k * 0.0143, "flap_content": 0.1, "flap_phase_deg": 10.0},
                       "flap": {"damping_ratio": 0.48}}
    return {"predicted": pred, "reduced": decay(1.0), "multibody": decay(edge_ratio_of_prediction),
            "multibody_unloaded": decay(1.06)}


@pytest.mark.parametrize("k, passes", [(0.901, True), (0.85, False), (1.099, True)])
def test_the_decay_against_the_prediction_at_10_percent(k, passes):
    d = _damping(k)
    by = {c.name: c for c in damping_checks(d, ValidationPlan(), 9.0)}
    assert set(by) == {f"damping.two_way.{m}.{mode}" for m in ("reduced", "multibody", "multibody_unloaded")
                       for mode in ("edge", "flap")}
    assert by["damping.two_way.multibody.edge"].passed is passes
    assert by["damping.two_way.multibody.edge"].value / by["damping.two_way.multibody.edge"].reference == pytest.approx(k)
    assert by["damping.two_way.reduced.edge"].passed and by["damping.two_way.multibody_unloaded.edge"].passed


def test_the_finding_states_the_loaded_beams_lower_damping():
    f = damping_finding(_damping(0.85), ValidationPlan())
    assert f["value"] == pytest.approx(0.85 * 0.0143)
    # (1 - 0.85 / 1.06) = 20 % lower edgewise damping under the mean loads than about the undeformed blade
    assert "falls by 20 %" in f["text"] and "+6.0 % from the prediction" in f["text"]
