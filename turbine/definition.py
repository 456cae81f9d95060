"""The turbine definition both models start from: decks in, typed and derived properties out."""
from __future__ import annotations

import sys
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from .blade import BladeModalProperties, BladeSections, blade_modal_properties, blade_sections
from .beamdyn import beamdyn_blade_sections, find_beamdyn_main, read_beamdyn
from .deck import ElastoDynMain, find_elastodyn_main, read_elastodyn_main
from .errors import DeckError
from .fst import read_fst
from .modeshapes import mode_shapes
from .operating import OperatingData, operating_data
from .tower import NacelleTower, nacelle_tower

__all__ = ["Turbine", "load_turbine", "packaged_deck_dir", "packaged_turbines"]


def packaged_deck_dir() -> Path:
    """Folder of the packaged NREL 5-MW OpenFAST decks (turbine/data/nrel5mw)."""
    return Path(str(resources.files("turbine") / "data" / "nrel5mw"))


@dataclass(frozen=True)
class Turbine:
    """An NREL-style three-bladed turbine, read from an OpenFAST ElastoDyn deck."""
    deck: ElastoDynMain
    sections: BladeSections
    blade: BladeModalProperties
    nacelle: NacelleTower
    mode_shape_source: str
    beamdyn: object | None = None     # turbine.beamdyn.BeamDynBlade, when the turbine has one
    operating: OperatingData | None = None   # rated speed, hub height, pitch schedule... (turbine/operating.py)
    aerodyn_main: str = ""            # the AeroDyn main file an .fst names; default: found in the deck folder

    def blade_description(self) -> dict:
        """The blade the reduced model carries (the multibody's default is the same deck's)."""
        return {"sections": self.sections.source, "mode_shapes": [self.blade.phi_in.name, self.blade.phi_out.name]}

    @property
    def blade_length_m(self) -> float:
        return self.deck.tip_radius_m - self.deck.hub_radius_m

    @property
    def hub_radius_m(self) -> float:
        return self.deck.hub_radius_m

    @property
    def name(self) -> str:
        return self.deck.path.stem


def packaged_turbines() -> dict:
    """Names accepted by --turbine for the packaged decks."""
    root = Path(str(resources.files("turbine") / "data"))
    return {"nrel5mw": root / "nrel5mw", "iea15mw": root / "iea15mw"}


def load_turbine(path=None, mode_shape_source: str = "auto",
                 tower_ss_hz: float | None = None,
                 tower_fa_hz: float | None = None, beamdyn=None) -> Turbine:
    """Read a deck (an OpenFAST .fst, an ElastoDyn main file, or a folder holding one .fst or one
    ElastoDyn main file; default the packaged NREL 5 MW).
    mode_shape_source: 'paper' (Eq. 49, fitted to the NREL 5 MW blade), 'elastodyn' (the deck's
    polynomials), 'computed' (the first modes of the deck's own sections, turbine/blade_modes.py)
    or 'auto': the paper's for the NREL 5 MW, computed for any other turbine (a deck's polynomials
    can be off its own sections: the IEA 15 MW's edgewise one by +1.6 % in Rayleigh frequency).
    beamdyn: a BeamDyn main file for the blade's sections, in both models ("" for none); default:
    the one an .fst names (BDBldFile(1)), else one beside the ElastoDyn main file, if any (the
    packaged NREL 5 MW keeps its BeamDyn deck apart, in beamdyn/, so that its blade has the
    ElastoDyn masses of the paper's model; pass it to use it)."""
    if isinstance(path, str) and path.lower() in packaged_turbines():
        path = packaged_turbines()[path.lower()]
    path = Path(path) if path is not None else packaged_deck_dir()
    fst = _fst_of(path)
    main = fst.elastodyn if fst else find_elastodyn_main(path)
    if beamdyn is not None:
        beamdyn = str(Path(beamdyn).resolve()) if str(beamdyn) else ""      # "": the ElastoDyn blade
    elif fst:
        beamdyn = str(fst.beamdyn) if fst.beamdyn else ""
        if beamdyn and fst.comp_elast == 1:
            print(f"ccatmd: note: {fst.path.name} runs ElastoDyn's blade (CompElast = 1) but names the BeamDyn "
                  f"blade {fst.beamdyn.name}: both models carry the BeamDyn blade (--beamdyn none: ElastoDyn's)",
                  file=sys.stderr)
    else:
        found = find_beamdyn_main(Path(main).parent)
        beamdyn = str(found) if found is not None else ""
    aerodyn = str(fst.aerodyn) if fst and fst.aerodyn else ""
    return _load(str(Path(main).resolve()), mode_shape_source, tower_ss_hz, tower_fa_hz, beamdyn, aerodyn)


def _fst_of(path: Path):
    """The OpenFAST main file given as the path, or the one .fst in a folder; else None."""
    if path.is_file():
        return read_fst(path) if path.suffix.lower() == ".fst" else None
    found = sorted(path.glob("*.fst")) if path.is_dir() else []
    if len(found) > 1:
        raise DeckError(path, "--turbine", f"holds {len(found)} OpenFAST .fst files, need at most one: "
                        + ", ".join(f.name for f in found))
    return read_fst(found[0]) if found else None


@lru_cache(maxsize=16)
def _load(main: str, mode_shape_source: str, tower_ss_hz: float | None, tower_fa_hz: float | None,
          beamdyn: str = "", aerodyn: str = "") -> Turbine:
    deck = read_elastodyn_main(main)
    op = operating_data(deck)
    if mode_shape_source == "auto":
        mode_shape_source = "paper" if op.name == "NREL 5 MW" else "computed"
    tower_ss_hz = op.tower_side_side_hz if tower_ss_hz is None else tower_ss_hz
    tower_fa_hz = op.tower_fore_aft_hz if tower_fa_hz is None else tower_fa_hz
    b0 = deck.blades[0]
    for k, b in enumerate(deck.blades[1:], start=2):
        if not (np.array_equal(b.mass_per_length, b0.mass_per_length)
                and np.array_equal(b.edge_stiffness, b0.edge_stiffness)
                and np.array_equal(b.flap_stiffness, b0.flap_stiffness)):
            raise DeckError(deck.path, f"BldFile({k})",
                            "blades differ; the reduced model needs three identical blades")
    length = deck.tip_radius_m - deck.hub_radius_m
    bd = read_beamdyn(beamdyn) if beamdyn else None
    # one blade for both models: the BeamDyn deck's when the turbine has one (the multibody's
    # default sections, multibody_model/sections.py), else the ElastoDyn blade's
    sec = (beamdyn_blade_sections(bd, length, deck.hub_radius_m) if bd is not None
           else blade_sections(b0, length, deck.hub_radius_m))
    phi_in, phi_out = mode_shapes(mode_shape_source, length, b0, sec)
    blade = blade_modal_properties(sec, phi_in, phi_out, b0.edge_damping_ratio, b0.flap_damping_ratio)
    if bd is not None:
        # BeamDyn's damping is stiffness proportional, mu K: zeta = mu omega / 2 at the blade's own
        # frequency (mu[3] bending about x_l, edgewise; mu[4] about y_l, flapwise)
        zeta = {d: float(bd.mu[i]) * np.pi * blade.nonrotating_frequency_hz(d) for d, i in (("in", 3), ("out", 4))}
        blade = blade_modal_properties(sec, phi_in, phi_out, zeta["in"], zeta["out"])
    tw = deck.tower
    nac = nacelle_tower(tw, deck.tower_height_m - deck.tower_base_height_m, deck.hub_mass_kg, deck.nacelle_mass_kg, blade,
                        tower_ss_hz, tower_fa_hz, 0.5 * (tw.fa_damping_ratio + tw.ss_damping_ratio))
    return Turbine(deck, sec, blade, nac, mode_shape_source, bd, op, aerodyn)
