"""A uniform blade written by the test (tests/deck_writer.py) against the classical cantilever and
an independent beam FE (tests/beam_fe.py): the ElastoDyn-only path of both models."""
import math

import numpy as np
import pytest

from beam_fe import blade_frequencies
from deck_writer import write_uniform_deck
from multibody_model import MultibodyOptions
from multibody_model.frequencies import natural_frequencies as mb_frequencies
from multibody_model.sections import ELASTODYN_DEFAULTS, blade_beam_sections
from turbine import load_turbine
from turbine.errors import ModelInputError

L, HUB, MASS, EI_FLAP, EI_EDGE = 60.0, 1.5, 300.0, 2e9, 6e9
BETA1 = 1.8751040687          # first root of cos b cosh b = -1


def _cantilever_hz(ei):
    return BETA1**2 / (2 * math.pi) * math.sqrt(ei / (MASS * L**4))

@pytest.fixture(scope="module")
def uniform(tmp_path_factory):
    main = write_uniform_deck(tmp_path_factory.mktemp("uniform"), length_m=L, hub_radius_m=HUB, mass_kg_m=MASS,
                              ei_flap=EI_FLAP, ei_edge=EI_EDGE)
    return load_turbine(main, mode_shape_source="elastodyn")

def test_elastodyn_only_sections_warn_and_name_their_defaults(uniform, capsys):
    s = blade_beam_sections(uniform, 24, 0.4, 0.7)
    err = capsys.readouterr().err
    assert s.source == "elastodyn" and "warning" in err and "EA = 1.72" in err and "GJ = 0.18" in err
    assert s.ea == pytest.approx(ELASTODYN_DEFAULTS["ea_over_ei_flap_per_m2"] * EI_FLAP)
    assert s.ei_flap == pytest.approx(EI_FLAP) and s.ei_edge == pytest.approx(EI_EDGE)
    with pytest.raises(ModelInputError, match="report"):
        blade_beam_sections(uniform, 24, 0.4, 0.7, source="report")
    with pytest.raises(ModelInputError, match="beamdyn"):
        blade_beam_sections(uniform, 24, 0.4, 0.7, source="beamdyn")

def test_uniform_blade_parked_is_the_classical_cantilever(uniform):
    """Multibody, ElastoDyn-only path (very heavy nacelle: the rotor held nearly clamped): the
    first flap and edge frequencies within 1 % of 1.8751^2 / (2 pi) sqrt(EI / (m L^4))."""
    f = mb_frequencies(uniform, 0.0, MultibodyOptions())
    assert f["sections"]["source"] == "elastodyn"
    assert f["blade_out_of_plane_hz"] == pytest.approx(_cantilever_hz(EI_FLAP), rel=0.01)
    assert f["blade_in_plane_hz"] == pytest.approx(_cantilever_hz(EI_EDGE), rel=0.01)

def test_uniform_blade_rotating_matches_an_independent_fe(uniform):
    """At 12.1 rpm (Omega / omega_flap = 0.5: +14 % centrifugal stiffening of the flap mode): the
    multibody's free decay within 1 % of a Hermite beam FE of the rotating cantilever (tests/
    beam_fe.py, the same hub radius), flap and edge; the reduced model with the deck's shapes
    (the exact shape's polynomial fit) within 1 % too."""
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    om = 12.1 * math.pi / 30
    fe, kind = blade_frequencies(np.array([0.0, L]), np.full(2, MASS), np.full(2, EI_EDGE), np.full(2, EI_FLAP),
                                 np.zeros(2), omega=om, hub_radius=HUB)
    f_flap = next(x for x, k in zip(fe, kind) if k == "out")
    f_edge = next(x for x, k in zip(fe, kind) if k == "in")
    assert f_flap > 1.1 * _cantilever_hz(EI_FLAP)
    mb = mb_frequencies(uniform, 12.1, MultibodyOptions())
    assert mb["blade_out_of_plane_hz"] == pytest.approx(f_flap, rel=0.01)
    assert mb["blade_in_plane_hz"] == pytest.approx(f_edge, rel=0.01)
    red = natural_frequencies(system_for(Case(uniform, make_devices("none", uniform), rpm=12.1)))
    assert red["blade_out_of_plane_hz"] == pytest.approx(f_flap, rel=0.01)
    assert red["blade_in_plane_hz"] == pytest.approx(f_edge, rel=0.01)

def test_computed_shapes_of_a_uniform_blade_are_the_cantilever_mode(uniform):
    """The computed mode shapes (turbine/blade_modes.py) of the uniform blade: in both directions the first mode is the
    classical cantilever's phi = cosh bx - cos bx - s (sinh bx - sin bx) (tip = 1) within 1e-4,
    and its Rayleigh frequency 1.8751^2 / (2 pi) sqrt(EI / (m L^4)) within 1e-4."""
    from turbine.blade import blade_modal_properties
    from turbine.modeshapes import mode_shapes
    sec = uniform.sections
    phi_in, phi_out = mode_shapes("computed", L, sections=sec)
    b = BETA1 / L
    s_ = (math.cosh(BETA1) + math.cos(BETA1)) / (math.sinh(BETA1) + math.sin(BETA1))
    x = np.linspace(0.0, L, 301)
    exact = np.cosh(b * x) - np.cos(b * x) - s_ * (np.sinh(b * x) - np.sin(b * x))
    for phi in (phi_in, phi_out):
        assert np.max(np.abs(phi(x) - exact / exact[-1])) < 1e-4
    mp = blade_modal_properties(sec, phi_in, phi_out, 0.0, 0.0)
    assert mp.nonrotating_frequency_hz("in") == pytest.approx(_cantilever_hz(EI_EDGE), rel=1e-4)
    assert mp.nonrotating_frequency_hz("out") == pytest.approx(_cantilever_hz(EI_FLAP), rel=1e-4)
