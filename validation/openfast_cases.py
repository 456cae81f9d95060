"""A case for all three models: our loads and OpenFAST's input set made from the same wind.

Steady wind (ti = 0): our loads as any run's; OpenFAST's InflowWind gets the same power law.
Turbulent: the field is synthesized from the seed, written as the .bts OpenFAST reads
(openfast_model/wind.py), read back, and sampled by our loads as OpenFAST's blades sample it."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from turbine.loads import aero_for, make_loads
from turbine.turbulence import GRID_MARGIN, openfast_time_shift_s, synthesize_field

__all__ = ["WIND_FILE", "openfast_case", "case_field", "reference_options", "reference_turbine"]

WIND_FILE = "wind.bts"
"""The field's file name in an OpenFAST input set (beside the .fst)."""


def case_field(tb, o):
    """The field of a turbulent case, long enough for OpenFAST's advection (seconds past the end)."""
    aero = aero_for(tb)
    op = tb.operating
    shift = float(openfast_time_shift_s(GRID_MARGIN * aero.tip_radius_m, tb.deck.overhang_m, o.wind_m_s))
    return synthesize_field(o.wind_m_s, o.ti, o.duration_s + shift, o.seed, hub_height_m=op.hub_height_m,
                            rotor_radius_m=aero.tip_radius_m, shear_exponent=o.shear_exponent)


def openfast_case(tb, o, folder, preroll_s: float):
    """(case, loads, info, deck options) for RunOptions o; a turbulent field is written into
    `folder` as WIND_FILE (made if missing) and read back for our loads."""
    from openfast_model import deck_options_for
    from openfast_model.model import apex_height_m
    from openfast_model.wind import field_as_our_loads_read_it, write_openfast_field
    from validation.runs import build_case
    if o.ti <= 0:
        case, loads, info = build_case(tb, o)
        return case, loads, info, deck_options_for(case, o.wind_m_s, o.shear_exponent, preroll_s=preroll_s)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = write_openfast_field(case_field(tb, o), folder / WIND_FILE, preroll_s, apex_height_m(tb))
    ours = field_as_our_loads_read_it(path, preroll_s, tb.operating.hub_height_m)
    loads = make_loads(tb, o.wind_m_s, o.ti, o.seed, o.duration_s, o.dt_s, o.rpm, o.pitch_deg, field_=ours,
                       shear_exponent=o.shear_exponent, sampling="openfast")
    case, loads, info = build_case(tb, o, loads=loads)
    deck = replace(deck_options_for(case, o.wind_m_s, o.shear_exponent, bts=WIND_FILE, preroll_s=preroll_s))
    return case, loads, info, deck


def reference_options(name: str):
    """The RunOptions of a shipped OpenFAST case (openfast_model/reference.py)."""
    from openfast_model.reference import REFERENCE_CASES
    from turbine.errors import ModelInputError
    from validation.runs import RunOptions
    if name not in REFERENCE_CASES:
        raise ModelInputError(f"OpenFAST reference {name!r} is not one of {', '.join(REFERENCE_CASES)}")
    return RunOptions(**REFERENCE_CASES[name])


def reference_turbine(name: str, turbine):
    """The turbine our models run a shipped case on: with BeamDyn blades, the same deck with its
    BeamDyn blade (the packaged NREL 5 MW keeps it in beamdyn/)."""
    from openfast_model.reference import reference_blade
    if reference_blade(name) == "elastodyn":
        return turbine
    from turbine import load_turbine
    from turbine.definition import packaged_deck_dir
    return load_turbine(beamdyn=packaged_deck_dir() / "beamdyn" / "NRELOffshrBsline5MW_BeamDyn.dat")
