"""The `ccatmd` command line (docs/cli.md): one module per subcommand (frequencies, matrices, bem,
loads, simulate, stability, validate, paper, sweep, view), the argument groups they share in
options.py, the parser, main and the JSON output in program.py.

Exit status (exit_codes.py): 0 every check passes, 1 a check failed, 2 bad input (the message
names the option and its allowed range; nothing written), 3 a solver failed, 128 + the signal
when interrupted (143 SIGTERM, 130 Ctrl-C). With --json exactly one JSON object goes to stdout;
messages and progress go to stderr.
"""
from .program import build_parser, main
from .validate import write_validation_outputs

__all__ = ["main", "build_parser", "write_validation_outputs"]
