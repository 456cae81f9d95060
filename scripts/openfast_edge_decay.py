"""The loaded collective edge mode's damping in OpenFAST, from free decays, with ElastoDyn and with
BeamDyn blades on the same case: is a geometrically exact loaded blade's edge mode less damped?

The case is the shipped linearization's (openfast_model/reference.py LINEARIZATION_CASE: 12 m/s
steady and uniform, 12.1 rpm, pitch 0, AeroDyn's quasi-steady BEM in the time domain). After
--settle seconds all three blades pitch by --step degrees at --rate deg/s (ServoDyn's override
maneuver, the same on each: a collective excitation); the same run without the maneuver is
subtracted, and the collective in-plane tip deflection's free response is fitted by the matrix
pencil (validation/identification.py), the pole nearest 1.11 Hz, as validation/damping.py does
for our models. --gravity off makes the state time-invariant, as our decays; --aero off and
--shear-scale take AeroDyn out and scale BeamDyn's shear. The runs of
openfast_model/reference_data/edge_decays.json were made with it (docs/openfast.md).
Run:  python scripts/openfast_edge_decay.py --openfast PATH --blade elastodyn|beamdyn [--gravity on|off]"""
from __future__ import annotations

import argparse
import json
import re
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np


def _set(text: str, key: str, value) -> str:
    """The OpenFAST input line `value  key  - ...` with its value replaced (key may hold (i))."""
    new, n = re.subn(r"^(\s*)\S+(\s+" + re.escape(key) + r"\s)", r"\g<1>" + str(value) + r"\2", text, flags=re.M)
    if n != 1:
        raise RuntimeError(f"{key}: found {n} times")
    return new


def _scale_beamdyn_shear(folder: Path, factor: float) -> None:
    """Multiply the BeamDyn blade's shear stiffnesses K11, K22 at every station by factor."""
    path = next(p for p in folder.glob("*BeamDyn_Blade.dat"))
    lines = path.read_text().splitlines()
    start = next(k for k, line in enumerate(lines) if "Distributed Properties" in line) + 1
    k = start
    while k < len(lines):
        if len(lines[k].split()) == 1:               # a station's span fraction, then K (6 rows), M (6 rows)
            for r in (0, 1):
                row = lines[k + 1 + r].split()
                row[r] = f"{float(row[r]) * factor:.6E}"
                lines[k + 1 + r] = "   " + "    ".join(row)
            k += 13
        else:
            k += 1
    path.write_text("\n".join(lines) + "\n")


def _run(case, opt, exe, folder: Path, gravity: bool, maneuver: dict | None, aero: bool = True,
         shear_scale: float = 1.0) -> dict:
    from openfast_model.decks import write_decks
    from openfast_model.outputs import read_channels
    from openfast_model.runner import run_openfast
    fst = write_decks(case, folder, opt)
    if shear_scale != 1.0:
        _scale_beamdyn_shear(folder, shear_scale)
    text = fst.read_text()
    if not gravity:
        text = _set(text, "Gravity", 0.0)
    if not aero:
        text = _set(text, "CompAero", 0)
    fst.write_text(text)
    if maneuver:
        sd_name = re.search(r'"([^"]+)"\s+ServoFile', text).group(1)
        sd = folder / sd_name
        s = sd.read_text()
        for i in (1, 2, 3):
            s = _set(s, f"TPitManS({i})", maneuver["t_s"])
            s = _set(s, f"PitManRat({i})", maneuver["rate_deg_s"])
            s = _set(s, f"BlPitchF({i})", maneuver["step_deg"])
        sd.write_text(s)
    t0 = time.perf_counter()
    out = run_openfast(fst, exe, progress=False)
    ch = read_channels(out)
    ch["_wall_s"] = time.perf_counter() - t0
    return ch


def _collective(ch: dict, direction: str) -> np.ndarray:
    """The blades' mean tip deflection in plane (+ toward the leading edge, as ours) or out of
    plane (+ downwind)."""
    ed, bd, sign = {"in": ("IPDefl", "TipTDyr", -1.0), "out": ("OoPDefl", "TipTDxr", 1.0)}[direction][:3]
    keys = [f"{ed}{i}" for i in (1, 2, 3)] if f"{ed}1" in ch else [f"B{i}{bd}" for i in (1, 2, 3)]
    return sign * np.mean([ch[k] for k in keys], axis=0)


def main(argv=None):
    from openfast_model.model import deck_options_for
    from openfast_model.reference import LINEARIZATION_CASE
    from openfast_model.runner import find_openfast
    from validation.identification import damped_mode_near
    from turbine import load_turbine
    from validation.openfast_cases import reference_turbine
    from validation.runs import RunOptions, build_case
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--openfast", default=None)
    a.add_argument("--blade", default="elastodyn", choices=("elastodyn", "beamdyn"))
    a.add_argument("--gravity", default="off", choices=("on", "off"))
    a.add_argument("--aero", default="on", choices=("on", "off"),
                   help="off: no AeroDyn (the structural damping alone; excite it with --gravity on and a larger step)")
    a.add_argument("--shear-scale", type=float, default=1.0, help="BeamDyn: scale the shear stiffnesses (1e3: rigid)")
    a.add_argument("--settle", type=float, default=30.0, help="[s] before the maneuver")
    a.add_argument("--decay", type=float, default=20.0, help="[s] after it")
    a.add_argument("--step", type=float, default=1.0, help="[deg] collective pitch step")
    a.add_argument("--rate", type=float, default=20.0, help="[deg/s] its rate")
    a.add_argument("--json", default=None)
    args = a.parse_args(argv)
    for name, v, lo in (("--step", args.step, 0.0), ("--rate", args.rate, 0.0), ("--shear-scale", args.shear_scale, 0.0),
                        ("--settle", args.settle, 1.0), ("--decay", args.decay, 5.0)):
        if not v > lo:
            a.error(f"{name} = {v:g} must be > {lo:g}")       # exit 2, nothing run
    exe = find_openfast(args.openfast)
    tb = reference_turbine("beamdyn_steady_none", load_turbine())     # the deck with its BeamDyn blade
    o = RunOptions(**{**LINEARIZATION_CASE, "duration_s": args.settle + args.decay})
    case, _, _ = build_case(tb, o)
    opt = replace(deck_options_for(case, o.wind_m_s, o.shear_exponent), preroll_s=0.0, blade=args.blade)
    maneuver = {"t_s": args.settle, "rate_deg_s": args.rate, "step_deg": args.step}
    with tempfile.TemporaryDirectory(prefix="ccatmd-edge-decay-") as tmp:
        base = _run(case, opt, exe, Path(tmp) / "base", args.gravity == "on", None, args.aero == "on",
                    args.shear_scale)
        kick = _run(case, opt, exe, Path(tmp) / "kick", args.gravity == "on", maneuver, args.aero == "on",
                    args.shear_scale)
    t = np.asarray(base["Time"], float)
    dt = float(t[1] - t[0])
    keep = t >= args.settle + args.step / args.rate + 0.2
    free = _collective(kick, "in")[keep] - _collective(base, "in")[keep]
    p = damped_mode_near(free, dt, 1.11, rel_band=0.12)      # not the flap pole (0.74 Hz natural)
    # (the edge pole's out-of-plane content is not fitted: the out-of-plane free response is the
    # flap pole and the step's static shift, and its edge share came out 0.5-3, not a measurement)
    res = {"blade": args.blade, "gravity": args.gravity, "aero": args.aero, "shear_scale": args.shear_scale,
           "step_deg": args.step, "rate_deg_s": args.rate,
           "frequency_hz": p.frequency_hz, "damping_ratio": p.damping_ratio,
           "free_amplitude_m": float(np.max(np.abs(free))), "wall_s": base["_wall_s"] + kick["_wall_s"]}
    print(json.dumps(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
