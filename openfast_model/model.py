"""OpenFAST as a model: a case in, the common result out (validation treats it as any model).

With an executable the case is written (decks.py), run (runner.py) and read back (outputs.py);
without one, a result shipped with the package for the same inputs is read instead
(reference.py), and a case with none is refused with exit 2."""
from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

from .decks import OpenFASTDeckOptions, write_decks
from .outputs import read_channels, result_from_outputs

__all__ = ["OpenFASTOptions", "simulate", "deck_options_for", "apex_height_m"]


@dataclass(frozen=True)
class OpenFASTOptions:
    executable: str | None = None     # None: $CCATMD_OPENFAST or `openfast` on PATH
    keep_folder: str | None = None    # write and run the decks here (kept); None: a temporary folder
    progress: bool = False
    decks: OpenFASTDeckOptions = OpenFASTDeckOptions()


def deck_options_for(case, wind_m_s: float, shear_exponent: float, bts: str | None = None,
                     preroll_s: float | None = None) -> OpenFASTDeckOptions:
    """The deck options of a case: the steady wind of our loads (or the .bts file). The power
    law is referred to the rotor apex's height in OpenFAST (with no tilt: TowerHt + Twr2Shft,
    89.56 m for the NREL 5 MW, where our loads put the hub at its report's 90 m): each station at
    height h above the apex then sees the wind ours sees at h above our hub, to 0.05 %."""
    kw = {} if preroll_s is None else {"preroll_s": preroll_s}
    return OpenFASTDeckOptions(wind_file=bts, steady_wind_m_s=None if bts else wind_m_s,
                               shear_exponent=shear_exponent, hub_height_m=apex_height_m(case.turbine), **kw)


def apex_height_m(turbine) -> float:
    """[m] the rotor apex above the ground in the written deck (shaft tilt 0)."""
    return float(turbine.deck.tower_height_m + turbine.deck.twr2shft_m)


def simulate(case, options: OpenFASTOptions):
    """Write, run and read back one OpenFAST run of `case`."""
    from .runner import find_openfast, openfast_version, run_openfast
    exe = find_openfast(options.executable)
    with tempfile.TemporaryDirectory(prefix="ccatmd-openfast-") as tmp:
        folder = Path(options.keep_folder) if options.keep_folder else Path(tmp)
        fst = write_decks(case, folder, options.decks)
        out = run_openfast(fst, exe, progress=options.progress)
        ch = read_channels(out)
        meta = dict(case.meta, inputs_hash=case.inputs_hash(), openfast=openfast_version(exe),
                    preroll_s=options.decks.preroll_s)
        return result_from_outputs(ch, case.devices.has_dampers, options.decks.preroll_s,
                                   params=dict(device=case.devices.kind, rpm=case.rpm, aero="openfast",
                                               dt_s=case.dt_s, duration_s=case.duration_s),
                                   meta=meta, source=str(out))
