"""`ccatmd loads`: turbulent BEM loads on the blades and the nacelle, generalized per DOF (the
paper's Eq. 47; Fig. 8 with --plot).

Exit status: 0 computed; 2 bad input; 3 the BEM iteration did not converge.
"""
from __future__ import annotations

import time

import numpy as np

from turbine.errors import ModelInputError

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("loads", help="turbulent BEM loads, generalized per DOF")
    options.add_turbine(p)
    options.add_json(p)
    options.add_time(p)
    options.add_seed(p)
    g = p.add_argument_group("wind and aerodynamics")
    options.add_wind(g, default=None, help="mean hub wind [m/s] (required unless --bts gives it)")
    options.add_turbulence(g)
    options.add_pitch(g)
    options.add_shear(g)
    options.add_wind_field(g)
    g.add_argument("--grid", type=int, default=11, help="turbulence grid points per side (default 11)")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="plot blade 1's loads (the paper's Fig. 8)")
    p.set_defaults(run=run, show=show)


def _stat(x) -> dict:
    return {"mean": float(np.mean(x)), "std": float(np.std(x)), "min": float(np.min(x)), "max": float(np.max(x))}


def run(args) -> tuple[int, dict]:
    from turbine.loads import gravity_generalized, make_loads
    from turbine.turbulence import read_bts
    tb = options.turbine_from(args)
    if args.plot:
        from validation.output import check_writable
        check_writable(args.plot)
    t0 = time.perf_counter()
    fld = read_bts(args.bts) if args.bts else None
    wind = args.wind if fld is None or args.wind is not None else fld.mean_wind_m_s
    if wind is None:
        raise ModelInputError("--wind is required (or --bts FILE)")
    L = make_loads(tb, wind, args.ti, options.seed(args), args.duration, args.dt, options.rotor_speed(args),
                   args.pitch, field_=fld, n_grid=args.grid, shear_exponent=options.shear(args),
                   allow_beyond_cut_out=args.allow_beyond_cut_out)
    wall = time.perf_counter() - t0
    g = gravity_generalized(tb, L.t, L.rpm)
    out = {"wind_m_s": wind, "ti": args.ti, "seed": args.seed, "duration_s": args.duration,
           "pitch_deg": L.pitch_deg, "rpm": L.rpm, "field": L.meta["field"],
           "in_plane_N": _stat(L.generalized["q1_in"] + g["q1_in"]),
           "out_of_plane_N": _stat(L.generalized["q1_out"]),
           "aero_in_plane_N": _stat(L.generalized["q1_in"]),
           "gravity_in_plane_N": _stat(g["q1_in"]),
           "nacelle_fore_aft_N": _stat(L.generalized["qn_out"]),
           "nacelle_side_side_N": _stat(L.generalized["qn_in"]),
           "hub_wind_m_s": _stat(L.hub_wind), "wall_s": wall,
           "note": "in_plane_N is aero + gravity (Eq. 47); out_of_plane_N is aero (no gravity out of plane)"}
    if args.plot:
        from validation.plots import plot_loads
        plot_loads(args.plot, L.t, L.generalized["q1_in"] + g["q1_in"], L.generalized["q1_out"],
                   f"blade 1 generalized loads, U = {wind:g} m/s, TI = {args.ti:g}, seed {args.seed}, "
                   f"pitch {L.pitch_deg:.2f} deg")
        out["plot"] = str(args.plot)
    return EXIT_OK, out


def show(out) -> None:
    for k in ("in_plane_N", "out_of_plane_N", "hub_wind_m_s"):
        v = out[k]
        print(f"{k:16s} mean {v['mean']:12.4g}  std {v['std']:12.4g}  min {v['min']:12.4g}  max {v['max']:12.4g}")
    print(f"pitch {out['pitch_deg']:.2f} deg, {out['wall_s']:.2f} s")
