"""Read OpenFAST decks (ElastoDyn main, blade and tower files; AeroDyn 15 blade file; airfoil polars).

Why a reader of our own and not ``openfast_io``: openfast_io 5.0 reads these files by line
position. The NREL 5-MW ElastoDyn blade file has six columns (with ``PitchAxis``), and
openfast_io then stores PitchAxis as ``StrcTwst`` and the twist as ``BMassDen`` without any
error (checked on the packaged deck). A missing line also comes back as an IndexError with no
file or field named. This reader finds every scalar by its label and every table column by
its header name, so it reads both the five- and six-column blade tables, and a missing or bad
field raises :class:`DeckError` naming the file and the field.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import DeckError

__all__ = [
    "ElastoDynMain", "ElastoDynBlade", "ElastoDynTower", "AeroDynBlade", "Polar",
    "read_elastodyn_main", "read_elastodyn_blade", "read_elastodyn_tower",
    "read_aerodyn_blade", "read_polar", "find_elastodyn_main", "find_decks",
]

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"
_LABEL_LINE = re.compile(r"^\s*(\S+)\s+([A-Za-z][A-Za-z0-9_]*(?:\(\d+\))?)(?:\s|$)")


class _Deck:
    """A text deck as lines, with lookups by label and by table header."""

    def __init__(self, path):
        self.path = Path(path)
        try:
            self.lines = self.path.read_text(errors="replace").splitlines()
        except OSError as e:
            raise DeckError(self.path, "<file>", f"cannot be read ({e.strerror})") from None
        self._labels = {}
        for i, line in enumerate(self.lines):
            m = _LABEL_LINE.match(line)
            if m:
                self._labels.setdefault(m.group(2).lower(), (m.group(1), i))

    def _key(self, label: str) -> str:
        """The label as this deck spells it: 'BldFile(1)' is also found as 'BldFile1' (the IEA
        15 MW decks and newer OpenFAST versions drop the parentheses)."""
        k = label.lower()
        if k not in self._labels:
            m = re.fullmatch(r"(.+)\((\d+)\)", k)
            if m and m.group(1) + m.group(2) in self._labels:
                return m.group(1) + m.group(2)
        return k

    def has(self, label: str) -> bool:
        return self._key(label) in self._labels

    def raw(self, label: str) -> str:
        try:
            return self._labels[self._key(label)][0]
        except KeyError:
            raise DeckError(self.path, label, "missing") from None

    def float(self, label: str, lo=None, hi=None, lo_open=False) -> float:
        raw = self.raw(label)
        try:
            v = float(raw.replace("d", "e").replace("D", "E"))
        except ValueError:
            raise DeckError(self.path, label, f"'{raw}' is not a number") from None
        if not math.isfinite(v):
            raise DeckError(self.path, label, f"value {raw} is not finite")
        if lo is not None and (v <= lo if lo_open else v < lo):
            raise DeckError(self.path, label, f"value {v:g} must be {'>' if lo_open else '>='} {lo:g}")
        if hi is not None and v > hi:
            raise DeckError(self.path, label, f"value {v:g} must be <= {hi:g}")
        return v

    def int(self, label: str, lo=None) -> int:
        v = self.float(label, lo=lo)
        if v != int(v):
            raise DeckError(self.path, label, f"value {v:g} must be an integer")
        return int(v)

    def string(self, label: str) -> str:
        return self.raw(label).strip('"').strip("'")

    def line_of(self, label: str) -> int:
        self.raw(label)
        return self._labels[self._key(label)][1]

    def table(self, first_column: str, n_rows: int, start: int = 0, units_line: bool = True
              ) -> dict[str, np.ndarray]:
        """The table whose header line starts with ``first_column``, read by column names."""
        for i in range(start, len(self.lines)):
            head = self.lines[i].split()
            if head and head[0].lower() == first_column.lower():
                break
        else:
            raise DeckError(self.path, first_column, "table header missing")
        names = head
        body = i + (2 if units_line else 1)
        rows = []
        for k in range(n_rows):
            j = body + k
            if j >= len(self.lines):
                raise DeckError(self.path, first_column,
                                f"table truncated: {k} of {n_rows} rows found")
            fields = self.lines[j].split()
            try:
                vals = [float(x.replace("d", "e").replace("D", "E")) for x in fields[:len(names)]]
            except ValueError:
                raise DeckError(self.path, first_column,
                                f"row {k + 1} (line {j + 1}) is not numeric: {self.lines[j].strip()!r}"
                                ) from None
            if len(vals) < len(names):
                raise DeckError(self.path, first_column,
                                f"row {k + 1} (line {j + 1}) has {len(vals)} of {len(names)} columns")
            rows.append(vals)
        arr = np.array(rows, dtype=float).reshape(n_rows, len(names))
        cols = {}
        for c, name in enumerate(names):
            col = arr[:, c]
            if not np.all(np.isfinite(col)):
                raise DeckError(self.path, name, "table column holds NaN or Inf")
            cols[name] = col
        return cols

    def column(self, cols: dict, name: str, positive: bool = False) -> np.ndarray:
        if name not in cols:
            raise DeckError(self.path, name, f"table column missing (columns: {', '.join(cols)})")
        col = cols[name]
        if positive and np.any(col <= 0):
            raise DeckError(self.path, name, f"must be > 0 at every station (min {col.min():g})")
        return col

    def polynomial(self, prefix: str) -> np.ndarray:
        """Mode-shape coefficients of x^2..x^6 (labels PREFIX(2)..PREFIX(6))."""
        return np.array([self.float(f"{prefix}({k})") for k in range(2, 7)])


@dataclass(frozen=True)
class ElastoDynBlade:
    """Distributed blade properties of an ElastoDyn blade file (mass already scaled by AdjBlMs)."""
    path: Path
    span_fraction: np.ndarray        # [-] BlFract
    structural_twist_rad: np.ndarray  # [rad] StrcTwst
    mass_per_length: np.ndarray      # [kg/m] BMassDen x AdjBlMs
    flap_stiffness: np.ndarray       # [N m^2] FlpStff x AdjFlSt (principal axis)
    edge_stiffness: np.ndarray       # [N m^2] EdgStff x AdjEdSt (principal axis)
    flap_damping_ratio: float        # [-] BldFlDmp(1) / 100
    edge_damping_ratio: float        # [-] BldEdDmp(1) / 100
    adj_mass: float                  # [-] AdjBlMs as read
    flap1_shape: np.ndarray          # coefficients of x^2..x^6, BldFl1Sh
    flap2_shape: np.ndarray          # BldFl2Sh
    edge1_shape: np.ndarray          # BldEdgSh


@dataclass(frozen=True)
class ElastoDynTower:
    """Distributed tower properties of an ElastoDyn tower file."""
    path: Path
    height_fraction: np.ndarray      # [-] HtFract
    mass_per_length: np.ndarray      # [kg/m] TMassDen x AdjTwMa
    fa_stiffness: np.ndarray         # [N m^2] TwFAStif x AdjFASt
    ss_stiffness: np.ndarray         # [N m^2] TwSSStif x AdjSSSt
    fa_damping_ratio: float          # [-] TwrFADmp(1) / 100
    ss_damping_ratio: float          # [-] TwrSSDmp(1) / 100
    fa1_shape: np.ndarray            # TwFAM1Sh(2..6)
    ss1_shape: np.ndarray            # TwSSM1Sh(2..6)


@dataclass(frozen=True)
class ElastoDynMain:
    """The scalars of an ElastoDyn main file this project uses, and its blade and tower files."""
    path: Path
    num_blades: int
    tip_radius_m: float
    hub_radius_m: float
    precone_deg: float
    shaft_tilt_deg: float
    overhang_m: float
    tower_height_m: float
    twr2shft_m: float
    hub_mass_kg: float
    nacelle_mass_kg: float
    rotor_speed_rpm: float
    blades: tuple[ElastoDynBlade, ...]
    tower: ElastoDynTower
    hub_inertia_kg_m2: float = 0.0
    tower_base_height_m: float = 0.0


def _resolve(deck: _Deck, label: str) -> Path:
    name = deck.string(label)
    p = (deck.path.parent / name).resolve()
    if not p.is_file():
        raise DeckError(deck.path, label, f"names '{name}', which does not exist (looked at {p})")
    return p


def read_elastodyn_blade(path) -> ElastoDynBlade:
    d = _Deck(path)
    n = d.int("NBlInpSt", lo=2)
    cols = d.table("BlFract", n)
    adj_m = d.float("AdjBlMs", lo=0, lo_open=True)
    frac = d.column(cols, "BlFract")
    if abs(frac[0]) > 1e-9 or abs(frac[-1] - 1) > 1e-9 or np.any(np.diff(frac) <= 0):
        raise DeckError(d.path, "BlFract", "must rise strictly from 0 to 1")
    return ElastoDynBlade(
        path=d.path,
        span_fraction=frac,
        structural_twist_rad=np.radians(d.column(cols, "StrcTwst")),
        mass_per_length=adj_m * d.column(cols, "BMassDen", positive=True),
        flap_stiffness=d.float("AdjFlSt", lo=0, lo_open=True) * d.column(cols, "FlpStff", positive=True),
        edge_stiffness=d.float("AdjEdSt", lo=0, lo_open=True) * d.column(cols, "EdgStff", positive=True),
        flap_damping_ratio=d.float("BldFlDmp(1)", lo=0, hi=100) / 100,
        edge_damping_ratio=d.float("BldEdDmp(1)", lo=0, hi=100) / 100,
        adj_mass=adj_m,
        flap1_shape=d.polynomial("BldFl1Sh"),
        flap2_shape=d.polynomial("BldFl2Sh"),
        edge1_shape=d.polynomial("BldEdgSh"),
    )


def read_elastodyn_tower(path) -> ElastoDynTower:
    d = _Deck(path)
    n = d.int("NTwInpSt", lo=2)
    cols = d.table("HtFract", n)
    frac = d.column(cols, "HtFract")
    if abs(frac[0]) > 1e-9 or abs(frac[-1] - 1) > 1e-9 or np.any(np.diff(frac) <= 0):
        raise DeckError(d.path, "HtFract", "must rise strictly from 0 to 1")
    return ElastoDynTower(
        path=d.path,
        height_fraction=frac,
        mass_per_length=d.float("AdjTwMa", lo=0, lo_open=True) * d.column(cols, "TMassDen", positive=True),
        fa_stiffness=d.float("AdjFASt", lo=0, lo_open=True) * d.column(cols, "TwFAStif", positive=True),
        ss_stiffness=d.float("AdjSSSt", lo=0, lo_open=True) * d.column(cols, "TwSSStif", positive=True),
        fa_damping_ratio=d.float("TwrFADmp(1)", lo=0, hi=100) / 100,
        ss_damping_ratio=d.float("TwrSSDmp(1)", lo=0, hi=100) / 100,
        fa1_shape=d.polynomial("TwFAM1Sh"),
        ss1_shape=d.polynomial("TwSSM1Sh"),
    )


def read_elastodyn_main(path) -> ElastoDynMain:
    d = _Deck(path)
    nb = d.int("NumBl", lo=1)
    if nb != 3:
        raise DeckError(d.path, "NumBl", f"value {nb} is not supported (the models are three-bladed)")
    blade_files = [_resolve(d, f"BldFile({k})") for k in range(1, nb + 1)]
    cache = {}
    blades = tuple(cache.setdefault(p, read_elastodyn_blade(p)) for p in blade_files)
    tip = d.float("TipRad", lo=0, lo_open=True)
    hub = d.float("HubRad", lo=0)
    if hub >= tip:
        raise DeckError(d.path, "HubRad", f"value {hub:g} must be below TipRad = {tip:g}")
    return ElastoDynMain(
        path=d.path, num_blades=nb, tip_radius_m=tip, hub_radius_m=hub,
        precone_deg=d.float("PreCone(1)"), shaft_tilt_deg=d.float("ShftTilt"),
        overhang_m=d.float("OverHang"), tower_height_m=d.float("TowerHt", lo=0, lo_open=True),
        twr2shft_m=d.float("Twr2Shft"), hub_mass_kg=d.float("HubMass", lo=0),
        nacelle_mass_kg=d.float("NacMass", lo=0), rotor_speed_rpm=d.float("RotSpeed"),
        blades=blades, tower=read_elastodyn_tower(_resolve(d, "TwrFile")),
        hub_inertia_kg_m2=d.float("HubIner", lo=0),
        tower_base_height_m=d.float("TowerBsHt") if d.has("TowerBsHt") else 0.0,
    )


def find_decks(folder, is_it, recursive: bool = True) -> list[Path]:
    """The .dat files under folder (or in it, recursive=False) whose text is_it(text) accepts."""
    found = []
    for f in sorted(Path(folder).rglob("*.dat") if recursive else Path(folder).glob("*.dat")):
        try:
            text = f.read_text(errors="replace")
        except OSError:
            continue
        if is_it(text):
            found.append(f)
    return found


def find_elastodyn_main(path) -> Path:
    """An ElastoDyn main file given itself or a folder holding exactly one."""
    p = Path(path)
    if p.is_file():
        return p
    if not p.is_dir():
        raise DeckError(p, "--turbine", "is neither a file nor a folder")
    found = find_decks(p, lambda s: "ELASTODYN" in s[:4000].upper() and re.search(r"\bBldFile\(?1\)?\s", s))
    if len(found) != 1:
        raise DeckError(p, "--turbine", f"holds {len(found)} ElastoDyn main files, need exactly one"
                        + (f": {', '.join(map(str, found))}" if found else ""))
    return found[0]


@dataclass(frozen=True)
class AeroDynBlade:
    """AeroDyn 15 blade definition: stations from the blade root."""
    path: Path
    span_m: np.ndarray     # [m] BlSpn from the root
    twist_rad: np.ndarray  # [rad] BlTwist
    chord_m: np.ndarray    # [m] BlChord
    airfoil_id: np.ndarray  # [-] BlAFID, 1-based


def read_aerodyn_blade(path) -> AeroDynBlade:
    d = _Deck(path)
    n = d.int("NumBlNds", lo=2)
    cols = d.table("BlSpn", n)
    span = d.column(cols, "BlSpn")
    if np.any(np.diff(span) <= 0):
        raise DeckError(d.path, "BlSpn", "must rise strictly")
    return AeroDynBlade(path=d.path, span_m=span,
                        twist_rad=np.radians(d.column(cols, "BlTwist")),
                        chord_m=d.column(cols, "BlChord", positive=True),
                        airfoil_id=d.column(cols, "BlAFID").astype(int))


@dataclass(frozen=True)
class Polar:
    """One airfoil table: lift and drag coefficients vs angle of attack."""
    path: Path
    alpha_rad: np.ndarray
    cl: np.ndarray
    cd: np.ndarray


def read_polar(path) -> Polar:
    d = _Deck(path)
    n = d.int("NumAlf", lo=1)
    start = d.line_of("NumAlf") + 1
    rows = []
    j = start
    while len(rows) < n:
        if j >= len(d.lines):
            raise DeckError(d.path, "NumAlf", f"table truncated: {len(rows)} of {n} rows found")
        s = d.lines[j].strip()
        j += 1
        if not s or s.startswith("!"):
            continue
        f = s.split()
        try:
            rows.append([float(x) for x in f[:3]])
        except ValueError:
            raise DeckError(d.path, "NumAlf", f"table row at line {j} is not numeric: {s!r}") from None
        if len(rows[-1]) < 3:
            raise DeckError(d.path, "NumAlf", f"table row at line {j} has fewer than 3 columns")
    a = np.array(rows)
    if not np.all(np.isfinite(a)):
        raise DeckError(d.path, "Cl/Cd", "polar table holds NaN or Inf")
    if n > 1 and np.any(np.diff(a[:, 0]) <= 0):
        raise DeckError(d.path, "Alpha", "angles of attack must rise strictly")
    return Polar(path=d.path, alpha_rad=np.radians(a[:, 0]), cl=a[:, 1], cd=a[:, 2])
