"""The OpenFAST main input file (.fst): which ElastoDyn, AeroDyn and BeamDyn decks a turbine uses.

Only the file names are read (EDFile, AeroFile, BDBldFile(1), CompElast); paths are relative to
the .fst, as OpenFAST takes them. A BeamDyn blade named by the .fst is the blade of both models
whenever the file exists (the order of preference: BeamDyn when the turbine has one), also with
CompElast = 1, where OpenFAST itself would run the ElastoDyn blade (the IEA 15 MW's own .fst files
are such): load_turbine says so on stderr, and `--beamdyn none` keeps the ElastoDyn blade. With
CompElast = 2 the file must exist.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .deck import _Deck, _resolve
from .errors import DeckError

__all__ = ["FastMain", "read_fst"]

_UNUSED = {"", "unused", "none"}


@dataclass(frozen=True)
class FastMain:
    path: Path
    elastodyn: Path
    aerodyn: Path | None      # None when CompAero = 0 or the name is "unused"
    beamdyn: Path | None      # BDBldFile(1), when it names an existing file
    comp_elast: int


def _optional(d: _Deck, label: str, required: bool) -> Path | None:
    """The file a label names; a required one through the deck reader's own _resolve (which
    names the field when it is missing or absent), an optional one None when unused or absent."""
    if required:
        if d.has(label) and d.string(label).lower() in _UNUSED:
            raise DeckError(d.path, label, f"is '{d.string(label)}', but the deck needs it")
        return _resolve(d, label)
    if not d.has(label) or d.string(label).lower() in _UNUSED:
        return None
    p = (d.path.parent / d.string(label)).resolve()
    return p if p.is_file() else None


def read_fst(path) -> FastMain:
    d = _Deck(path)
    comp_elast = d.int("CompElast", lo=1)
    if comp_elast > 3:
        raise DeckError(d.path, "CompElast", f"value {comp_elast} is not 1 (ElastoDyn), 2 (BeamDyn) or 3")
    comp_aero = d.int("CompAero", lo=0) if d.has("CompAero") else 2
    return FastMain(d.path, _resolve(d, "EDFile"), _optional(d, "AeroFile", comp_aero == 2),
                    _optional(d, "BDBldFile(1)", comp_elast == 2), comp_elast)
