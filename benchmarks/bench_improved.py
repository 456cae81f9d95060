"""Benchmark: the improved reduced model against the paper's, the same 600 s CCATMD run (200 kN
cable, stroke-aware LQR, real turbulent loads, dt = 0.01 s), alternated in the same minutes.

Goal (docs/improved_model.md): the improved model at most 2x the paper's model's time, whole run
(case in, result out; the loads and the controller are made once, outside the timing).
Run:  python benchmarks/bench_improved.py [--repeats N] [--cable consistent] [--two-way]
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from dataclasses import replace


def main(argv=None):
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--repeats", type=int, default=9)
    a.add_argument("--cable", default="consistent")
    a.add_argument("--two-way", action="store_true")
    args = a.parse_args(argv)
    from reduced_model.variants import reduced_variant
    from turbine import load_turbine
    from validation.runs import RunOptions, build_case
    tb = load_turbine()
    case, _, _ = build_case(tb, RunOptions(device="ccatmd", tension_n=200e3, cable=args.cable, seed=1,
                                           duration_s=600.0, dt_s=0.01, weights="stroke-aware",
                                           lqr_reference="mean_static"))
    if args.two_way:
        case = replace(case, aero="two-way")
    models = {name: reduced_variant(name) for name in ("paper", "improved")}
    for m in models.values():            # compile and warm the caches
        m.simulate(case)
    times = {name: [] for name in models}
    for _ in range(args.repeats):
        for name, m in models.items():
            t0 = time.perf_counter()
            r = m.simulate(case)
            times[name].append(time.perf_counter() - t0)
            assert not r.failed, r.message
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"{time.strftime('%Y-%m-%d %H:%M')}; {args.repeats} alternated repeats; cable {args.cable}, "
          f"{'two-way' if args.two_way else 'one-way'}")
    for k, v in med.items():
        print(f"  {k:9s} median {1e3 * v:7.1f} ms  (min {1e3 * min(times[k]):.1f}, max {1e3 * max(times[k]):.1f})")
    print(f"  improved / paper: {med['improved'] / med['paper']:.2f} (goal <= 2)")


if __name__ == "__main__":
    main()
