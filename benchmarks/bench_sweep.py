"""Benchmark: a reduced-model sweep on Dask, 2 local workers vs 1 (same process, same cases).

Goal: speed-up >= 1.8x on this 2-core machine. The cases: tension 0..250 kN x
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


def _busy(_):
    import numpy as np
    a = np.random.default_rng(0).standard_normal((300, 300))
    t = time.perf_counter()
    for _ in range(150):
        np.linalg.solve(a + 30 * np.eye(300), a)
    s = 0
    for i in range(3_000_000):
        s += i
    return time.perf_counter() - t


def machine_ceiling() -> float:
    """What two processes of plain CPU-bound work gain over one on this machine (the ceiling
    any 2-worker sweep can reach)."""
    import multiprocessing as mp
    t0 = time.perf_counter()
    for k in range(4):
        _busy(k)
    t1 = time.perf_counter() - t0
    t0 = time.perf_counter()
    with mp.get_context("spawn").Pool(2) as p:
        p.map(_busy, range(4))
    return t1 / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ceiling", action="store_true", help="only the machine's own 2-process ceiling")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--duration", type=float, default=600.0)
    a = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    if a.ceiling:
        print(json.dumps({"machine_two_process_ceiling": [machine_ceiling() for _ in range(3)]}))
        return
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
               median_1=m1, median_2=m2, speedup=m1 / m2, machine_two_process_ceiling=machine_ceiling())
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
