"""The program: the parser of every subcommand, main, the exit status and the JSON output.

Exit status (exit_codes.py): 0 every check passes, 1 a check failed, 2 bad input (a one-line
message naming the option and its allowed range; nothing written), 3 a solver failed (or another
computation stopped: a one-line message, no traceback), 128 + the signal when interrupted (143
SIGTERM, 130 Ctrl-C).
"""
from __future__ import annotations

import argparse
import contextlib
import json
import math
import signal
import sys

import numpy as np

from turbine.errors import Interrupted, ModelInputError, SolverError, interrupt_signal, request_interrupt

from . import bem, frequencies, loads, matrices, openfast, paper, simulate, stability, sweep, validate, view
from .exit_codes import EXIT_BAD_INPUT, EXIT_CODES_HELP, EXIT_INTERRUPTED, EXIT_SOLVER_FAILED

__all__ = ["SUBCOMMANDS", "build_parser", "subcommand_parsers", "arguments", "main"]

SUBCOMMANDS = (frequencies, matrices, bem, loads, simulate, stability, validate, paper, sweep, openfast, view)
"""Each module: add_parser(subparsers), which sets the defaults run (args -> (exit status, output))
and show (output -> text on stdout)."""


class _Parser(argparse.ArgumentParser):
    """Bad arguments raise ModelInputError (exit 2, one line); options are spelt out in full."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):
        raise ModelInputError(message)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="ccatmd", description="Validation harness for blade vibration control: "
                "reduced Euler-Lagrange model vs Exudyn multibody model (NREL 5 MW).",
                epilog=EXIT_CODES_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", parser_class=_Parser, metavar="COMMAND")
    for module in SUBCOMMANDS:
        module.add_parser(sub)
    return p


def subcommand_parsers(parser: argparse.ArgumentParser | None = None) -> dict[str, argparse.ArgumentParser]:
    """The parser of each subcommand, by name; a subcommand with actions of its own (openfast)
    gives one entry per action ('openfast write')."""
    parser = parser or build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    out = {}
    for name, p in sub.choices.items():
        nested = next((a for a in p._actions if isinstance(a, argparse._SubParsersAction)), None)
        if nested is None:
            out[name] = p
        else:
            out.update({f"{name} {action}": q for action, q in nested.choices.items()})
    return out


def arguments(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    """The options and positional arguments of a (sub)command parser, without --help."""
    return [a for a in parser._actions if not isinstance(a, argparse._HelpAction)]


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
    request_interrupt(signum)
    raise SystemExit(EXIT_INTERRUPTED + signum)


def _one_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return text[0] if text else type(e).__name__


def main(argv=None) -> int:
    try:
        signal.signal(signal.SIGTERM, _terminate)
    except ValueError:   # not the main thread (e.g. called from a test runner thread)
        pass
    parser = build_parser()
    try:
        try:
            args = parser.parse_args(argv)
        except SystemExit as e:          # --help
            return int(e.code or 0)
        if not args.command:
            parser.print_help(sys.stderr)
            return EXIT_BAD_INPUT
        # with --json, stdout holds the one JSON object only: what the libraries print on the way
        # (Exudyn's solver warnings, for one) goes to stderr
        with contextlib.redirect_stdout(sys.stderr) if getattr(args, "json", False) else contextlib.nullcontext():
            code, out = args.run(args)
    except ModelInputError as e:
        print(f"ccatmd: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SolverError as e:
        print(f"ccatmd: solver failure: {_one_line(e)}", file=sys.stderr)
        return EXIT_SOLVER_FAILED
    except Interrupted as e:
        print(f"ccatmd: {e}", file=sys.stderr)
        return EXIT_INTERRUPTED + e.signum
    except KeyboardInterrupt:
        print("ccatmd: interrupted (Ctrl-C); nothing half-written is left", file=sys.stderr)
        return EXIT_INTERRUPTED + signal.SIGINT
    except BaseException as e:
        # _terminate's exit from outside a multibody step (loads, design, assembly), also when it
        # surfaces through native code as another exception (numba: SystemError): say so too
        sig = interrupt_signal()
        if sig is not None:
            print(f"ccatmd: interrupted by signal {sig} (outside a multibody run); nothing written", file=sys.stderr)
            return EXIT_INTERRUPTED + sig
        if not isinstance(e, Exception):
            raise
        print(f"ccatmd: computation failed: {type(e).__name__}: {_one_line(e)}", file=sys.stderr)
        return EXIT_SOLVER_FAILED
    if args.json:
        sys.stdout.write(json.dumps(_jsonable(out), allow_nan=False) + "\n")
    else:
        args.show(out)
    return code
