"""`ccatmd matrices`: the reduced model's mass, damping and stiffness matrices and forcing at a time.

Exit status: 0 computed; 2 bad input.
"""
from __future__ import annotations

import numpy as np

from turbine.errors import check_range

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("matrices", help="the reduced model's M, C, K at a time")
    options.add_turbine(p)
    options.add_json(p)
    options.add_devices(p)
    options.add_reduced(p)
    p.add_argument("--time", type=float, default=0.0, help="time [s], 0 .. 1e6 (default 0)")
    p.set_defaults(run=run, show=show)


def run(args) -> tuple[int, dict]:
    from reduced_model.variants import reduced_variant
    from turbine.case import Case
    from turbine.devices import make_devices
    tb = options.turbine_from(args)
    t = check_range("--time", args.time, 0.0, 1e6, "s")
    rpm = options.rotor_speed(args)
    case = Case(tb, make_devices(args.device, tb, cable_tension_n=args.tension or 100e3, rpm=rpm), rpm=rpm,
                cable_model=options.REDUCED_CABLES[args.reduced_cable])
    m = reduced_variant(args.reduced).matrices(case, t)
    out = {"device": args.device, "reduced": args.reduced, "time_s": t, "rpm": case.rpm, "dofs": m["dofs"],
           "M": m["M"].tolist(), "C": m["C"].tolist(), "K": m["K"].tolist(), "forcing_N": m["forcing_N"].tolist()}
    if case.devices.has_cables:
        out["K_cable"] = m["K_cable"].tolist()
        out["cable_model"] = options.REDUCED_CABLES[args.reduced_cable]
    return EXIT_OK, out


def show(out) -> None:
    np.set_printoptions(linewidth=200, precision=4)
    print("DOFs:", " ".join(out["dofs"]))
    for k in ("M", "C", "K"):
        print(f"{k} at t = {out['time_s']:g} s:")
        print(np.array(out[k]))
