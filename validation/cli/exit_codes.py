"""The exit status of `ccatmd`, one meaning each (the `ccatmd --help` epilog prints EXIT_CODES_HELP)."""
from __future__ import annotations

__all__ = ["EXIT_OK", "EXIT_CHECK_FAILED", "EXIT_BAD_INPUT", "EXIT_SOLVER_FAILED", "EXIT_INTERRUPTED",
           "EXIT_CODES_HELP"]

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_SOLVER_FAILED = 3
EXIT_INTERRUPTED = 128
"""Plus the signal's number: 143 for SIGTERM, 130 for Ctrl-C (SIGINT)."""

EXIT_CODES_HELP = """\
exit status:
  0    every check passed (validate), the command did what it was asked
  1    a check failed: validate's verdict is fail, a sweep case failed (its row says why),
       or the viewer exited with an error
  2    bad input: the one-line message names the option and its allowed range; nothing written
  3    a solver failed: a time integration or iteration did not converge (NaN, divergence,
       Newton), or another computation stopped; the message says where
  143  interrupted by SIGTERM (130: Ctrl-C); nothing half-written is left
With --json exactly one JSON object goes to stdout (also with exit 1 or 3 where a result
exists); messages and progress go to stderr."""
