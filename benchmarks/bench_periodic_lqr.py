"""Benchmark: the periodic LQR (turbine/periodic_lqr.py) of the reduced model's 24-state
CCATMD system at 12.1 rpm, 200 steps a revolution, the paper's weights (Q = I, R = 1e-10 I);
beside it python-control's lqr of the averaged system (today's design), in the same minutes.
Median of 5; goal: under 1 s.
Run:  python benchmarks/bench_periodic_lqr.py"""
import json
import statistics
import time

import numpy as np


def main():
    import control as ct

    from reduced_model.design import design_matrices
    from turbine import load_turbine
    from turbine.periodic_lqr import periodic_lqr
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(load_turbine(), RunOptions(device="ccatmd", duration_s=10.0, aero="one-way", ti=0.0))
    s, A_avg, B_avg = design_matrices(case, "averaged")
    n, m = B_avg.shape
    Q, R = np.eye(n), 1e-10 * np.eye(m)
    walls, lqr_walls = [], []
    for _ in range(5):
        t = time.perf_counter()
        res = periodic_lqr(s.state_matrix, s.input_state_matrix, Q, R, s.period_s, steps=200)
        walls.append(time.perf_counter() - t)
        t = time.perf_counter()
        ct.lqr(A_avg, B_avg, Q, R, method="scipy")
        lqr_walls.append(time.perf_counter() - t)
    print(json.dumps({"states": n, "inputs": m, "steps": 200, "periodic_lqr_s": statistics.median(walls),
                      "periods_swept": res.periods_swept,
                      "max_floquet_multiplier": float(np.max(np.abs(res.floquet_multipliers))),
                      "averaged_lqr_s": statistics.median(lqr_walls)}))


if __name__ == "__main__":
    main()
