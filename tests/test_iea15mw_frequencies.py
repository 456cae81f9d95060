"""The IEA 15 MW's natural frequencies: both models parked against each other, an independent beam FE
of the deck's ElastoDyn sections and an outside FE of the same file; the multibody spinning up."""
import math

import numpy as np
import pytest

from beam_fe import blade_frequencies
from multibody_model import MultibodyOptions
from multibody_model.frequencies import natural_frequencies as mb_frequencies
from turbine import load_turbine


# An Euler-Bernoulli FE of the IEA 15 MW's ElastoDyn blade file by someone outside this code
# (github.com/IEAWindSystems/IEA-15-240-RWT/issues/278, 2025-10-19): first flap 0.540 Hz, first
# edge 0.732 Hz (the definition report's 0.555 / 0.642 Hz belong to an earlier blade: "the model
# has evolved since the report", github.com/IEAWindSystems/IEA-15-240-RWT/issues/247).
IEA_ELASTODYN_FE_FLAP_HZ, IEA_ELASTODYN_FE_EDGE_HZ = 0.540, 0.732

@pytest.fixture(scope="module")
def iea_parked_multibody():
    return mb_frequencies(load_turbine("iea15mw"), 0.0, MultibodyOptions())

def test_iea15mw_parked_frequencies_of_both_models_agree(iea_parked_multibody):
    """The IEA 15 MW parked, the reduced model (shapes computed from the deck's sections,
    the default for a turbine other than the NREL 5 MW) against the multibody: within 2 % in flap
    and edge (measured +0.6 %). Its lone blade within 0.2 % of an independent FE of the same
    ElastoDyn sections (tests/beam_fe.py), and both it and the multibody within 1 % of an outside FE
    of that file (the IEA repository's issues/278). The deck's own polynomials give a Rayleigh
    frequency 1.5 % above the blade's first edgewise mode: that was the 2.2 % between the models."""
    from scipy.linalg import eigh
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    tb = load_turbine("iea15mw")
    assert tb.mode_shape_source == "computed"
    red = natural_frequencies(system_for(Case(tb, make_devices("none", tb), rpm=0.0)))
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
        assert red[k] == pytest.approx(iea_parked_multibody[k], rel=0.02)
    # the multibody's parked blade frequencies are the means over three blades on the flexible nacelle
    assert iea_parked_multibody["blade_out_of_plane_hz"] == pytest.approx(IEA_ELASTODYN_FE_FLAP_HZ, rel=0.01)
    assert iea_parked_multibody["blade_in_plane_hz"] == pytest.approx(IEA_ELASTODYN_FE_EDGE_HZ, rel=0.01)
    b0 = tb.deck.blades[0]
    fe, kind = blade_frequencies(b0.span_fraction * tb.blade_length_m, b0.mass_per_length, b0.edge_stiffness,
                                 b0.flap_stiffness, b0.structural_twist_rad, n_el=200)
    fe_in, fe_out = (next(f for f, d in zip(fe, kind) if d == want) for want in ("in", "out"))
    bl = tb.blade
    lone = np.sqrt(eigh(np.array([[bl.ke_in, bl.kc], [bl.kc, bl.ke_out]]), np.diag([bl.m2_in, bl.m2_out]),
                        eigvals_only=True)) / (2 * math.pi)
    assert lone[0] == pytest.approx(fe_out, rel=0.002)
    assert lone[1] == pytest.approx(fe_in, rel=0.002)
    assert lone[0] == pytest.approx(IEA_ELASTODYN_FE_FLAP_HZ, rel=0.01)
    assert lone[1] == pytest.approx(IEA_ELASTODYN_FE_EDGE_HZ, rel=0.01)
    deck = load_turbine("iea15mw", mode_shape_source="elastodyn").blade
    assert deck.nonrotating_frequency_hz("in") > fe_in * 1.01
    assert deck.nonrotating_frequency_hz("out") > fe_out

def test_iea15mw_multibody_spins_up(iea_parked_multibody):
    """A 121 m rotor: the raw node translations include the rigid rotation (up to the diameter),
    so the divergence bound must not read a half turn as a blow-up (it did: 200 m < 242 m)."""
    tb = load_turbine("iea15mw")
    parked = iea_parked_multibody
    f = mb_frequencies(tb, 7.56, MultibodyOptions(), decay_s=10.0)
    assert f["blade_out_of_plane_hz"] > parked["blade_out_of_plane_hz"]      # centrifugal stiffening
    assert f["blade_in_plane_hz"] == pytest.approx(parked["blade_in_plane_hz"], rel=0.05)
