"""`ccatmd validate`: the reduced model cross-checked against the multibody model; writes
report.md, the figures, validate.rrd, validate.parquet and validate_openfast.parquet to --out; the finished runs under
<out>/runs while it works (picked up again with --resume after an interruption; removed once
the outputs are written, unless --keep-runs).

Exit status: 0 every check passes; 1 a check failed; 2 bad input (nothing written); 3 a solver failed.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from turbine.errors import check_range

from . import options
from .exit_codes import EXIT_CHECK_FAILED, EXIT_OK

__all__ = ["add_parser", "run", "show", "write_validation_outputs"]


def add_parser(sub) -> None:
    p = sub.add_parser("validate", help="cross-check the reduced model against the multibody model")
    options.add_turbine(p)
    options.add_json(p)
    options.add_reduced(p)
    p.add_argument("--quick", action="store_true",
                   help="60 s runs of none / tmd / ccatmd200, one-way and two-way, and the two steady OpenFAST cases "
                        "(about 2.5 minutes on two cores)")
    options.add_time(p, duration=None, dt=False, duration_help="simulated time per run [s], 10..3600 (default 600, "
                                                               "with --quick 60)")
    options.add_seed(p)
    g = p.add_argument_group("wind and aerodynamics")
    options.add_shear(g)
    p.add_argument("--openfast", default=None, metavar="PATH",
                   help="rerun the OpenFAST cases with this executable (v5.0.0) instead of reading the shipped "
                        "results (docs/openfast.md)")
    # the geometrically exact blade is the reference; validate runs the floating-frame one itself
    options.add_multibody(p, blade=False)
    options.add_run_store(p, out="ccatmd-validate", resume=False)
    options.add_workers(p, "the independent multibody runs")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(run=run, show=show)


def write_validation_outputs(v: dict, out_dir: Path, seed: int) -> Path:
    """report.md, the figures, validate.rrd and validate.parquet (the against-OpenFAST cases'
    series apart, in validate_openfast.parquet) of a validation run in out_dir."""
    from validation.output import atomic_write_text
    from validation.plots import plot_campbell, plot_comparison, plot_spectra
    from validation.recording import record_runs, validation_blueprint
    from validation.report import check_table, validation_markdown
    figs = {}
    for name, fn in (("in_plane_tip.png", lambda p: plot_comparison(p, v["runs"], "q1_in", "blade 1 in-plane tip: reduced vs multibody")),
                     ("out_of_plane_tip.png", lambda p: plot_comparison(p, v["runs"], "q1_out", "blade 1 out-of-plane tip")),
                     ("in_plane_spectra.png", lambda p: plot_spectra(p, v["runs"], "q1_in", "blade 1 in-plane tip spectra")),
                     ("campbell.png", lambda p: plot_campbell(p, v["campbell"]))):
        fn(out_dir / name)
        figs[name[:-4].replace("_", " ")] = name
    rrd = out_dir / "validate.rrd"
    md = validation_markdown(v, figs, seed, rrd.name)
    labels = [k for k in v["runs"] if "multibody" in v["runs"][k] and not v["runs"][k]["multibody"].failed]
    freq_md = "\n".join(md.split("## Frequencies (Hz)")[1].split("## Responses")[0].splitlines())
    runs = {**v["runs"], **v.get("openfast_runs", {})}     # OpenFAST's series beside ours, a tab per case
    record_runs(rrd, runs, loads=v["loads"], markdown="# Checks\n\n" + check_table(v["checks"]),
                blueprint=validation_blueprint(labels + list(v.get("openfast_runs", {})), runs=runs,
                                               rotor_label=labels[-1] if labels else None),
                documents={"frequencies": "# Frequencies (Hz)\n" + freq_md, "report_full": md}, rotor_labels=set(labels),
                parquet_apart={"_openfast": list(v.get("openfast_runs", {}))})
    atomic_write_text(out_dir / "report.md", md)
    return rrd


def run(args) -> tuple[int, dict]:
    from validation.checks import ValidationPlan, run_validation
    plan = ValidationPlan.quick() if args.quick else ValidationPlan()
    if args.duration is not None:
        plan = replace(plan, duration_s=check_range("--duration", args.duration, 10.0, 3600.0, "s"))
    plan = replace(plan, seed=options.seed(args), rpm=options.rotor_speed(args), shear_exponent=options.shear(args),
                   reduced=args.reduced)
    if args.openfast:
        from openfast_model.runner import find_openfast
        plan = replace(plan, openfast_executable=str(find_openfast(args.openfast)))
    mbo = options.multibody_options(args)
    tb = options.turbine_from(args)
    workers = options.workers(args)
    out_dir = options.output_folder(args)
    v = run_validation(tb, plan, mbo, verbose=not args.quiet, workers=workers, scheduler=args.scheduler,
                       run_store=out_dir / "runs", resume=args.resume)
    rrd = write_validation_outputs(v, out_dir, plan.seed)
    options.finish_run_store(args, out_dir)
    from validation.checks.improved_gaps import gap_rows
    result = {"passed": v["passed"], "checks": [c.as_dict() for c in v["checks"]],
              "n_checks": len(v["checks"]), "n_failed": sum(not (c.passed or c.indicative) for c in v["checks"]),
              "n_indicative": sum(c.indicative for c in v["checks"]), "calibrations": v["calibrations"],
              "findings": [{k: f[k] for k in f if k != "detail"} | ({"detail": f["detail"]} if "detail" in f else {})
                           for f in v["findings"]],
              "frequencies": v["frequencies"], "campbell": v["campbell"], "quick": bool(args.quick),
              "plan": v["plan"], "seed": plan.seed, "n_elements": v["n_elements"], "wall_s": v["wall_s"],
              "multibody_sections": v.get("multibody_sections"), "reduced_blade": v.get("reduced_blade"),
              "openfast": v.get("openfast_metrics", {}), "reduced": plan.reduced,
              "gaps_against_the_paper_model": gap_rows(v),
              "report": str(out_dir / "report.md"), "rrd": str(rrd), "parquet": str(rrd.with_suffix(".parquet"))}
    if v.get("openfast_runs"):
        result["parquet_openfast"] = str(rrd.with_name(rrd.stem + "_openfast.parquet"))
    return (EXIT_OK if v["passed"] else EXIT_CHECK_FAILED), result


def show(out) -> None:
    for c in out["checks"]:
        mark = ("pass" if c["passed"] else "FAIL") if not c.get("indicative") else ("ind." if c["passed"] else "ind!")
        print(f"  [{mark}] {c['name']:58s} {c['value']!s:>12.10} (ref {c['reference']!s:.8}, tol {c['tolerance']:g}, {c['kind']})")
    for f in out["findings"]:
        print(f"  * {f['name']}: {f['text']}")
    n = out["n_checks"] - out.get("n_indicative", 0)
    print(f"{n - out['n_failed']} of {n} checks pass ({out.get('n_indicative', 0)} indicative); report {out['report']}, "
          f"recording {out['rrd']}")
