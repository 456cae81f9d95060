"""`ccatmd stability`: the Floquet analysis of the periodic system (the reduced model), open loop
or closed with the LQR designed with the paper's weights (Q = I, Eq. 50).

Exit status: 0 computed (stable or not: the verdict is in the output); 2 bad input.
"""
from __future__ import annotations

import math
from dataclasses import replace

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("stability", help="Floquet analysis of the periodic system")
    options.add_turbine(p)
    options.add_json(p)
    options.add_devices(p)
    options.add_damper_tuning(p)
    # a linear analysis: no stroke or force limits, and the paper's LQR weights
    options.add_control(p, limits=False)
    options.add_reduced(p)
    g = p.add_argument_group("wind and aerodynamics")
    options.add_aero(g)
    options.add_wind(g, default=12.0,
                     help="steady uniform wind [m/s] of the two-way aerodynamic damping (default 12; used with "
                          "--aero two-way)")
    p.set_defaults(run=run, show=show)


def run(args) -> tuple[int, dict]:
    from reduced_model.design import design_lqr
    from reduced_model.variants import reduced_variant
    from turbine.case import Case
    from validation.runs import devices_for, for_turbine
    tb = options.turbine_from(args)
    o = for_turbine(tb, options.run_options(args))
    case = Case(tb, devices_for(tb, o), rpm=o.rpm, cable_model=o.cable)
    if o.device in ("atmd", "ccatmd"):
        fb, _ = design_lqr(case, o.design, reference="zero")
        case = replace(case, controller=fb)
    if o.aero == "two-way":
        from validation.damping import steady_case
        case = replace(case, loads=steady_case(tb, o.wind_m_s, o.rpm, duration_s=1.0).loads, aero="two-way")
    r = reduced_variant(args.reduced).floquet_stability(case)
    out = {"device": o.device, "reduced": args.reduced, "rpm": o.rpm, "cable": o.cable if o.device == "ccatmd" else None, "aero": o.aero,
           "wind_m_s": o.wind_m_s if o.aero == "two-way" else None,
           "stable": r["stable"], "max_floquet_multiplier": r["max_floquet_multiplier"],
           "max_floquet_exponent_real_1_s": r["max_floquet_exponent_real_1_s"],
           "n_states": r["n_states"], "period_s": r["period_s"],
           "closed_loop": case.controller.design if case.controller is not None else "open loop"}
    if o.device in ("tmd", "atmd", "ccatmd"):
        blade = case.devices.blade[0]
        out["blade_damper_stiffness_N_m"] = blade.stiffness_n_m
        out["blade_damper_effective_stiffness_N_m"] = blade.stiffness_n_m - blade.mass_kg * (o.rpm * math.pi / 30) ** 2
    return EXIT_OK, out


def show(out) -> None:
    print(f"{out['device']} at {out['rpm']:g} rpm ({out['closed_loop']}): "
          f"{'stable' if out['stable'] else 'NOT stable'}, max |Floquet multiplier| = {out['max_floquet_multiplier']:.6f}")
