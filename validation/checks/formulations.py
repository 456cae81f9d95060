"""Formulation against formulation: the floating-frame blade (value) against the geometrically
exact beam (reference), same sections, same grid, identical loads."""
from __future__ import annotations

import numpy as np

from .metrics import correlation
from .tolerances import TOLERANCES, Check, at_least, relative

__all__ = ["formulation_checks", "fidelity_goal"]


def fidelity_goal() -> str:
    """The floating-frame blade's fidelity goal in words, from its tolerances."""
    f, c, s = (TOLERANCES[k][0] for k in ("formulation_frequency", "formulation_correlation", "formulation_std"))
    return f"{100 * f:g} % on the frequencies, {c:g} correlation, {100 * s:g} % on the std"


def formulation_checks(rpm: float, freqs: dict, mb_out: dict, labels) -> tuple[list[Check], dict, dict]:
    """(checks, finding, detail): blade frequencies parked and at `rpm` (mb_out[('frequencies_ffrf',
    rpm)] against freqs['multibody']), blade 1's tip responses and cable tension under identical
    loads (mb_out[('run_ffrf', label)] against mb_out[('run', label)]), and each run's wall time."""
    checks, detail = [], {"frequencies": {}, "runs": {}}
    for state, r in (("parked", 0.0), ("rotating", rpm)):
        f_ff, f_ge = mb_out[("frequencies_ffrf", r)], freqs["multibody"][state]
        for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
            checks.append(relative(f"frequency.ffrf_vs_ge.{state}.{k[:-3]}", f_ff[k], f_ge[k], "formulation_frequency",
                                   "Hz", "floating-frame (value) vs geometrically exact (reference)"
                                   + (", free decays" if r else ", eigenvalues")))
            detail["frequencies"].setdefault(state, {})[k] = {"ffrf": f_ff[k], "ge": f_ge[k]}
    walls = []
    for label in labels:
        ge, ff = mb_out[("run", label)], mb_out[("run_ffrf", label)]
        if ge.failed or ff.failed:
            checks.append(Check(f"run.{label}.multibody_ffrf_completes", float(not ff.failed), 1.0, 1.0, not ff.failed,
                                "min", "", "a run must complete", ff.message))
            continue
        row = {"wall_s": {"ge": ge.meta["wall_s"], "ffrf": ff.meta["wall_s"]}}
        walls.append(ge.meta["wall_s"] / ff.meta["wall_s"])
        for key, name in (("in_plane", "q1_in"), ("out_of_plane", "q1_out")):
            a, b = ge.dof(name), ff.dof(name)
            row[key] = {"correlation": correlation(b, a), "std_ge": float(np.std(a)), "std_ffrf": float(np.std(b))}
            checks.append(at_least(f"response.ffrf_vs_ge.{label}.{key}_correlation", row[key]["correlation"],
                                   "formulation_correlation", "-", "blade 1 tip, floating-frame vs geometrically exact",
                                   ref=1.0))
            checks.append(relative(f"response.ffrf_vs_ge.{label}.{key}_std", row[key]["std_ffrf"], row[key]["std_ge"],
                                   "formulation_std", "m", "blade 1 tip, floating-frame (value) vs geometrically exact"))
        if ge.cable_tension.size and np.any(ge.cable_tension):
            a, b = ge.cable_tension[0], ff.cable_tension[0]
            row["tension"] = {"correlation": correlation(b, a), "std_ge": float(np.std(a)), "std_ffrf": float(np.std(b)),
                              "mean_ge": float(np.mean(a)), "mean_ffrf": float(np.mean(b))}
            checks.append(at_least(f"cable.ffrf_vs_ge.{label}.tension_correlation", row["tension"]["correlation"],
                                   "formulation_correlation", "-", "blade 1 cable tension history", ref=1.0))
            checks.append(relative(f"cable.ffrf_vs_ge.{label}.tension_std", row["tension"]["std_ffrf"],
                                   row["tension"]["std_ge"], "formulation_std", "N", "blade 1 cable tension"))
        detail["runs"][label] = row
    ok = all(c.passed for c in checks)
    fq = detail["frequencies"]
    gap = max(abs(v["ffrf"] / v["ge"] - 1) for st in fq.values() for v in st.values())
    corr = {lab: r["in_plane"]["correlation"] for lab, r in detail["runs"].items()}
    detail["default"] = "ffrf" if ok else "ge"
    goal = fidelity_goal()
    text = (f"floating-frame blade (linear modes in the hub frame, geometric stiffness added) against the geometrically "
            f"exact beams: blade frequencies within {100 * gap:.2f} % (parked eigenvalues, free decays at {rpm:g} rpm); "
            f"blade-1 in-plane correlation " + ", ".join(f"{lab} {c:.4f}" for lab, c in corr.items())
            + (f"; {np.median(walls):.1f}x faster (median over the runs)" if walls else "")
            + (f". It meets its fidelity goal ({goal}), so it could be the default" if ok else
               f". It does not meet its fidelity goal ({goal}) on these turbulent records, so the "
               "geometrically exact blade stays the default and the reference. Free decays at rated speed with "
               "the TMD and the steel-cable CCATMD agree to 0.999 (tests/test_ffrf.py); the uncontrolled 60 s run without gravity "
               "correlates 0.998 at 5 % of the loads, 0.994 at 25 %, 0.901 at full loads (scripts/ffrf_amplitude.py): the gap grows "
               "with the deflection (3.8 m steady, +-2 m flap swings with one-way "
               "aerodynamics), the large-deflection coupling linear modes cannot follow (docs/ffrf.md)"))
    return checks, {"name": "formulation.ffrf_vs_ge", "value": gap, "unit": "-", "detail": detail, "text": text}, detail
