"""Any OpenFAST turbine (issue 14): the deck reader's spellings, the multibody blade sections from
a BeamDyn deck / the report's table / ElastoDyn with stated defaults, and a uniform blade written
by the test against the classical cantilever and an independent beam FE."""
import math
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from beam_fe import blade_frequencies
from deck_writer import write_uniform_deck
from multibody_model import MultibodyOptions
from multibody_model.frequencies import natural_frequencies as mb_frequencies
from multibody_model.sections import ELASTODYN_DEFAULTS, blade_beam_sections
from turbine.beamdyn import beamdyn_to_section_frame, diagonal_section
from turbine import load_turbine
from turbine.deck import read_elastodyn_main
from turbine.errors import DeckError, ModelInputError

ROOT = Path(__file__).resolve().parents[1]
NREL_BEAMDYN = ROOT / "turbine" / "data" / "nrel5mw" / "beamdyn" / "NRELOffshrBsline5MW_BeamDyn.dat"
L, HUB, MASS, EI_FLAP, EI_EDGE = 60.0, 1.5, 300.0, 2e9, 6e9
BETA1 = 1.8751040687          # first root of cos b cosh b = -1


def _cantilever_hz(ei):
    return BETA1**2 / (2 * math.pi) * math.sqrt(ei / (MASS * L**4))


@pytest.fixture(scope="module")
def uniform(tmp_path_factory):
    main = write_uniform_deck(tmp_path_factory.mktemp("uniform"), length_m=L, hub_radius_m=HUB, mass_kg_m=MASS,
                              ei_flap=EI_FLAP, ei_edge=EI_EDGE)
    return load_turbine(main, mode_shape_source="elastodyn")


def test_labels_without_parentheses(tmp_path):
    """The IEA 15 MW main file spells BldFile1, BldFlDmp1: read as BldFile(1), BldFlDmp(1)."""
    main = write_uniform_deck(tmp_path)
    text = main.read_text().replace("BldFile(1)", "BldFile1").replace("BldFile(2)", "BldFile2").replace(
        "BldFile(3)", "BldFile3")
    main.write_text(text)
    blade = tmp_path / "blade.dat"
    blade.write_text(blade.read_text().replace("BldFlDmp(1)", "BldFlDmp1"))
    d = read_elastodyn_main(main)
    assert d.blades[0].flap_damping_ratio == pytest.approx(0.005)
    main.write_text(text.replace('"blade.dat"    BldFile3', '"nowhere.dat"    BldFile3'))
    with pytest.raises(DeckError, match="BldFile"):
        read_elastodyn_main(main)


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
    """turbine/blade_modes.py on the uniform blade: in both directions the first mode is the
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


# An Euler-Bernoulli FE of the IEA 15 MW's ElastoDyn blade file by someone outside this code
# (IEAWindSystems/IEA-15-240-RWT issue #278, 2025-10-19): first flap 0.540 Hz, first edge 0.732 Hz
# (the definition report's 0.555 / 0.642 Hz belong to an earlier blade: "the model has evolved
# since the report", same repository, issue #247).
IEA_ELASTODYN_FE_FLAP_HZ, IEA_ELASTODYN_FE_EDGE_HZ = 0.540, 0.732


@pytest.fixture(scope="module")
def iea_parked_multibody():
    return mb_frequencies(load_turbine("iea15mw"), 0.0, MultibodyOptions())


def test_iea15mw_parked_frequencies_of_both_models_agree(iea_parked_multibody):
    """Issue 14: the IEA 15 MW parked, the reduced model (shapes computed from the deck's sections,
    the default for a turbine other than the NREL 5 MW) against the multibody: within 2 % in flap
    and edge (measured +0.6 %). Its lone blade within 0.2 % of an independent FE of the same
    ElastoDyn sections (tests/beam_fe.py), and both it and the multibody within 1 % of an outside FE
    of that file (issue #278 of the IEA repository). The deck's own polynomials give a Rayleigh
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


def test_nrel_beamdyn_deck_is_the_report_blade_but_for_mass_and_shear(nrel):
    """The NREL 5 MW's BeamDyn deck (OpenFAST v5.0.0 example): bending, EA, GJ and twist equal to
    ElastoDyn + Table 2-1 station by station after the element means; its masses are the
    unscaled BMassDen (no AdjBlMs) and its shear stiffness 0.1 EA (the report gives none)."""
    tb = load_turbine(beamdyn=NREL_BEAMDYN)
    rep = blade_beam_sections(nrel, 24, 0.68, 1.09)
    bd = blade_beam_sections(tb, 24, 0.68, 1.09)
    assert rep.source == "report" and bd.source == "beamdyn"
    for k in ("ea", "gj", "ei_flap", "ei_edge"):
        assert np.allclose(getattr(bd, k), getattr(rep, k), rtol=1e-9), k
    assert np.allclose(bd.twist_nodes_rad, rep.twist_nodes_rad, atol=1e-9)
    adj = nrel.deck.blades[0].adj_mass
    assert np.allclose(bd.mass * adj, rep.mass, rtol=1e-9)
    assert np.allclose(bd.inertia * adj, rep.inertia, rtol=1e-9)
    assert np.allclose(bd.stiffness[:, 1, 1], 0.1 * bd.ea, rtol=1e-9)


@pytest.mark.parametrize("rpm", [0.0, 12.1])
def test_nrel_beamdyn_and_report_multibody_agree(nrel, rpm):
    """Built from the BeamDyn deck with the deck's two differences made equal (mass x AdjBlMs,
    GA = 10 EA), the multibody's first flap and edge frequencies are those of the ElastoDyn +
    Table 2-1 build within 0.5 % (issue 14), parked and at 12.1 rpm; the raw deck's own shear
    (0.1 EA) and mass move them by -0.5 / +1.2 % (parked, measured: stated in the README)."""
    tb = load_turbine(beamdyn=NREL_BEAMDYN)
    d = tb.beamdyn
    K = d.stiffness.copy()
    K[:, 0, 0] = K[:, 1, 1] = 10.0 * K[:, 2, 2]
    same = replace(tb, beamdyn=replace(d, mass=d.mass * nrel.deck.blades[0].adj_mass, stiffness=K))
    a = mb_frequencies(nrel, rpm, MultibodyOptions(sections="report"))
    b = mb_frequencies(same, rpm, MultibodyOptions(sections="beamdyn"))
    assert b["sections"]["source"] == "beamdyn"
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
        assert b[k] == pytest.approx(a[k], rel=0.005), k


def test_beamdyn_mapping_keeps_a_physical_offset_on_its_side():
    """The mirror mapping (sections.py: x = z_l, y = -y_l, z = -x_l, curvatures as pseudovectors) is
    a change of frame, not of the section: a physical strain state (axial strain with flapwise
    curvature, which a tension-centre offset couples) stores the same energy in both frames, and
    the matrix keeps its eigenvalues."""
    EA, EIf, EIe, d = 1e9, 2e8, 6e8, 0.3
    K = np.diag([1e8, 1e8, EA, EIe, EIf, 5e7])
    K[2, 4] = K[4, 2] = -EA * d
    Ke = beamdyn_to_section_frame(K)
    # a strain state in BeamDyn components: axial 1e-4, curvature about y_l 1e-3 (flapwise)
    eps_bd = np.array([0, 0, 1e-4, 0, 1e-3, 0])
    # the same physical state in this model's frame: x = z_l, y = -y_l, z = -x_l (curvatures x -1)
    eps_e = np.array([1e-4, 0, 0, 0, -(-1e-3), 0])
    assert eps_bd @ K @ eps_bd == pytest.approx(eps_e @ Ke @ eps_e, rel=1e-12)
    assert np.allclose(np.sort(np.linalg.eigvalsh(Ke)), np.sort(np.linalg.eigvalsh(K)))


def test_iea15mw_is_packaged_with_its_operating_data():
    """`--turbine iea15mw`: the packaged IEA 15 MW decks (ElastoDyn labels without parentheses,
    AeroDyn's AirDens "default"), its operating data from turbine/data/iea15mw/operating.json with
    sources, and what the file lacks derived from the deck and said so."""
    tb = load_turbine("iea15mw")
    op = tb.operating
    assert tb.blade_length_m == pytest.approx(117.0) and tb.deck.precone_deg == -4.0
    assert op.rated_rotor_speed_rpm == 7.56 and op.rated_power_w == 15e6
    assert "tabular" in op.sources["rated_wind_m_s"] and "Rayleigh" in op.sources["tower_fore_aft_hz"]
    assert "upper bound" in op.sources["tower_fore_aft_hz"]     # TowerBsHt = 15 m: the monopile is not in it
    assert tb.nacelle.target_fore_aft_hz == pytest.approx(op.tower_fore_aft_hz)
    from turbine.loads import steady_pitch_deg
    assert steady_pitch_deg(10.0, tb) == 0.0
    p12, p15, p20 = steady_pitch_deg(12.0, tb), steady_pitch_deg(15.0, tb), steady_pitch_deg(20.0, tb)
    assert 0 < p12 < p15 < p20    # the BEM pitch that holds rated power rises with the wind


def test_nrel_tower_rayleigh_is_near_the_report(nrel):
    """The deck-derived tower frequency another turbine gets (turbine/operating.py) against the NREL
    report's full-system FAST values it would replace: within 10 % (measured +7 / +9 %)."""
    from turbine.constants import NREL_TOWER_FA_HZ, NREL_TOWER_SS_HZ
    from turbine.operating import rayleigh_tower_hz
    assert rayleigh_tower_hz(nrel.deck, "fa") == pytest.approx(NREL_TOWER_FA_HZ, rel=0.10)
    assert rayleigh_tower_hz(nrel.deck, "ss") == pytest.approx(NREL_TOWER_SS_HZ, rel=0.10)


def test_cli_commands_on_the_iea15mw(capsys, tmp_path):
    import json
    from validation.cli import main
    assert main(["frequencies", "--turbine", "iea15mw", "--json"]) == 0
    f = json.loads(capsys.readouterr().out)
    assert f["rpm"] == 7.56 and f["turbine"].startswith("IEA") and "blade_in_plane_hz" not in f["references"]
    assert main(["bem", "--turbine", "iea15mw", "--wind", "10", "--json"]) == 0
    b = json.loads(capsys.readouterr().out)
    assert b["rpm"] == 7.56 and 0.4 < b["cp"] < 0.6
    assert main(["loads", "--turbine", "iea15mw", "--wind", "12", "--duration", "20", "--json"]) == 0
    lo = json.loads(capsys.readouterr().out)
    assert lo["out_of_plane_N"]["mean"] > 0
    assert main(["frequencies", "--turbine", "nowhere-15mw"]) == 2


def test_iea15mw_beamdyn_sections_say_what_they_condense():
    tb = load_turbine("iea15mw", beamdyn=ROOT / "turbine/data/iea15mw/IEA-15-240-RWT/IEA-15-240-RWT_BeamDyn.dat")
    s = blade_beam_sections(tb, 24, 0.5, 0.7)
    text = " ".join(s.notes)
    assert s.source == "beamdyn" and "condensed" in text and "pre-bend" in text and "mass-centre" in text
    off = s.stiffness - np.einsum("nii->ni", s.stiffness)[:, :, None] * np.eye(6)
    assert not np.any(off)            # Exudyn's beam takes a diagonal section only


def test_diagonal_section_is_the_stiffness_about_the_tension_centre_and_principal_axes():
    """A section whose tension centre sits at e off the reference axis (z) and whose principal
    axes are turned by a: about the reference axis K = [[EA, EA e], [EA e, EI + EA e^2]] in
    (axial, bending about y), the bending block rotated by a. The diagonal section gets back EI_1,
    EI_2 about the tension centre and the angle a (closed form)."""
    EA, EI1, EI2, e, a = 5e9, 2e9, 8e9, 0.4, np.radians(12.0)
    c, s_ = np.cos(a), np.sin(a)
    R = np.array([[c, -s_], [s_, c]])
    B = R @ np.diag([EI1, EI2]) @ R.T                     # principal values turned by a
    K = np.diag([EA, 1e10, 1e10, 3e8, 0.0, 0.0])
    K[4:, 4:] = B
    # the tension centre at z = e: axial strain couples with curvature about y (moment arm e)
    K[0, 4] = K[4, 0] = EA * e
    K[4, 4] += EA * e**2
    d, theta, info = diagonal_section(K)
    assert d[0] == pytest.approx(EA) and d[3] == pytest.approx(3e8)
    assert sorted(d[4:]) == pytest.approx(sorted([EI1, EI2]), rel=1e-9)
    assert abs(theta) == pytest.approx(a, rel=1e-9)
    assert info["axial-bending/torsion"] > 0 and info["bending-bending"] > 0


def test_bad_operating_data_names_the_field(tmp_path):
    import json
    main = write_uniform_deck(tmp_path)
    (tmp_path / "operating.json").write_text(json.dumps({"values": {"rated_power_w": {"value": "abc"}}}))
    with pytest.raises(DeckError, match="rated_power_w"):
        load_turbine(main)
    (tmp_path / "operating.json").write_text(json.dumps({"values": {"rated_speed": 7.0}}))
    with pytest.raises(DeckError, match="rated_speed"):
        load_turbine(main)


def test_paper_refuses_another_turbine(capsys):
    from validation.cli import main
    assert main(["paper", "--turbine", "iea15mw", "--no-multibody", "--seeds", "1"]) == 2
    assert "NREL 5 MW" in capsys.readouterr().err


def test_iea15mw_multibody_spins_up(iea_parked_multibody):
    """A 121 m rotor: the raw node translations include the rigid rotation (up to the diameter),
    so the divergence bound must not read a half turn as a blow-up (it did: 200 m < 242 m)."""
    tb = load_turbine("iea15mw")
    parked = iea_parked_multibody
    f = mb_frequencies(tb, 7.56, MultibodyOptions(), decay_s=10.0)
    assert f["blade_out_of_plane_hz"] > parked["blade_out_of_plane_hz"]      # centrifugal stiffening
    assert f["blade_in_plane_hz"] == pytest.approx(parked["blade_in_plane_hz"], rel=0.05)


def _cp_table():
    """The IEA 15 MW's Cp and Ct over (TSR, pitch) from its ROSCO table (Cp_Ct_Cq.IEA15MW.txt)."""
    lines = (ROOT / "turbine/data/iea15mw/IEA-15-240-RWT/Cp_Ct_Cq.IEA15MW.txt").read_text().splitlines()
    after = lambda key: next(i for i, s in enumerate(lines) if key in s)
    pitch = np.array(lines[after("Pitch angle vector") + 1].split(), float)
    tsr = np.array(lines[after("TSR vector") + 1].split(), float)

    def matrix(key):
        rows, j = [], after(key) + 1
        while len(rows) < tsr.size:
            if lines[j].strip():
                rows.append(np.array(lines[j].split(), float))
            j += 1
        return np.array(rows)
    return tsr, pitch, matrix("Power coefficient"), matrix("Thrust coefficient")


# How the ROSCO toolbox wrote Cp_Ct_Cq.IEA15MW.txt (its header: "Written on Jan-13-22 using the
# ROSCO toolbox"): rosco/toolbox/turbine.py, load_blade_info, runs CCBlade on the AeroDyn blade with
# the deck's precone and tilt, a power-law shear of exponent 0.2 ("NOTE: HARD CODED") about the hub
# height TowerHt + Twr2Shft, loads averaged over 8 azimuth sectors, CCBlade's Buhl high-thrust
# correction, and a straight blade (no precurve passed); CCBlade's Cp and Ct refer to pi (Rtip
# cos precone)^2. Its hub loss moves these points by less than 0.1 % (measured), ours has none.
IEA_TABLE_SHEAR, IEA_TABLE_SECTORS = 0.2, 8


@pytest.mark.parametrize("tsr", [7.0, 8.0, 9.0, 10.0, 11.0])
@pytest.mark.parametrize("pitch", [0.0, 2.0, 5.0])
def test_iea15mw_bem_against_its_cp_ct_table(tsr, pitch):
    """Our BEM, set up as the table's was, against the IEA's ROSCO Cp/Ct table: within 5 % (issue 14)
    over TSR 7-11 and pitch 0-5 deg, the design point TSR 9, pitch 0 included."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    t, p, cp, ct = _cp_table()
    i, j = int(np.argmin(abs(t - tsr))), int(np.argmin(abs(p - pitch)))
    assert t[i] == tsr and p[j] == pitch
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    wind = tb.operating.rated_wind_m_s
    rpm = tsr * wind / aero.tip_radius_m * 30 / math.pi
    r = steady_rotor(aero, wind, rpm, pitch, precone_deg=-tb.deck.precone_deg, tilt_deg=-tb.deck.shaft_tilt_deg,
                     shear_exponent=IEA_TABLE_SHEAR, hub_height_m=tb.deck.tower_height_m + tb.deck.twr2shft_m,
                     n_sector=IEA_TABLE_SECTORS, correction="buhl")
    assert r["cp"] == pytest.approx(cp[i, j], rel=0.05)
    assert r["ct"] == pytest.approx(ct[i, j], rel=0.05)


def test_iea15mw_design_point_needs_buhls_correction_not_prebend():
    """From TSR 9 to 11 at pitch 0 the table's Cp falls (0.469 -> 0.419); with Buhl's correction ours
    falls too and stays within 5 %, with Spera's a_c = 0.2 it keeps rising - the table's
    straight-blade model has no pre-bend, so pre-bend is not what separated the two."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    t, p, cp, _ = _cp_table()
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    j = int(np.argmin(abs(p)))
    geo = dict(precone_deg=-tb.deck.precone_deg, tilt_deg=-tb.deck.shaft_tilt_deg, shear_exponent=IEA_TABLE_SHEAR,
               hub_height_m=tb.deck.tower_height_m + tb.deck.twr2shft_m, n_sector=IEA_TABLE_SECTORS)
    tsr = (9.0, 10.0, 11.0)
    table = np.array([cp[int(np.argmin(abs(t - x))), j] for x in tsr])
    ours = {corr: np.array([steady_rotor(aero, 10.0, x * 10.0 / aero.tip_radius_m * 30 / math.pi, 0.0,
                                         correction=corr, **geo)["cp"] for x in tsr]) for corr in ("spera", "buhl")}
    assert np.all(np.diff(table) < 0)
    assert np.all(np.diff(ours["buhl"]) < 0) and np.all(np.abs(ours["buhl"] / table - 1) < 0.05)
    assert np.all(np.diff(ours["spera"]) > 0)


def test_bem_tilt_and_cone_lift_the_rotor_into_faster_wind():
    """The sign of the azimuth terms: with upwind cone and the upwind side lifted (tilt > 0), every
    element sits r sin(cone) sin(tilt) higher and the top of the rotor sees more of the shaft-normal
    wind, so in sheared wind the rotor makes more power than with the tilt the other way; without
    shear the two are mirror images and equal."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    h = tb.deck.tower_height_m + tb.deck.twr2shft_m
    p = {tilt: steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=tilt, shear_exponent=0.2, hub_height_m=h,
                            n_sector=8)["power_W"] for tilt in (6.0, -6.0)}
    assert p[6.0] > 1.005 * p[-6.0]
    q = {tilt: steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=tilt, n_sector=8)["power_W"]
         for tilt in (6.0, -6.0)}
    assert q[6.0] == pytest.approx(q[-6.0], rel=1e-9)


def test_bem_sectors_and_shear_invariants():
    """Without shear or tilt every azimuth sees the same wind: 8 sectors give 1 sector's rotor
    exactly; with tilt the first-order azimuth terms cancel over the sectors (8 and 16 agree); bad
    settings name the field."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    one = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0)
    eight = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, n_sector=8)
    assert eight["power_W"] == pytest.approx(one["power_W"], rel=1e-12)
    assert eight["thrust_N"] == pytest.approx(one["thrust_N"], rel=1e-12)
    t8 = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=6.0, n_sector=8)
    t16 = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=6.0, n_sector=16)
    assert t16["power_W"] == pytest.approx(t8["power_W"], rel=1e-3)
    with pytest.raises(ModelInputError, match="n_sector"):
        steady_rotor(aero, 10.0, 7.0, 2.0, n_sector=0)
    with pytest.raises(ModelInputError, match="hub_height_m"):
        steady_rotor(aero, 10.0, 7.0, 2.0, shear_exponent=0.2)
    with pytest.raises(ModelInputError, match="hub_height_m"):
        steady_rotor(aero, 10.0, 7.0, 2.0, shear_exponent=0.2, hub_height_m=50.0, n_sector=8)


def test_cli_runs_and_validates_on_the_iea15mw(capsys, tmp_path):
    """Every computing command once on the IEA 15 MW, short: simulate with every device (reduced),
    the multibody briefly, stability, validate --quick on 20 s records."""
    import json
    from turbine.deck import read_aerodyn_blade
    from validation.cli import main

    def chord_at_075(blade_file, length):
        b = read_aerodyn_blade(blade_file)
        return float(np.interp(0.75 * length, b.span_m, b.chord_m))
    data = ROOT / "turbine" / "data"
    chord_ratio = (chord_at_075(data / "iea15mw/IEA-15-240-RWT/IEA-15-240-RWT_AeroDyn15_blade.dat", 117.0)
                   / chord_at_075(data / "nrel5mw/aerodyn/NRELOffshrBsline5MW_AeroDyn_blade.dat", 61.5))
    for dev in ("none", "tmd", "atmd", "ccatmd"):
        assert main(["simulate", "--turbine", "iea15mw", "--device", dev, "--duration", "20", "--json"]) == 0, dev
        out = json.loads(capsys.readouterr().out)
        # the paper's +-1.5 m at the NREL 5 MW's chord at 0.75 L, scaled by this blade's chord there
        # (both chords read from the AeroDyn blade files here)
        assert out["rpm"] == 7.56 and out["stroke_limit_m"] == pytest.approx(1.5 * chord_ratio, rel=1e-6)
    assert main(["simulate", "--turbine", "iea15mw", "--model", "multibody", "--device", "tmd", "--duration", "10",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model"] == "multibody"
    assert main(["stability", "--turbine", "iea15mw", "--device", "tmd", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["stable"] is True
    code = main(["validate", "--turbine", "iea15mw", "--quick", "--duration", "20", "--out", str(tmp_path / "v"),
                 "--quiet", "--json"])
    v = json.loads(capsys.readouterr().out)
    assert code in (0, 1) and (tmp_path / "v" / "report.md").is_file()
    assert not any(c["name"].startswith("frequency.reduced.parked.blade") for c in v["checks"])   # no paper Table 1
    names = {f["name"] for f in v["findings"]}
    assert {"turbine.not_the_papers", "turbine.deck_mode_shapes"} <= names
    # the IEA's quick verdict is pinned by name (validation/known_failures.py): a change of any
    # verdict fails here and has to be looked at
    from validation.known_failures import KNOWN_FAILURES
    failing = {c["name"] for c in v["checks"] if not (c["passed"] or c["indicative"])}
    assert failing == set(KNOWN_FAILURES["iea15mw-quick"])


def test_bad_beamdyn_deck_names_the_field(tmp_path, capsys):
    """A truncated BeamDyn blade file, and one whose stations do not end at eta = 1: a DeckError
    naming the field, and exit 2 from the CLI (no output written)."""
    from validation.cli import main
    src = ROOT / "turbine" / "data" / "nrel5mw" / "beamdyn"
    (tmp_path / "NRELOffshrBsline5MW_BeamDyn.dat").write_text((src / "NRELOffshrBsline5MW_BeamDyn.dat").read_text())
    lines = (src / "NRELOffshrBsline5MW_BeamDyn_Blade.dat").read_text().splitlines()
    blade = tmp_path / "NRELOffshrBsline5MW_BeamDyn_Blade.dat"
    blade.write_text("\n".join(lines[: len(lines) // 2]))
    with pytest.raises(DeckError, match="station_total"):
        load_turbine(beamdyn=tmp_path / "NRELOffshrBsline5MW_BeamDyn.dat")
    assert main(["frequencies", "--beamdyn", str(tmp_path / "NRELOffshrBsline5MW_BeamDyn.dat"), "--json"]) == 2
    assert "station_total" in capsys.readouterr().err
    assert main(["frequencies", "--beamdyn", str(tmp_path / "missing.dat")]) == 2
    assert "--beamdyn" in capsys.readouterr().err


def _write_fst(folder: Path, ed: Path, aero: Path, bd, comp_elast: int = 1) -> Path:
    """An OpenFAST main file in OpenFAST's layout (value, label, description), paths relative to it."""
    rel = lambda p: os.path.relpath(p, folder) if isinstance(p, Path) else p
    lines = ["------- OpenFAST INPUT FILE -------------------------------------------", "written by the test",
             "---------------------- SIMULATION CONTROL --------------------------------------",
             "False         Echo            - Echo input data to <RootName>.ech (flag)",
             "---------------------- FEATURE SWITCHES AND FLAGS ------------------------------",
             f"{comp_elast:<13d} CompElast       - Compute structural dynamics (switch) {{1=ElastoDyn; 2=ElastoDyn + BeamDyn for blades}}",
             "1             CompInflow      - Compute inflow wind velocities (switch)",
             "2             CompAero        - Compute aerodynamic loads (switch) {2=AeroDyn v15}",
             "---------------------- INPUT FILES ---------------------------------------------",
             f'"{rel(ed)}"    EDFile          - Name of file containing ElastoDyn input parameters (quoted string)',
             f'"{rel(bd)}"    BDBldFile(1)    - Name of file containing BeamDyn input parameters for blade 1 (quoted string)',
             f'"{rel(bd)}"    BDBldFile(2)    - Name of file containing BeamDyn input parameters for blade 2 (quoted string)',
             f'"{rel(aero)}"  AeroFile        - Name of file containing aerodynamic input parameters (quoted string)']
    path = folder / "turbine.fst"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_an_fst_names_the_decks_and_its_beamdyn_blade(tmp_path, capsys):
    """--turbine X.fst (or a folder holding one): ElastoDyn, AeroDyn and the BeamDyn blade from the
    file names it holds (here the IEA 15 MW's, whose BeamDyn deck sits in another folder than its
    ElastoDyn main file); the multibody then takes its sections from that BeamDyn deck.
    'unused' BeamDyn with CompElast = 1 falls back to the ElastoDyn sections; a missing EDFile or
    a BeamDyn blade CompElast = 2 needs but lacks is an error naming the field (CLI exit 2)."""
    from validation.cli import main
    data = ROOT / "turbine" / "data" / "iea15mw"
    ed = data / "IEA-15-240-RWT-Monopile" / "IEA-15-240-RWT-Monopile_ElastoDyn.dat"
    aero = data / "IEA-15-240-RWT-Monopile" / "IEA-15-240-RWT-Monopile_AeroDyn15.dat"
    bd = data / "IEA-15-240-RWT" / "IEA-15-240-RWT_BeamDyn.dat"
    (tmp_path / "a").mkdir()
    fst = _write_fst(tmp_path / "a", ed, aero, bd)
    tb = load_turbine(fst)
    assert tb.deck.path == ed.resolve() and tb.beamdyn is not None and Path(tb.aerodyn_main) == aero.resolve()
    assert load_turbine(tmp_path / "a").beamdyn is not None           # the folder holding the .fst
    assert blade_beam_sections(tb, 24, 0.4, 0.7).source == "beamdyn"
    from turbine.loads import aero_for
    assert aero_for(tb).span_m.size > 10
    (tmp_path / "b").mkdir()
    assert load_turbine(_write_fst(tmp_path / "b", ed, aero, "unused")).beamdyn is None
    (tmp_path / "c").mkdir()
    bad = _write_fst(tmp_path / "c", ed, aero, "unused", comp_elast=2)
    with pytest.raises(DeckError, match="BDBldFile"):
        load_turbine(bad)
    (tmp_path / "d").mkdir()
    missing = _write_fst(tmp_path / "d", tmp_path / "nope.dat", aero, "unused")
    assert main(["frequencies", "--turbine", str(missing), "--json"]) == 2
    assert "EDFile" in capsys.readouterr().err


def test_a_beamdyn_turbine_gives_both_models_the_same_blade(monkeypatch):
    """With a BeamDyn deck the reduced model's sections come from it too (one blade for both models,
    through the same diagonal_section): both carry the same mass. On the IEA 15 MW,
    parked, the reduced model is Euler-Bernoulli and the multibody's beam has the deck's shear
    stiffness: with that made 100x (shear rigid) the two agree within 1 % in flap and edge; the
    deck's shear flexibility lowers the beam's frequencies by more than 1 % (README: the gap it
    leaves between the models)."""
    import dataclasses
    import multibody_model.sections as sections
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    bd_main = ROOT / "turbine/data/iea15mw/IEA-15-240-RWT/IEA-15-240-RWT_BeamDyn.dat"
    tb = load_turbine("iea15mw", beamdyn=bd_main)
    assert tb.sections.source == "beamdyn"
    mb_sec = blade_beam_sections(tb, 24, 0.5, 0.7)
    assert mb_sec.source == "beamdyn"
    assert tb.blade.m0 == pytest.approx(float(np.sum(mb_sec.mass * np.diff(mb_sec.x_nodes_m))), rel=1e-3)
    red = natural_frequencies(system_for(Case(tb, make_devices("none", tb), rpm=0.0)))
    deck_shear = mb_frequencies(tb, 0.0, MultibodyOptions())
    original = sections._from_beamdyn

    def shear_rigid(turbine, x, bd_):
        s = original(turbine, x, bd_)
        K = s.stiffness.copy()
        K[:, 1, 1] *= 100.0
        K[:, 2, 2] *= 100.0
        return dataclasses.replace(s, stiffness=K)
    monkeypatch.setattr(sections, "_from_beamdyn", shear_rigid)
    rigid = mb_frequencies(tb, 0.0, MultibodyOptions())
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
        assert red[k] == pytest.approx(rigid[k], rel=0.01)
        assert deck_shear[k] < 0.99 * rigid[k]


def test_the_cli_keeps_one_blade_for_both_models(capsys):
    """Beside a BeamDyn blade (which the reduced model carries) the CLI refuses multibody sections
    from another deck, exit 2 naming --sections; --beamdyn none gives both models the ElastoDyn blade."""
    import json
    from validation.cli import main
    bd = str(ROOT / "turbine/data/iea15mw/IEA-15-240-RWT/IEA-15-240-RWT_BeamDyn.dat")
    assert main(["frequencies", "--turbine", "iea15mw", "--beamdyn", bd, "--model", "multibody",
                 "--sections", "report", "--json"]) == 2
    assert "--sections" in capsys.readouterr().err
    assert main(["frequencies", "--turbine", "iea15mw", "--beamdyn", "none", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["models"]["reduced"]["blade"]["sections"] == "elastodyn"
    assert main(["frequencies", "--turbine", "iea15mw", "--beamdyn", bd, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["models"]["reduced"]["blade"]["sections"] == "beamdyn"
