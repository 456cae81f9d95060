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
