"""The BeamDyn blade: the deck's sections in this model's frame, condensed to the diagonal section
Exudyn's beam takes, against hand computations from the 6 x 6 matrices, the NREL report's table,
and one blade for both models."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from multibody_model import MultibodyOptions
from multibody_model.frequencies import natural_frequencies as mb_frequencies
from multibody_model.sections import blade_beam_sections
from turbine import load_turbine
from turbine.beamdyn import beamdyn_to_section_frame, diagonal_section

ROOT = Path(__file__).resolve().parents[1]
NREL_BEAMDYN = ROOT / "turbine" / "data" / "nrel5mw" / "beamdyn" / "NRELOffshrBsline5MW_BeamDyn.dat"
IEA_BEAMDYN = ROOT / "turbine" / "data" / "iea15mw" / "IEA-15-240-RWT" / "IEA-15-240-RWT_BeamDyn.dat"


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

# rotating, the frequencies come from free decays (30 s of CPU): the slow tier
@pytest.mark.parametrize("rpm", [0.0, pytest.param(12.1, marks=pytest.mark.slow)])
def test_nrel_beamdyn_and_report_multibody_agree(nrel, rpm):
    """Built from the BeamDyn deck with the deck's two differences made equal (mass x AdjBlMs,
    GA = 10 EA), the multibody's first flap and edge frequencies are those of the ElastoDyn +
    Table 2-1 build within 0.5 %, parked and at 12.1 rpm; the raw deck's own shear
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


def test_iea15mw_condensed_bending_is_the_schur_complement_of_each_station():
    """By hand from each station's 6 x 6 BeamDyn matrix (order: shear x_l, shear y_l, axial z_l,
    bending about x_l, about y_l, torsion): with no net axial force in bending the bending block
    is K_bb - k_b k_b^T / EA, whose eigenvalues are the principal bending stiffnesses about the
    tension centre, in any frame. Both models carry them: the diagonal sections' flap and edge
    values at every station, and the reduced model's sections (linear between the stations),
    whose EI_in + EI_out is that block's trace at any twist. The multibody's sections say what they condensed and dropped."""
    tb = load_turbine("iea15mw", beamdyn=IEA_BEAMDYN)
    bd = tb.beamdyn
    K = bd.stiffness
    B = K[:, 3:5, 3:5] - np.einsum("ni,nj->nij", K[:, 3:5, 2], K[:, 2, 3:5]) / K[:, 2, 2][:, None, None]
    principal = np.linalg.eigvalsh(B)                        # (n, 2), ascending
    assert np.max(np.abs(K[:, 2, 3:5]) / K[:, 2, 2][:, None]) > 0    # the deck is coupled
    Ke = beamdyn_to_section_frame(K)
    for k in range(K.shape[0]):
        d, _, _ = diagonal_section(Ke[k])
        assert sorted(d[4:]) == pytest.approx(principal[k], rel=1e-9)
        assert d[0] == pytest.approx(K[k, 2, 2], rel=1e-12)
    sec = tb.sections
    xs = bd.eta * tb.blade_length_m
    trace = np.interp(sec.x_m, xs, principal.sum(axis=1))
    assert sec.ei_in + sec.ei_out == pytest.approx(trace, rel=1e-9)
    s = blade_beam_sections(tb, 24, 0.5, 0.7)
    text = " ".join(s.notes)
    assert s.source == "beamdyn" and "condensed" in text and "pre-bend" in text and "mass-centre" in text
    off = s.stiffness - np.einsum("nii->ni", s.stiffness)[:, :, None] * np.eye(6)
    assert not np.any(off)            # Exudyn's geometrically exact beam takes a diagonal section only


def test_a_beamdyn_turbine_gives_both_models_the_same_blade(monkeypatch):
    """With a BeamDyn deck the reduced model's sections come from it too (one blade for both models,
    through the same diagonal_section): both carry the same mass. On the IEA 15 MW,
    parked, the reduced model is Euler-Bernoulli and the multibody's beam has the deck's shear
    stiffness: with that made 100x (shear rigid) the two agree within 1 % in flap and edge; the
    deck's shear flexibility lowers the beam's frequencies by more than 1 % (README: the gap it
    leaves between the models)."""
    import dataclasses
    import multibody_model.assembly as assembly
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    bd_main = IEA_BEAMDYN
    tb = load_turbine("iea15mw", beamdyn=bd_main)
    assert tb.sections.source == "beamdyn"
    mb_sec = blade_beam_sections(tb, 24, 0.5, 0.7)
    assert mb_sec.source == "beamdyn"
    assert tb.blade.m0 == pytest.approx(float(np.sum(mb_sec.mass * np.diff(mb_sec.x_nodes_m))), rel=1e-3)
    red = natural_frequencies(system_for(Case(tb, make_devices("none", tb), rpm=0.0)))
    deck_shear = mb_frequencies(tb, 0.0, MultibodyOptions())
    original = assembly.blade_beam_sections

    def shear_rigid(*args, **kw):
        # the sections the assembly builds its beams from, shear stiffnesses (GAy, GAz) x 100
        s = original(*args, **kw)
        K = s.stiffness.copy()
        K[:, 1, 1] *= 100.0
        K[:, 2, 2] *= 100.0
        return dataclasses.replace(s, stiffness=K)
    monkeypatch.setattr(assembly, "blade_beam_sections", shear_rigid)
    rigid = mb_frequencies(tb, 0.0, MultibodyOptions())
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
        assert red[k] == pytest.approx(rigid[k], rel=0.01)
        assert deck_shear[k] < 0.99 * rigid[k]


def test_the_cli_keeps_one_blade_for_both_models(capsys):
    """Beside a BeamDyn blade (which the reduced model carries) the CLI refuses multibody sections
    from another deck, exit 2 naming --sections; --beamdyn none gives both models the ElastoDyn blade."""
    import json
    from validation.cli import main
    bd = str(IEA_BEAMDYN)
    assert main(["frequencies", "--turbine", "iea15mw", "--beamdyn", bd, "--model", "multibody",
                 "--multibody-sections", "report", "--json"]) == 2
    assert "--multibody-sections" in capsys.readouterr().err
    assert main(["frequencies", "--turbine", "iea15mw", "--beamdyn", "none", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["models"]["reduced"]["blade"]["sections"] == "elastodyn"
    assert main(["frequencies", "--turbine", "iea15mw", "--beamdyn", bd, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["models"]["reduced"]["blade"]["sections"] == "beamdyn"
