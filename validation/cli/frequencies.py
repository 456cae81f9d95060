"""`ccatmd frequencies`: the first blade and tower frequencies of each model, parked and rotating,
beside the paper's and the NREL report's; with --wind the damping ratios of the collective modes.

Exit status: 0 computed; 2 bad input; 3 a solver failed (a free decay of the multibody model).
"""
from __future__ import annotations

from turbine.constants import (NREL_TOWER_FA_HZ, NREL_TOWER_SS_HZ, PAPER_BLADE_IN_PLANE_HZ,
                               PAPER_BLADE_OUT_OF_PLANE_HZ)
from turbine.errors import ModelInputError
from validation.checks.frequencies import FREQUENCY_KEYS

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("frequencies", help="first blade and tower frequencies of each model")
    options.add_turbine(p)
    options.add_json(p)
    p.add_argument("--model", default="reduced", choices=("reduced", "multibody", "all"),
                   help="which model: reduced (default), multibody or all")
    options.add_reduced(p)
    g = p.add_argument_group("wind and aerodynamics (damping ratios)")
    options.add_wind(g, default=None,
                     help="steady uniform wind [m/s]: adds the damping ratios of the collective edge and flap modes "
                          "about that steady state (default: none, frequencies only)")
    options.add_pitch(g)
    options.add_aero(g)
    # the frequencies run without devices: no cable option
    options.add_multibody(p, cable=False)
    p.set_defaults(run=run, show=show)


def _references(op) -> dict:
    if op.name == "NREL 5 MW":
        return {"blade_in_plane_hz": {"value": PAPER_BLADE_IN_PLANE_HZ, "source": "paper Table 1"},
                "blade_out_of_plane_hz": {"value": PAPER_BLADE_OUT_OF_PLANE_HZ, "source": "paper Table 1"},
                "tower_side_side_hz": {"value": NREL_TOWER_SS_HZ, "source": "NREL report Table 9-1 (FAST)"},
                "tower_fore_aft_hz": {"value": NREL_TOWER_FA_HZ, "source": "NREL report Table 9-1 (FAST)"}}
    # the paper's Table 1 is the NREL blade's; the tower targets are this turbine's (turbine/operating.py)
    return {"tower_side_side_hz": {"value": op.tower_side_side_hz, "source": op.sources.get("tower_side_side_hz", "")},
            "tower_fore_aft_hz": {"value": op.tower_fore_aft_hz, "source": op.sources.get("tower_fore_aft_hz", "")}}


def run(args) -> tuple[int, dict]:
    from reduced_model.variants import reduced_variant
    from turbine.case import Case
    from turbine.devices import make_devices
    rpm = options.rotor_speed(args)
    models = ["reduced", "multibody"] if args.model == "all" else [args.model]
    if args.aero == "two-way" and args.wind is None:
        raise ModelInputError("--aero two-way needs --wind (the steady wind of the aerodynamic damping) [m/s]")
    tb = options.turbine_from(args)
    out = {"rpm": rpm, "turbine": tb.operating.name, "models": {}, "references": _references(tb.operating)}
    for name in models:
        res = {}
        for label, r in (("parked", 0.0), ("rotating", rpm)):
            if name == "multibody":
                from multibody_model.frequencies import natural_frequencies as mb_frequencies
                f = mb_frequencies(tb, r, options.multibody_options(args))
            else:
                f = reduced_variant(args.reduced).natural_frequencies(Case(tb, make_devices("none", tb), rpm=r))
            res[label] = {"rpm": r, **f}
        at = res["rotating"]
        entry = {k: at[k] for k in FREQUENCY_KEYS}
        entry["rpm"] = rpm
        if name == "reduced":
            entry["blade"] = tb.blade_description()
            entry["reduced"] = args.reduced
            entry["multiblade"] = reduced_variant(args.reduced).multiblade_frequencies(
                Case(tb, make_devices("none", tb), rpm=rpm, gravity=False))
        entry["parked"] = res["parked"]
        entry["rotating"] = res["rotating"]
        entry["change_with_speed_percent"] = {k: 100.0 * (at[k] / res["parked"][k] - 1.0) for k in FREQUENCY_KEYS}
        entry["deviation_from_reference_percent_parked"] = {
            k: 100.0 * (res["parked"][k] / out["references"][k]["value"] - 1.0) for k in out["references"]}
        out["models"][name] = entry
    if args.wind is not None:
        _damping(args, tb, rpm, models, out)
        _openfast_beside(tb, rpm, args.wind, out)
    return EXIT_OK, out


def _openfast_beside(tb, rpm: float, wind: float, out: dict) -> None:
    """Where the steady state is the shipped OpenFAST linearization's (NREL 5 MW, its wind, rpm
    and pitch), OpenFAST's rotor modes in multi-blade coordinates beside ours: with AeroDyn's
    induction frozen (our two-way loads' assumption), quasi-steady, and without aerodynamics."""
    from openfast_model.reference import LINEARIZATION_AERO, LINEARIZATION_CASE, load_linearization
    pitch = out["models"][next(iter(out["models"]))].get("damping", {}).get("pitch_deg")
    c = LINEARIZATION_CASE
    if tb.operating.name != "NREL 5 MW" or abs(rpm - 12.1) > 1e-9 or abs(wind - c["wind_m_s"]) > 1e-9 or (
            pitch is None or abs(pitch - c["pitch_deg"]) > 1e-9):
        return
    e = {"method": "OpenFAST v5.0.0 (ElastoDyn blades) linearized at 36 azimuths, multi-blade coordinates, "
                   "azimuth-averaged; frequency_hz damped (as ours)", "rpm": rpm, "wind_m_s": wind, "pitch_deg": pitch}
    for aero in LINEARIZATION_AERO:
        lin = load_linearization(aero)
        e[aero] = {m: {"frequency_hz": v["damped_frequency_hz"], "damping_ratio": v["damping_ratio"]}
                   for m, v in lin["named"].items()}
    out["openfast_linearization"] = e


def _damping(args, tb, rpm, models, out):
    """Damping ratios of the collective edge and flap modes in steady wind (validation/damping.py):
    the reduced model's from the damped eigenvalues of its linearization, the multibody's from
    free decays; with --aero two-way the aerodynamic damping is in both. The steady state is one
    of uniform wind (no shear): the collective modes are those of an axisymmetric rotor."""
    from validation.damping import decay_damping, predicted_damping, steady_case
    out["aero"] = args.aero
    out["wind_m_s"] = args.wind
    for label, r in (("parked", 0.0), ("rotating", rpm)):
        case = steady_case(tb, args.wind, r, args.aero, pitch_deg=args.pitch)
        pred = predicted_damping(case, args.reduced)
        for name in models:
            if name == "reduced":
                d = {m: {"frequency_hz": v["frequency_hz"], "damping_ratio": v["damping_ratio"],
                         "structural_damping_ratio": v["structural_damping_ratio"]} for m, v in pred.items()}
                how = "damped eigenvalues of the linearization (multi-blade coordinates, collective modes)"
            else:
                d = decay_damping("multibody", case, pred, options.multibody_options(args))
                for m in d:
                    d[m]["predicted_damping_ratio"] = pred[m]["damping_ratio"]
                how = "free decay (collective pulse, matrix pencil) against the reduced model's linearized prediction"
            e = out["models"][name].setdefault("damping", {"method": how, "pitch_deg": case.meta["pitch_deg"]})
            e[label] = {"rpm": r, **d}


def show(out) -> None:
    for name, e in out["models"].items():
        print(f"{name} model (first modes, Hz; parked / {out['rpm']:g} rpm / reference)")
        for k in FREQUENCY_KEYS:
            ref = out["references"].get(k)
            tail = f" {ref['value']:8.4f}  ({ref['source']})" if ref else ""
            print(f"  {k:24s} {e['parked'][k]:8.4f} {e['rotating'][k]:8.4f}{tail}")
        if "damping" in e:
            print(f"  damping ratios at {out['wind_m_s']:g} m/s, {out['aero']} (collective modes; parked / rotating):")
            for m in ("edge", "flap"):
                print(f"    {m:5s} {100 * e['damping']['parked'][m]['damping_ratio']:7.3f} % "
                      f"{100 * e['damping']['rotating'][m]['damping_ratio']:7.3f} %")
    of = out.get("openfast_linearization")
    if of:
        print(f"OpenFAST linearization at {of['rpm']:g} rpm, {of['wind_m_s']:g} m/s, pitch {of['pitch_deg']:g} deg "
              "(collective modes: Hz, damping ratio)")
        for aero in ("frozen", "quasi-steady", "none"):
            print(f"  {aero:13s}" + "".join(f"  {m} {of[aero][m]['frequency_hz']:.4f} Hz {100 * of[aero][m]['damping_ratio']:6.3f} %"
                                            for m in ("edge", "flap") if m in of[aero]))
