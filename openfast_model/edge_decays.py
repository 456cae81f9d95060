"""OpenFAST's free decays of the collective edge mode (reference_data/edge_decays.json, made by
scripts/openfast_edge_decay.py; docs/openfast.md "Free decays"): ElastoDyn and BeamDyn blades
on the linearization's case, kicked by a collective pitch step of a few tenths of a degree.

The damping is linear in the step, so its value at pitch 0 is the straight line's intercept.
AeroDyn's time domain has the quasi-steady BEM only; the frozen induction of our two-way loads
is reached through ElastoDyn's two linearizations (frozen and quasi-steady), by their
difference or their ratio: the two ends of the estimate."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from turbine.errors import ModelInputError

from .reference import load_linearization, reference_data_dir

__all__ = ["EDGE_DECAY_FILE", "BEAMDYN_LINEARIZATION_FILE", "load_edge_decays", "damping_at_zero_pitch",
           "frozen_edge_damping", "load_beamdyn_linearization"]

EDGE_DECAY_FILE = "edge_decays.json"
BEAMDYN_LINEARIZATION_FILE = "beamdyn_linearization.json"
"""OpenFAST's linearization with BeamDyn blades on the same case (scripts/openfast_beamdyn_linearization.py):
the frozen induction measured directly, its BeamDyn Jacobians taken to the turning frame first."""


def load_edge_decays(folder: Path | None = None) -> dict:
    """The shipped record: {'made_by', 'openfast', 'case', 'runs': [{blade, step_deg, rate_deg_s,
    shear_scale, frequency_hz, damping_ratio, wall_s}]}."""
    path = (Path(folder) if folder else reference_data_dir()) / EDGE_DECAY_FILE
    if not path.is_file():
        raise ModelInputError(f"no OpenFAST edge decays in {path.parent}")
    return json.loads(path.read_text())


def load_beamdyn_linearization(folder: Path | None = None) -> dict:
    """{'runs': {'frozen'|'quasi-steady'|'none': {'corrected'|'as_written': {'edge': {frequency_hz,
    damping_ratio, ...}, 'tower_modes_hz', 'spread', 'azimuths'}}}, 'case', 'made_by', ...}."""
    path = (Path(folder) if folder else reference_data_dir()) / BEAMDYN_LINEARIZATION_FILE
    if not path.is_file():
        raise ModelInputError(f"no OpenFAST BeamDyn linearization in {path.parent}")
    return json.loads(path.read_text())


def damping_at_zero_pitch(record: dict, blade: str, shear_scale: float = 1.0) -> float:
    """The blade's edge damping ratio at pitch step 0: the intercept of the line through its
    decays (at least two steps)."""
    runs = [r for r in record["runs"] if r["blade"] == blade and r["shear_scale"] == shear_scale]
    if len(runs) < 2:
        raise ModelInputError(f"edge decays: {len(runs)} run(s) for blade {blade!r}, shear x {shear_scale:g}")
    step = np.array([r["step_deg"] for r in runs])
    zeta = np.array([r["damping_ratio"] for r in runs])
    return float(np.polyfit(step, zeta, 1)[1])


def frozen_edge_damping(record: dict, blade: str = "beamdyn") -> tuple[float, float]:
    """(low, high) estimate of the blade's edge damping with the induction frozen: its
    quasi-steady value at pitch 0 less ElastoDyn's linearized frozen-to-quasi-steady
    difference, and scaled by their ratio."""
    qs = damping_at_zero_pitch(record, blade)
    lin_frozen = load_linearization("frozen")["named"]["edge"]["damping_ratio"]
    lin_qs = load_linearization("quasi-steady")["named"]["edge"]["damping_ratio"]
    a, b = qs - (lin_qs - lin_frozen), qs * lin_frozen / lin_qs
    return min(a, b), max(a, b)
