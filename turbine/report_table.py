"""The NREL report's distributed blade table (Table 2-1): the section data the ElastoDyn deck
lacks but a beam model needs — axial stiffness EAStff, torsional stiffness GJStff and the
sectional mass moments of inertia FlpIner, EdgIner.

Source: J. Jonkman et al., NREL/TP-500-38060 (2009), Table 2-1, p. 5 (text extracted in
turbine/data/nrel5mw/report_tables/, see REFERENCE_VALUES.md). The table's BMassDen is the
unscaled DOWEC mass; the deck raises it by AdjBlMs = 1.04536, and so do we for the inertias.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from .errors import DeckError

__all__ = ["ReportBladeTable", "read_report_blade_table"]


@dataclass(frozen=True)
class ReportBladeTable:
    span_fraction: np.ndarray     # BlFract [-]
    ea: np.ndarray                # EAStff [N]
    gj: np.ndarray                # GJStff [N m^2]
    flap_inertia: np.ndarray      # FlpIner [kg m] (unscaled)
    edge_inertia: np.ndarray      # EdgIner [kg m] (unscaled)
    mass_per_length: np.ndarray   # BMassDen [kg/m] (unscaled)
    flap_stiffness: np.ndarray    # FlpStff [N m^2]
    edge_stiffness: np.ndarray    # EdgStff [N m^2]


def _default_path() -> Path:
    return Path(str(resources.files("turbine") / "data" / "nrel5mw" / "report_tables"
                    / "Jonkman2009_NREL-TP-500-38060_tables.txt"))


@lru_cache(maxsize=2)
def read_report_blade_table(path: str | None = None) -> ReportBladeTable:
    p = Path(path) if path else _default_path()
    lines = p.read_text().splitlines()
    try:
        i = next(k for k, line in enumerate(lines) if "Table 2-1. Distributed Blade Structural Properties" in line)
    except StopIteration:
        raise DeckError(p, "Table 2-1", "not found") from None
    head = lines[i + 1].split()
    rows = []
    num = re.compile(r"^-?\d")
    for line in lines[i + 3:]:
        f = line.split()
        if not f or not num.match(f[0]):
            break
        rows.append([float(x) for x in f])
    a = np.array(rows)
    col = {name: a[:, k] for k, name in enumerate(head)}
    need = ("BlFract", "EAStff", "GJStff", "FlpIner", "EdgIner", "BMassDen", "FlpStff", "EdgStff")
    for n in need:
        if n not in col:
            raise DeckError(p, n, "column missing in Table 2-1")
    return ReportBladeTable(col["BlFract"], col["EAStff"], col["GJStff"], col["FlpIner"], col["EdgIner"],
                            col["BMassDen"], col["FlpStff"], col["EdgStff"])
