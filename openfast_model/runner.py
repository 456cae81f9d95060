"""Run an OpenFAST executable on an input set, with progress, and find its output file."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

from turbine.errors import ModelInputError, SolverError

__all__ = ["find_openfast", "openfast_version", "run_openfast", "NORMAL_TERMINATION"]

NORMAL_TERMINATION = "OpenFAST terminated normally."
"""What OpenFAST prints last when the run finished (FAST_Subs.f90, ExitThisProgram)."""

_PROGRESS = re.compile(r"Time:\s*([0-9.]+)\s*of\s*([0-9.]+)\s*seconds")


def find_openfast(executable: str | None = None) -> Path:
    """The OpenFAST executable: the one given, else $CCATMD_OPENFAST, else `openfast` on PATH."""
    given = executable or os.environ.get("CCATMD_OPENFAST")
    if given:
        p = Path(given)
        found = p if p.is_file() else (Path(shutil.which(given)) if shutil.which(given) else None)
        if found is None or not os.access(found, os.X_OK):
            raise ModelInputError(f"--openfast = {given}: no executable file there")
        return found.resolve()
    on_path = shutil.which("openfast")
    if on_path is None:
        raise ModelInputError("no OpenFAST executable: put `openfast` (v5.0.0) on PATH, set CCATMD_OPENFAST, "
                              "or pass --openfast PATH")
    return Path(on_path).resolve()


def openfast_version(executable: Path) -> str:
    """The version line OpenFAST prints with -v (e.g. 'OpenFAST-v5.0.0')."""
    r = subprocess.run([str(executable), "-v"], capture_output=True, text=True, timeout=60)
    m = re.search(r"OpenFAST-\S+", r.stdout + r.stderr)
    return m.group(0) if m else "unknown"


def run_openfast(fst: Path, executable: Path, progress: bool = True, timeout_s: float | None = None) -> Path:
    """Run OpenFAST on `fst` in its folder; returns the output file. Its screen output goes to
    <root>.log beside it; a run that does not end normally raises SolverError with its last lines."""
    fst = Path(fst).resolve()
    log_path = fst.with_suffix(".log")
    t0 = time.perf_counter()
    with open(log_path, "w") as log:
        p = subprocess.Popen([str(executable), fst.name], cwd=fst.parent, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, bufsize=1)
        try:
            for line in p.stdout:
                log.write(line)
                m = _PROGRESS.search(line)
                if progress and m:
                    done, total = float(m.group(1)), float(m.group(2))
                    el = time.perf_counter() - t0
                    print(f"\r  openfast {fst.parent.name}: {done:7.1f} of {total:g} s simulated, {el:5.0f} s",
                          end="", file=sys.stderr, flush=True)
                if timeout_s is not None and time.perf_counter() - t0 > timeout_s:
                    p.kill()
                    raise SolverError(f"OpenFAST on {fst} took more than {timeout_s:g} s")
            p.wait()
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
    if progress:
        print(file=sys.stderr, flush=True)
    text = log_path.read_text(errors="replace")
    if p.returncode != 0 or NORMAL_TERMINATION not in text:
        tail = " | ".join(line.strip() for line in text.strip().splitlines()[-6:] if line.strip())
        raise SolverError(f"OpenFAST on {fst} did not terminate normally (exit {p.returncode}): {tail}")
    for ext in (".outb", ".out"):
        out = fst.with_suffix(ext)
        if out.is_file():
            return out
    raise SolverError(f"OpenFAST on {fst} wrote no output file")
