"""The control verdict on a seed: the blade-1 in-plane tip's vibration (less its azimuth-
synchronous part), edgewise band and total std, and the actuator's 1P force, for no damper, the
passive TMD, and the ATMD and CCATMD under the paper's control (Q = I with stroke-aware damper
weights, about the static point), the default (vibration weights about the periodic orbit), the
default from the blade's sensors (LQG), and the periodic and multi-blade LQRs of the vibration
weights. 12 m/s, TI 10 %, pitch 0, two-way aerodynamics, consistent cable, 660 s measured from
t = 60 s (docs/vibration.md).

    python scripts/control_verdict.py --seed 11 [--multibody] --out verdict.json
"""
from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

import numpy as np

from reduced_model.design import vibration_lqr, vibration_weights
from reduced_model.observer_design import lqg_feedback, lqg_floquet
from reduced_model.periodic_design import periodic_feedback
from turbine import load_turbine
from turbine.constants import RPM_TO_RAD_S
from turbine.vibration import harmonic_1p
from validation.checks.metrics import response_metrics
from validation.runs import RunOptions, build_case, run_model

START_S = 60.0


def measure(r, rpm: float) -> dict:
    if r.failed:
        return {"failed": r.message}
    m = r.t >= START_S
    rr = replace(r, t=r.t[m], q=r.q[:, m], qd=r.qd[:, m], u=r.u[:, m] if r.u.size else r.u,
                 cable_force=r.cable_force[:, m], cable_tension=r.cable_tension[:, m])
    ip = response_metrics(rr, rpm)["in_plane"]
    out = {"vibration_std_m": ip["vibration_std"], "edge_band_std_m": ip["band_std"]["edge"], "std_m": ip["std"],
           "stroke_max_m": float(np.max(np.abs(rr.dof("d1")))) if "d1" in rr.dof_names else 0.0}
    if rr.u.size:
        out["force_1p_n"] = harmonic_1p(rr.u[0], rpm * RPM_TO_RAD_S * rr.t)[1]
        out["force_max_n"] = float(np.max(np.abs(rr.u[0])))
    out["wall_s"] = float(r.meta.get("wall_s", 0.0))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--multibody", action="store_true", help="also the multibody model (none, tmd, and the default "
                                                                "and LQG ATMD and CCATMD)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    tb = load_turbine()
    base = dict(seed=a.seed, pitch_deg=0.0, aero="two-way", cable="consistent", duration_s=600.0 + START_S)
    rows, cases = {}, {}
    paper_control = dict(weights="stroke-aware", lqr_reference="mean_static")
    for label, kw in (("none", dict(device="none")), ("tmd", dict(device="tmd")),
                      ("atmd paper control", dict(device="atmd", **paper_control)), ("atmd", dict(device="atmd")),
                      ("ccatmd paper control", dict(device="ccatmd", **paper_control)), ("ccatmd", dict(device="ccatmd"))):
        t0 = time.perf_counter()
        cases[label], _, _ = build_case(tb, RunOptions(**base, **kw))
        rows[label] = {"reduced": measure(run_model("reduced", cases[label]), 12.1),
                       "design_s": time.perf_counter() - t0}
        print(label, rows[label], flush=True)
    for dev in ("atmd", "ccatmd"):
        c = cases[dev]
        lqg = replace(c, controller=lqg_feedback(c, c.controller, seed=a.seed))
        cases[dev + " lqg"] = lqg
        fl = lqg_floquet(lqg, lqg.controller)
        rows[dev + " lqg"] = {"reduced": measure(run_model("reduced", lqg), 12.1),
                              "floquet": {k: v for k, v in fl.items() if k != "max_multiplier"} |
                              {"max_multiplier": fl["max_multiplier"][1.0]}}
        print(dev + " lqg", rows[dev + " lqg"], flush=True)
    c = cases["atmd"]
    fb, _ = vibration_lqr(c, "averaged", orbit=c.controller.orbit)
    q = vibration_weights(c)
    for kind in ("averaged", "mbc", "periodic"):
        ctrl = fb if kind == "averaged" else periodic_feedback(c, kind, beta=1e-8, q_weights=q, orbit=c.controller.orbit)
        rows[f"atmd {kind} lqr"] = {"reduced": measure(run_model("reduced", replace(c, controller=ctrl)), 12.1)}
        print(kind, rows[f"atmd {kind} lqr"], flush=True)
    if a.multibody:
        for label in ("none", "tmd", "atmd paper control", "atmd", "atmd lqg", "ccatmd paper control", "ccatmd",
                      "ccatmd lqg"):
            rows[label]["multibody"] = measure(run_model("multibody", cases[label]), 12.1)
            print(label, "multibody", rows[label]["multibody"], flush=True)
    with open(a.out, "w") as f:
        json.dump({"seed": a.seed, "case": base, "rows": rows}, f, indent=1, default=float)


if __name__ == "__main__":
    main()
