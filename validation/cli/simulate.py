"""`ccatmd simulate`: one run of a model (reduced or multibody) under turbulent loads.

Exit status: 0 the run finished; 2 bad input; 3 a solver failed (the time integration stopped:
NaN, divergence or Newton; with --json the output still says where, failed_at_s).
"""
from __future__ import annotations

import sys
from pathlib import Path

from turbine.errors import ModelInputError

from . import options
from .exit_codes import EXIT_OK, EXIT_SOLVER_FAILED

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("simulate", help="one run of a model under turbulent loads")
    options.add_turbine(p)
    options.add_json(p)
    options.add_time(p)
    options.add_seed(p)
    p.add_argument("--model", default="reduced", choices=("reduced", "multibody"),
                   help="which model runs: reduced (default) or multibody")
    options.add_reduced(p)
    g = p.add_argument_group("wind and aerodynamics")
    options.add_wind(g, default=12.0, help="mean hub wind [m/s] (default 12)")
    options.add_turbulence(g)
    options.add_pitch(g)
    options.add_shear(g)
    options.add_aero(g)
    options.add_wind_field(g)
    options.add_devices(p)
    options.add_damper_tuning(p)
    options.add_control(p)
    p.add_argument("--allow-unstable", action="store_true",
                   help="run a passive case the Floquet analysis calls unstable (a TMD tuned at 1P)")
    options.add_multibody(p)
    p.add_argument("--rrd", default=None, metavar="FILE.rrd",
                   help="record the run to a Rerun file (and its full-rate series to FILE.parquet)")
    p.set_defaults(run=run, show=show)


def run(args) -> tuple[int, dict]:
    from turbine.frames import SIGN_CONVENTION
    from validation.runs import build_case, run_model
    if args.rrd:
        from validation.output import check_writable
        check_writable(args.rrd)
    tb = options.turbine_from(args)
    o = options.run_options(args, shear_exponent=options.shear(args))
    mb = options.multibody_options(args, progress=o.duration_s >= 30) if args.model == "multibody" else None
    if mb is not None and mb.blade == "ffrf" and o.aero != "one-way":
        # refused before the loads and the controller are made, not after
        raise ModelInputError("--multibody-blade ffrf takes --aero one-way only (two-way: --multibody-blade ge)")
    case, loads, info = build_case(tb, o)
    res = run_model(args.model, case, mb, args.reduced)
    out = {"model": args.model, "reduced": args.reduced if args.model == "reduced" else None, "device": o.device, "cable": o.cable, "tension_N": o.tension_n,
           "wind_m_s": o.wind_m_s, "ti": o.ti, "seed": o.seed, "rpm": o.rpm, "pitch_deg": loads.pitch_deg,
           "aero": o.aero,
           **res.stats(), "loads_wall_s": info.get("loads_wall_s", 0.0),
           "controller": info.get("design", ""), "stroke_limit_m": info["run_options"].stroke_limit_m,
           "stroke_exceeded": bool(res.meta.get("stroke_exceeded", False)),
           "inputs_hash": res.meta["inputs_hash"]}
    if args.model == "multibody":
        out.update(n_elements=res.meta["n_elements"], blade=res.meta["blade"], multibody_cable=mb.cable,
                   solver_step_s=res.meta.get("solver_step_s"), solver=res.meta.get("solver"),
                   stop_hits=res.meta.get("stop_hits"), initial_tension_N=res.meta.get("initial_tension_N"))
    out["sign_convention"] = SIGN_CONVENTION
    if case.loads is not None:
        from reduced_model.variants import reduced_variant
        out["static_in_plane_split_m"] = reduced_variant(args.reduced).static_in_plane_split(case)
    if res.failed:
        out["failed_at_s"] = float(res.t[-1]) if res.t.size else 0.0
    if "stroke_aware" in info:
        out["stroke_aware"] = info["stroke_aware"]
    if args.rrd:
        from validation.recording import record_runs
        record_runs(args.rrd, {f"{o.device}": {args.model: res}}, loads=loads)
        out["rrd"] = str(args.rrd)
        out["parquet"] = str(Path(args.rrd).with_suffix(".parquet"))
    if res.failed:
        print(f"ccatmd: solver failure: {res.message}", file=sys.stderr)
        return EXIT_SOLVER_FAILED, out
    return EXIT_OK, out


def show(out) -> None:
    a, b = out["tip_in_plane_m"], out["tip_out_of_plane_m"]
    print(f"{out['model']} / {out['device']}: in-plane tip p2p {a['p2p']:.3f} m, peak {a['peak']:.3f} m, "
          f"std {a['std']:.3f} m; out-of-plane p2p {b['p2p']:.3f} m; stroke max {out['stroke_max_m']:.2f} m; "
          f"force max {out['force_max_N']:.0f} N; {out['wall_s'] * 1e3:.0f} ms")
    print(f"  in-plane tip mean {a['mean']:+.3f} m, out-of-plane mean {b['mean']:+.3f} m "
          "(in-plane + toward the leading edge, out-of-plane + downwind)")
    sp = out.get("static_in_plane_split_m")
    if sp:
        print(f"  static in-plane tip under the mean loads ({out.get('reduced') or 'paper'} reduced model): tangential load {sp['tangential_m']:+.3f} m, "
              f"flap-edge coupling {sp['coupling_m']:+.3f} m, total {sp['total_m']:+.3f} m")
