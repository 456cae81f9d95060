"""Benchmark: what the LQG loop's estimator (turbine/kalman.py) adds to a run. The default
CCATMD (vibration weights about the periodic orbit), 12 m/s, TI 10 %, two-way, pitch 0: the
reduced model 600 s and the multibody 60 s, with full-state feedback and with the Kalman filter
from the blade's signals, interleaved in the same minutes; medians of 5 (reduced) and 3
(multibody). Goal: at most +30 % (reduced) and +10 % (multibody).
Run:  python benchmarks/bench_observer.py [--no-multibody]"""
import json
import statistics
import sys
import time
from dataclasses import replace


def main():
    from reduced_model.observer_design import lqg_feedback
    from turbine import load_turbine
    from validation.runs import RunOptions, build_case, run_model
    tb = load_turbine()
    out = {}
    for model, duration, n in (("reduced", 600.0, 5), ("multibody", 60.0, 3)):
        if model == "multibody" and "--no-multibody" in sys.argv:
            continue
        case, _, _ = build_case(tb, RunOptions(device="ccatmd", duration_s=duration, aero="two-way", pitch_deg=0.0,
                                               cable="consistent"))
        t0 = time.perf_counter()
        lqg = replace(case, controller=lqg_feedback(case, case.controller))
        design_s = time.perf_counter() - t0
        run_model(model, replace(lqg, duration_s=min(duration, 10.0)))      # compile / warm up
        full, est = [], []
        for _ in range(n):
            for c, walls in ((case, full), (lqg, est)):
                t = time.perf_counter()
                r = run_model(model, c)
                walls.append(time.perf_counter() - t)
                assert not r.failed, r.message
        out[model] = {"duration_s": duration, "full_state_s": statistics.median(full), "lqg_s": statistics.median(est),
                      "added_pct": 100 * (statistics.median(est) / statistics.median(full) - 1),
                      "kalman_design_s": design_s}
        print(json.dumps({model: out[model]}), flush=True)


if __name__ == "__main__":
    main()
