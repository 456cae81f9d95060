"""Errors raised for bad input, and the one range check every module uses."""
from __future__ import annotations

import math

__all__ = ["ModelInputError", "DeckError", "SolverError", "Interrupted", "request_interrupt", "interrupt_signal",
           "check_range"]


class ModelInputError(ValueError):
    """A parameter is outside its allowed range. The message names it, its value and the range."""


class DeckError(ModelInputError):
    """An OpenFAST input file is missing a field or holds a value that cannot be used."""

    def __init__(self, path, field: str, problem: str):
        self.path = str(path)
        self.field = field
        super().__init__(f"{self.path}: field '{field}': {problem}")


class SolverError(RuntimeError):
    """A time integration failed (NaN, Inf or divergence); names the time and the DOF."""

    def __init__(self, message: str, time_s: float = math.nan, dof: str = ""):
        self.time_s = time_s
        self.dof = dof
        super().__init__(message)


_INTERRUPT = {"signal": None}


def request_interrupt(signum: int) -> None:
    """Record that the process was asked to stop (a signal handler calls this)."""
    _INTERRUPT["signal"] = int(signum)


def interrupt_signal() -> int | None:
    """The signal that asked this process to stop, or None."""
    return _INTERRUPT["signal"]


class Interrupted(RuntimeError):
    """A run stopped because the process was asked to (SIGTERM, SIGINT), not because it failed;
    result holds what was computed, marked interrupted."""

    def __init__(self, message: str, signum: int, result=None):
        self.signum = signum
        self.result = result
        super().__init__(message)


def check_range(name: str, value, lo=None, hi=None, unit: str = "", *,
                lo_open: bool = False, hi_open: bool = False, hint: str = "") -> float:
    """Return float(value) if lo <= value <= hi (or strict where *_open), else raise ModelInputError."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ModelInputError(f"{name} = {value!r} is not a number") from None
    u = f" {unit}" if unit else ""
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    rng = f"{'(' if lo_open or lo is None else '['}{lo_s}, {hi_s}{')' if hi_open or hi is None else ']'}"
    bad = not math.isfinite(v)
    if lo is not None:
        bad |= v <= lo if lo_open else v < lo
    if hi is not None:
        bad |= v >= hi if hi_open else v > hi
    if bad:
        val = f"{value:g}" if isinstance(value, (int, float)) else f"{value!r}"
        raise ModelInputError(f"{name} = {val}{u} is outside the allowed range {rng}{u}"
                              + (f" ({hint})" if hint else ""))
    return v
