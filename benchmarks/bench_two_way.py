"""Benchmark: two-way aerodynamics against one-way, 600 s of the CCATMD case (12 m/s,
TI 10 %, 200 kN consistent cable, stroke-aware LQR), same process, same minutes.

Goals: reduced model two-way <= 3x its one-way time, multibody <= 1.3x.
Reduced: medians of 11 alternating runs (simulate() wall: integration and the per-step damping).
Multibody: one-way then two-way, each in a fresh process (fast Exudyn build, the defaults).
Run:  python benchmarks/bench_two_way.py [--duration S] [--json FILE] [--skip-multibody]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_CHILD = r"""
import json, sys, time
from dataclasses import replace
import numpy as np
from multibody_model import simulate
from turbine import load_turbine
from validation.runs import RunOptions, build_case
cfg = json.loads(sys.argv[1])
tb = load_turbine()
case, _, _ = build_case(tb, RunOptions(device="ccatmd", tension_n=200e3, cable="consistent", duration_s=cfg["duration"]))
case = replace(case, aero=cfg["aero"])
t0 = time.perf_counter()
r = simulate(case)
wall = time.perf_counter() - t0
assert not r.failed, r.message
s = r.meta["solver"]
print(json.dumps(dict(wall_s=wall, newton_iterations=s["newton_iterations"], jacobians=s["jacobians"],
                      tip_in_plane_std_m=float(np.std(r.dof("q1_in"))), tip_out_of_plane_std_m=float(np.std(r.dof("q1_out"))))))
"""


def _reduced(duration: float, n: int = 11) -> dict:
    from reduced_model import simulate
    from turbine import load_turbine
    from validation.runs import RunOptions, build_case
    tb = load_turbine()
    case, _, _ = build_case(tb, RunOptions(device="ccatmd", tension_n=200e3, cable="consistent", duration_s=duration))
    two = replace(case, aero="two-way")
    simulate(case), simulate(two)          # compile
    w1, w2 = [], []
    for _ in range(n):
        for c, w in ((case, w1), (two, w2)):
            t0 = time.perf_counter()
            r = simulate(c)
            w.append(time.perf_counter() - t0)
            assert not r.failed, r.message
    m1, m2 = statistics.median(w1), statistics.median(w2)
    return dict(one_way_median_s=m1, two_way_median_s=m2, ratio=m2 / m1, runs=n)


def _multibody(duration: float) -> dict:
    out = {}
    for aero in ("one-way", "two-way"):
        env = dict(os.environ, PYTHONPATH=str(ROOT), CCATMD_EXUDYN_FAST="1")
        r = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(dict(duration=duration, aero=aero))], env=env,
                           capture_output=True, text=True, cwd=tempfile.gettempdir())
        if r.returncode != 0:
            raise RuntimeError(r.stderr[-2000:])
        out[aero] = json.loads(r.stdout.strip().splitlines()[-1])
        print(f"multibody {aero}: {out[aero]['wall_s']:.1f} s", file=sys.stderr, flush=True)
    out["ratio"] = out["two-way"]["wall_s"] / out["one-way"]["wall_s"]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--json", default=None)
    ap.add_argument("--skip-multibody", action="store_true")
    a = ap.parse_args()
    out = dict(machine=f"{platform.node()} {platform.processor() or platform.machine()} ({os.cpu_count()} cores)",
               date=time.strftime("%Y-%m-%d %H:%M"), duration_s=a.duration, reduced=_reduced(a.duration))
    print(f"reduced: {out['reduced']['ratio']:.2f}x", file=sys.stderr, flush=True)
    if not a.skip_multibody:
        out["multibody"] = _multibody(a.duration)
    print(json.dumps(out, indent=1))
    if a.json:
        from validation.output import atomic_write_text
        atomic_write_text(a.json, json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
