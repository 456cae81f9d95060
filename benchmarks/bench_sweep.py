"""Benchmark: a reduced-model sweep on Dask, 2 local workers vs 1 (same process, same cases).

Goal (sweeps issue): speed-up >= 1.8x on this 2-core machine. The cases: tension 0..250 kN x
N seeds, 600 s each (loads, stroke-aware LQR design and the run on the worker). Each timing is a
fresh store (nothing reused) and includes starting the LocalCluster.
Run:  python benchmarks/bench_sweep.py [--seeds 4] [--repeats 2]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

from validation.sweep import parse_params, run_sweep, sweep_cases


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--duration", type=float, default=600.0)
    a = ap.parse_args()
    specs = sweep_cases(parse_params(["tension=0,50e3,100e3,150e3,200e3,250e3"]), a.seeds, ["reduced"],
                        {"options": {"duration_s": a.duration}})
    times = {1: [], 2: []}
    for _ in range(a.repeats):
        for w in (1, 2):
            with tempfile.TemporaryDirectory() as d:
                t0 = time.perf_counter()
                r = run_sweep(specs, Path(d), workers=w, progress=False)
                times[w].append(time.perf_counter() - t0)
                assert r["failed"] == 0 and r["computed"] == len(specs)
    m1, m2 = statistics.median(times[1]), statistics.median(times[2])
    out = dict(machine=f"{platform.machine()} ({os.cpu_count()} cores)", date=time.strftime("%Y-%m-%d"),
               cases=len(specs), duration_s=a.duration, one_worker_s=times[1], two_workers_s=times[2],
               median_1=m1, median_2=m2, speedup=m1 / m2)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
