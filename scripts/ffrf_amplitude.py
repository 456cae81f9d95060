"""The floating-frame blade against the geometrically exact one as the loads grow: the same
60 s uncontrolled one-way case (12 m/s, TI 10 %, seed 1) with the aerodynamic loads scaled by
0.05, 0.25 and 1 without gravity, and 1 with it, blade-1 tip correlation and std ratio, in and
out of plane. Shows whether the formulations part with the deflection (docs/ffrf.md).
Run:  python scripts/ffrf_amplitude.py [--duration 60]"""
from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

from multibody_model import MultibodyOptions, simulate
from turbine import load_turbine
from validation.runs import RunOptions, build_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0)
    a = ap.parse_args()
    tb = load_turbine()
    case0, _, _ = build_case(tb, RunOptions(device="none", duration_s=a.duration))
    rows = []
    for scale, gravity in ((0.05, False), (0.25, False), (1.0, False), (1.0, True)):
        d = case0.loads.distributed
        loads = replace(case0.loads, distributed=dict(d, pN=np.asarray(d["pN"]) * scale, pT=np.asarray(d["pT"]) * scale))
        case = replace(case0, loads=loads, gravity=gravity)
        r = {b: simulate(case, MultibodyOptions(blade=b)) for b in ("ge", "ffrf")}
        row = {"load_scale": scale, "gravity": gravity}
        for n in ("q1_in", "q1_out"):
            x, y = r["ge"].dof(n), r["ffrf"].dof(n)
            row[n] = {"correlation": float(np.corrcoef(x, y)[0, 1]), "std_ratio": float(y.std() / x.std()),
                      "mean_ge_m": float(x.mean())}
        rows.append(row)
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
