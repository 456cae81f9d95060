"""Benchmark: 600 s of turbulent loads for three blades at dt = 0.01 s, turbulence included.

Goal: <= 2 s. Also how the cost grows with duration and turbulence grid size.
Run:  python benchmarks/bench_loads.py [--repeats N] [--scaling]
"""
from __future__ import annotations

import argparse
import statistics
import time

from turbine import load_turbine
from turbine.loads import make_loads


def run(tb, duration=600.0, grid=11, seed=1):
    t0 = time.perf_counter()
    L = make_loads(tb, 12.0, 0.10, seed, duration_s=duration, n_grid=grid)
    return time.perf_counter() - t0, L.meta["field_wall_s"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--scaling", action="store_true")
    args = ap.parse_args()
    tb = load_turbine()
    run(tb, 20.0)   # warm-up: numba compile/cache load, deck and polar reading
    walls = [run(tb, seed=s) for s in range(args.repeats)]
    tot = statistics.median(w for w, _ in walls)
    fld = statistics.median(f for _, f in walls)
    print(f"600 s, 3 blades x 19 stations, dt = 0.01 s, 11 x 11 turbulence grid: median {tot:.2f} s "
          f"(turbulence synthesis {fld:.2f} s) over {args.repeats} seeds (goal <= 2 s)")
    if args.scaling:
        for d in (150.0, 300.0, 600.0, 1200.0):
            w = statistics.median(run(tb, d, seed=s)[0] for s in range(3))
            print(f"  duration {d:6.0f} s, grid 11: {w:.2f} s")
        for g in (7, 9, 11, 13, 15):
            w = statistics.median(run(tb, 600.0, g, seed=s)[1] for s in range(3))
            print(f"  duration 600 s, grid {g:2d}: synthesis {w:.2f} s")


if __name__ == "__main__":
    main()
