"""The `ccatmd` command line (contract: shared/spec/CLI.md).

Exit status: 0 success, 1 a validation check failed, 2 bad input (the message names the option
and the allowed range). With --json exactly one JSON object goes to stdout; logs go to stderr.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from turbine.constants import (MAX_ROTOR_SPEED_RPM, NREL_TOWER_FA_HZ, NREL_TOWER_SS_HZ,
                               PAPER_BLADE_IN_PLANE_HZ, PAPER_BLADE_OUT_OF_PLANE_HZ,
                               PAPER_ROTOR_SPEED_RPM)
from turbine.errors import ModelInputError, SolverError, check_range

__all__ = ["main"]

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise ModelInputError(message)


def _common(p: argparse.ArgumentParser, *, duration=False, seed=False):
    p.add_argument("--turbine", default=None, metavar="PATH",
                   help="OpenFAST ElastoDyn main file or a folder holding one (default: packaged NREL 5 MW)")
    p.add_argument("--mode-shapes", default="paper", choices=("paper", "elastodyn"),
                   help="blade mode shapes: the paper's Eq. 49 (default) or the deck's polynomials")
    p.add_argument("--rpm", type=float, default=PAPER_ROTOR_SPEED_RPM, help="rotor speed [rpm]")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    if duration:
        p.add_argument("--duration", type=float, default=600.0, help="simulated time [s]")
        p.add_argument("--dt", type=float, default=0.01, help="time step [s]")
    if seed:
        p.add_argument("--seed", type=int, default=1, help="turbulence seed")


def _turbine(args):
    from turbine import load_turbine
    return load_turbine(args.turbine, mode_shape_source=args.mode_shapes)


def _rpm(args) -> float:
    return check_range("--rpm", args.rpm, 0.0, MAX_ROTOR_SPEED_RPM, "rpm")


# --- frequencies ----------------------------------------------------------------------------
def _cmd_frequencies(args) -> tuple[int, dict]:
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    rpm = _rpm(args)
    models = ["reduced", "multibody"] if args.model == "all" else [args.model]
    tb = _turbine(args)
    out = {"rpm": rpm, "models": {}, "references": {
        "blade_in_plane_hz": {"value": PAPER_BLADE_IN_PLANE_HZ, "source": "paper Table 1"},
        "blade_out_of_plane_hz": {"value": PAPER_BLADE_OUT_OF_PLANE_HZ, "source": "paper Table 1"},
        "tower_side_side_hz": {"value": NREL_TOWER_SS_HZ, "source": "NREL report Table 9-1 (FAST)"},
        "tower_fore_aft_hz": {"value": NREL_TOWER_FA_HZ, "source": "NREL report Table 9-1 (FAST)"}}}
    for name in models:
        if name == "multibody":
            raise ModelInputError("--model multibody: the multibody model is not built yet "
                                  "(allowed now: reduced)")
        res = {}
        for label, r in (("parked", 0.0), ("rotating", rpm)):
            s = system_for(Case(tb, make_devices("none", tb), rpm=r))
            f = natural_frequencies(s)
            res[label] = {"rpm": r, **{k.replace("_hz", "_hz"): v for k, v in f.items()}}
        at = res["rotating"]
        entry = {k: at[k] for k in ("blade_in_plane_hz", "blade_out_of_plane_hz",
                                    "tower_side_side_hz", "tower_fore_aft_hz")}
        entry["rpm"] = rpm
        entry["parked"] = res["parked"]
        entry["rotating"] = res["rotating"]
        entry["change_with_speed_percent"] = {
            k: 100.0 * (at[k] / res["parked"][k] - 1.0) for k in
            ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz")}
        entry["deviation_from_reference_percent_parked"] = {
            k: 100.0 * (res["parked"][k] / out["references"][k]["value"] - 1.0)
            for k in out["references"]}
        out["models"][name] = entry
    return EXIT_OK, out


def _print_frequencies(out):
    for name, e in out["models"].items():
        print(f"{name} model (first modes, Hz; parked / {out['rpm']:g} rpm / reference)")
        for k, ref in out["references"].items():
            print(f"  {k:24s} {e['parked'][k]:8.4f} {e['rotating'][k]:8.4f} {ref['value']:8.4f}  ({ref['source']})")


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


COMMANDS = {}


def _build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="ccatmd", description="Validation harness for blade vibration control: "
                "reduced Euler-Lagrange model vs Exudyn multibody model (NREL 5 MW).")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    f = sub.add_parser("frequencies", help="first blade and tower frequencies of each model")
    _common(f)
    f.add_argument("--model", default="reduced", choices=("reduced", "multibody", "all"))
    COMMANDS["frequencies"] = (_cmd_frequencies, _print_frequencies)
    m = sub.add_parser("matrices", help="the reduced model's M, C, K at a time")
    _common(m)
    m.add_argument("--device", default="ccatmd", choices=("none", "tmd", "atmd", "ccatmd"))
    m.add_argument("--time", type=float, default=0.0, help="time [s]")
    m.add_argument("--tension", type=float, default=None, help="cable pre-tension [N] (ccatmd)")
    m.add_argument("--cable", default="paper", choices=("paper", "consistent"))
    COMMANDS["matrices"] = (_cmd_matrices, _print_matrices)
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


def main(argv=None) -> int:
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
        if not args.command:
            parser.print_help(sys.stderr)
            return EXIT_BAD_INPUT
        run, show = COMMANDS[args.command]
        code, out = run(args)
    except ModelInputError as e:
        print(f"ccatmd: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SolverError as e:
        print(f"ccatmd: solver failure: {e}", file=sys.stderr)
        return EXIT_CHECK_FAILED
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(_jsonable(out), allow_nan=False) + "\n")
    else:
        show(out)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
