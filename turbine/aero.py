"""The rotor's aerodynamic definition: AeroDyn 15 stations, chord, twist and the airfoil polars."""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .deck import _Deck, find_decks, read_aerodyn_blade, read_polar
from .errors import DeckError

__all__ = ["RotorAero", "load_rotor_aero", "find_aerodyn_main", "OPENFAST_DEFAULT_AIR_DENSITY"]

OPENFAST_DEFAULT_AIR_DENSITY = 1.225
"""[kg/m^3] AeroDyn's AirDens = "default" takes the glue code's value: the .fst template's
AirDens 1.225 (OpenFAST docs, user/fast/input_file.rst, environmental conditions)."""


@dataclass(frozen=True)
class RotorAero:
    """Blade stations (from the blade root) with chord, twist and one polar each."""
    span_m: np.ndarray        # [m] from the blade root
    hub_radius_m: float
    tip_radius_m: float
    chord_m: np.ndarray
    twist_rad: np.ndarray
    polars: tuple            # per station, Polar
    air_density: float       # [kg/m^3]
    n_blades: int = 3
    source: str = ""

    @property
    def r_m(self) -> np.ndarray:
        """Station radius from the rotor axis [m]."""
        return self.hub_radius_m + self.span_m

    def coefficients(self, alpha_rad: np.ndarray):
        """Cl, Cd at angle of attack alpha_rad (..., n_station), linear in alpha (AeroDyn default)."""
        a = np.asarray(alpha_rad)
        a = (a + np.pi) % (2 * np.pi) - np.pi
        cl = np.empty_like(a)
        cd = np.empty_like(a)
        for k, p in enumerate(self.polars):
            cl[..., k] = np.interp(a[..., k], p.alpha_rad, p.cl)
            cd[..., k] = np.interp(a[..., k], p.alpha_rad, p.cd)
        return cl, cd


def find_aerodyn_main(folder: Path) -> Path:
    """The AeroDyn 15 main file in a deck folder (the one that names ADBlFile(1))."""
    found = find_decks(folder, lambda s: re.search(r"\bADBlFile\(1\)", s) and re.search(r"\bAFNames\b", s))
    if len(found) != 1:
        raise DeckError(folder, "AeroDyn main file", f"found {len(found)} in the deck folder, need exactly one")
    return found[0]


def _afnames(deck: _Deck) -> list[str]:
    n = deck.int("NumAFfiles", lo=1)
    i = deck.line_of("AFNames")
    names = []
    for j in range(i, i + n):
        if j >= len(deck.lines):
            raise DeckError(deck.path, "AFNames", f"lists {len(names)} of NumAFfiles = {n} files")
        names.append(deck.lines[j].split()[0].strip('"').strip("'"))
    return names


def _resolve_polar(deck: _Deck, name: str, root: Path) -> Path:
    p = deck.path.parent / name
    if p.is_file():
        return p
    base = Path(name).name.lower()
    for f in root.rglob("*"):
        if f.is_file() and f.name.lower() == base:
            return f
    raise DeckError(deck.path, "AFNames", f"names '{name}', which was not found under {root}")


def load_rotor_aero(deck_root: Path, hub_radius_m: float, tip_radius_m: float, main: Path | None = None) -> RotorAero:
    """The rotor of the AeroDyn main file `main`, or of the one found under deck_root."""
    main = main if main is not None else find_aerodyn_main(deck_root)
    return _load(str(main), str(deck_root), hub_radius_m, tip_radius_m)


@lru_cache(maxsize=8)
def _load(main: str, root: str, hub_radius_m: float, tip_radius_m: float) -> RotorAero:
    d = _Deck(main)
    rho = (OPENFAST_DEFAULT_AIR_DENSITY if d.string("AirDens").lower() == "default"
           else d.float("AirDens", lo=0, lo_open=True))
    blade_file = d.path.parent / d.string("ADBlFile(1)")
    if not blade_file.is_file():
        raise DeckError(d.path, "ADBlFile(1)", f"names '{blade_file}', which does not exist")
    blade = read_aerodyn_blade(blade_file)
    names = _afnames(d)
    polars_by_id = {}
    for afid in sorted(set(blade.airfoil_id.tolist())):
        if not 1 <= afid <= len(names):
            raise DeckError(blade.path, "BlAFID", f"value {afid} is outside 1..{len(names)}")
        polars_by_id[afid] = read_polar(_resolve_polar(d, names[afid - 1], Path(root)))
    polars = tuple(polars_by_id[i] for i in blade.airfoil_id)
    if blade.span_m[-1] > tip_radius_m - hub_radius_m + 1e-3:
        raise DeckError(blade.path, "BlSpn", f"last station {blade.span_m[-1]:g} m is beyond the blade "
                                             f"length {tip_radius_m - hub_radius_m:g} m")
    return RotorAero(blade.span_m, hub_radius_m, tip_radius_m, blade.chord_m, blade.twist_rad,
                     polars, rho, 3, str(main))
