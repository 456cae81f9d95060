"""The `ccatmd` command line (contract: shared/spec/CLI.md).

Exit status: 0 success, 1 a validation check failed, 2 bad input (the message names the option
and the allowed range). With --json exactly one JSON object goes to stdout; logs go to stderr.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from turbine.constants import (MAX_ROTOR_SPEED_RPM, NREL_TOWER_FA_HZ, NREL_TOWER_SS_HZ,
                               PAPER_BLADE_IN_PLANE_HZ, PAPER_BLADE_OUT_OF_PLANE_HZ,
                               PAPER_ROTOR_SPEED_RPM)
from turbine.errors import Interrupted, ModelInputError, SolverError, check_range, interrupt_signal
from turbine.modeshapes import MODE_SHAPE_SOURCES

__all__ = ["main"]

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise ModelInputError(message)


def _common(p: argparse.ArgumentParser, *, duration=False, seed=False):
    p.add_argument("--turbine", default=None, metavar="PATH|NAME",
                   help="an OpenFAST .fst (the ElastoDyn, AeroDyn and BeamDyn files it names), an ElastoDyn main "
                        "file, a folder holding one of either, or a packaged turbine: nrel5mw (default), iea15mw")
    p.add_argument("--mode-shapes", default="auto", choices=("auto",) + MODE_SHAPE_SOURCES,
                   help="reduced model's blade mode shapes: the paper's Eq. 49 (fitted to the NREL 5 MW), the deck's "
                        "polynomials, or computed from the deck's sections (FE); auto (default): the paper's for the "
                        "NREL 5 MW, computed for another turbine")
    p.add_argument("--rpm", type=float, default=None,
                   help="rotor speed [rpm] (default: the turbine's rated speed; NREL 5 MW 12.1, the paper's)")
    p.add_argument("--beamdyn", default=None, metavar="FILE|none",
                   help="BeamDyn main file: the blade of both models (sections, damping); default: the one an .fst "
                        "names, else one beside the ElastoDyn main file, if any; none: the ElastoDyn blade")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    if duration:
        p.add_argument("--duration", type=float, default=600.0, help="simulated time [s]")
        p.add_argument("--dt", type=float, default=0.01, help="time step [s]")
    if seed:
        p.add_argument("--seed", type=int, default=1, help="turbulence seed")


def _turbine(args):
    from turbine import load_turbine
    bd = getattr(args, "beamdyn", None)
    if bd is not None and bd.lower() == "none":
        bd = ""
    elif bd is not None and not Path(bd).is_file():
        raise ModelInputError(f"--beamdyn {bd}: no such file (a BeamDyn main file, or none)")
    tb = load_turbine(args.turbine, mode_shape_source=args.mode_shapes, beamdyn=bd)
    sections = getattr(args, "sections", "auto")
    if tb.beamdyn is not None and sections not in ("auto", "beamdyn"):
        raise ModelInputError(f"--sections {sections}: this turbine has a BeamDyn blade ({tb.beamdyn.path.name}), "
                              f"which the reduced model carries; the two models would have different blades "
                              f"(--beamdyn none for the ElastoDyn blade in both)")
    return tb


def _mb_options(args, progress: bool = False):
    from multibody_model import MultibodyOptions
    n_el = getattr(args, "elements", None)
    n_el = MultibodyOptions.n_elements if n_el is None else int(check_range("--elements", n_el, 4, 400))
    return MultibodyOptions(n_elements=n_el, cable=getattr(args, "mb_cable", "steel"),
                            sections=getattr(args, "sections", "auto"), blade=getattr(args, "blade", "ge"),
                            progress=progress)


def _seed(args) -> int:
    """--seed: a non-negative integer below 2^32 (numpy's seed range)."""
    return int(check_range("--seed", getattr(args, "seed", 1), 0, 2**32 - 1))


def _rpm(args) -> float:
    return check_range("--rpm", args.rpm, 0.0, MAX_ROTOR_SPEED_RPM, "rpm")


# --- frequencies ----------------------------------------------------------------------------
def _cmd_frequencies(args) -> tuple[int, dict]:
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    rpm = _rpm(args)
    models = ["reduced", "multibody"] if args.model == "all" else [args.model]
    if args.aero == "two-way" and args.wind is None:
        raise ModelInputError("--aero two-way needs --wind (the steady wind of the aerodynamic damping) [m/s]")
    tb = _turbine(args)
    op = tb.operating
    if op.name == "NREL 5 MW":
        refs = {"blade_in_plane_hz": {"value": PAPER_BLADE_IN_PLANE_HZ, "source": "paper Table 1"},
                "blade_out_of_plane_hz": {"value": PAPER_BLADE_OUT_OF_PLANE_HZ, "source": "paper Table 1"},
                "tower_side_side_hz": {"value": NREL_TOWER_SS_HZ, "source": "NREL report Table 9-1 (FAST)"},
                "tower_fore_aft_hz": {"value": NREL_TOWER_FA_HZ, "source": "NREL report Table 9-1 (FAST)"}}
    else:
        # the paper's Table 1 is the NREL blade's; the tower targets are this turbine's (turbine/operating.py)
        refs = {"tower_side_side_hz": {"value": op.tower_side_side_hz, "source": op.sources.get("tower_side_side_hz", "")},
                "tower_fore_aft_hz": {"value": op.tower_fore_aft_hz, "source": op.sources.get("tower_fore_aft_hz", "")}}
    out = {"rpm": rpm, "turbine": op.name, "models": {}, "references": refs}
    for name in models:
        res = {}
        for label, r in (("parked", 0.0), ("rotating", rpm)):
            if name == "multibody":
                from multibody_model.frequencies import natural_frequencies as mb_frequencies
                f = mb_frequencies(tb, r, _mb_options(args))
            else:
                f = natural_frequencies(system_for(Case(tb, make_devices("none", tb), rpm=r)))
            res[label] = {"rpm": r, **f}
        at = res["rotating"]
        entry = {k: at[k] for k in ("blade_in_plane_hz", "blade_out_of_plane_hz",
                                    "tower_side_side_hz", "tower_fore_aft_hz")}
        entry["rpm"] = rpm
        if name == "reduced":
            entry["blade"] = tb.blade_description()
        entry["parked"] = res["parked"]
        entry["rotating"] = res["rotating"]
        entry["change_with_speed_percent"] = {
            k: 100.0 * (at[k] / res["parked"][k] - 1.0) for k in
            ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz")}
        entry["deviation_from_reference_percent_parked"] = {
            k: 100.0 * (res["parked"][k] / out["references"][k]["value"] - 1.0)
            for k in out["references"]}
        out["models"][name] = entry
    if args.wind is not None:
        _frequencies_damping(args, tb, rpm, models, out)
    return EXIT_OK, out


def _frequencies_damping(args, tb, rpm, models, out):
    """Damping ratios of the collective edge and flap modes in steady wind (validation/damping.py):
    the reduced model's from the damped eigenvalues of its linearization, the multibody's from
    free decays; with --aero two-way the aerodynamic damping is in both."""
    from validation.damping import decay_damping, predicted_damping, steady_case
    out["aero"] = args.aero
    out["wind_m_s"] = args.wind
    for label, r in (("parked", 0.0), ("rotating", rpm)):
        case = steady_case(tb, args.wind, r, args.aero, pitch_deg=args.pitch)
        pred = predicted_damping(case)
        for name in models:
            if name == "reduced":
                d = {m: {"frequency_hz": v["frequency_hz"], "damping_ratio": v["damping_ratio"],
                         "structural_damping_ratio": v["structural_damping_ratio"]} for m, v in pred.items()}
                how = "damped eigenvalues of the linearization (multi-blade coordinates, collective modes)"
            else:
                d = decay_damping("multibody", case, pred, _mb_options(args))
                for m in d:
                    d[m]["predicted_damping_ratio"] = pred[m]["damping_ratio"]
                how = "free decay (collective pulse, matrix pencil) against the reduced model's linearized prediction"
            e = out["models"][name].setdefault("damping", {"method": how, "pitch_deg": case.meta["pitch_deg"]})
            e[label] = {"rpm": r, **d}


def _print_frequencies(out):
    for name, e in out["models"].items():
        print(f"{name} model (first modes, Hz; parked / {out['rpm']:g} rpm / reference)")
        for k in ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz"):
            ref = out["references"].get(k)
            tail = f" {ref['value']:8.4f}  ({ref['source']})" if ref else ""
            print(f"  {k:24s} {e['parked'][k]:8.4f} {e['rotating'][k]:8.4f}{tail}")
        if "damping" in e:
            print(f"  damping ratios at {out['wind_m_s']:g} m/s, {out['aero']} (collective modes; parked / rotating):")
            for m in ("edge", "flap"):
                print(f"    {m:5s} {100 * e['damping']['parked'][m]['damping_ratio']:7.3f} % "
                      f"{100 * e['damping']['rotating'][m]['damping_ratio']:7.3f} %")


# --- matrices -------------------------------------------------------------------------------
def _cmd_matrices(args) -> tuple[int, dict]:
    from reduced_model import system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    tb = _turbine(args)
    t = check_range("--time", args.time, 0.0, 1e6, "s")
    case = Case(tb, make_devices(args.device, tb, cable_tension_n=args.tension or 100e3,
                                 rpm=_rpm(args)), rpm=_rpm(args), cable_model=args.cable)
    s = system_for(case)
    M, C, K = s.mck(t)
    out = {"device": args.device, "time_s": t, "rpm": case.rpm, "dofs": list(s.dof_names),
           "M": M.tolist(), "C": C.tolist(), "K": K.tolist(),
           "forcing_N": s.forcing(t).tolist()}
    if case.devices.has_cables:
        out["K_cable"] = s.cable_stiffness().tolist()
        out["cable_model"] = args.cable
    return EXIT_OK, out


def _print_matrices(out):
    np.set_printoptions(linewidth=200, precision=4)
    print("DOFs:", " ".join(out["dofs"]))
    for k in ("M", "C", "K"):
        print(f"{k} at t = {out['time_s']:g} s:")
        print(np.array(out[k]))


# --- bem -----------------------------------------------------------------------------------
def _cmd_bem(args) -> tuple[int, dict]:
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    tb = _turbine(args)
    check_range("--wind", args.wind, 0.0, None, "m/s", lo_open=True)
    check_range("--pitch", args.pitch, -10.0, 90.0, "deg")
    rpm = _rpm(args)
    geo = dict(precone_deg=-tb.deck.precone_deg, tilt_deg=-tb.deck.shaft_tilt_deg) if args.deck_geometry else {}
    check_range("--shear", args.shear, 0.0, 1.0)
    sectors = args.sectors if args.sectors is not None else (8 if args.shear else 1)
    check_range("--sectors", sectors, 2 if args.shear else 1, 360, hint="--shear needs at least 2" if args.shear else "")
    inflow = {"shear_exponent": args.shear, "n_sector": int(sectors)}
    if args.shear:
        inflow["hub_height_m"] = tb.operating.hub_height_m
    r = steady_rotor(aero_for(tb), args.wind, rpm, args.pitch, correction=args.correction, **geo, **inflow)
    return EXIT_OK, {"wind_m_s": args.wind, "pitch_deg": args.pitch, "rpm": rpm,
                     "correction": args.correction, "geometry": geo or "vertical rotor (paper)", **inflow, **r}


def _print_bem(out):
    print(f"U = {out['wind_m_s']:g} m/s, {out['rpm']:g} rpm, pitch {out['pitch_deg']:g} deg: "
          f"P = {out['power_W'] / 1e3:.0f} kW, T = {out['thrust_N'] / 1e3:.0f} kN, "
          f"Cp = {out['cp']:.4f}, Ct = {out['ct']:.4f}, TSR = {out['tsr']:.2f}")


# --- loads ---------------------------------------------------------------------------------
def _stat(x):
    return {"mean": float(np.mean(x)), "std": float(np.std(x)), "min": float(np.min(x)),
            "max": float(np.max(x))}


def _cmd_loads(args) -> tuple[int, dict]:
    import time as _time
    from turbine.loads import gravity_generalized, make_loads
    from turbine.turbulence import read_bts
    tb = _turbine(args)
    if args.plot:
        from validation.output import check_writable
        check_writable(args.plot)
    t0 = _time.perf_counter()
    fld = read_bts(args.bts) if args.bts else None
    wind = args.wind if fld is None or args.wind is not None else fld.mean_wind_m_s
    if wind is None:
        raise ModelInputError("--wind is required (or --bts FILE)")
    L = make_loads(tb, wind, args.ti, _seed(args), args.duration, args.dt, _rpm(args), args.pitch,
                   field_=fld, n_grid=args.grid, shear_exponent=args.shear,
                   allow_beyond_cut_out=args.allow_beyond_cut_out)
    wall = _time.perf_counter() - t0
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


def _print_loads(out):
    for k in ("in_plane_N", "out_of_plane_N", "hub_wind_m_s"):
        v = out[k]
        print(f"{k:16s} mean {v['mean']:12.4g}  std {v['std']:12.4g}  min {v['min']:12.4g}  max {v['max']:12.4g}")
    print(f"pitch {out['pitch_deg']:.2f} deg, {out['wall_s']:.2f} s")


# --- simulate / stability ------------------------------------------------------------------
def _run_options(args):
    from validation.runs import RunOptions
    tmd_w = None
    if getattr(args, "tmd_frequency", None) is not None:
        tmd_w = (_rpm(args) * math.pi / 30.0 if str(args.tmd_frequency).upper() == "1P"
                 else 2 * math.pi * check_range("--tmd-frequency", float(args.tmd_frequency), 0.0, None,
                                                "Hz", lo_open=True))
    return RunOptions(
        device=args.device, tension_n=args.tension, wind_m_s=getattr(args, "wind", 12.0),
        ti=getattr(args, "ti", 0.1), seed=_seed(args),
        duration_s=getattr(args, "duration", 600.0), dt_s=getattr(args, "dt", 0.01), rpm=_rpm(args),
        pitch_deg=getattr(args, "pitch", None), cable=args.cable, design=args.design,
        weights=args.weights, tuning=args.tuning, rotation_corrected=args.rotation_corrected,
        tmd_frequency_rad_s=tmd_w, mass_ratio=args.mass_ratio, location_fraction=args.location,
        stroke_limit_m=args.stroke_limit, force_limit_n=args.force_limit,
        allow_beyond_cut_out=getattr(args, "allow_beyond_cut_out", False),
        bts=getattr(args, "bts", None), allow_unstable=getattr(args, "allow_unstable", False),
        aero=getattr(args, "aero", "one-way")).validate()


def _cmd_simulate(args) -> tuple[int, dict]:
    from validation.runs import build_case, run_model
    if args.rrd:
        from validation.output import check_writable
        check_writable(args.rrd)
    tb = _turbine(args)
    o = _run_options(args)
    mb = _mb_options(args, progress=args.model == "multibody" and o.duration_s >= 30) if args.model == "multibody" else None
    case, loads, info = build_case(tb, o)
    res = run_model(args.model, case, mb)
    out = {"model": args.model, "device": o.device, "cable": o.cable, "tension_N": o.tension_n,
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
    from turbine.frames import SIGN_CONVENTION
    out["sign_convention"] = SIGN_CONVENTION
    if case.loads is not None:
        from reduced_model.static_split import static_in_plane_split
        out["static_in_plane_split_m"] = static_in_plane_split(case)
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
        print(f"ccatmd: run failed: {res.message}", file=sys.stderr)
        return EXIT_CHECK_FAILED, out
    return EXIT_OK, out


def _print_simulate(out):
    a, b = out["tip_in_plane_m"], out["tip_out_of_plane_m"]
    print(f"{out['model']} / {out['device']}: in-plane tip p2p {a['p2p']:.3f} m, peak {a['peak']:.3f} m, "
          f"std {a['std']:.3f} m; out-of-plane p2p {b['p2p']:.3f} m; stroke max {out['stroke_max_m']:.2f} m; "
          f"force max {out['force_max_N']:.0f} N; {out['wall_s'] * 1e3:.0f} ms")
    print(f"  in-plane tip mean {a['mean']:+.3f} m, out-of-plane mean {b['mean']:+.3f} m "
          "(in-plane + toward the leading edge, out-of-plane + downwind)")
    sp = out.get("static_in_plane_split_m")
    if sp:
        print(f"  static in-plane tip under the mean loads (reduced model): tangential load {sp['tangential_m']:+.3f} m, "
              f"flap-edge coupling {sp['coupling_m']:+.3f} m, total {sp['total_m']:+.3f} m")


def _cmd_stability(args) -> tuple[int, dict]:
    from dataclasses import replace as _replace

    from reduced_model.design import design_lqr
    from reduced_model.stability import floquet_stability
    from turbine.case import Case
    from validation.runs import devices_for, for_turbine
    tb = _turbine(args)
    o = _run_options(args)
    o = for_turbine(tb, o)
    case = Case(tb, devices_for(tb, o), rpm=o.rpm, cable_model=o.cable)
    if o.device in ("atmd", "ccatmd"):
        fb, _ = design_lqr(case, o.design, reference="zero")
        case = _replace(case, controller=fb)
    if o.aero == "two-way":
        from validation.damping import steady_case
        case = _replace(case, loads=steady_case(tb, o.wind_m_s, o.rpm, pitch_deg=getattr(args, "pitch", None),
                                                duration_s=1.0).loads, aero="two-way")
    r = floquet_stability(case, include_cable=True)
    out = {"device": o.device, "rpm": o.rpm, "cable": o.cable if o.device == "ccatmd" else None, "aero": o.aero,
           "wind_m_s": o.wind_m_s if o.aero == "two-way" else None,
           "stable": r["stable"], "max_floquet_multiplier": r["max_floquet_multiplier"],
           "max_floquet_exponent_real_1_s": r["max_floquet_exponent_real_1_s"],
           "n_states": r["n_states"], "period_s": r["period_s"],
           "closed_loop": case.controller.design if case.controller is not None else "open loop"}
    if o.device in ("tmd", "atmd", "ccatmd"):
        out["blade_damper_stiffness_N_m"] = case.devices.blade[0].stiffness_n_m
        out["blade_damper_effective_stiffness_N_m"] = (case.devices.blade[0].stiffness_n_m
                                                       - case.devices.blade[0].mass_kg * (o.rpm * math.pi / 30) ** 2)
    return EXIT_OK, out


def _print_stability(out):
    print(f"{out['device']} at {out['rpm']:g} rpm ({out['closed_loop']}): "
          f"{'stable' if out['stable'] else 'NOT stable'}, max |Floquet multiplier| = {out['max_floquet_multiplier']:.6f}")


def _mb_args(p):
    p.add_argument("--elements", type=int, default=None,
                   help="multibody: beam elements per blade (default 24: the frequency-converged count)")
    p.add_argument("--mb-cable", default="steel", choices=("steel", "constant_tension"),
                   help="multibody cable: elastic steel (default) or an ideal constant-tension tensioner")
    p.add_argument("--sections", default="auto", choices=("auto", "beamdyn", "report", "elastodyn"),
                   help="multibody blade sections: auto = the BeamDyn deck if any, else the NREL report's Table 2-1 "
                        "if it fits the deck, else ElastoDyn with stated defaults")
    p.add_argument("--blade", default="ge", choices=("ge", "ffrf"),
                   help="multibody blade formulation: ge = geometrically exact beams (default, the reference), "
                        "ffrf = floating-frame reduced-order blades (faster, linear modes, one-way aerodynamics only)")


# --- validate / paper / view ------------------------------------------------------------
def _out_dir(args) -> Path:
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ModelInputError(f"--out {out}: exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not getattr(args, "overwrite", False):
        raise ModelInputError(f"--out {out}: the folder exists and is not empty; pass --overwrite to replace its files")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ModelInputError(f"--out {out}: cannot create the folder ({e.strerror or type(e).__name__})") from None
    from validation.output import check_writable
    check_writable(out / "report.md")
    return out


def write_validation_outputs(v: dict, out_dir: Path, seed: int) -> Path:
    """report.md, the figures, validate.rrd and validate.parquet of a validation run in out_dir."""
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
    record_runs(rrd, v["runs"], loads=v["loads"], markdown="# Checks\n\n" + check_table(v["checks"]),
                blueprint=validation_blueprint(labels, runs=v["runs"]), documents={"frequencies": "# Frequencies (Hz)\n" + freq_md,
                                                                   "report_full": md})
    atomic_write_text(out_dir / "report.md", md)
    return rrd


def _cmd_validate(args) -> tuple[int, dict]:
    from validation.checks import ValidationPlan, run_validation
    plan = ValidationPlan.quick() if args.quick else ValidationPlan()
    if args.duration is not None:
        plan = _replace_plan(plan, duration_s=check_range("--duration", args.duration, 10.0, 3600.0, "s"))
    plan = _replace_plan(plan, seed=_seed(args), rpm=_rpm(args))
    mbo = _mb_options(args)
    if mbo.blade != "ge":
        raise ModelInputError(f"--blade {mbo.blade}: validate runs the geometrically exact blade as the multibody "
                              "reference and checks the floating-frame one against it itself (use --blade ge)")
    tb = _turbine(args)
    workers = _workers(args)
    out_dir = _out_dir(args)
    v = run_validation(tb, plan, mbo, verbose=not args.quiet, workers=workers)
    rrd = write_validation_outputs(v, out_dir, plan.seed)
    result = {"passed": v["passed"], "checks": [c.as_dict() for c in v["checks"]],
              "n_checks": len(v["checks"]), "n_failed": sum(not (c.passed or c.indicative) for c in v["checks"]),
              "n_indicative": sum(c.indicative for c in v["checks"]), "calibrations": v["calibrations"],
              "findings": [{k: f[k] for k in f if k != "detail"} | ({"detail": f["detail"]} if "detail" in f else {})
                           for f in v["findings"]],
              "frequencies": v["frequencies"], "campbell": v["campbell"], "quick": bool(args.quick),
              "plan": v["plan"], "seed": plan.seed, "n_elements": v["n_elements"], "wall_s": v["wall_s"],
              "multibody_sections": v.get("multibody_sections"), "reduced_blade": v.get("reduced_blade"),
              "report": str(out_dir / "report.md"), "rrd": str(rrd), "parquet": str(rrd.with_suffix(".parquet"))}
    return (EXIT_OK if v["passed"] else EXIT_CHECK_FAILED), result


def _workers(args) -> int:
    from validation.parallel import default_workers
    if args.workers is None:
        return default_workers()
    return int(check_range("--workers", args.workers, 1, 256))


def _replace_plan(plan, **kw):
    from dataclasses import replace as _r
    return _r(plan, **kw)


def _print_validate(out):
    for c in out["checks"]:
        mark = ("pass" if c["passed"] else "FAIL") if not c.get("indicative") else ("ind." if c["passed"] else "ind!")
        print(f"  [{mark}] {c['name']:58s} {c['value']!s:>12.10} (ref {c['reference']!s:.8}, tol {c['tolerance']:g}, {c['kind']})")
    for f in out["findings"]:
        print(f"  * {f['name']}: {f['text']}")
    n = out["n_checks"] - out.get("n_indicative", 0)
    print(f"{n - out['n_failed']} of {n} checks pass ({out.get('n_indicative', 0)} indicative); report {out['report']}, "
          f"recording {out['rrd']}")


def _cmd_paper(args) -> tuple[int, dict]:
    from validation.output import atomic_write_text
    from validation.paper import paper_markdown, run_paper
    from validation.plots import plot_comparison
    from validation.recording import record_runs, validation_blueprint
    seeds = int(check_range("--seeds", args.seeds, 1, 50))
    dur = check_range("--duration", args.duration, 10.0, 3600.0, "s")
    try:
        pitch = None if str(args.pitch).lower() == "schedule" else check_range("--pitch", float(args.pitch), -10, 90, "deg")
    except ValueError:
        raise ModelInputError(f"--pitch = {args.pitch!r} is not a number or 'schedule'") from None
    tb = _turbine(args)
    if tb.operating.name != "NREL 5 MW":
        raise ModelInputError(f"--turbine: `paper` runs the paper's cases, which are the NREL 5 MW's (12.1 rpm, its "
                              f"blade and devices); {tb.operating.name} is not supported here (use validate or simulate)")
    mb_seeds = int(check_range("--multibody-seeds", args.multibody_seeds, 1, seeds))
    if not args.no_multibody and getattr(args, "blade", "ge") != "ge":
        raise ModelInputError(f"--blade {args.blade}: paper's multibody columns include two-way aerodynamics, which "
                              "only the geometrically exact blade has (use --blade ge, or --no-multibody)")
    workers = _workers(args)
    out_dir = _out_dir(args)
    p = run_paper(tb, seeds, dur, multibody=not args.no_multibody, pitch_deg=pitch, mb_options=_mb_options(args),
                  verbose=not args.quiet, multibody_seeds=mb_seeds, workers=workers)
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
    md = paper_markdown(p, figs, rrd.name)
    atomic_write_text(out_dir / "report.md", md)
    return EXIT_OK, {"cases": p["cases"], "seeds": seeds, "multibody_seeds": p["multibody_seeds"],
                     "clipped_fraction": p["clipped_fraction"], "duration_s": dur, "multibody": not args.no_multibody,
                     "pitch_deg": pitch, "wall_s": p["wall_s"], "report": str(out_dir / "report.md"), "rrd": str(rrd)}


def _print_paper(out):
    for row in out["cases"]:
        ours = row["ours"].get("reduced_paper_cable", {}).get("p2p_reduction_pct")
        paper = row["paper"].get("p2p_reduction_pct")
        print(f"  {row['case']:14s} p2p reduction: paper {paper if paper is not None else '-'}, "
              f"ours (reduced, paper cable) {ours['mean']:.1f} ± {ours['std']:.1f}" if ours else f"  {row['case']}")
    print(f"report {out['report']}, recording {out['rrd']}")


def _cmd_sweep(args) -> tuple[int, dict]:
    from validation.output import atomic_path
    from validation.plots import plot_sweep
    from validation.sweep import parse_params, results_table, run_sweep, sweep_cases
    params = parse_params(args.param)
    if not params:
        raise ModelInputError("--param NAME=V1,V2,... is required (at least one)")
    seeds = int(check_range("--seeds", args.seeds, 1, 1000))
    models = ["reduced", "multibody"] if args.model == "both" else [args.model]
    if args.workers is not None:
        check_range("--workers", args.workers, 1, 256)
    out_dir = Path(args.out)
    if out_dir.exists() and not out_dir.is_dir():
        raise ModelInputError(f"--out {out_dir}: exists and is not a folder")
    from validation.output import check_writable
    check_writable(out_dir)          # its parent must exist and be writable; created once connected
    base = {"options": {"device": args.device, "duration_s": check_range("--duration", args.duration, 1.0, 3600.0, "s"),
                        "wind_m_s": args.wind, "ti": args.ti, "rpm": _rpm(args), "cable": args.cable,
                        "tension_n": args.tension},
            "turbine": args.turbine, "mode_shapes": args.mode_shapes}
    specs = sweep_cases(params, seeds, models, base)
    stats = run_sweep(specs, out_dir, workers=args.workers, scheduler=args.scheduler, resume=not args.no_resume,
                      progress=not args.json or True)
    df = results_table(specs, out_dir)
    table = out_dir / "sweep.parquet"
    with atomic_path(table) as tmp:
        df.to_parquet(tmp, index=False)
    out = {"runs": stats["total"], "computed": stats["computed"], "reused": stats["reused"],
           "failed": int(df["failed"].astype(bool).sum()) if "failed" in df else 0, "wall_s": stats["wall_s"],
           "table": str(table), "params": params, "seeds": seeds, "models": models}
    first = next(iter(params))
    if first != "device" and first != "cable" and "reduction_tip_in_plane_p2p_m_pct" in df:
        plot = out_dir / f"sweep_{first}.png"
        plot_sweep(plot, df, first, title=f"in-plane tip p2p reduction vs {first} ({seeds} seeds)")
        out["plot"] = str(plot)
        d = df[(~df["baseline"].astype(bool)) & (~df["failed"].astype(bool))]
        out["reduction_p2p_mean_by_value"] = {str(k): float(v) for k, v in
                                              d.groupby(f"param_{first}")["reduction_tip_in_plane_p2p_m_pct"].mean().items()}
        out["root_edge_del_reduction_mean_by_value"] = {str(k): float(v) for k, v in
                                                        d.groupby(f"param_{first}")["reduction_root_edge_del_nm_pct"].mean().items()}
    return (EXIT_OK if out["failed"] == 0 else EXIT_CHECK_FAILED), out


def _print_sweep(out):
    print(f"{out['runs']} cases ({out['computed']} computed, {out['reused']} reused, {out['failed']} failed) in "
          f"{out['wall_s']:.1f} s; table {out['table']}" + (f", plot {out['plot']}" if "plot" in out else ""))


def _cmd_view(args) -> tuple[int, dict]:
    import shutil
    import subprocess
    p = Path(args.file)
    if not p.is_file():
        raise ModelInputError(f"FILE {p}: no such recording")
    with open(p, "rb") as f:
        head = f.read(4)
    if head != RRD_MAGIC:
        raise ModelInputError(f"FILE {p}: not a Rerun recording (an .rrd file starts with {RRD_MAGIC!r}, this one with {head!r})")
    if not args.web and sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ModelInputError("no display (DISPLAY and WAYLAND_DISPLAY are unset): the native viewer cannot open a "
                              f"window; use `ccatmd view {p} --web` and open the printed address in a browser")
    from .recording import rerun_executable
    exe = rerun_executable()
    if exe is None:
        raise ModelInputError("the rerun viewer is not installed (pip install 'rerun-sdk==0.41.*')")
    cmd = [exe, str(p)]
    if args.web:
        cmd = [exe, "--web-viewer", "--bind", "127.0.0.1", "--web-viewer-port", str(args.port), str(p)]
        print(f"ccatmd view: web viewer on http://127.0.0.1:{args.port}", file=sys.stderr)
    code = subprocess.call(cmd)
    return (EXIT_OK if code == 0 else EXIT_CHECK_FAILED), {"file": str(p), "web": bool(args.web), "exit": code}


RRD_MAGIC = b"RRF2"
"""The first bytes of a Rerun 0.41 recording file."""


def _print_view(out):
    pass


def _device_args(p, stability=False):
    p.add_argument("--device", default="ccatmd", choices=("none", "tmd", "atmd", "ccatmd"))
    p.add_argument("--tension", type=float, default=100e3, help="cable pre-tension [N] (ccatmd)")
    p.add_argument("--cable", default="paper", choices=("paper", "consistent"),
                   help="cable forces: the paper's Eq. 32-34 or the consistent geometric spring")
    p.add_argument("--design", default="frozen", choices=("frozen", "averaged"), help="LQR design model")
    p.add_argument("--weights", default="stroke-aware", choices=("stroke-aware", "paper"),
                   help="LQR weights: the paper's Q = I (Eq. 50) or damper weights raised until strokes fit")
    p.add_argument("--tuning", default="paper", choices=("paper", "own", "den_hartog", "h2"),
                   help="damper tuning: paper (Luft at 6.67 rad/s, the paper's blade), own (Luft at this model's own rotating in-plane frequency, rotation-corrected), den_hartog, h2")
    p.add_argument("--rotation-corrected", action="store_true",
                   help="add m Omega^2 to the blade damper stiffness (tuning in the rotating frame)")
    p.add_argument("--tmd-frequency", default=None, help="blade damper tuning frequency [Hz] or 1P")
    p.add_argument("--mass-ratio", type=float, default=0.03)
    p.add_argument("--location", type=float, default=0.75, help="damper position x0/L")
    p.add_argument("--stroke-limit", type=float, default=None,
                   help="+- damper stroke [m] (default: the paper's 1.5 m; on another blade scaled by its chord at x0)")
    p.add_argument("--force-limit", type=float, default=float("inf"), help="actuator force limit [N]")


COMMANDS = {}


def _build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="ccatmd", description="Validation harness for blade vibration control: "
                "reduced Euler-Lagrange model vs Exudyn multibody model (NREL 5 MW).")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    f = sub.add_parser("frequencies", help="first blade and tower frequencies of each model")
    _common(f)
    f.add_argument("--model", default="reduced", choices=("reduced", "multibody", "all"))
    f.add_argument("--wind", type=float, default=None,
                   help="steady wind [m/s]: with --aero two-way, damping ratios with the aerodynamic damping")
    f.add_argument("--pitch", type=float, default=None, help="pitch [deg] (default: the NREL schedule at --wind)")
    f.add_argument("--aero", default="one-way", choices=("one-way", "two-way"),
                   help="one-way: the paper's precomputed loads; two-way: the blades' own velocities enter "
                        "the BEM inflow (frozen induction, first order; turbine/aero_coupling.py)")
    _mb_args(f)
    COMMANDS["frequencies"] = (_cmd_frequencies, _print_frequencies)
    m = sub.add_parser("matrices", help="the reduced model's M, C, K at a time")
    _common(m)
    m.add_argument("--device", default="ccatmd", choices=("none", "tmd", "atmd", "ccatmd"))
    m.add_argument("--time", type=float, default=0.0, help="time [s]")
    m.add_argument("--tension", type=float, default=None, help="cable pre-tension [N] (ccatmd)")
    m.add_argument("--cable", default="paper", choices=("paper", "consistent"))
    COMMANDS["matrices"] = (_cmd_matrices, _print_matrices)
    b = sub.add_parser("bem", help="steady BEM of the rotor")
    _common(b)
    b.add_argument("--wind", type=float, required=True, help="wind speed [m/s]")
    b.add_argument("--pitch", type=float, default=0.0, help="blade pitch [deg]")
    b.add_argument("--correction", default="spera", choices=("spera", "buhl"),
                   help="high-thrust correction: Glauert/Spera a_c = 0.2 (Hansen, default) or Buhl (AeroDyn)")
    b.add_argument("--deck-geometry", action="store_true",
                   help="include the deck's precone and shaft tilt (default: vertical rotor as the paper)")
    b.add_argument("--shear", type=float, default=0.0,
                   help="power-law shear exponent about the hub height [-], 0..1 (default 0: uniform wind)")
    b.add_argument("--sectors", type=int, default=None,
                   help="azimuth sectors the loads are averaged over (default 1, or 8 with --shear)")
    COMMANDS["bem"] = (_cmd_bem, _print_bem)
    lo = sub.add_parser("loads", help="turbulent BEM loads, generalized per DOF")
    _common(lo, duration=True, seed=True)
    lo.add_argument("--wind", type=float, default=None, help="mean hub wind [m/s]")
    lo.add_argument("--ti", type=float, default=0.10, help="turbulence intensity [-], 0..1")
    lo.add_argument("--pitch", type=float, default=None,
                    help="fixed blade pitch [deg] (default: NREL Table 7-1 steady schedule)")
    lo.add_argument("--bts", default=None, metavar="FILE", help="TurbSim .bts full field instead of synthesis")
    lo.add_argument("--grid", type=int, default=11, help="turbulence grid points per side")
    lo.add_argument("--shear", type=float, default=0.2, help="power-law shear exponent")
    lo.add_argument("--allow-beyond-cut-out", action="store_true")
    lo.add_argument("--plot", default=None, metavar="FILE.png", help="plot blade 1 loads (paper Fig. 8)")
    COMMANDS["loads"] = (_cmd_loads, _print_loads)
    si = sub.add_parser("simulate", help="one run of a model under turbulent loads")
    _common(si, duration=True, seed=True)
    si.add_argument("--model", default="reduced", choices=("reduced", "multibody"))
    _device_args(si)
    _mb_args(si)
    si.add_argument("--wind", type=float, default=12.0, help="mean hub wind [m/s]")
    si.add_argument("--ti", type=float, default=0.10)
    si.add_argument("--pitch", type=float, default=None,
                    help="fixed pitch [deg] (default: the turbine's steady schedule, turbine/operating.py)")
    si.add_argument("--bts", default=None, metavar="FILE")
    si.add_argument("--allow-beyond-cut-out", action="store_true")
    si.add_argument("--allow-unstable", action="store_true", help="run a passive case the Floquet analysis calls unstable")
    si.add_argument("--rrd", default=None, metavar="FILE.rrd", help="record the run to a Rerun file")
    si.add_argument("--aero", default="one-way", choices=("one-way", "two-way"),
                   help="one-way: the paper's precomputed loads; two-way: the blades' own velocities enter "
                        "the BEM inflow (frozen induction, first order; turbine/aero_coupling.py)")
    COMMANDS["simulate"] = (_cmd_simulate, _print_simulate)
    st = sub.add_parser("stability", help="Floquet analysis of the periodic system")
    _common(st)
    _device_args(st, stability=True)
    st.add_argument("--wind", type=float, default=12.0, help="steady wind [m/s] of the two-way aerodynamic damping")
    st.add_argument("--aero", default="one-way", choices=("one-way", "two-way"),
                   help="one-way: the paper's precomputed loads; two-way: the blades' own velocities enter "
                        "the BEM inflow (frozen induction, first order; turbine/aero_coupling.py)")
    COMMANDS["stability"] = (_cmd_stability, _print_stability)
    va = sub.add_parser("validate", help="cross-check the reduced model against the multibody model")
    _common(va, seed=True)
    _mb_args(va)
    va.add_argument("--quick", action="store_true", help="60 s runs of none / tmd / ccatmd200, one-way and two-way (about 70 s on two cores)")
    va.add_argument("--duration", type=float, default=None, help="simulated time per run [s] (default 600, quick 60)")
    va.add_argument("--out", default="ccatmd-validate", metavar="DIR", help="folder for report.md, validate.rrd, figures")
    va.add_argument("--quiet", action="store_true", help="no progress on stderr")
    va.add_argument("--workers", type=int, default=None,
                    help="local processes for the independent multibody runs (default: one per core; 1 = in this process)")
    va.add_argument("--overwrite", action="store_true", help="replace the files of an existing --out folder")
    COMMANDS["validate"] = (_cmd_validate, _print_validate)
    pa = sub.add_parser("paper", help="the paper's case table on both models, ours beside theirs")
    _common(pa)
    _mb_args(pa)
    pa.add_argument("--seeds", type=int, default=3, help="turbulence seeds for the reduced model")
    pa.add_argument("--duration", type=float, default=600.0, help="simulated time per run [s]")
    pa.add_argument("--pitch", default="0", help="fixed pitch [deg] (default 0: the paper's load level) or 'schedule'")
    pa.add_argument("--no-multibody", action="store_true", help="reduced model only")
    pa.add_argument("--multibody-seeds", type=int, default=1, help="seeds run on the multibody model too (1..--seeds)")
    pa.add_argument("--workers", type=int, default=None,
                    help="local processes for the multibody runs (default: one per core; 1 = in this process)")
    pa.add_argument("--out", default="ccatmd-paper", metavar="DIR")
    pa.add_argument("--quiet", action="store_true")
    pa.add_argument("--overwrite", action="store_true", help="replace the files of an existing --out folder")
    COMMANDS["paper"] = (_cmd_paper, _print_paper)
    sw = sub.add_parser("sweep", help="parameter sweeps and seeds on Dask, resumable")
    _common(sw, duration=True)
    sw.add_argument("--param", action="append", metavar="NAME=V1,V2,...",
                    help="a swept parameter (repeatable): tension, mass_ratio, location, wind, ti, rpm, "
                         "stroke_limit, duration, device, cable")
    sw.add_argument("--seeds", type=int, default=6, help="turbulence seeds per combination (IEC: 6)")
    sw.add_argument("--model", default="reduced", choices=("reduced", "multibody", "both"))
    sw.add_argument("--device", default="ccatmd", choices=("none", "tmd", "atmd", "ccatmd"))
    sw.add_argument("--tension", type=float, default=100e3)
    sw.add_argument("--cable", default="paper", choices=("paper", "consistent"))
    sw.add_argument("--wind", type=float, default=12.0)
    sw.add_argument("--ti", type=float, default=0.10)
    sw.add_argument("--workers", type=int, default=None, help="local Dask workers (default: one per core)")
    sw.add_argument("--scheduler", default=None, metavar="ADDR", help="an existing Dask scheduler, e.g. tcp://127.0.0.1:8786")
    sw.add_argument("--no-resume", action="store_true", help="recompute every case")
    sw.add_argument("--out", default="ccatmd-sweep", metavar="DIR")
    COMMANDS["sweep"] = (_cmd_sweep, _print_sweep)
    vw = sub.add_parser("view", help="open a recording in the Rerun viewer")
    vw.add_argument("file", metavar="FILE.rrd")
    vw.add_argument("--web", action="store_true", help="serve the web viewer on 127.0.0.1")
    vw.add_argument("--port", type=int, default=9090, help="web viewer port")
    vw.add_argument("--json", action="store_true")
    COMMANDS["view"] = (_cmd_view, _print_view)
    return p


def _jsonable(o):
    if isinstance(o, dict):
        return {k: _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, (np.floating, float)):
        v = float(o)
        return v if math.isfinite(v) else None
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.ndarray):
        return _jsonable(o.tolist())
    return o


def _terminate(signum, frame):
    # unwinds through atomic_path, which removes its temporary file: nothing half-written stays;
    # a multibody run in progress sees the request at its next step and reports itself interrupted
    from turbine.errors import request_interrupt
    request_interrupt(signum)
    raise SystemExit(128 + signum)


def main(argv=None) -> int:
    import signal
    try:
        signal.signal(signal.SIGTERM, _terminate)
    except ValueError:   # not the main thread (e.g. called from a test runner thread)
        pass
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
        if not args.command:
            parser.print_help(sys.stderr)
            return EXIT_BAD_INPUT
        run, show = COMMANDS[args.command]
        if getattr(args, "rpm", 0.0) is None:
            args.rpm = _turbine(args).operating.rated_rotor_speed_rpm
        code, out = run(args)
    except ModelInputError as e:
        print(f"ccatmd: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SolverError as e:
        print(f"ccatmd: solver failure: {e}", file=sys.stderr)
        return EXIT_CHECK_FAILED
    except Interrupted as e:
        print(f"ccatmd: {e}", file=sys.stderr)
        return 128 + e.signum
    except BaseException:
        # _terminate's exit from outside a multibody step (loads, design, assembly), also when it
        # surfaces through native code as another exception (numba: SystemError): say so too
        sig = interrupt_signal()
        if sig is None:
            raise
        print(f"ccatmd: interrupted by signal {sig} (outside a multibody run); nothing written", file=sys.stderr)
        return 128 + sig
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(_jsonable(out), allow_nan=False) + "\n")
    else:
        show(out)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
