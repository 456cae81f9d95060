"""Regenerate the OpenFAST results shipped in openfast_model/reference_data/ from an OpenFAST
executable (v5.0.0 built from source: see that folder's README).

Run:  python scripts/openfast_references.py --openfast /path/to/openfast [NAME ...]
Each case: its input set written as `ccatmd openfast write` writes it (outputs at
REFERENCE_OUTPUT_DT_S), OpenFAST run on it in a temporary folder, and the output file and the
case's options kept. The names linearization_frozen, linearization_quasi-steady and
linearization_none are OpenFAST's linearizations of LINEARIZATION_CASE (their .lin files kept in
a folder of that name). Prints the wall time of each run."""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path


def main(argv=None):
    from dataclasses import replace

    from openfast_model import write_decks
    from openfast_model.decks import PREROLL_S
    from openfast_model.reference import REFERENCE_CASES, REFERENCE_OUTPUT_DT_S, reference_blade, reference_data_dir
    from openfast_model.runner import find_openfast, openfast_version, run_openfast
    from turbine import load_turbine
    from validation.openfast_cases import WIND_FILE, openfast_case, reference_options, reference_turbine

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--openfast", default=None, help="the OpenFAST executable (default: openfast on PATH)")
    p.add_argument("--out", default=None, help="folder for the files (default: the package's reference_data)")
    p.add_argument("names", nargs="*", help=f"cases (default all: {', '.join(REFERENCE_CASES)})")
    a = p.parse_args(argv)
    exe = find_openfast(a.openfast)
    version = openfast_version(exe)
    out = Path(a.out) if a.out else reference_data_dir()
    out.mkdir(parents=True, exist_ok=True)
    tb = load_turbine()
    from openfast_model.reference import LINEARIZATION_AERO
    lin_names = [f"linearization_{x}" for x in LINEARIZATION_AERO]
    for name in a.names or list(REFERENCE_CASES) + lin_names:
        if name in lin_names:
            _linearization(name.removeprefix("linearization_"), exe, version, out, tb)
            continue
        o = reference_options(name)
        turbine = reference_turbine(name, tb)
        with tempfile.TemporaryDirectory(prefix=f"ccatmd-of-{name}-") as tmp:
            case, loads, _, opt = openfast_case(turbine, o, Path(tmp), PREROLL_S)
            opt = replace(opt, output_dt_s=REFERENCE_OUTPUT_DT_S, blade=reference_blade(name))
            fst = write_decks(case, Path(tmp), opt)
            wind = Path(tmp) / WIND_FILE
            wind_sha256 = hashlib.sha256(wind.read_bytes()).hexdigest() if wind.is_file() else None
            t0 = time.perf_counter()
            outfile = run_openfast(fst, exe, progress=True)
            wall = time.perf_counter() - t0
            shutil.copyfile(outfile, out / f".{name}.outb.tmp")
        rec = {"options": REFERENCE_CASES[name], "device": o.device, "rpm": o.rpm, "pitch_deg": loads.pitch_deg,
               "shear_exponent": o.shear_exponent, "preroll_s": opt.preroll_s, "output_dt_s": REFERENCE_OUTPUT_DT_S,
               "has_dampers": case.devices.has_dampers, "inputs_hash": case.inputs_hash(), "turbine": tb.name,
               "blade": reference_blade(name), "wind_sha256": wind_sha256,
               "openfast": version, "wall_s": round(wall, 1)}
        # the pair appears whole: the output under its name first, the record last
        (out / f".{name}.json.tmp").write_text(json.dumps(rec, indent=1) + "\n")
        os.replace(out / f".{name}.outb.tmp", out / f"{name}.outb")
        os.replace(out / f".{name}.json.tmp", out / f"{name}.json")
        print(f"{name}: {wall:.0f} s, {(out / f'{name}.outb').stat().st_size / 1e6:.2f} MB", file=sys.stderr)


def _linearization(aero: str, exe, version: str, out: Path, tb) -> None:
    """OpenFAST's linearization of LINEARIZATION_CASE with AeroDyn `aero`: its .lin files and a
    record, in out/linearization_<aero>/ (replaced whole)."""
    from openfast_model.linearization import LIN_SETTLE_S, N_AZIMUTH, run_linearization
    from openfast_model.model import deck_options_for
    from openfast_model.reference import LINEARIZATION_CASE, linearization_dir
    from validation.runs import RunOptions, build_case
    o = RunOptions(**LINEARIZATION_CASE)
    case, _, _ = build_case(tb, o)
    with tempfile.TemporaryDirectory(prefix=f"ccatmd-oflin-{aero}-") as tmp:
        t0 = time.perf_counter()
        run_linearization(case, deck_options_for(case, o.wind_m_s, o.shear_exponent), exe, lin_aero=aero,
                          folder=tmp)
        wall = time.perf_counter() - t0
        dest = linearization_dir(aero, out)
        staged = out / f".linearization_{aero}.tmp"
        shutil.rmtree(staged, ignore_errors=True)
        staged.mkdir()
        for p in Path(tmp).glob("ccatmd.*.lin"):
            shutil.copyfile(p, staged / p.name)
        rec = {"options": LINEARIZATION_CASE, "lin_aero": aero, "root": "ccatmd", "settle_s": LIN_SETTLE_S,
               "n_azimuth": N_AZIMUTH, "turbine": tb.name, "openfast": version, "wall_s": round(wall, 1)}
        (staged / "linearization.json").write_text(json.dumps(rec, indent=1) + "\n")
        shutil.rmtree(dest, ignore_errors=True)
        os.replace(staged, dest)
    print(f"linearization_{aero}: {wall:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
