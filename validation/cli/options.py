"""The argument groups the subcommands share, and the readers that turn them into library inputs.

Groups: the turbine (deck, blade, rotor speed); wind and aerodynamics; the devices (kind, cable,
tuning, control); the multibody model; run bookkeeping (seed, time, output folder, workers).
Choices are spelt with hyphens on the command line; the readers map them to the library's values
(`den-hartog` -> 'den_hartog', `constant-tension` -> 'constant_tension'). Every reader takes the
parsed namespace as `args` and reads an option as `args.<dest>` or `getattr(args, "<dest>", ...)`
(tests/test_cli_options.py follows these reads to prove that every option is used).
"""
from __future__ import annotations

import argparse
import math
import shutil
from pathlib import Path

from turbine.constants import MAX_ROTOR_SPEED_RPM
from turbine.errors import ModelInputError, check_range
from turbine.loads import DEFAULT_SHEAR_EXPONENT
from turbine.modeshapes import MODE_SHAPE_SOURCES

__all__ = ["DEFAULT_SHEAR_EXPONENT", "DEVICES", "TUNINGS", "MULTIBODY_CABLES", "add_turbine", "add_json",
           "add_time", "add_seed", "add_wind", "add_turbulence", "add_pitch", "add_shear", "add_aero",
           "add_wind_field", "add_devices", "add_damper_tuning", "add_control", "add_multibody", "add_run_store",
           "add_workers", "finish_run_store", "turbine_from", "rotor_speed", "seed", "shear", "multibody_options", "run_options",
           "workers", "output_folder"]


DEVICES = ("none", "tmd", "atmd", "ccatmd")
TUNINGS = {"paper": "paper", "own": "own", "den-hartog": "den_hartog", "h2": "h2"}
MULTIBODY_CABLES = {"steel": "steel", "constant-tension": "constant_tension"}
REDUCED_CABLES = {"paper": "paper", "consistent": "consistent", "consistent-compressed": "consistent_compressed",
                  "consistent-compressed-tilt": "consistent_compressed_tilt"}
MULTIBODY_SECTIONS = ("auto", "beamdyn", "report", "elastodyn")
MULTIBODY_BLADES = ("ge", "ffrf")


def add_reduced(p: argparse.ArgumentParser) -> None:
    """--reduced: which reduced model runs (reduced_model/variants.py)."""
    p.add_argument("--reduced", default="paper", choices=("paper", "improved"),
                   help="the reduced model: paper (default, the 12-DOF model of Fitzgerald & Basu 2014, for "
                        "reproduction) or improved (four coupled modes a blade from its sections, "
                        "docs/improved_model.md)")


# --- the turbine ----------------------------------------------------------------------------
def add_turbine(p: argparse.ArgumentParser, *, rpm: bool = True, mode_shapes: bool = True,
                beamdyn: bool = True) -> None:
    """--turbine and, where the command uses them, the reduced model's blade (--mode-shapes,
    --beamdyn) and the rotor speed (--rpm)."""
    g = p.add_argument_group("turbine")
    g.add_argument("--turbine", default=None, metavar="PATH|NAME",
                   help="an OpenFAST .fst (the ElastoDyn, AeroDyn and BeamDyn files it names), an ElastoDyn main "
                        "file, a folder holding one of either, or a packaged turbine: nrel5mw (default), iea15mw")
    if mode_shapes:
        g.add_argument("--mode-shapes", default="auto", choices=("auto",) + MODE_SHAPE_SOURCES,
                       help="reduced model's blade mode shapes: the paper's Eq. 49 (fitted to the NREL 5 MW), the "
                            "deck's polynomials, or computed from the deck's sections (FE); auto (default): the "
                            "paper's for the NREL 5 MW, computed for another turbine")
    if beamdyn:
        g.add_argument("--beamdyn", default=None, metavar="FILE|none",
                       help="BeamDyn main file: the blade of both models (sections, damping); default: the one an "
                            ".fst names, else one beside the ElastoDyn main file, if any; none: the ElastoDyn blade")
    if rpm:
        g.add_argument("--rpm", type=float, default=None,
                       help="rotor speed [rpm] (default: the turbine's rated speed; NREL 5 MW 12.1, the paper's)")


def add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true",
                   help="print one JSON object on stdout (the fields are listed in docs/cli.md); logs go to stderr")


def turbine_from(args):
    """The turbine of --turbine with the blade of --mode-shapes and --beamdyn; refuses multibody
    sections that differ from a BeamDyn blade the reduced model carries."""
    from turbine import load_turbine
    bd = getattr(args, "beamdyn", None)
    if bd is not None and bd.lower() == "none":
        bd = ""
    elif bd is not None and not Path(bd).is_file():
        raise ModelInputError(f"--beamdyn {bd}: no such file (a BeamDyn main file, or none)")
    tb = load_turbine(args.turbine, mode_shape_source=getattr(args, "mode_shapes", "auto"), beamdyn=bd)
    sections = getattr(args, "multibody_sections", "auto")
    if tb.beamdyn is not None and sections not in ("auto", "beamdyn"):
        raise ModelInputError(f"--multibody-sections {sections}: this turbine has a BeamDyn blade "
                              f"({tb.beamdyn.path.name}), which the reduced model carries; the two models would have "
                              f"different blades (--beamdyn none for the ElastoDyn blade in both)")
    return tb


def rotor_speed(args) -> float:
    """--rpm [rpm], checked; absent: the turbine's rated speed (kept on args, looked up once)."""
    if args.rpm is None:
        args.rpm = turbine_from(args).operating.rated_rotor_speed_rpm
    return check_range("--rpm", args.rpm, 0.0, MAX_ROTOR_SPEED_RPM, "rpm")


# --- time, seed -----------------------------------------------------------------------------
def add_time(p: argparse.ArgumentParser, *, duration=600.0, duration_help: str = "simulated time [s] (default 600)",
             dt: bool = True) -> None:
    p.add_argument("--duration", type=float, default=duration, help=duration_help)
    if dt:
        p.add_argument("--dt", type=float, default=0.01,
                       help="time step [s] (default 0.01; at least 10 steps per period of the fastest mode)")


def add_seed(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seed", type=int, default=1, help="turbulence seed, 0 .. 2^32 - 1 (default 1)")


def seed(args) -> int:
    """--seed: a non-negative integer below 2^32 (numpy's seed range)."""
    return int(check_range("--seed", args.seed, 0, 2**32 - 1))


# --- wind and aerodynamics ------------------------------------------------------------------
def add_wind(p: argparse.ArgumentParser, *, default, help: str, required: bool = False) -> None:
    p.add_argument("--wind", type=float, default=default, required=required, help=help)


def add_turbulence(p: argparse.ArgumentParser) -> None:
    p.add_argument("--ti", type=float, default=0.10, help="turbulence intensity [-], 0..1 (default 0.10)")


def add_pitch(p: argparse.ArgumentParser, what: str = "fixed blade pitch") -> None:
    p.add_argument("--pitch", type=float, default=None,
                   help=f"{what} [deg] (default: the turbine's steady schedule at --wind, turbine/operating.py; "
                        f"the NREL 5 MW's is its report's Table 7-1)")


def add_shear(p: argparse.ArgumentParser) -> None:
    p.add_argument("--shear", type=float, default=DEFAULT_SHEAR_EXPONENT,
                   help=f"power-law shear exponent of the mean wind about the hub height [-], 0..1 "
                        f"(default {DEFAULT_SHEAR_EXPONENT:g}; 0: uniform wind)")


def shear(args) -> float:
    return check_range("--shear", args.shear, 0.0, 1.0)


def add_aero(p: argparse.ArgumentParser) -> None:
    p.add_argument("--aero", default="one-way", choices=("one-way", "two-way"),
                   help="one-way (default): the paper's precomputed loads; two-way: the blades' own velocities enter "
                        "the BEM inflow (frozen induction, first order; turbine/aero_coupling.py)")


def add_wind_field(p: argparse.ArgumentParser) -> None:
    """A measured field instead of the synthesized one, and the cut-out override."""
    p.add_argument("--bts", default=None, metavar="FILE",
                   help="a TurbSim .bts full field instead of the synthesized one (its mean wind unless --wind)")
    p.add_argument("--allow-beyond-cut-out", action="store_true",
                   help="accept a mean wind above the turbine's cut-out (the steady schedule ends there)")


# --- devices --------------------------------------------------------------------------------
def add_devices(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("devices")
    g.add_argument("--device", default="ccatmd", choices=DEVICES,
                   help="none, tmd (passive blade dampers), atmd (active, LQR), ccatmd (active, cable-connected; "
                        "default)")
    g.add_argument("--tension", type=float, default=100e3, help="cable pre-tension [N] (ccatmd; default 100e3)")
    g.add_argument("--reduced-cable", default="paper", choices=tuple(REDUCED_CABLES),
                   help="the reduced model's cable forces: paper (default; the paper's Eq. 32-34), consistent (the "
                        "consistent geometric spring), consistent-compressed (and the outer blade's compression), "
                        "consistent-compressed-tilt (and the moment of the damper's guide turning with the blade)")


def add_damper_tuning(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("blade dampers")
    g.add_argument("--tuning", default="paper", choices=tuple(TUNINGS),
                   help="damper tuning: paper (default; Luft at 6.67 rad/s, the paper's blade), own (Luft at this "
                        "model's own rotating in-plane frequency, rotation-corrected), den-hartog (equal peaks: ratio "
                        "1/(1 + mu)), h2 (least H2 norm of the in-plane tip under white-noise forces)")
    g.add_argument("--rotation-corrected", action="store_true",
                   help="add m Omega^2 to the blade damper stiffness (tuning in the rotating frame)")
    g.add_argument("--tmd-frequency", default=None, metavar="HZ|1P",
                   help="blade damper tuning frequency [Hz], or 1P (the rotor speed); default: from --tuning")
    g.add_argument("--mass-ratio", type=float, default=0.03,
                   help="blade damper mass over the blade's mass [-], (0, 0.2] (default 0.03, the paper's)")
    g.add_argument("--location", type=float, default=0.75,
                   help="damper position along the blade x0/L [-] (default 0.75, the paper's)")


def add_control(p: argparse.ArgumentParser, *, limits: bool = True) -> None:
    """--design; with limits the stroke-aware weights and the stroke and force limits the
    time-domain run enforces (a linear analysis has no use for them)."""
    g = p.add_argument_group("control")
    g.add_argument("--design", default="frozen", choices=("frozen", "averaged"),
                   help="LQR design model: frozen (default; the system at t = 0) or averaged over one rotor revolution")
    g.add_argument("--lqr-reference", default="periodic", choices=("periodic", "mean-static"),
                   help="what the LQR regulates about: periodic (default; the passive structure's periodic orbit under "
                        "gravity and the mean loads: the feedback acts on the vibration only, docs/vibration.md) or "
                        "mean-static (the static deflection under the mean loads)")
    if limits:
        g.add_argument("--weights", default="vibration", choices=("vibration", "stroke-aware", "paper"),
                       help="LQR weights: vibration (default; Q on the blades' in-plane tips, the strokes free), "
                            "stroke-aware (Q = I with the damper weights raised until strokes fit) or the paper's Q = I "
                            "(Eq. 50)")
        g.add_argument("--observer", default="none", choices=("none", "kalman"),
                       help="none (default; full-state feedback, the paper's assumption) or kalman: a steady Kalman "
                            "filter from the strokes, stroke rates, accelerometers at the dampers and root moments")
        g.add_argument("--sensor-noise", type=float, default=1.0,
                       help="the sensors' noise as a multiple of their stated levels (default 1, docs/vibration.md)")
        g.add_argument("--stroke-limit", type=float, default=None,
                       help="+- damper stroke [m] (default: the paper's 1.5 m; on another blade scaled by its chord at "
                            "x0)")
        g.add_argument("--force-limit", type=float, default=float("inf"),
                       help="actuator force limit [N] (default inf: none)")


def _tmd_frequency_rad_s(args) -> float | None:
    if args.tmd_frequency is None:
        return None
    if str(args.tmd_frequency).upper() == "1P":
        return rotor_speed(args) * math.pi / 30.0
    return 2 * math.pi * check_range("--tmd-frequency", args.tmd_frequency, 0.0, None, "Hz", lo_open=True)


def run_options(args, **loads):
    """RunOptions of the device, tuning and control groups, the rotor speed, and what of the wind
    group and time the subcommand has; loads: further RunOptions fields (shear_exponent)."""
    from validation.runs import RunOptions
    d = RunOptions()
    return RunOptions(
        device=args.device, tension_n=args.tension, cable=REDUCED_CABLES[args.reduced_cable], rpm=rotor_speed(args),
        tuning=TUNINGS[args.tuning], rotation_corrected=args.rotation_corrected,
        tmd_frequency_rad_s=_tmd_frequency_rad_s(args), mass_ratio=args.mass_ratio,
        location_fraction=args.location, design=getattr(args, "design", d.design),
        lqr_reference=getattr(args, "lqr_reference", d.lqr_reference).replace("-", "_"),
        weights=getattr(args, "weights", d.weights), observer=getattr(args, "observer", d.observer),
        sensor_noise=getattr(args, "sensor_noise", d.sensor_noise), stroke_limit_m=getattr(args, "stroke_limit", d.stroke_limit_m),
        force_limit_n=getattr(args, "force_limit", d.force_limit_n),
        wind_m_s=getattr(args, "wind", d.wind_m_s), ti=getattr(args, "ti", d.ti),
        seed=seed(args) if hasattr(args, "seed") else d.seed,
        duration_s=getattr(args, "duration", d.duration_s), dt_s=getattr(args, "dt", d.dt_s),
        pitch_deg=getattr(args, "pitch", d.pitch_deg), bts=getattr(args, "bts", d.bts),
        allow_beyond_cut_out=getattr(args, "allow_beyond_cut_out", d.allow_beyond_cut_out),
        allow_unstable=getattr(args, "allow_unstable", d.allow_unstable), aero=getattr(args, "aero", d.aero),
        **loads).validate()


# --- the multibody model --------------------------------------------------------------------
def add_multibody(p: argparse.ArgumentParser, *, cable: bool = True, blade: bool = True) -> None:
    """The multibody model's options; cable where it runs devices, blade where both formulations can run."""
    g = p.add_argument_group("multibody model")
    g.add_argument("--multibody-elements", type=int, default=None,
                   help="beam elements per blade, 4..400 (default 24: the frequency-converged count)")
    if cable:
        g.add_argument("--multibody-cable", default="steel", choices=tuple(MULTIBODY_CABLES),
                       help="the multibody cable: steel (default; elastic) or constant-tension (an ideal tensioner)")
    g.add_argument("--multibody-sections", default="auto", choices=MULTIBODY_SECTIONS,
                   help="blade sections: auto (default) = the BeamDyn deck if any, else the NREL report's Table 2-1 "
                        "if it fits the deck, else ElastoDyn with stated defaults")
    if blade:
        g.add_argument("--multibody-blade", default="ge", choices=MULTIBODY_BLADES,
                       help="blade formulation: ge (default) = geometrically exact beams, the reference; ffrf = "
                            "floating-frame reduced-order blades (faster, linear modes, one-way aerodynamics only)")


def multibody_options(args, progress: bool = False):
    from multibody_model import MultibodyOptions
    n_el = args.multibody_elements
    n_el = MultibodyOptions.n_elements if n_el is None else int(check_range("--multibody-elements", n_el, 4, 400))
    return MultibodyOptions(n_elements=n_el, cable=MULTIBODY_CABLES[getattr(args, "multibody_cable", "steel")],
                            sections=args.multibody_sections, blade=getattr(args, "multibody_blade", "ge"),
                            progress=progress)


# --- runs kept on disk, workers -------------------------------------------------------------
def add_workers(p: argparse.ArgumentParser, what: str) -> None:
    """--workers or --scheduler (one of them): where the independent runs go."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None,
                   help=f"local processes for {what}, 1..256 (default: one per core; 1 = in this process)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help=f"an existing Dask scheduler for {what}, e.g. tcp://127.0.0.1:8786")


def workers(args) -> int:
    """--workers, or with --scheduler a first connection to it, so that an unreachable scheduler
    is refused (exit 2) before any folder is made or any load computed."""
    from validation.parallel import dask_client, default_workers
    if getattr(args, "scheduler", None):
        with dask_client(1, args.scheduler):
            pass
    if args.workers is None:
        return default_workers()
    return int(check_range("--workers", args.workers, 1, 256))


def add_run_store(p: argparse.ArgumentParser, *, out: str, resume: bool, overwrite: bool = True) -> None:
    """--out, --resume/--no-resume (pick up the finished runs kept in the folder), with overwrite
    --overwrite (a non-empty folder needs one of --overwrite and --resume)."""
    p.add_argument("--out", default=out, metavar="DIR", help=f"the output folder (default {out})")
    if overwrite:
        p.add_argument("--overwrite", action="store_true", help="replace the files of an existing --out folder")
        kept = "under --out/runs and compute only the others (default off); a non-empty --out folder is then allowed"
    else:
        kept = "under --out and compute only the others (default on; --no-resume recomputes every one)"
    p.add_argument("--resume", action=argparse.BooleanOptionalAction, default=resume,
                   help=f"pick up the finished runs kept {kept}")
    if overwrite:
        p.add_argument("--keep-runs", action="store_true",
                       help="keep --out/runs once the outputs are written (the full validate's runs are about "
                            "360 MB); by default they are kept only until then, for a --resume after an interruption")


def finish_run_store(args, out_dir: Path) -> None:
    """The outputs are written: the kept runs have done their job unless --keep-runs."""
    if not args.keep_runs:
        shutil.rmtree(out_dir / "runs", ignore_errors=True)


def output_folder(args) -> Path:
    """--out, created; refused if a file, or a non-empty folder without --overwrite or --resume."""
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ModelInputError(f"--out {out}: exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not (args.overwrite or args.resume):
        raise ModelInputError(f"--out {out}: the folder exists and is not empty; pass --overwrite to replace its "
                              f"files, or --resume to pick up its finished runs")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ModelInputError(f"--out {out}: cannot create the folder ({e.strerror or type(e).__name__})") from None
    from validation.output import check_writable
    check_writable(out / "report.md")
    return out
