"""Benchmark: a 600 s CCATMD run of the reduced model (12 DOF, nonlinear cable, LQR gain, dt = 0.01 s).

Goal: <= 50 ms on this 2-core machine. Baseline in the same process: plain
scipy solve_ivp (RK45, default tolerances) on the same equations, for the ratio.
Run:  python benchmarks/bench_reduced.py [--repeats N] [--no-baseline]
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

from reduced_model import matrices as mx
from reduced_model.dofs import ALL_DOFS
from reduced_model.model import simulate, system_for
from turbine import load_turbine
from turbine.case import Case, GeneralizedLoads, StateFeedback
from turbine.devices import make_devices
from turbine.lqr import lqr_design


def make_case_real_loads(duration=600.0, dt=0.01, seed=1, cable="paper"):
    """12 m/s, TI 10 %, pitch 0 (the paper's case), stroke-aware LQR: the run `ccatmd simulate` makes."""
    from validation.runs import RunOptions, build_case
    tb = load_turbine()
    case, _, _ = build_case(tb, RunOptions(device="ccatmd", tension_n=200e3, cable=cable, seed=seed,
                                           duration_s=duration, dt_s=dt, pitch_deg=0.0))
    return case


def make_case(duration=600.0, dt=0.01, seed=7):
    tb = load_turbine()
    dev = make_devices("ccatmd", tb, cable_tension_n=200e3)
    t = np.arange(int(round(duration / dt)) + 1) * dt
    rng = np.random.default_rng(seed)

    def band(mean, std):
        # low-pass filtered noise, a stand-in for turbulent loads of the paper's Fig. 8 size
        x = np.cumsum(rng.standard_normal(t.size))
        x -= np.convolve(x, np.ones(500) / 500, mode="same")
        return mean + std * x / x.std()
    omega = 12.1 * 2 * np.pi / 60
    vals = {}
    for i in range(3):
        psi = omega * t + 2 * np.pi * i / 3
        vals[f"q{i + 1}_in"] = band(2.5e4, 4e3) + 3e3 * np.sin(psi)
        vals[f"q{i + 1}_out"] = band(1.2e5, 1e4) + 8e3 * np.cos(psi)
    vals["qn_out"] = band(3.6e5, 2.5e4)
    loads = GeneralizedLoads(t, vals)
    base = Case(tb, dev, duration_s=duration, dt_s=dt, loads=loads)
    s = system_for(base)
    d = lqr_design(s.state_matrix(0.0), s.input_state_matrix(0.0))
    return Case(tb, dev, duration_s=duration, dt_s=dt, loads=loads,
                controller=StateFeedback(s.embed_gain(d.gain), "LQR, frozen at t = 0"))


def baseline_solve_ivp(case, x0):
    """RK45 from the state x0 (24,) [q; q'] in ALL_DOFS order: ccatmd's own initial state (the
    static equilibrium under the loads at t = 0, Case.initial), or the two would differ from t = 0."""
    s = system_for(case)
    G = case.controller.gain
    L = case.loads
    idx = [ALL_DOFS.index(k) for k in L.values]
    Fv = np.array(list(L.values.values()))
    M, C, K = (np.zeros((12, 12)) for _ in range(3))
    f, J = np.zeros(12), np.zeros((12, 12))

    def rhs(t, x):
        q, v = x[:12], x[12:]
        mx.assemble(t, s.p, M, C, K)
        mx.forcing(t, s.p, f)
        k = min(int(t / case.dt_s), Fv.shape[1] - 2)
        w = t / case.dt_s - k
        f[idx] += (1 - w) * Fv[:, k] + w * Fv[:, k + 1]
        mx.cable_forces(q, s.p, f, J, False)
        f[[1, 3, 5, 7]] += -G @ x
        return np.concatenate([v, np.linalg.solve(M, f - C @ v - K @ q)])

    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, case.duration_s), np.asarray(x0, dtype=float), t_eval=case.time_s)
    return time.perf_counter() - t0, sol


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=11)
    ap.add_argument("--no-baseline", action="store_true")
    args = ap.parse_args()
    case = make_case()
    t0 = time.perf_counter()
    r = simulate(case)  # includes numba compilation (or cache load) on the first call
    first = time.perf_counter() - t0
    walls = []
    for _ in range(args.repeats):
        r = simulate(case)
        walls.append(r.meta["wall_s"])
    med = statistics.median(walls)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"python {platform.python_version()}")
    print(f"first call (compile or cache load + run): {first:.2f} s")
    print(f"600 s CCATMD, 12 DOF, dt = 0.01 s: median {1e3 * med:.1f} ms, min {1e3 * min(walls):.1f} ms "
          f"over {args.repeats} runs (goal <= 50 ms)")
    st = r.stats()
    print(f"  tip in-plane std {st['tip_in_plane_m']['std']:.4f} m, stroke max {st['stroke_max_m']:.3f} m, "
          f"force max {st['force_max_N']:.0f} N (synthetic loads, paper LQR weights)")
    for cable in ("paper", "consistent"):
        real = make_case_real_loads(cable=cable)
        walls_r = [simulate(real).meta["wall_s"] for _ in range(args.repeats)]
        st = simulate(real).stats()
        print(f"600 s CCATMD, BEM turbulent loads (12 m/s, TI 10 %), stroke-aware LQR, {cable} cable: "
              f"median {1e3 * statistics.median(walls_r):.1f} ms; stroke max {st['stroke_max_m']:.2f} m")
    if not args.no_baseline:
        assert tuple(r.dof_names) == tuple(ALL_DOFS), r.dof_names
        tb, sol = baseline_solve_ivp(case, np.concatenate([r.q[:, 0], r.qd[:, 0]]))
        diff = np.max(np.abs(sol.y[0] - r.dof("q1_in"))) / np.max(np.abs(r.dof("q1_in")))
        print(f"baseline scipy solve_ivp (RK45, default tol), same case: {tb:.2f} s, "
              f"{sol.nfev} rhs evaluations; ratio {tb / med:.0f}x; max diff in q1_in {100 * diff:.2f} % of peak")


if __name__ == "__main__":
    main()
