"""The OpenFAST results shipped with the package: which cases, and reading one back.

Each case is a set of `ccatmd simulate` options; `scripts/openfast_references.py` writes its
input set with `ccatmd openfast write`, runs OpenFAST v5.0.0 on it and keeps the output file
(the channels of channels.py only, at REFERENCE_OUTPUT_DT_S) with the options beside it, in
openfast_model/reference_data/ (its README says which OpenFAST, built how, run how)."""
from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from turbine.errors import ModelInputError

from .outputs import read_channels, result_from_outputs

__all__ = ["REFERENCE_CASES", "SETTLE_S", "REFERENCE_OUTPUT_DT_S", "reference_blade", "reference_data_dir",
           "load_reference", "available_references", "LINEARIZATION_CASE", "LINEARIZATION_AERO",
           "linearization_dir", "load_linearization"]

REFERENCE_OUTPUT_DT_S = 0.02
"""[s] output step of the shipped files: 25 Hz Nyquist, 20 samples per period of the 3P and
edgewise frequencies the checks look at (0.6, 1.1 Hz); half the size of the case's 0.01 s."""

REFERENCE_CASES = {
    "steady_none": dict(device="none", wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=90.0, aero="two-way"),
    "steady_tmd": dict(device="tmd", wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=90.0, aero="two-way"),
    "turbulent_none": dict(device="none", wind_m_s=12.0, ti=0.1, seed=1, pitch_deg=0.0, duration_s=600.0,
                           aero="two-way"),
    "turbulent_tmd": dict(device="tmd", wind_m_s=12.0, ti=0.1, seed=1, pitch_deg=0.0, duration_s=600.0,
                          aero="two-way"),
    "beamdyn_steady_none": dict(device="none", wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=90.0,
                                aero="two-way"),
    "beamdyn_turbulent_none": dict(device="none", wind_m_s=12.0, ti=0.1, seed=1, pitch_deg=0.0, duration_s=600.0,
                                   aero="two-way"),
}
"""name -> RunOptions fields (the rest default: 12.1 rpm, shear 0.2, seed 1, dt 0.01 s). Our
models run them with two-way aerodynamics, the closest to AeroDyn's coupled BEM."""

SETTLE_S = {name: 30.0 for name in REFERENCE_CASES}
"""[s] the start of each record the statistics skip: our reduced model starts from its static
equilibrium, not from the periodic steady state; the in-plane mode's transient (two-way
damping about 2 %, 1/(zeta omega) = 7 s) is below 2 % of its start after 30 s."""


def reference_blade(name: str) -> str:
    """'beamdyn' for the cases run with the turbine's BeamDyn blades (OpenFAST and ours), else
    'elastodyn' (OpenFAST's ElastoDyn blade; ours as the turbine has it)."""
    return "beamdyn" if name.startswith("beamdyn_") else "elastodyn"


def reference_data_dir() -> Path:
    return Path(str(resources.files("openfast_model") / "reference_data"))


def available_references(folder: Path | None = None) -> list[str]:
    folder = Path(folder) if folder else reference_data_dir()
    return [n for n in REFERENCE_CASES if (folder / f"{n}.outb").is_file() and (folder / f"{n}.json").is_file()]


def load_reference(name: str, folder: Path | None = None, turbine_name: str | None = None):
    """The shipped OpenFAST result of case `name` (SimulationResult, model 'openfast')."""
    folder = Path(folder) if folder else reference_data_dir()
    rec_path = folder / f"{name}.json"
    if not rec_path.is_file():
        raise ModelInputError(f"no OpenFAST reference {name!r} in {folder}")
    rec = json.loads(rec_path.read_text())
    if turbine_name is not None and rec.get("turbine") != turbine_name:
        raise ModelInputError(f"{rec_path}: the OpenFAST reference is of turbine {rec.get('turbine')!r}, "
                              f"not {turbine_name!r}")
    if rec.get("options") != REFERENCE_CASES.get(name):
        raise ModelInputError(f"{rec_path}: made for options {rec.get('options')}, the case is now "
                              f"{REFERENCE_CASES.get(name)}; regenerate with scripts/openfast_references.py")

    out = folder / f"{name}.outb"
    return result_from_outputs(read_channels(out), rec["has_dampers"], rec["preroll_s"],
                               params=dict(device=rec["device"], rpm=rec["rpm"], aero="openfast"),
                               meta=dict(openfast=rec["openfast"], reference=name, preroll_s=rec["preroll_s"]),
                               source=str(out))


LINEARIZATION_CASE = dict(device="none", wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=10.0, aero="two-way",
                          shear_exponent=0.0)
"""The case OpenFAST linearizes (openfast_model/linearization.py): 12 m/s steady and uniform (the
steady state of `ccatmd frequencies --wind`, validation/damping.py: an axisymmetric rotor's
collective modes), pitch 0, 12.1 rpm, ElastoDyn blades; the record length plays no part."""

LINEARIZATION_AERO = ("frozen", "quasi-steady", "none")
"""AeroDyn in the shipped linearizations: induction frozen, quasi-steady BEM, no aerodynamics."""


def linearization_dir(aero: str, folder: Path | None = None) -> Path:
    return (Path(folder) if folder else reference_data_dir()) / f"linearization_{aero}"


def load_linearization(aero: str, folder: Path | None = None) -> dict:
    """The shipped OpenFAST linearization with AeroDyn `aero` in multi-blade coordinates
    (linearized_modes, plus 'named': named_modes, and 'record': how it was made)."""
    from .linearization import linearized_modes, named_modes, read_linearizations
    if aero not in LINEARIZATION_AERO:
        raise ModelInputError(f"OpenFAST linearization {aero!r} is not one of {', '.join(LINEARIZATION_AERO)}")
    where = linearization_dir(aero, folder)
    rec_path = where / "linearization.json"
    if not rec_path.is_file():
        raise ModelInputError(f"no OpenFAST linearization {aero!r} in {where}")
    rec = json.loads(rec_path.read_text())
    if rec.get("options") != LINEARIZATION_CASE or rec.get("lin_aero") != aero:
        raise ModelInputError(f"{rec_path}: made for {rec.get('options')} ({rec.get('lin_aero')}), the case is now "
                              f"{LINEARIZATION_CASE} ({aero}); regenerate with scripts/openfast_references.py")
    out = linearized_modes(read_linearizations(where, rec["root"]))
    return dict(out, named=named_modes(out["modes"]), record=rec)
