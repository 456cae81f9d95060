"""`ccatmd paper`: the paper's case table (docs/model.md §8) on both models, ours beside theirs;
writes report.md, the figures and paper.rrd to --out, the finished runs under <out>/runs while it
works (picked up again with --resume; removed once the outputs are written, unless --keep-runs).

Exit status: 0 the table is made; 2 bad input (nothing written); 3 a solver failed.
"""
from __future__ import annotations

from turbine.errors import ModelInputError, check_range

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("paper", help="the paper's case table on both models, ours beside theirs")
    # the paper's cases are at 12.1 rpm, the NREL 5 MW's: no --rpm
    options.add_turbine(p, rpm=False)
    options.add_json(p)
    p.add_argument("--seeds", type=int, default=3, help="turbulence seeds for the reduced model, 1..50 (default 3)")
    options.add_time(p, dt=False, duration_help="simulated time per run [s], 10..3600 (default 600)")
    g = p.add_argument_group("wind and aerodynamics")
    g.add_argument("--pitch", default="0", metavar="DEG|schedule",
                   help="fixed pitch [deg], -10..90; default 0: the paper's case (its loads are at zero pitch, unlike "
                        "the other commands' default); schedule: the turbine's steady schedule")
    options.add_shear(g)
    p.add_argument("--no-multibody", action="store_true", help="the reduced model only")
    options.add_reduced(p)
    p.add_argument("--multibody-seeds", type=int, default=1,
                   help="seeds run on the multibody model too, 1..--seeds (default 1)")
    # the multibody columns include two-way aerodynamics, which only the geometrically exact blade has
    options.add_multibody(p, blade=False)
    options.add_run_store(p, out="ccatmd-paper", resume=False)
    options.add_workers(p, "the multibody runs")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(run=run, show=show)


def _pitch(args) -> float | None:
    if str(args.pitch).lower() == "schedule":
        return None
    try:
        pitch = float(args.pitch)
    except ValueError:
        raise ModelInputError(f"--pitch = {args.pitch!r} is not a number or 'schedule'") from None
    return check_range("--pitch", pitch, -10, 90, "deg")


def run(args) -> tuple[int, dict]:
    from validation.output import atomic_write_text
    from validation.paper import paper_markdown, run_paper
    from validation.plots import plot_comparison
    from validation.recording import record_runs, validation_blueprint
    seeds = int(check_range("--seeds", args.seeds, 1, 50))
    dur = check_range("--duration", args.duration, 10.0, 3600.0, "s")
    pitch = _pitch(args)
    alpha = options.shear(args)
    tb = options.turbine_from(args)
    if tb.operating.name != "NREL 5 MW":
        raise ModelInputError(f"--turbine: `paper` runs the paper's cases, which are the NREL 5 MW's (12.1 rpm, its "
                              f"blade and devices); {tb.operating.name} is not supported here (use validate or simulate)")
    mb_seeds = int(check_range("--multibody-seeds", args.multibody_seeds, 1, seeds))
    workers = options.workers(args)
    out_dir = options.output_folder(args)
    p = run_paper(tb, seeds, dur, multibody=not args.no_multibody, pitch_deg=pitch,
                  mb_options=options.multibody_options(args), verbose=not args.quiet, multibody_seeds=mb_seeds,
                  workers=workers, shear_exponent=alpha, scheduler=args.scheduler, run_store=out_dir / "runs",
                  resume=args.resume, reduced=args.reduced)
    figs = {}
    for wind in (12, 18):
        sub = {k: v for k, v in p["runs"].items() if k.startswith(f"{wind}_")}
        for dof, what in (("q1_in", "in-plane tip"), ("q1_out", "out-of-plane tip"), ("d1", "damper stroke")):
            name = f"paper_{wind}ms_{dof}.png"
            plot_comparison(out_dir / name, sub, dof, f"{wind} m/s: blade 1 {what} (last 100 s)",
                            models=("reduced_paper_cable", "reduced", "multibody"))
            figs[f"{wind} m/s {what}"] = name
    rrd = out_dir / "paper.rrd"
    labels = [k for k in p["runs"] if "multibody" in p["runs"][k]]
    record_runs(rrd, p["runs"], loads=p["loads"], blueprint=validation_blueprint(labels or list(p["runs"]), runs=p["runs"],
                                                rotor_label=(labels or [None])[-1]),
                markdown=None)
    atomic_write_text(out_dir / "report.md", paper_markdown(p, figs, rrd.name))
    options.finish_run_store(args, out_dir)
    return EXIT_OK, {"cases": p["cases"], "seeds": seeds, "multibody_seeds": p["multibody_seeds"],
                     "clipped_fraction": p["clipped_fraction"], "duration_s": dur, "multibody": not args.no_multibody,
                     "pitch_deg": pitch, "wall_s": p["wall_s"], "report": str(out_dir / "report.md"), "rrd": str(rrd)}


def show(out) -> None:
    for row in out["cases"]:
        ours = row["ours"].get("reduced_paper_cable", {}).get("p2p_reduction_pct")
        paper = row["paper"].get("p2p_reduction_pct")
        print(f"  {row['case']:14s} p2p reduction: paper {paper if paper is not None else '-'}, "
              f"ours (reduced, paper cable) {ours['mean']:.1f} ± {ours['std']:.1f}" if ours else f"  {row['case']}")
    print(f"report {out['report']}, recording {out['rrd']}")
