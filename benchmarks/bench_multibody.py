"""Benchmark: 600 s of the full multibody CCATMD model (12 m/s, TI 10 %, 200 kN, steel cables,
aero loads at the blade nodes and the stroke-aware LQR in the loop, dt = 0.01 s).

Goal (issue: the multibody model): >= 10x faster than real time (<= 60 s wall). The element
count stays at the frequency-converged default (24 per blade). Baseline in the same process:
the reduced model on the same case, for the ratio. Reports the solver's own time breakdown.
Run:  python benchmarks/bench_multibody.py [--duration S] [--repeats N] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

from multibody_model import MultibodyOptions, simulate as mb_simulate
from reduced_model import simulate as red_simulate
from turbine import load_turbine
from validation.runs import RunOptions, build_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--elements", type=int, default=MultibodyOptions.n_elements)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    tb = load_turbine()
    case, _, _ = build_case(tb, RunOptions(device="ccatmd", tension_n=200e3, cable="consistent",
                                           duration_s=a.duration))
    red = []
    for _ in range(5):
        t0 = time.perf_counter()
        red_simulate(case)
        red.append(time.perf_counter() - t0)
    walls, metas = [], []
    opt = MultibodyOptions(n_elements=a.elements)
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        r = mb_simulate(case, opt)
        walls.append(time.perf_counter() - t0)
        metas.append(r.meta)
        assert not r.failed, r.message
    m = metas[-1]
    s = m["solver"]
    total_sim = a.duration + m["pre_roll_s"]
    out = dict(machine=f"{platform.node()} {platform.processor() or platform.machine()} ({os.cpu_count()} cores)",
               date=time.strftime("%Y-%m-%d"), duration_s=a.duration, pre_roll_s=m["pre_roll_s"],
               n_elements=a.elements, coordinates=None,
               multibody_wall_median_s=statistics.median(walls), multibody_walls_s=walls,
               real_time_factor=a.duration / statistics.median(walls),
               reduced_wall_median_s=statistics.median(red),
               ratio_multibody_over_reduced=statistics.median(walls) / statistics.median(red),
               ms_per_step=1e3 * statistics.median(walls) / (total_sim / case.dt_s),
               newton_iterations_per_step=s["newton_iterations"] / s["steps"],
               jacobians=s["jacobians"], steps=s["steps"],
               solver_time_s=s["time_s"],
               python_hook_share=s["time_s"]["python"] / s["time_s"]["total"])
    print(json.dumps(out, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
