"""Benchmark: Floquet analysis of the 24-state closed-loop CCATMD system (goal <= 1 s).

Monodromy over one rotor period by the 4th-order commutator-free Magnus integrator (200 steps,
400 matrix exponentials of 24 x 24). Run:  python benchmarks/bench_stability.py
"""
from __future__ import annotations

import statistics
import time
from dataclasses import replace

from reduced_model.design import design_lqr
from reduced_model.stability import floquet_stability
from turbine import load_turbine
from turbine.case import Case
from turbine.devices import make_devices


def main():
    tb = load_turbine()
    case = Case(tb, make_devices("ccatmd", tb, cable_tension_n=200e3), cable_model="consistent")
    fb, _ = design_lqr(case, reference="zero")
    case = replace(case, controller=fb)
    floquet_stability(case)
    walls = []
    for _ in range(7):
        t0 = time.perf_counter()
        r = floquet_stability(case)
        walls.append(time.perf_counter() - t0)
    print(f"Floquet, 24 states, closed loop (LQR, consistent cable 200 kN): median {statistics.median(walls):.3f} s "
          f"over 7 (goal <= 1 s); max |mu| = {r['max_floquet_multiplier']:.6f}, stable = {r['stable']}")


if __name__ == "__main__":
    main()
