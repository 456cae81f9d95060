"""Which Exudyn build the model loads: exudynCPPfast (no range checks, AVX2; the same results to
round-off, 1.17x faster on the 600 s benchmark, benchmarks/README.md) unless CCATMD_EXUDYN_FAST=0 or exudyn was
imported before this package (then whatever build that import chose). The tests run the
checked build (tests/conftest.py). Exudyn announces the fast build on stdout; that line is
swallowed so `--json` output stays one JSON object."""
from __future__ import annotations

import contextlib
import io
import os
import sys

if "exudyn" not in sys.modules and os.environ.get("CCATMD_EXUDYN_FAST", "1") != "0":
    sys.exudynFast = True
    with contextlib.redirect_stdout(io.StringIO()):
        import exudyn  # noqa: F401

import exudyn  # noqa: E402

FAST_BUILD = hasattr(exudyn, "exudynCPPfast")
"""True when the loaded build is exudynCPPfast (results carry it in meta['exudyn_build'])."""
