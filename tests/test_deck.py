"""The deck reader: the packaged NREL 5 MW, and clear errors for broken decks."""
import shutil

import numpy as np
import pytest

from turbine import DeckError, load_turbine, packaged_deck_dir
from turbine.deck import read_aerodyn_blade, read_elastodyn_blade, read_polar

DECK = packaged_deck_dir()
BLADE = DECK / "elastodyn" / "NRELOffshrBsline5MW_Blade.dat"


def test_packaged_deck_reads_the_six_column_blade_table():
    b = read_elastodyn_blade(BLADE)
    # first and last stations as printed in the deck (StrcTwst 13.308 deg, BMassDen 678.935 kg/m)
    assert np.degrees(b.structural_twist_rad[0]) == pytest.approx(13.308)
    assert b.mass_per_length[0] == pytest.approx(678.935 * 1.04536)
    assert b.edge_stiffness[-1] == pytest.approx(5.01e6)
    assert len(b.span_fraction) == 49


def test_aerodyn_blade_and_polars():
    a = read_aerodyn_blade(DECK / "aerodyn" / "NRELOffshrBsline5MW_AeroDyn_blade.dat")
    assert len(a.span_m) == 19 and a.span_m[-1] == pytest.approx(61.4999)
    assert np.max(a.chord_m) == pytest.approx(4.652)      # REFERENCE_VALUES.md §3
    p = read_polar(DECK / "airfoils" / "DU21_A17.dat")
    assert len(p.cl) == 142 and np.degrees(p.alpha_rad[0]) == pytest.approx(-180)


def _copy_deck(tmp_path):
    dst = tmp_path / "deck"
    shutil.copytree(DECK, dst)
    return dst


def _edit(path, old, new):
    s = path.read_text()
    assert old in s
    path.write_text(s.replace(old, new, 1))


def test_folder_deck_loads_like_the_packaged_one(tmp_path):
    d = _copy_deck(tmp_path)
    assert load_turbine(d).blade.m0 == pytest.approx(load_turbine().blade.m0, rel=1e-12)


@pytest.mark.parametrize("file,old,new,field", [
    ("elastodyn/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", "TipRad", "TipRadius", "TipRad"),
    ("elastodyn/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", "     240000   NacMass", "     abc   NacMass", "NacMass"),
    ("elastodyn/NRELOffshrBsline5MW_Blade.dat", "AdjBlMs", "AdjBlMass", "AdjBlMs"),
    ("elastodyn/NRELOffshrBsline5MW_Blade.dat", "6.7893500E+02", "nan", "BMassDen"),
    ("elastodyn/NRELOffshrBsline5MW_Blade.dat", "        49   NBlInpSt", "        60   NBlInpSt", "BlFract"),
    ("elastodyn/NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat", "TwFAM1Sh(3)", "TwFAM1Sh(9)", "TwFAM1Sh(3)"),
])
def test_broken_deck_names_file_and_field(tmp_path, file, old, new, field):
    d = _copy_deck(tmp_path)
    _edit(d / file, old, new)
    with pytest.raises(DeckError) as e:
        load_turbine(d)
    assert field in str(e.value)
    assert (d / file).name in str(e.value)


def test_polar_with_nan(tmp_path):
    d = _copy_deck(tmp_path)
    f = d / "airfoils" / "DU21_A17.dat"
    lines = f.read_text().splitlines()
    i = next(k for k, l in enumerate(lines) if "NumAlf" in l) + 3
    parts = lines[i].split()
    parts[1] = "NaN"
    lines[i] = "  ".join(parts)
    f.write_text("\n".join(lines))
    with pytest.raises(DeckError, match="DU21_A17.dat.*NaN"):
        read_polar(f)


def test_truncated_polar(tmp_path):
    d = _copy_deck(tmp_path)
    f = d / "airfoils" / "DU21_A17.dat"
    f.write_text("\n".join(f.read_text().splitlines()[:70]))
    with pytest.raises(DeckError, match="truncated"):
        read_polar(f)
