"""`ccatmd openfast write|run`: the case as an OpenFAST v5.0.0 input set, and a run of it.

write: the case options of `simulate` (device none or tmd); the folder appears complete or not
at all (written under a temporary name, then renamed). run: an OpenFAST executable on a folder
`write` made; its outputs read back into the common result (docs/openfast.md).
Exit status: 0 done; 2 bad input (no executable, a device OpenFAST cannot run, a broken output);
3 OpenFAST did not terminate normally.
"""
from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

from turbine.errors import ModelInputError

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run_write", "show_write", "run_run", "show_run"]

CASE_FILE = "ccatmd_case.json"
"""Beside the decks: the options the case was written from (run reads the pre-roll and devices)."""


def add_parser(sub) -> None:
    p = sub.add_parser("openfast", help="write the case as an OpenFAST input set, or run OpenFAST on one")
    osub = p.add_subparsers(dest="openfast_command", metavar="ACTION", required=True)
    w = osub.add_parser("write", help="an OpenFAST v5.0.0 input set for the case (device none or tmd)")
    options.add_turbine(w)
    options.add_json(w)
    options.add_time(w)
    options.add_seed(w)
    g = w.add_argument_group("wind and aerodynamics")
    options.add_wind(g, default=12.0, help="mean hub wind [m/s] (default 12)")
    options.add_turbulence(g)
    options.add_pitch(g)
    options.add_shear(g)
    options.add_devices(w)
    options.add_damper_tuning(w)
    w.add_argument("--preroll", type=float, default=None,
                   help="[s] simulated before t = 0 and not written, 0..600 (default 30)")
    w.add_argument("--out", required=True, metavar="DIR", help="the folder to write (must not exist or be empty)")
    w.set_defaults(run=run_write, show=show_write)
    r = osub.add_parser("run", help="run OpenFAST on a folder `ccatmd openfast write` made")
    r.add_argument("folder", metavar="DIR", help="the folder `ccatmd openfast write` made")
    r.add_argument("--openfast", default=None, metavar="PATH",
                   help="the OpenFAST executable (default: $CCATMD_OPENFAST, else `openfast` on PATH)")
    options.add_json(r)
    r.set_defaults(run=run_run, show=show_run)
    p.set_defaults(run=run_write, show=show_write)


def _empty_target(path: Path) -> Path:
    if path.exists() and (not path.is_dir() or any(path.iterdir())):
        raise ModelInputError(f"--out {path}: exists and is not an empty folder")
    parent = path.resolve().parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ModelInputError(f"--out {path}: folder {parent} does not exist or is not writable")
    return path


def run_write(args) -> tuple[int, dict]:
    from openfast_model import write_decks
    from openfast_model.decks import PREROLL_S
    from turbine.errors import check_range
    from validation.openfast_cases import openfast_case
    out = _empty_target(Path(args.out))
    if args.device in ("atmd", "ccatmd"):
        raise ModelInputError(f"--device {args.device}: OpenFAST drives an active structural controller only from an "
                              "external Bladed-style controller library (StC_CMODE 5), which ccatmd does not build; "
                              "openfast write takes --device none or tmd")
    preroll = PREROLL_S if args.preroll is None else check_range("--preroll", args.preroll, 0.0, 600.0, "s")
    tb = options.turbine_from(args)
    o = options.run_options(args, shear_exponent=options.shear(args))
    steps = preroll / o.dt_s          # the output starts at the pre-roll's end: a whole number of output steps
    if abs(steps - round(steps)) > 1e-9:
        raise ModelInputError(f"--preroll {preroll:g}: must be a whole number of --dt {o.dt_s:g} s")
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.resolve().parent))
    try:
        case, loads, _, deck_opt = openfast_case(tb, o, tmp, preroll)
        fst = write_decks(case, tmp, deck_opt)
        record = {"device": o.device, "wind_m_s": o.wind_m_s, "ti": o.ti, "seed": o.seed, "rpm": o.rpm,
                  "pitch_deg": loads.pitch_deg, "shear_exponent": o.shear_exponent, "duration_s": o.duration_s,
                  "dt_s": o.dt_s, "preroll_s": preroll, "has_dampers": case.devices.has_dampers,
                  "inputs_hash": case.inputs_hash(), "turbine": tb.name, "fst": fst.name}
        (tmp / CASE_FILE).write_text(json.dumps(record, indent=1) + "\n")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)       # mkdtemp makes it private; the folder is the user's
        if out.exists():
            out.rmdir()
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return EXIT_OK, dict(record, folder=str(out), files=sorted(p.name for p in out.rglob("*") if p.is_file()))


def show_write(out) -> None:
    print(f"OpenFAST input set for {out['device']} at {out['wind_m_s']:g} m/s in {out['folder']} "
          f"({len(out['files'])} files; run it: ccatmd openfast run {out['folder']})")


def read_case_record(folder: Path) -> dict:
    p = Path(folder) / CASE_FILE
    if not p.is_file():
        raise ModelInputError(f"{folder}: no {CASE_FILE}; not a folder `ccatmd openfast write` made")
    try:
        return json.loads(p.read_text())
    except json.JSONDecodeError as e:
        raise ModelInputError(f"{p}: not readable ({e.msg})") from None


def run_run(args) -> tuple[int, dict]:
    from openfast_model import read_channels, result_from_outputs
    from openfast_model.runner import find_openfast, openfast_version, run_openfast
    folder = Path(args.folder)
    rec = read_case_record(folder)
    exe = find_openfast(args.openfast)
    outfile = run_openfast(folder / rec["fst"], exe, progress=True)
    res = result_from_outputs(read_channels(outfile), rec["has_dampers"], rec["preroll_s"], source=str(outfile))
    return EXIT_OK, {"folder": str(folder), "output": str(outfile), "openfast": openfast_version(exe),
                     "device": rec["device"], "wind_m_s": rec["wind_m_s"], **res.stats()}


def show_run(out) -> None:
    a, b = out["tip_in_plane_m"], out["tip_out_of_plane_m"]
    print(f"{out['openfast']} / {out['device']}: in-plane tip mean {a['mean']:+.3f} m, std {a['std']:.3f} m; "
          f"out-of-plane mean {b['mean']:+.3f} m, std {b['std']:.3f} m ({out['output']})")
