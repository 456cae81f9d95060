"""`ccatmd view`: open a recording in the Rerun viewer (native, or the web viewer on 127.0.0.1).

Exit status: 0 the viewer closed normally; 1 the viewer exited with an error; 2 bad input (not
a recording, no display, no viewer installed).
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from turbine.errors import ModelInputError

from . import options
from .exit_codes import EXIT_CHECK_FAILED, EXIT_OK

__all__ = ["add_parser", "run", "show", "RRD_MAGIC"]

RRD_MAGIC = b"RRF2"
"""The first bytes of a Rerun 0.41 recording file."""


def add_parser(sub) -> None:
    p = sub.add_parser("view", help="open a recording in the Rerun viewer")
    p.add_argument("file", metavar="FILE.rrd", help="a recording (validate.rrd, paper.rrd, simulate --rrd)")
    p.add_argument("--web", action="store_true", help="serve the web viewer on 127.0.0.1 instead of a window")
    p.add_argument("--port", type=int, default=9090, help="the web viewer's port (default 9090)")
    options.add_json(p)
    p.set_defaults(run=run, show=show)


def run(args) -> tuple[int, dict]:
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
    from validation.recording import rerun_executable
    exe = rerun_executable()
    if exe is None:
        raise ModelInputError("the rerun viewer is not installed (pip install 'rerun-sdk==0.41.*')")
    cmd = [exe, str(p)]
    if args.web:
        cmd = [exe, "--web-viewer", "--bind", "127.0.0.1", "--web-viewer-port", str(args.port), str(p)]
        print(f"ccatmd view: web viewer on http://127.0.0.1:{args.port}", file=sys.stderr)
    code = subprocess.call(cmd)
    return (EXIT_OK if code == 0 else EXIT_CHECK_FAILED), {"file": str(p), "web": bool(args.web), "exit": code}


def show(out) -> None:
    """The viewer is the output: nothing to print."""
