"""Reading any OpenFAST turbine: the ElastoDyn reader's spellings, operating data, an OpenFAST
.fst naming its decks, bad decks named by field (exit 2 from the CLI), and the packaged IEA 15 MW
against its definition report."""
import math
import os
import re
from pathlib import Path

import pytest

from deck_writer import write_uniform_deck
from multibody_model.sections import blade_beam_sections
from turbine import load_turbine
from turbine.deck import read_elastodyn_main
from turbine.errors import DeckError

ROOT = Path(__file__).resolve().parents[1]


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

def test_bad_operating_data_names_the_field(tmp_path):
    import json
    main = write_uniform_deck(tmp_path)
    (tmp_path / "operating.json").write_text(json.dumps({"values": {"rated_power_w": {"value": "abc"}}}))
    with pytest.raises(DeckError, match="rated_power_w"):
        load_turbine(main)
    (tmp_path / "operating.json").write_text(json.dumps({"values": {"rated_speed": 7.0}}))
    with pytest.raises(DeckError, match="rated_speed"):
        load_turbine(main)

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


def test_a_tower_stiffer_than_the_blades_is_refused_naming_the_tower_file(tmp_path, capsys):
    """A uniform-blade deck beside a tower 1000x stiffer than the test deck's: its Rayleigh
    frequency is far above the blade's first edgewise and flapwise ones, where the one-mass tower
    (tuned below the blade mode it couples to) has no stiffness. `ccatmd frequencies` exits 2 with
    a message naming the deck's tower file, its stiffness field and both frequencies; no traceback."""
    from validation.cli import main
    main_file = write_uniform_deck(tmp_path, nacelle_mass_kg=2.4e5, tower_ei=5.0e14)
    code = main(["frequencies", "--turbine", str(main_file), "--json"])
    captured = capsys.readouterr()
    assert code == 2
    assert "tower.dat" in captured.err and "TwSSStif" in captured.err
    assert "Traceback" not in captured.err and captured.out == ""
    # the frequencies it names: the tower's target above the lone blade's first edgewise one, which
    # is the uniform cantilever's 1.8751^2 / (2 pi) sqrt(EI / (m L^4)) (EI 6e9 N m^2, 300 kg/m, 60 m)
    found = re.search(r"target frequency ([0-9.]+) Hz is at or above the lone blade's first edgewise "
                      r"frequency ([0-9.]+) Hz", captured.err)
    assert found is not None, captured.err
    tower_hz, blade_hz = float(found.group(1)), float(found.group(2))
    assert blade_hz == pytest.approx(1.8751040687**2 / (2 * math.pi) * math.sqrt(6e9 / (300.0 * 60.0**4)), abs=2e-4)
    assert tower_hz > blade_hz
    with pytest.raises(DeckError, match="tower.dat"):
        load_turbine(main_file)


def test_iea15mw_is_the_definition_reports_turbine():
    """`--turbine iea15mw` against the IEA-15-240-RWT definition report (Gaertner et al. 2020,
    NREL/TP-5000-75698, Table 1-1): rated rotor speed 7.56 rpm, rated power 15 MW, blade length
    117 m, precone -4 deg, rotor diameter 240 m and hub height 150 m (nominal: the deck's TipRad 120.97 m at -4 deg precone spans
    241.4 m, its TowerHt + Twr2Shft is 148.7 m, both within 1 %). Above rated the BEM pitch that
    holds rated power rises with the wind; below it the blades stay at fine pitch."""
    tb = load_turbine("iea15mw")
    op = tb.operating
    assert op.rated_rotor_speed_rpm == 7.56 and op.rated_power_w == 15e6
    assert tb.blade_length_m == pytest.approx(117.0) and tb.deck.precone_deg == -4.0   # Table 1-1: 117 m, -4 deg
    # what operating.json lacks is derived and says so (the tower's Rayleigh estimate is an upper
    # bound: TowerBsHt = 15 m, the monopile is not in it)
    assert "tabular" in op.sources["rated_wind_m_s"] and "Rayleigh" in op.sources["tower_fore_aft_hz"]
    assert "upper bound" in op.sources["tower_fore_aft_hz"]
    diameter = 2 * tb.deck.tip_radius_m * math.cos(math.radians(tb.deck.precone_deg))
    assert diameter == pytest.approx(240.0, rel=0.01)
    assert op.hub_height_m == pytest.approx(150.0, rel=0.01)
    from turbine.loads import steady_pitch_deg
    assert steady_pitch_deg(10.0, tb) == 0.0
    p12, p15, p20 = steady_pitch_deg(12.0, tb), steady_pitch_deg(15.0, tb), steady_pitch_deg(20.0, tb)
    assert 0 < p12 < p15 < p20


def test_nrel_tower_rayleigh_is_near_the_report(nrel):
    """The deck-derived tower frequency another turbine gets (turbine/operating.py) against the NREL
    report's full-system FAST values it would replace: within 10 % (measured +7 / +9 %)."""
    from turbine.constants import NREL_TOWER_FA_HZ, NREL_TOWER_SS_HZ
    from turbine.operating import rayleigh_tower_hz
    assert rayleigh_tower_hz(nrel.deck, "fa") == pytest.approx(NREL_TOWER_FA_HZ, rel=0.10)
    assert rayleigh_tower_hz(nrel.deck, "ss") == pytest.approx(NREL_TOWER_SS_HZ, rel=0.10)
