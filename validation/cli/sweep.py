"""`ccatmd sweep`: parameter sweeps x seeds x models on Dask, resumable (validation/sweep.py);
writes one row per case under --out and the table sweep.parquet.

Exit status: 0 every case ran; 1 a case failed (its row in the table says why); 2 bad input.
"""
from __future__ import annotations

from pathlib import Path

from turbine.errors import ModelInputError, check_range

from . import options
from .exit_codes import EXIT_CHECK_FAILED, EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    from validation.sweep import SWEEP_PARAMS
    p = sub.add_parser("sweep", help="parameter sweeps and seeds on Dask, resumable")
    # the cases load their turbine on the workers with its own BeamDyn blade, if any: no --beamdyn
    options.add_turbine(p, beamdyn=False)
    options.add_json(p)
    options.add_time(p, duration_help="simulated time per case [s], 1..3600 (default 600)")
    p.add_argument("--param", action="append", metavar="NAME=V1,V2,...",
                   help="a swept parameter (repeatable): " + ", ".join(SWEEP_PARAMS))
    p.add_argument("--seeds", type=int, default=6, help="turbulence seeds per combination, 1..1000 (default 6, IEC's)")
    p.add_argument("--model", default="reduced", choices=("reduced", "multibody", "all"),
                   help="which model runs each case: reduced (default), multibody or all")
    options.add_reduced(p)
    g = p.add_argument_group("wind and aerodynamics")
    options.add_wind(g, default=12.0, help="mean hub wind [m/s] (default 12; or --param wind=...)")
    options.add_turbulence(g)
    options.add_shear(g)
    options.add_devices(p)
    options.add_workers(p, "the cases")
    options.add_run_store(p, out="ccatmd-sweep", resume=True, overwrite=False)
    p.set_defaults(run=run, show=show)


def run(args) -> tuple[int, dict]:
    from validation.output import atomic_path, check_writable
    from validation.plots import plot_sweep
    from validation.sweep import parse_params, results_table, run_sweep, sweep_cases
    params = parse_params(args.param)
    if not params:
        raise ModelInputError("--param NAME=V1,V2,... is required (at least one)")
    seeds = int(check_range("--seeds", args.seeds, 1, 1000))
    models = ["reduced", "multibody"] if args.model == "all" else [args.model]
    n_workers = options.workers(args)
    out_dir = Path(args.out)
    if out_dir.exists() and not out_dir.is_dir():
        raise ModelInputError(f"--out {out_dir}: exists and is not a folder")
    check_writable(out_dir)          # its parent must exist and be writable; created once connected
    base = {"options": {"device": args.device, "duration_s": check_range("--duration", args.duration, 1.0, 3600.0, "s"),
                        "dt_s": args.dt, "wind_m_s": args.wind, "ti": args.ti, "rpm": options.rotor_speed(args),
                        "cable": options.REDUCED_CABLES[args.reduced_cable], "tension_n": args.tension,
                        "shear_exponent": options.shear(args)},
            "turbine": args.turbine, "mode_shapes": args.mode_shapes, "reduced": args.reduced}
    specs = sweep_cases(params, seeds, models, base)
    stats = run_sweep(specs, out_dir, workers=n_workers, scheduler=args.scheduler, resume=args.resume, progress=True)
    df = results_table(specs, out_dir)
    table = out_dir / "sweep.parquet"
    with atomic_path(table) as tmp:
        df.to_parquet(tmp, index=False)
    out = {"runs": stats["total"], "computed": stats["computed"], "reused": stats["reused"],
           "failed": int(df["failed"].astype(bool).sum()) if "failed" in df else 0, "wall_s": stats["wall_s"],
           "table": str(table), "params": params, "seeds": seeds, "models": models}
    first = next(iter(params))
    if first not in ("device", "cable") and "reduction_tip_in_plane_p2p_m_pct" in df:
        plot = out_dir / f"sweep_{first}.png"
        plot_sweep(plot, df, first, title=f"in-plane tip p2p reduction vs {first} ({seeds} seeds)")
        out["plot"] = str(plot)
        d = df[(~df["baseline"].astype(bool)) & (~df["failed"].astype(bool))]
        out["reduction_p2p_mean_by_value"] = {str(k): float(v) for k, v in
                                              d.groupby(f"param_{first}")["reduction_tip_in_plane_p2p_m_pct"].mean().items()}
        out["root_edge_del_reduction_mean_by_value"] = {str(k): float(v) for k, v in
                                                        d.groupby(f"param_{first}")["reduction_root_edge_del_nm_pct"].mean().items()}
    return (EXIT_OK if out["failed"] == 0 else EXIT_CHECK_FAILED), out


def show(out) -> None:
    print(f"{out['runs']} cases ({out['computed']} computed, {out['reused']} reused, {out['failed']} failed) in "
          f"{out['wall_s']:.1f} s; table {out['table']}" + (f", plot {out['plot']}" if "plot" in out else ""))
