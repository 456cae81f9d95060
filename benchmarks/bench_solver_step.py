"""The multibody solver step against fidelity: one case at 0.01, 0.02 and 0.03 s (the fidelity goal:
in-plane tip correlation >= 0.999, std within 0.5 %).

    python benchmarks/bench_solver_step.py [--device tmd] [--duration 120] [--json F]

Each step in a fresh process, one after the other; the in-plane and out-of-plane tip of blade 1
compared with the 0.01 s run (correlation, std). MultibodyOptions refuses step_multiple 3 (a
0.03 s step fails the CCATMD's first pre-roll step); the child sets it past that check to
measure it, with a 21 s pre-roll so that it is a whole number of steps.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

_CHILD = r"""
import json, sys, time
import numpy as np
from multibody_model import MultibodyOptions, simulate
from turbine import load_turbine
from validation.runs import RunOptions, build_case
cfg = json.loads(sys.argv[1])
tb = load_turbine()
case, _, _ = build_case(tb, RunOptions(device=cfg["device"], tension_n=200e3, cable="consistent",
                                       duration_s=cfg["duration"]))
m = cfg["m"]
opt = MultibodyOptions(step_multiple=min(m, 2), settle_s=11.0 if m == 3 else 10.0)
object.__setattr__(opt, "step_multiple", m)     # past the 1-or-2 check, to measure 0.03 s
t0 = time.perf_counter()
r = simulate(case, opt)
wall = time.perf_counter() - t0
s = r.meta["solver"]
np.savez(cfg["npz"], q1_in=r.dof("q1_in"), q1_out=r.dof("q1_out"))
print(json.dumps(dict(m=m, wall_s=wall, failed=r.failed, step_fallback=r.meta.get("step_fallback"),
                      steps=s["steps"], newton_iterations=s["newton_iterations"], jacobians=s["jacobians"])))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", default="tmd", choices=("none", "tmd", "atmd", "ccatmd"))
    ap.add_argument("--duration", type=float, default=120.0, help="run length [s]")
    ap.add_argument("--json", default=None, help="write the figures here")
    args = ap.parse_args()
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    rows, series = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for m in (1, 2, 3):
            npz = str(Path(tmp) / f"m{m}.npz")
            cfg = dict(device=args.device, duration=args.duration, m=m, npz=npz)
            out = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(cfg)], env=env, check=True,
                                 capture_output=True, text=True).stdout
            row = json.loads(out.strip().splitlines()[-1])
            series[m] = dict(np.load(npz))
            rows.append(row)
    for row in rows:
        for k in ("q1_in", "q1_out"):
            a, b = series[1][k], series[row["m"]][k]
            row[f"{k}_correlation"] = float(np.corrcoef(a, b)[0, 1])
            row[f"{k}_std_change"] = float(b.std() / a.std() - 1.0)
        print(f"{0.01 * row['m']:.2f} s: {row['wall_s']:6.1f} s wall, {row['steps']} steps, "
              f"{row['newton_iterations']} Newton its, in-plane corr {row['q1_in_correlation']:.5f} "
              f"std {100 * row['q1_in_std_change']:+.2f} %, out-of-plane corr {row['q1_out_correlation']:.5f}"
              + (f"  [fallback: {row['step_fallback']}]" if row["step_fallback"] else ""))
    if args.json:
        tmp = Path(args.json).with_suffix(".tmp")
        tmp.write_text(json.dumps(dict(device=args.device, duration_s=args.duration, runs=rows), indent=1))
        tmp.replace(args.json)


if __name__ == "__main__":
    main()
