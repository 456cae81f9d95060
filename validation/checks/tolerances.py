"""Every tolerance of `ccatmd validate`, with its reason and where its number comes from, and the
Check record a verdict is written into.

A source says what the number is: an outside reference (the paper's Table 1, its Section 6.1), a
goal set before seeing results, or a bound chosen by us before or after seeing results.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["TOLERANCES", "Check", "relative", "relative_with_floor", "at_least", "at_most", "run_failed"]

GOAL = "the validation's goal, set before seeing results"
CHOSEN_BEFORE = "chosen before seeing results"
CHOSEN_AFTER = "chosen after seeing results"
RELATIVE_AFTER = ("chosen after seeing results: a relative criterion in place of the first bound in percentage "
                  "points")
FIDELITY_GOAL = ("the floating-frame blade's fidelity goal (0.1 % frequencies, 0.999 correlation, 0.5 % std), set "
                 "before seeing results")

TOLERANCES = {
    # name: (value, one-line reason, where the number comes from)
    "freq_vs_paper": (0.05, "the paper's Table 1 frequencies come from its own mode shapes", GOAL),
    "freq_models_in_plane": (0.01, "the 1.06 Hz check: both models must place the in-plane mode within 1 %", GOAL),
    "freq_models_out_of_plane": (0.02, "flap: the assumed shape stiffens the reduced model (a Rayleigh-Ritz error)",
                                 CHOSEN_AFTER),
    "freq_models_tower": (0.01, "one Mn, kn definition shared by both models", CHOSEN_BEFORE),
    "stiffening_relative": (0.20, "centrifugal stiffening 0 -> rated rpm: the two models' percentages within 20 % of "
                                  "each other, or 0.1 point (the free-decay fit's resolution) where that is larger",
                            RELATIVE_AFTER),
    "std_in_plane": (0.05, "the uncontrolled in-plane tip std", GOAL),
    "std_out_of_plane": (0.10, "flap has no aerodynamic damping with one-way loads; its resonant part is sensitive",
                         CHOSEN_AFTER),
    "correlation": (0.98, "the time-series correlation of the in-plane tip", GOAL),
    "peak_1p": (0.10, "the 1P (gravity + shear) amplitude is quasi-static", CHOSEN_BEFORE),
    "mode_peak_hz": (0.01, "the in-plane spectral peak (interpolated) within 1 % in both models", GOAL),
    "reduction_relative": (0.20, "a device's reduction in the reduced model within 20 % of the multibody's, or 2 "
                                 "points where that is larger (both models see the same loads, so the seed's scatter "
                                 "largely cancels)", RELATIVE_AFTER),
    "stroke_margin": (1.0, "the damper stroke stays within the limit (ratio <= 1) on loads the controller was not "
                           "designed on", "the paper's Section 6.1: the stroke the blade's chord allows "
                                          "(docs/model.md §5)"),
    "tension_constancy": (0.10, "the reduced model assumes a constant tension: +-10 % of T_cab", CHOSEN_BEFORE),
    "mean_in_plane": (0.05, "the two models' mean in-plane tip deflections", GOAL),
    "damping_linearized": (0.10, "the collective edge / flap modes' free-decay damping ratio (12 m/s, two-way) within "
                                 "10 % of structural + linearized BEM damping (the reduced model's damped eigenvalues)",
                           GOAL),
    "formulation_frequency": (0.001, "the floating-frame blade's blade frequencies within 0.1 % of the geometrically "
                                     "exact beam's (same sections, same grid)", FIDELITY_GOAL),
    "formulation_correlation": (0.999, "the floating-frame blade's time series against the geometrically exact beam's "
                                       "under identical loads (blade 1)", FIDELITY_GOAL),
    "formulation_std": (0.005, "the floating-frame blade's std within 0.5 % of the geometrically exact beam's",
                        FIDELITY_GOAL),
    "openfast_mean": (0.10, "each model's mean tip deflection (the three blades' average) within 10 % of OpenFAST's on "
                            "the same case: ElastoDyn has its own mode shapes and tower, so the number is an outside "
                            "one", CHOSEN_BEFORE),
    "openfast_1p": (0.10, "the 1P amplitude of the tip (gravity and shear, quasi-static) within 10 % of OpenFAST's",
                    CHOSEN_BEFORE),
    "openfast_1p_phase_deg": (10.0, "the phase of the 1P tip response within 10 deg of OpenFAST's: the sign of the "
                                    "gravity sag, which the frames fix", CHOSEN_BEFORE),
    "openfast_stroke_1p": (0.15, "the damper's 1P stroke within 15 % of OpenFAST's StC (the damper rides on the "
                                 "blade's 1P motion)", CHOSEN_BEFORE),
    "openfast_vibration_std": (0.10, "on the turbulent cases, the std of the tip response less its azimuth-synchronous "
                                     "mean (the vibration a damper can act on) within 10 % of OpenFAST's", CHOSEN_BEFORE),
    "openfast_vibration_correlation": (0.80, "the in-plane tip vibration (less its azimuth-synchronous mean) correlated "
                                             "with OpenFAST's on the same wind; below 1 because the two codes differ in "
                                             "structure and because the deflected tip reads the advected field later in "
                                             "OpenFAST (docs/wind_sampling.md)", CHOSEN_BEFORE),
    "openfast_edge_peak": (0.02, "the in-plane spectral peak near the edgewise mode within 2 % of OpenFAST's",
                           CHOSEN_BEFORE),
    "openfast_tmd_ratio": (0.05, "the TMD's effect, in-plane vibration std with TMD / without, within 0.05 of "
                                 "OpenFAST's ratio", CHOSEN_BEFORE),
    "mean_in_plane_sign": (0.0, "thrust and pT both push the tip toward the leading edge (turbine/frames.py), so the "
                                "mean in-plane deflection is positive",
                           "a sign from the load directions (docs/model.md §1), no tolerance"),
}


@dataclass
class Check:
    name: str
    value: float
    reference: float
    tolerance: float
    passed: bool
    kind: str          # 'rel' |value/reference - 1| <= tol; 'rel_floor' |value - reference| <= max(tol |reference|, floor); 'min' value >= tol; 'max' value <= tol
    unit: str = ""
    reason: str = ""
    note: str = ""
    source: str = ""
    indicative: bool = False    # reported, not counted in the verdict (a statistic of too short a record)

    def as_dict(self):
        d = asdict(self)
        for k in ("value", "reference", "tolerance"):
            v = d[k]
            d[k] = None if v is None or (isinstance(v, float) and not math.isfinite(v)) else float(v)
        return d


def relative(name, value, ref, tol_key, unit="", note="") -> Check:
    """|value / ref - 1| <= tolerance."""
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and abs(value / ref - 1.0) <= tol)
    return Check(name, float(value), float(ref), tol, ok, "rel", unit, why, note, src)


def relative_with_floor(name, value, ref, tol_key, floor, unit="", note="") -> Check:
    """|value - ref| <= max(tol |ref|, floor): relative, with an absolute floor near zero."""
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and abs(value - ref) <= max(tol * abs(ref), floor))
    return Check(name, float(value), float(ref), tol, ok, "rel_floor", unit, why,
                 (note + "; " if note else "") + f"floor {floor:g} {unit}".rstrip(), src)


def at_least(name, value, tol_key, unit="", note="", ref=None) -> Check:
    """value >= tolerance (the reference shown is `ref`, default the tolerance)."""
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and value >= tol)
    return Check(name, float(value), float(tol if ref is None else ref), tol, ok, "min", unit, why, note, src)


def at_most(name, value, tol_key, unit="", note="", ref=None) -> Check:
    """value <= tolerance (the reference shown is `ref`, default the tolerance)."""
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and value <= tol)
    return Check(name, float(value), float(tol if ref is None else ref), tol, ok, "max", unit, why, note, src)


def run_failed(name: str, message: str) -> Check:
    """A run that did not complete: a failed check carrying the solver's message."""
    return Check(name, 0.0, 1.0, 1.0, False, "min", "", "a run must complete", message)
