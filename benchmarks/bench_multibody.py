"""Benchmark: 600 s of the full multibody CCATMD model (12 m/s, TI 10 %, 200 kN steel cables,
aero loads at the blade nodes and the stroke-aware LQR in the loop; the harness's benchmark case).

The multibody speed goal: >= 3x faster than the code of 2026-12-16 (commit 9664acd), same machine, same
minute, with the fidelity unchanged (in-plane tip correlation >= 0.999, std within 0.5 %).
Each configuration runs in its own fresh process, one after the other:
- today_commit: the code of 9664acd itself, checked out into a temporary git worktree (--baseline-commit);
- today_settings: this code with today's settings (Exudyn's checked build, the load carrier's
  numerical Jacobian, a 0.01 s step, Newton 1e-4 / 0.1): the fidelity reference (same physics);
- new: this code's defaults (fast build, declared zero Jacobian, 0.02 s step, Newton 3e-4 / 0.3);
- new_checked: the defaults in the checked build, for Exudyn's timers (the fast build has none);
- new_ffrf: the defaults with the floating-frame blade (--multibody-blade ffrf), fast build;
- second_round (--second-round): the defaults of 2026-12-16 evening (the elements' dashpots as
  numerically differentiated connectors), fast build: what the damping matrix gives.
Run:  python benchmarks/bench_multibody.py [--duration S] [--json FILE] [--skip-commit] [--device ccatmd|tmd|none]
      [--skip-checked] [--skip-ffrf] [--skip-settings] [--second-round]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE_COMMIT = "9664acd"

_CHILD = r"""
import json, sys, time
import numpy as np
from multibody_model import MultibodyOptions, simulate
from turbine import load_turbine
from validation.runs import RunOptions, build_case
cfg = json.loads(sys.argv[1])
tb = load_turbine()
case, _, _ = build_case(tb, RunOptions(device=cfg.get("device", "ccatmd"), tension_n=200e3, cable="consistent",
                                       duration_s=cfg["duration"]))
opt = MultibodyOptions(**cfg.get("options", {}))
t0 = time.perf_counter()
r = simulate(case, opt)
wall = time.perf_counter() - t0
assert not r.failed, r.message
s = r.meta["solver"]
np.savez(cfg["npz"], q1_in=r.dof("q1_in"), q1_out=r.dof("q1_out"),
         d1=r.dof("d1") if "d1" in r.dof_names else np.zeros(1), tension=r.cable_tension[0])
print(json.dumps(dict(wall_s=wall, steps=s["steps"], newton_iterations=s["newton_iterations"],
                      jacobians=s["jacobians"], timers_s=s["time_s"], build=r.meta.get("exudyn_build", "checked"),
                      solver_step_s=r.meta.get("solver_step_s", case.dt_s), step_fallback=r.meta.get("step_fallback"))))
"""

TODAY_SETTINGS = dict(load_jacobian="numerical", step_multiple=1, newton_rel_tol=1e-4, newton_abs_tol=1e-1,
                      element_damping="connector")
# the defaults of the second round (2026-12-16), before the element damping matrix
SECOND_ROUND = dict(element_damping="connector")


def _run(pythonpath: Path, cfg: dict, fast: bool) -> dict:
    env = dict(os.environ, PYTHONPATH=str(pythonpath), CCATMD_EXUDYN_FAST="1" if fast else "0")
    r = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(cfg)], env=env, capture_output=True, text=True,
                       cwd=tempfile.gettempdir())
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-2000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


def main():
    import numpy as np
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--json", default=None)
    ap.add_argument("--skip-commit", action="store_true", help="do not time the checked-out commit of today")
    ap.add_argument("--baseline-commit", default=BASELINE_COMMIT)
    ap.add_argument("--device", default="ccatmd", choices=("ccatmd", "tmd", "none"))
    ap.add_argument("--skip-checked", action="store_true", help="do not run the checked build (timers)")
    ap.add_argument("--skip-ffrf", action="store_true", help="do not run the floating-frame blade")
    ap.add_argument("--skip-settings", action="store_true",
                    help="do not run today's settings (the fidelity reference: deterministic, one run has it)")
    ap.add_argument("--second-round", action="store_true", help="also run the defaults of 2026-12-16 evening")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="ccatmd-bench-"))
    runs = {}
    plan = [("today_settings", ROOT, dict(options=TODAY_SETTINGS), False),
            ("new", ROOT, dict(options={}), True),
            ("new_checked", ROOT, dict(options={}), False),
            ("new_ffrf", ROOT, dict(options={"blade": "ffrf"}), True)]
    if a.skip_checked:
        plan = [p for p in plan if p[0] != "new_checked"]
    if a.skip_ffrf:
        plan = [p for p in plan if p[0] != "new_ffrf"]
    if a.skip_settings:
        plan = [p for p in plan if p[0] != "today_settings"]
    if a.second_round:
        plan.insert([p[0] for p in plan].index("new") + 1, ("second_round", ROOT, dict(options=SECOND_ROUND), True))
    wt = None
    if not a.skip_commit:
        wt = tmp / "baseline"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(wt), a.baseline_commit],
                       check=True, capture_output=True)
        plan.insert(0, ("today_commit", wt, dict(options={}), False))
    try:
        for name, path, cfg, fast in plan:
            cfg = dict(cfg, duration=a.duration, npz=str(tmp / f"{name}.npz"), device=a.device)
            runs[name] = _run(path, cfg, fast)
            print(f"{name}: {runs[name]['wall_s']:.1f} s", file=sys.stderr, flush=True)
    finally:
        if wt is not None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)], capture_output=True)
    new = np.load(tmp / "new.npz")
    keys = [k for k in ("q1_in", "q1_out", "d1", "tension") if np.std(new[k]) > 0]

    def fidelity(x, ref_name="today_settings"):
        if ref_name not in runs:
            return None
        ref = np.load(tmp / f"{ref_name}.npz")
        return {k: dict(correlation=float(np.corrcoef(ref[k], x[k])[0, 1]), std_ratio=float(np.std(x[k]) / np.std(ref[k])))
                for k in keys}
    fid = fidelity(new)
    fid_ffrf = fidelity(np.load(tmp / "new_ffrf.npz")) if "new_ffrf" in runs else None
    base = runs.get("today_commit", runs.get("today_settings", {})).get("wall_s")
    out = dict(machine=f"{platform.node()} {platform.processor() or platform.machine()} ({os.cpu_count()} cores)",
               date=time.strftime("%Y-%m-%d %H:%M"), duration_s=a.duration, runs=runs,
               speedup_vs_today_commit=(runs["today_commit"]["wall_s"] / runs["new"]["wall_s"]) if "today_commit" in runs else None,
               speedup_vs_today_settings=runs["today_settings"]["wall_s"] / runs["new"]["wall_s"]
               if "today_settings" in runs else None,
               real_time_factor_new=a.duration / runs["new"]["wall_s"],
               real_time_factor_today=a.duration / base if base else None,
               fidelity_new_vs_today_settings=fid, device=a.device,
               speedup_ffrf_vs_today_commit=(runs["today_commit"]["wall_s"] / runs["new_ffrf"]["wall_s"])
               if "today_commit" in runs and "new_ffrf" in runs else None,
               speedup_ffrf_vs_new=runs["new"]["wall_s"] / runs["new_ffrf"]["wall_s"] if "new_ffrf" in runs else None,
               speedup_vs_second_round=runs["second_round"]["wall_s"] / runs["new"]["wall_s"] if "second_round" in runs else None,
               fidelity_new_vs_second_round=fidelity(new, "second_round"),
               fidelity_ffrf_vs_today_settings=fid_ffrf)
    print(json.dumps(out, indent=1))
    if a.json:
        tmp_json = a.json + ".tmp"
        with open(tmp_json, "w") as f:
            json.dump(out, f, indent=1)
        os.replace(tmp_json, a.json)


if __name__ == "__main__":
    main()
