"""Benchmark: the same case through the reduced model, the multibody model and OpenFAST (ElastoDyn
blades, BeamDyn blades), one after the other in the same minutes. Case: NREL 5 MW, 12 m/s steady,
shear 0.2, pitch 0, 12.1 rpm, two-way aerodynamics, without and with the TMD (BeamDyn: without;
OpenFAST refuses dampers with BeamDyn blades here), --duration s of record. Each model also runs
its own start: OpenFAST its pre-roll (30 s), the multibody its spin-up and settling (20 s); the
reduced model starts on its static solution. Wall time of the whole call (decks written, OpenFAST
run and its output read back), median of --repeat runs, and its ratio to the reduced model's.
Run:  python benchmarks/bench_three_models.py --openfast /path/to/openfast [--duration 60] [--repeat 3]"""
from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path


def _timed(fn, repeat: int) -> float:
    walls = []
    for _ in range(repeat):
        t = time.perf_counter()
        res = fn()
        walls.append(time.perf_counter() - t)
        if res.failed:
            raise RuntimeError(f"{res.model}: {res.message}")
    return statistics.median(walls)


def main(argv=None):
    from multibody_model import simulate as mb_sim
    from multibody_model.options import MultibodyOptions
    from openfast_model.decks import PREROLL_S
    from openfast_model.model import OpenFASTOptions
    from openfast_model.model import simulate as of_sim
    from openfast_model.runner import find_openfast
    from reduced_model import simulate as red_sim
    from turbine import load_turbine
    from validation.openfast_cases import openfast_case, reference_turbine
    from validation.runs import RunOptions
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--openfast", default=None)
    p.add_argument("--duration", type=float, default=60.0)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args(argv)
    exe = str(find_openfast(a.openfast))
    tb = load_turbine()
    out = {"machine": f"{platform.machine()}, {platform.processor() or ''}".strip(", "), "duration_s": a.duration,
           "repeat": a.repeat, "date": time.strftime("%Y-%m-%d %H:%M"), "cases": {}}
    with tempfile.TemporaryDirectory() as tmp:     # the numba kernels compiled before any timing
        red_sim(openfast_case(tb, RunOptions(duration_s=2.0, ti=0.0, aero="two-way"), Path(tmp), PREROLL_S)[0])
    for device in ("none", "tmd"):
        o = RunOptions(device=device, wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=a.duration, aero="two-way")
        row = {}
        with tempfile.TemporaryDirectory() as tmp:
            case, _, _, deck = openfast_case(tb, o, Path(tmp), PREROLL_S)
            row["reduced"] = _timed(lambda: red_sim(case), a.repeat)
            row["multibody"] = _timed(lambda: mb_sim(case, MultibodyOptions()), a.repeat)
            row["openfast_elastodyn"] = _timed(
                lambda: of_sim(case, OpenFASTOptions(executable=exe, decks=deck)), a.repeat)
            if device == "none":
                bd_case, _, _, bd_deck = openfast_case(reference_turbine("beamdyn_steady_none", tb), o, Path(tmp),
                                                       PREROLL_S)
                row["openfast_beamdyn"] = _timed(
                    lambda: of_sim(bd_case, OpenFASTOptions(executable=exe, decks=replace(bd_deck, blade="beamdyn"))),
                    a.repeat)
        row["ratio_to_reduced"] = {m: round(w / row["reduced"], 1) for m, w in row.items() if m != "reduced"}
        out["cases"][device] = row
        print(json.dumps({device: row}), flush=True)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
