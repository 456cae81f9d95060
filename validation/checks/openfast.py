"""Against OpenFAST: each of our models beside OpenFAST on the same case (the shipped
references, or OpenFAST rerun): the tip's mean and 1P amplitude and phase in and out of plane,
and with dampers the damper's 1P stroke."""
from __future__ import annotations

import math

import numpy as np

from turbine.constants import RPM_TO_RAD_S

from .tolerances import TOLERANCES, Check, relative, run_failed

__all__ = ["harmonic_1p", "openfast_metrics", "openfast_checks", "OUR_MODELS"]

OUR_MODELS = ("reduced", "multibody")


def harmonic_1p(x: np.ndarray, psi: np.ndarray) -> tuple[float, float, float]:
    """Least-squares x = c0 + a cos psi + b sin psi over the record: (mean c0, amplitude, phase
    [deg] = atan2(b, a)). psi is blade 1's azimuth (0 up): the gravity sag of an in-plane tip,
    + toward the leading edge, is + sin psi (turbine/frames.py)."""
    A = np.column_stack([np.ones_like(psi), np.cos(psi), np.sin(psi)])
    c0, a, b = np.linalg.lstsq(A, np.asarray(x, float), rcond=None)[0]
    return float(c0), float(math.hypot(a, b)), float(math.degrees(math.atan2(b, a)))


def openfast_metrics(res, rpm: float, azimuth0_rad: float = 0.0) -> dict:
    """Blade-averaged mean and blade-1 1P amplitude and phase, in and out of plane; the damper's
    1P stroke where the run has dampers. The azimuth is the case's (OpenFAST's own is checked
    against it when its result is read)."""
    psi = rpm * RPM_TO_RAD_S * res.t + azimuth0_rad
    out = {}
    for key, dof in (("in_plane", "in"), ("out_of_plane", "out")):
        means = [float(np.mean(res.dof(f"q{i}_{dof}"))) for i in (1, 2, 3)]
        _, amp, phase = harmonic_1p(res.dof(f"q1_{dof}"), psi)
        out[key] = {"mean": float(np.mean(means)), "amp_1p": amp, "phase_1p_deg": phase}
    if "d1" in res.dof_names:
        _, amp, phase = harmonic_1p(res.dof("d1"), psi)
        out["stroke"] = {"amp_1p": amp, "phase_1p_deg": phase}
    return out


def _phase_check(name: str, value: float, ref: float) -> Check:
    tol, why, src = TOLERANCES["openfast_1p_phase_deg"]
    d = (value - ref + 180.0) % 360.0 - 180.0
    return Check(name, value, ref, tol, bool(abs(d) <= tol), "rel_floor", "deg", why, f"difference {d:+.1f} deg", src)


def openfast_checks(label: str, runs: dict, rpm: float, azimuth0_rad: float = 0.0) -> tuple[list, dict]:
    """(checks, metrics by model) of case `label`; runs: model -> result, with 'openfast'."""
    of = runs.get("openfast")
    if of is None or of.failed:
        return [run_failed(f"openfast.{label}.openfast_completes", getattr(of, "message", "no result"))], {}
    metrics = {"openfast": openfast_metrics(of, rpm, azimuth0_rad)}
    checks = []
    ref = metrics["openfast"]
    for model in OUR_MODELS:
        r = runs.get(model)
        if r is None:
            continue
        if r.failed:
            checks.append(run_failed(f"openfast.{label}.{model}_completes", r.message))
            continue
        m = metrics[model] = openfast_metrics(r, rpm, azimuth0_rad)
        for key in ("in_plane", "out_of_plane"):
            base = f"openfast.{label}.{model}.{key}"
            checks.append(relative(f"{base}_mean", m[key]["mean"], ref[key]["mean"], "openfast_mean", "m"))
            checks.append(relative(f"{base}_1p_amplitude", m[key]["amp_1p"], ref[key]["amp_1p"], "openfast_1p", "m"))
            checks.append(_phase_check(f"{base}_1p_phase", m[key]["phase_1p_deg"], ref[key]["phase_1p_deg"]))
        if "stroke" in m and "stroke" in ref:
            checks.append(relative(f"openfast.{label}.{model}.stroke_1p_amplitude", m["stroke"]["amp_1p"],
                                   ref["stroke"]["amp_1p"], "openfast_stroke_1p", "m"))
    return checks, metrics
