"""OpenFAST's shipped edge-mode free decays (openfast_model/edge_decays.py) against OpenFAST's own
linearization, and the reduced model's loaded edge damping against the value they settle.

Outside numbers only: both sides of the first check are OpenFAST's; the second compares our
linearized prediction with OpenFAST-BeamDyn's decays (docs/openfast.md, "Free decays")."""
import pytest

from openfast_model.edge_decays import damping_at_zero_pitch, frozen_edge_damping, load_edge_decays
from openfast_model.reference import load_linearization


@pytest.fixture(scope="module")
def decays():
    return load_edge_decays()


def test_elastodyn_decays_reproduce_its_linearization(decays):
    """The decay method: ElastoDyn's decays at pitch 0 equal its quasi-steady linearization
    (two independent ways OpenFAST gives the same mode's damping) within 1 %."""
    lin = load_linearization("quasi-steady")["named"]["edge"]["damping_ratio"]
    assert damping_at_zero_pitch(decays, "elastodyn") == pytest.approx(lin, rel=0.01)


def test_reduced_model_loaded_edge_damping_is_within_10_percent_of_beamdyn(nrel, decays):
    """The loaded collective edge damping at 12 m/s, pitch 0 (frozen induction, validation/
    damping.py's prediction, which the reduced model's decays match): within 10 % of both ends
    of OpenFAST-BeamDyn's frozen-induction estimate."""
    from validation.damping import predicted_damping, steady_case
    ours = predicted_damping(steady_case(nrel, 12.0, 12.1, pitch_deg=0.0))["edge"]["damping_ratio"]
    low, high = frozen_edge_damping(decays)
    assert abs(ours / low - 1) <= 0.10 and abs(ours / high - 1) <= 0.10


@pytest.fixture(scope="module")
def bd_lin():
    from openfast_model.edge_decays import load_beamdyn_linearization
    return load_beamdyn_linearization()["runs"]


def test_beamdyn_linearization_in_the_turning_frame_agrees_with_openfast_itself(bd_lin, decays):
    """BeamDyn's linearization, its Jacobians taken to the turning frame: quasi-steady it gives
    BeamDyn's own free decays (damping within 2 %, frequency 0.5 %), without aerodynamics
    ElastoDyn's structural edge mode (frequency 0.2 %, damping 2 %); as OpenFAST v5.0.0 writes
    them, it misses its own decays by over 20 %."""
    qs = bd_lin["quasi-steady"]["corrected"]["edge"]
    assert qs["damping_ratio"] == pytest.approx(damping_at_zero_pitch(decays, "beamdyn"), rel=0.02)
    f_decay = [r["frequency_hz"] for r in decays["runs"] if r["blade"] == "beamdyn" and r["shear_scale"] == 1.0]
    assert qs["damped_frequency_hz"] == pytest.approx(min(f_decay), rel=0.005)
    ed_none = load_linearization("none")["named"]["edge"]
    none = bd_lin["none"]["corrected"]["edge"]
    assert none["frequency_hz"] == pytest.approx(ed_none["frequency_hz"], rel=0.002)
    assert none["damping_ratio"] == pytest.approx(ed_none["damping_ratio"], rel=0.02)
    raw = bd_lin["quasi-steady"]["as_written"]["edge"]["damping_ratio"]
    assert raw / damping_at_zero_pitch(decays, "beamdyn") - 1 > 0.20


@pytest.mark.parametrize("reduced", ["paper", "improved"])
def test_reduced_models_loaded_edge_damping_within_10_percent_of_beamdyn_frozen(nrel, bd_lin, reduced):
    """The value that holds for frozen induction, measured: BeamDyn's linearization with the
    induction frozen. Both reduced models' linearized edge damping (12 m/s, pitch 0) within 10 %."""
    from validation.damping import predicted_damping, steady_case
    ours = predicted_damping(steady_case(nrel, 12.0, 12.1, pitch_deg=0.0), reduced)["edge"]["damping_ratio"]
    assert abs(ours / bd_lin["frozen"]["corrected"]["edge"]["damping_ratio"] - 1) <= 0.10
