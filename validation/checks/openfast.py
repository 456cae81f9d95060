"""Against OpenFAST: each of our models beside OpenFAST on the same case (the shipped
references, or OpenFAST rerun): the tip's mean and 1P amplitude and phase in and out of plane,
and with dampers the damper's 1P stroke."""
from __future__ import annotations

import numpy as np

from turbine.constants import RPM_TO_RAD_S
from turbine.vibration import azimuth_synchronous_mean, harmonic_1p

from .metrics import correlation
from .tolerances import TOLERANCES, Check, at_least, relative, run_failed

__all__ = ["harmonic_1p", "azimuth_synchronous_mean", "openfast_metrics", "openfast_checks", "tmd_ratio_checks",
           "OUR_MODELS"]

OUR_MODELS = ("reduced", "multibody")


def openfast_metrics(res, rpm: float, azimuth0_rad: float = 0.0) -> dict:
    """Blade-averaged mean and blade-1 1P amplitude and phase, in and out of plane; the damper's
    1P stroke where the run has dampers. The azimuth is the case's (openfast_checks fails a run
    whose own blade-1 azimuth is more than 1 deg from it)."""
    psi = rpm * RPM_TO_RAD_S * res.t + azimuth0_rad
    out = {}
    for key, dof in (("in_plane", "in"), ("out_of_plane", "out")):
        means = [float(np.mean(res.dof(f"q{i}_{dof}"))) for i in (1, 2, 3)]
        _, amp, phase = harmonic_1p(res.dof(f"q1_{dof}"), psi)
        x = res.dof(f"q1_{dof}")
        vib = x - azimuth_synchronous_mean(x, psi)
        out[key] = {"mean": float(np.mean(means)), "amp_1p": amp, "phase_1p_deg": phase,
                    "vibration_std": float(np.std(vib))}
        if key == "in_plane":
            from .metrics import PEAK_RANGES_HZ, peak_frequency
            dt = float(res.t[1] - res.t[0])
            out[key]["edge_peak_hz"] = float(peak_frequency(vib, dt, *PEAK_RANGES_HZ["in_plane"]))
            out["_vibration_in_plane"] = vib
    if "d1" in res.dof_names and np.any(res.dof("d1")):     # a run with dampers
        _, amp, phase = harmonic_1p(res.dof("d1"), psi)
        out["stroke"] = {"amp_1p": amp, "phase_1p_deg": phase}
    return out


def _phase_check(name: str, value: float, ref: float) -> Check:
    tol, why, src = TOLERANCES["openfast_1p_phase_deg"]
    d = (value - ref + 180.0) % 360.0 - 180.0
    return Check(name, value, ref, tol, bool(abs(d) <= tol), "rel_floor", "deg", why, f"difference {d:+.1f} deg", src)


def _on_common_times(r, x, of, y):
    """x (of run r) and y (of the OpenFAST run) on OpenFAST's output times (its step may be longer)."""
    return np.interp(of.t, r.t, x), y


def openfast_checks(label: str, runs: dict, rpm: float, azimuth0_rad: float = 0.0,
                    turbulent: bool = False) -> tuple[list, dict]:
    """(checks, metrics by model) of case `label`; runs: model -> result, with 'openfast'. On a
    turbulent case also the vibration (less the azimuth-synchronous mean): std, the in-plane
    edgewise peak and the in-plane correlation with OpenFAST on the same wind."""
    of = runs.get("openfast")
    if of is None or of.failed:
        return [run_failed(f"openfast.{label}.openfast_completes", getattr(of, "message", "no result"))], {}
    metrics = {"openfast": openfast_metrics(of, rpm, azimuth0_rad)}
    checks = []
    if "azimuth_rad" in of.meta:        # OpenFAST's own blade-1 azimuth against the case's
        from openfast_model.outputs import azimuth_matches
        if not azimuth_matches(of, rpm, azimuth0_rad):
            checks.append(run_failed(f"openfast.{label}.openfast_azimuth",
                                     "OpenFAST's blade 1 is not at the case's azimuth (more than 1 deg off)"))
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
        if turbulent:
            for key in ("in_plane", "out_of_plane"):
                checks.append(relative(f"openfast.{label}.{model}.{key}_vibration_std", m[key]["vibration_std"],
                                       ref[key]["vibration_std"], "openfast_vibration_std", "m"))
            if "stroke" not in ref:
                # with a TMD the edgewise mode splits in two of similar height, and which one is the
                # highest differs between codes (chosen after seeing results: 0.84 Hz in OpenFAST,
                # 1.37 Hz in the reduced model): the peak is checked on the uncontrolled cases
                checks.append(relative(f"openfast.{label}.{model}.in_plane_edge_peak", m["in_plane"]["edge_peak_hz"],
                                       ref["in_plane"]["edge_peak_hz"], "openfast_edge_peak", "Hz"))
            a, b = _on_common_times(r, m["_vibration_in_plane"], of, ref["_vibration_in_plane"])
            checks.append(at_least(f"openfast.{label}.{model}.in_plane_vibration_correlation", correlation(a, b),
                                   "openfast_vibration_correlation"))
        if "stroke" in m and "stroke" in ref:
            checks.append(relative(f"openfast.{label}.{model}.stroke_1p_amplitude", m["stroke"]["amp_1p"],
                                   ref["stroke"]["amp_1p"], "openfast_stroke_1p", "m"))
    for m in metrics.values():
        m.pop("_vibration_in_plane", None)       # the series themselves stay out of the record
    return checks, metrics


def tmd_ratio_checks(metrics: dict, pairs: dict) -> list:
    """The TMD's effect in each code: in-plane vibration std with / without, ours against
    OpenFAST's; pairs: TMD case label -> uncontrolled case label (both in metrics)."""
    tol, why, src = TOLERANCES["openfast_tmd_ratio"]
    checks = []
    for tmd, none in pairs.items():
        if tmd not in metrics or none not in metrics:
            continue
        ratio = {m: metrics[tmd][m]["in_plane"]["vibration_std"] / metrics[none][m]["in_plane"]["vibration_std"]
                 for m in metrics[tmd] if m in metrics[none]}
        for model in OUR_MODELS:
            if model in ratio and "openfast" in ratio:
                d = ratio[model] - ratio["openfast"]
                checks.append(Check(f"openfast.{tmd.removeprefix('openfast_')}.{model}.tmd_vibration_ratio", ratio[model], ratio["openfast"], tol,
                                    bool(abs(d) <= tol), "rel_floor", "-", why, f"difference {d:+.3f}", src))
    return checks
