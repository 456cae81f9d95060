"""The cross-checks of `ccatmd validate`: where the reduced model agrees with the multibody model.

Every check has a value, a reference, a tolerance (a named constant below with its reason) and a
verdict. Findings (which cable model the multibody follows, the size of the effects the reduced
model neglects) are reported beside the checks, with numbers, not verdicts.

Both models are fed the same case (same loads arrays, same devices, the same LQR gain). The
multibody run starts from its settled state after the pre-roll; the reduced model is started
from that same state (its coordinates measured on the multibody, multibody_model/observe.py),
so the comparison is not polluted by two different start-up transients.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from turbine.constants import (NREL_BLADE_DAMPING_RATIO,
                               PAPER_BLADE_IN_PLANE_HZ, PAPER_BLADE_IN_PLANE_RAD_S, PAPER_BLADE_OUT_OF_PLANE_HZ,
                               RPM_TO_RAD_S)

__all__ = ["Check", "TOLERANCES", "run_validation", "response_metrics", "reduction_percent"]

# --- tolerances: (value, one-line reason, where the number comes from) --------------------------
# source: "issue N" (a bound an issue set), an outside reference, or "chosen" (ours; "after
# seeing results" where it was set after the numbers were known).
TOLERANCES = {
    "freq_vs_paper": (0.05, "the paper's Table 1 frequencies come from its own mode shapes", "issue 6"),
    "freq_models_in_plane": (0.01, "the 1.06 Hz check: both models must place the in-plane mode within 1 %", "issue 6"),
    "freq_models_out_of_plane": (0.02, "flap: the assumed shape stiffens the reduced model (a Rayleigh-Ritz error)",
                                 "chosen after seeing results (issue 6)"),
    "freq_models_tower": (0.01, "one Mn, kn definition shared by both models", "chosen (issue 6)"),
    "stiffening_relative": (0.20, "centrifugal stiffening 0 -> rated rpm: the two models' percentages within 20 % of "
                                  "each other, or 0.1 point (the free-decay fit's resolution) where that is larger",
                            "chosen (issue 15 asked for a relative criterion)"),
    "std_in_plane": (0.05, "the uncontrolled in-plane tip std", "issue 6"),
    "std_out_of_plane": (0.10, "flap has no aerodynamic damping with one-way loads; its resonant part is sensitive",
                         "chosen after seeing results (issue 6)"),
    "correlation": (0.98, "the time-series correlation of the in-plane tip", "issue 6"),
    "peak_1p": (0.10, "the 1P (gravity + shear) amplitude is quasi-static", "chosen (issue 6)"),
    "mode_peak_hz": (0.01, "the in-plane spectral peak (interpolated) within 1 % in both models", "issue 6"),
    "reduction_relative": (0.20, "a device's reduction in the reduced model within 20 % of the multibody's, or 2 "
                                 "points where that is larger (both models see the same loads, so the seed's scatter "
                                 "largely cancels)", "chosen (issue 15 asked for a relative criterion)"),
    "stroke_margin": (1.0, "the damper stroke stays within the limit (ratio <= 1) on loads the controller was not "
                           "designed on", "the blade's chord (MODEL.md §5, Section 6.1)"),
    "tension_constancy": (0.10, "the reduced model assumes a constant tension: +-10 % of T_cab", "chosen (issue 6)"),
    "mean_in_plane": (0.05, "the two models' mean in-plane tip deflections", "issue 11"),
    "damping_linearized": (0.10, "the collective edge / flap modes' free-decay damping ratio (12 m/s, two-way) within "
                                 "10 % of structural + linearized BEM damping (the reduced model's damped eigenvalues)",
                           "issue 12"),
    "formulation_frequency": (0.001, "the floating-frame blade's blade frequencies within 0.1 % of the geometrically "
                                     "exact beam's (same sections, same grid)", "issue 13"),
    "formulation_correlation": (0.999, "the floating-frame blade's time series against the geometrically exact beam's "
                                       "under identical loads (blade 1)", "issue 13"),
    "formulation_std": (0.005, "the floating-frame blade's std within 0.5 % of the geometrically exact beam's",
                        "issue 13"),
    "mean_in_plane_sign": (0.0, "thrust and pT both push the tip toward the leading edge (turbine/frames.py), so the "
                                "mean in-plane deflection is positive", "issue 11"),
}

STATISTICAL_PREFIXES = ("response.", "control.", "stroke.", "cable.")
"""Checks on statistics of a turbulent record: on a record shorter than FULL_RECORD_S (--quick)
they are reported as indicative and not counted in the verdict. With 0.5 % damping the in-plane
mode's correlation time is 1/(zeta omega) = 30 s, so a 60 s record holds about one independent
sample of its resonant response: its std scatters by tens of percent between realizations."""

FULL_RECORD_S = 600.0


@dataclass
class Check:
    name: str
    value: float
    reference: float
    tolerance: float
    passed: bool
    kind: str          # 'rel' |value/reference - 1| <= tol; 'abs' |value - reference| <= tol; 'min' value >= tol; 'max' value <= tol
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


def _deck_mode_shapes_finding(turbine) -> dict:
    """How far the ElastoDyn deck's mode-shape polynomials are from the first modes of the blade's
    sections: the one-direction Rayleigh frequency each polynomial gives on them against the one
    the sections' own first mode shape gives (and the coupled FE mode's, for reference)."""
    from turbine.blade import blade_modal_properties
    from turbine.modeshapes import mode_shapes
    sec = turbine.sections
    deck = blade_modal_properties(sec, *mode_shapes("elastodyn", sec.length_m, turbine.deck.blades[0]), 0.0, 0.0)
    shapes = mode_shapes("computed", sec.length_m, sections=sec)
    own = blade_modal_properties(sec, *shapes, 0.0, 0.0)
    f = {d: (deck.nonrotating_frequency_hz(d), own.nonrotating_frequency_hz(d)) for d in ("in", "out")}
    gap = {d: f[d][0] / f[d][1] - 1.0 for d in f}
    return {"name": "turbine.deck_mode_shapes", "value": gap["in"], "unit": "",
            "text": f"the ElastoDyn deck's mode-shape polynomials on the blade both models carry ({sec.source} "
                    f"sections), one-direction Rayleigh frequencies: in-plane {f['in'][0]:.4f} Hz, "
                    f"{100 * gap['in']:+.1f} % above the {f['in'][1]:.4f} Hz of the sections' own first in-plane shape "
                    f"({shapes[0].name}); out-of-plane {f['out'][0]:.4f} Hz, {100 * gap['out']:+.1f} % above "
                    f"{f['out'][1]:.4f} Hz ({shapes[1].name}); the reduced model uses {turbine.mode_shape_source} "
                    f"shapes (--mode-shapes)"}


def _rel(name, value, ref, tol_key, unit="", note=""):
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and abs(value / ref - 1.0) <= tol)
    return Check(name, float(value), float(ref), tol, ok, "rel", unit, why, note, src)


def _rel_floor(name, value, ref, tol_key, floor, unit="", note=""):
    """|value - ref| <= max(tol |ref|, floor): relative, with an absolute floor near zero."""
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and abs(value - ref) <= max(tol * abs(ref), floor))
    return Check(name, float(value), float(ref), tol, ok, "rel_floor", unit, why,
                 (note + "; " if note else "") + f"floor {floor:g} {unit}".rstrip(), src)


def _abs(name, value, ref, tol_key, unit="", note=""):
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and abs(value - ref) <= tol)
    return Check(name, float(value), float(ref), tol, ok, "abs", unit, why, note, src)


def _min(name, value, tol_key, unit="", note="", ref=None):
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and value >= tol)
    return Check(name, float(value), float(tol if ref is None else ref), tol, ok, "min", unit, why, note, src)


def _max(name, value, tol_key, unit="", note="", ref=None):
    tol, why, src = TOLERANCES[tol_key]
    ok = bool(np.isfinite(value) and value <= tol)
    return Check(name, float(value), float(tol if ref is None else ref), tol, ok, "max", unit, why, note, src)


# --- metrics --------------------------------------------------------------------------------
def _spectrum(x, dt):
    x = np.asarray(x, float) - np.mean(x)
    n = x.size
    w = np.hanning(n)
    X = np.fft.rfft(x * w)
    f = np.fft.rfftfreq(n, dt)
    amp = 2 * np.abs(X) / np.sum(w)          # single-sided amplitude of a sinusoid
    return f, amp


BANDS_HZ = {"1p": (0.15, 0.25), "flap": (0.6, 0.85), "edge": (0.85, 1.3)}
"""Frequency bands [Hz] of the in-plane tip response at 12.1 rpm: 1P (0.2 Hz, gravity), the
flap mode seen through the flap-edge coupling (0.74 Hz rotating), the edgewise mode (1.1 Hz)."""
PEAK_RANGES_HZ = {"in_plane": (0.8, 1.4), "out_of_plane": (0.55, 0.95)}
"""Where the spectral peak of the in-plane / out-of-plane tip response is sought (NREL 5 MW)."""


def bands_for(turbine, rpm: float) -> dict:
    """The bands and peak ranges for a turbine: the NREL 5 MW's above at 12.1 rpm; for another
    turbine (or speed) the same ratios to its 1P and its reduced model's rotating flap and edge
    frequencies (NREL: 1P 0.202, flap 0.742, edge 1.102 Hz)."""
    if getattr(turbine.operating, "name", "") == "NREL 5 MW" and abs(rpm - 12.1) < 1e-9:
        return {"bands": dict(BANDS_HZ), "peaks": dict(PEAK_RANGES_HZ)}
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    f = natural_frequencies(system_for(Case(turbine, make_devices("none", turbine), rpm=rpm)))
    f1p, ff, fe = rpm / 60.0, f["blade_out_of_plane_hz"], f["blade_in_plane_hz"]
    ref = {"1p": 12.1 / 60, "flap": 0.742, "edge": 1.102}
    scale = {"1p": f1p / ref["1p"], "flap": ff / ref["flap"], "edge": fe / ref["edge"]}
    bands = {k: (lo * scale[k], hi * scale[k]) for k, (lo, hi) in BANDS_HZ.items()}
    peaks = {"in_plane": tuple(v * scale["edge"] for v in PEAK_RANGES_HZ["in_plane"]),
             "out_of_plane": tuple(v * scale["flap"] for v in PEAK_RANGES_HZ["out_of_plane"])}
    return {"bands": bands, "peaks": peaks}


def peak_frequency(x, dt: float, f_lo: float, f_hi: float) -> float:
    """Frequency [Hz] of the largest spectral peak of x in [f_lo, f_hi]: zero-padded Hann spectrum
    refined by a parabola through the log amplitudes (the raw bin of a 60 s record is 17 mHz, 1.5 %
    of 1.1 Hz); the same estimator as the multibody whirl fit."""
    from multibody_model.frequencies import whirl_frequency
    return whirl_frequency(x, dt, f_lo, f_hi)


def response_metrics(res, rpm: float, blade: int = 1, bands: dict | None = None) -> dict:
    """Statistics of blade `blade`'s tip (in- and out-of-plane): std, peak, p2p, mean, the 1P
    amplitude, the spectral peak frequency in the peak ranges and the std in the bands of `bands`
    (bands_for; default the NREL 5 MW's: in-plane peak 0.8-1.4 Hz), high-frequency std (> 2 Hz)."""
    dt = float(res.t[1] - res.t[0])
    out = {}
    ranges = bands or {"bands": BANDS_HZ, "peaks": PEAK_RANGES_HZ}
    f1p = rpm * RPM_TO_RAD_S / (2 * np.pi)
    for key, name in (("in_plane", f"q{blade}_in"), ("out_of_plane", f"q{blade}_out")):
        x = res.dof(name)
        f, a = _spectrum(x, dt)
        k1 = np.argmin(np.abs(f - f1p))
        pk = peak_frequency(x, dt, *ranges["peaks"][key])
        X = np.fft.rfft(x - x.mean())
        fx = np.fft.rfftfreq(x.size, dt)
        hi = np.fft.irfft(X * (fx > 2.0), x.size)
        bands = {name: float(np.std(np.fft.irfft(X * ((fx >= lo) & (fx < hi_)), x.size)))
                 for name, (lo, hi_) in ranges["bands"].items()}
        out[key] = {"std": float(np.std(x)), "peak": float(np.max(np.abs(x))), "p2p": float(np.ptp(x)),
                    "mean": float(np.mean(x)), "amp_1p": float(np.max(a[max(k1 - 2, 0):k1 + 3])),
                    "mode_peak_hz": float(pk), "std_above_2hz": float(np.std(hi)),
                    "band_std": bands}
    return out


def reduction_percent(controlled: dict, uncontrolled: dict, stat: str) -> float:
    return 100.0 * (1.0 - controlled["in_plane"][stat] / uncontrolled["in_plane"][stat])


def _corr(a, b):
    a = a - a.mean()
    b = b - b.mean()
    return float(np.dot(a, b) / math.sqrt(np.dot(a, a) * np.dot(b, b)))


DETUNING_FACTORS = (0.9, 0.95, 0.975, 1.0, 1.025, 1.05, 1.1)


def detuning_table(turbine, plan, loads) -> dict:
    """The reduced model's passive TMD (Luft damping, rotation-corrected) tuned at factors of its
    own rotating in-plane frequency, on the plan's loads: reductions of the blade-1 in-plane tip
    std, p2p and edgewise-band std against the uncontrolled run; and the paper's 6.67 rad/s."""
    from reduced_model import simulate as red_sim
    from validation.runs import RunOptions, build_case, own_in_plane_rad_s
    own = own_in_plane_rad_s(turbine, plan.rpm)
    base = dict(wind_m_s=plan.wind_m_s, ti=plan.ti, seed=plan.seed, duration_s=plan.duration_s, rpm=plan.rpm,
                cable="consistent")
    none_case, _, _ = build_case(turbine, RunOptions(device="none", **base), loads=loads)
    m0 = response_metrics(red_sim(none_case), plan.rpm, bands=plan.bands)["in_plane"]

    def row(tuning, w, factor):
        case, _, _ = build_case(turbine, RunOptions(device="tmd", tuning=tuning, tmd_frequency_rad_s=w, **base),
                                loads=loads)
        m = response_metrics(red_sim(case), plan.rpm, bands=plan.bands)["in_plane"]
        return {"factor": factor, "tuning_rad_s": w,
                "std_reduction_pct": 100 * (1 - m["std"] / m0["std"]),
                "p2p_reduction_pct": 100 * (1 - m["p2p"] / m0["p2p"]),
                "edge_band_std_reduction_pct": 100 * (1 - m["band_std"]["edge"] / m0["band_std"]["edge"])}
    rows = [row("own", f * own, f) for f in DETUNING_FACTORS]
    w_paper = PAPER_BLADE_IN_PLANE_RAD_S
    return {"own_rad_s": own, "rows": rows, "paper_rad_s": w_paper, "paper": row("paper", w_paper, w_paper / own)}


def _frequency_gap_finding(freqs: dict, rpm: float, zeta: float = NREL_BLADE_DAMPING_RATIO,
                           shape: str = "paper Eq. 49") -> dict:
    """What the rotating in-plane frequency gap means, written from its sign and size (zeta: the
    blade's structural damping ratio, the deck's; shape: the reduced model's in-plane shape)."""
    fr, fm = freqs["reduced"]["rotating"]["blade_in_plane_hz"], freqs["multibody"]["rotating"]["blade_in_plane_hz"]
    bw = 2 * zeta * fm
    gap = fr - fm
    side = (f"higher: its one assumed mode shape per direction ({shape}) constrains the beam, "
            "a Rayleigh-Ritz stiffening"
            if gap > 0 else "lower than the beam's")
    if abs(gap) > bw:
        effect = (f"larger than the half-power bandwidth {1e3 * bw:.1f} mHz at the structural damping ratio "
                  f"{100 * zeta:.3f} %, so lightly damped resonant responses of the two models drift "
                  f"out of phase over a long record (low correlation without added damping)")
    else:
        effect = (f"within the half-power bandwidth {1e3 * bw:.1f} mHz at the structural damping ratio "
                  f"{100 * zeta:.3f} %, so the resonant responses stay in phase")
    return {"name": "frequency_gap_vs_bandwidth", "value": gap, "unit": "Hz",
            "text": f"in-plane mode at {rpm:g} rpm: reduced {fr:.4f} Hz, multibody {fm:.4f} Hz (the reduced model is "
                    f"{abs(1e3 * gap):.1f} mHz, {abs(100 * (fr / fm - 1)):.2f} % {side}); the gap is {effect}"}


def _response_checks(prefix: str, red, mb, Mr: dict, Mm: dict, note: str) -> list[Check]:
    """Blade 1's tip: in-plane std and correlation, out-of-plane std, reduced vs multibody."""
    return [_rel(f"{prefix}.in_plane_std", Mr["in_plane"]["std"], Mm["in_plane"]["std"], "std_in_plane", "m",
                 note + "reduced (value) vs multibody (reference), blade 1"),
            _min(f"{prefix}.in_plane_correlation", _corr(red.dof("q1_in"), mb.dof("q1_in")), "correlation", "-",
                 note + "blade 1 in-plane tip, reduced vs multibody", ref=1.0),
            _rel(f"{prefix}.out_of_plane_std", Mr["out_of_plane"]["std"], Mm["out_of_plane"]["std"], "std_out_of_plane",
                 "m", note.rstrip("; "))]


def _aero_neglect_findings(metrics: dict) -> list[dict]:
    """What the one-way loads hide: each model's in-plane tip std and p2p, and each device's
    reductions, one-way beside two-way; how much of each reduction survives."""
    out = []
    rows = {}
    for label, m in metrics.items():
        for model in ("reduced", "multibody"):
            if model not in m or f"{model}_two_way" not in m:
                continue
            one, two = m[model]["in_plane"], m[f"{model}_two_way"]["in_plane"]
            row = {"std_one_way_m": one["std"], "std_two_way_m": two["std"], "p2p_one_way_m": one["p2p"],
                   "p2p_two_way_m": two["p2p"], "edge_band_std_one_way_m": one["band_std"]["edge"],
                   "edge_band_std_two_way_m": two["band_std"]["edge"],
                   "out_of_plane_std_one_way_m": m[model]["out_of_plane"]["std"],
                   "out_of_plane_std_two_way_m": m[f"{model}_two_way"]["out_of_plane"]["std"]}
            for stat in ("std", "p2p"):
                r1 = m.get("reduction_percent", {}).get(stat, {}).get(model)
                r2 = m.get("reduction_percent_two_way", {}).get(stat, {}).get(model)
                row[f"{stat}_reduction_one_way_pct"] = r1
                row[f"{stat}_reduction_two_way_pct"] = r2
            if label != "none" and model in metrics.get("none", {}) and f"{model}_two_way" in metrics.get("none", {}):
                # the device's own effect: the edgewise band it is tuned to
                for aero, key in (("one_way", model), ("two_way", f"{model}_two_way")):
                    b0 = metrics["none"][key]["in_plane"]["band_std"]["edge"]
                    row[f"edge_band_reduction_{aero}_pct"] = 100 * (1 - m[key]["in_plane"]["band_std"]["edge"] / b0)
            rows.setdefault(label, {})[model] = row
    if "none" in rows:
        parts = []
        for model, r in rows["none"].items():
            share = lambda b, t: 100 * (b / t) ** 2
            parts.append(f"{model}: in-plane std {r['std_one_way_m']:.3f} -> {r['std_two_way_m']:.3f} m, edgewise band "
                         f"{r['edge_band_std_one_way_m']:.3f} -> {r['edge_band_std_two_way_m']:.3f} m ("
                         f"{share(r['edge_band_std_one_way_m'], r['std_one_way_m']):.1f} -> "
                         f"{share(r['edge_band_std_two_way_m'], r['std_two_way_m']):.1f} % of the in-plane variance), "
                         f"out-of-plane std {r['out_of_plane_std_one_way_m']:.3f} -> {r['out_of_plane_std_two_way_m']:.3f} m")
        out.append({"name": "aero_neglect.uncontrolled", "value": rows["none"].get("multibody", {}).get("std_two_way_m"),
                    "unit": "m", "detail": rows["none"],
                    "text": "uncontrolled, one-way -> two-way aerodynamics: " + "; ".join(parts)})
    dev = []
    for label, by in rows.items():
        if label == "none":
            continue
        for model, r in by.items():
            if r["p2p_reduction_one_way_pct"] is None or r["p2p_reduction_two_way_pct"] is None:
                continue
            dev.append(f"{label} {model} p2p {r['p2p_reduction_one_way_pct']:+.1f} -> {r['p2p_reduction_two_way_pct']:+.1f} %, "
                       f"std {r['std_reduction_one_way_pct']:+.1f} -> {r['std_reduction_two_way_pct']:+.1f} %, edgewise band "
                       f"{r.get('edge_band_reduction_one_way_pct', float('nan')):+.0f} -> "
                       f"{r.get('edge_band_reduction_two_way_pct', float('nan')):+.0f} %")
    if dev:
        out.append({"name": "aero_neglect.reductions", "value": None, "unit": "%", "detail": rows,
                    "text": "in-plane tip reductions against the uncontrolled run of the same model and aerodynamics, "
                            "one-way -> two-way: " + "; ".join(dev)})
    return out


def _damping_finding(damping: dict, plan) -> dict:
    p = damping["predicted"]
    txt = []
    for mode in ("edge", "flap"):
        txt.append(f"{mode}: predicted {100 * p[mode]['damping_ratio']:.2f} % (structural "
                   f"{100 * p[mode]['structural_damping_ratio']:.2f} %), reduced decay "
                   f"{100 * damping['reduced'][mode]['damping_ratio']:.2f} %, multibody decay "
                   f"{100 * damping['multibody'][mode]['damping_ratio']:.2f} %")
    fc = {m: (damping[m]["edge"].get("flap_content"), damping[m]["edge"].get("flap_phase_deg"))
          for m in ("reduced", "multibody", "multibody_unloaded")}
    un = damping["multibody_unloaded"]["edge"]["damping_ratio"]
    return {"name": "damping.two_way", "value": damping["multibody"]["edge"]["damping_ratio"], "unit": "-",
            "detail": damping,
            "text": f"collective modes at {plan.wind_m_s:g} m/s, {plan.rpm:g} rpm, two-way: " + "; ".join(txt)
                    + f". About the undeformed blade (the same damping, no mean loads) the multibody's edge mode has "
                      f"{100 * un:.2f} % ({100 * (un / p['edge']['damping_ratio'] - 1):+.1f} % from the prediction): the "
                      f"linearization and its projection hold; under the mean loads the beam's steady flap deflection "
                      f"couples its edgewise mode to flap through the deflected geometry and the edgewise damping falls by "
                      f"{100 * (1 - damping['multibody']['edge']['damping_ratio'] / un):.0f} %, which a model linearized "
                      f"about the undeformed blade cannot show. The edgewise mode's out-of-plane content (collective flap "
                      f"over edge amplitude, phase): reduced {fc['reduced'][0]:+.3f} at {fc['reduced'][1]:.0f} deg, "
                      f"multibody loaded {fc['multibody'][0]:+.3f} at {fc['multibody'][1]:.0f} deg, unloaded "
                      f"{fc['multibody_unloaded'][0]:+.3f} at {fc['multibody_unloaded'][1]:.0f} deg"}


FORMULATION_CASES = ("none", "tmd", "ccatmd200")
"""The cases run with both multibody blade formulations (one-way: the floating-frame blade has no
two-way aerodynamics)."""


def _formulation_checks(plan, freqs: dict, mb_out: dict, labels) -> tuple[list, dict, dict]:
    """The floating-frame blade (value) against the geometrically exact one (reference): blade
    frequencies parked and rotating, blade 1's tip responses and cable tension under identical
    loads; and the wall time of each run."""
    checks, detail = [], {"frequencies": {}, "runs": {}}
    for state, rpm in (("parked", 0.0), ("rotating", plan.rpm)):
        f_ff, f_ge = mb_out[("frequencies_ffrf", rpm)], freqs["multibody"][state]
        for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
            checks.append(_rel(f"frequency.ffrf_vs_ge.{state}.{k[:-3]}", f_ff[k], f_ge[k], "formulation_frequency", "Hz",
                               "floating-frame (value) vs geometrically exact (reference)"
                               + (", free decays" if rpm else ", eigenvalues")))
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
            row[key] = {"correlation": _corr(b, a), "std_ge": float(np.std(a)), "std_ffrf": float(np.std(b))}
            checks.append(_min(f"response.ffrf_vs_ge.{label}.{key}_correlation", row[key]["correlation"],
                               "formulation_correlation", "-", "blade 1 tip, floating-frame vs geometrically exact",
                               ref=1.0))
            checks.append(_rel(f"response.ffrf_vs_ge.{label}.{key}_std", row[key]["std_ffrf"], row[key]["std_ge"],
                               "formulation_std", "m", "blade 1 tip, floating-frame (value) vs geometrically exact"))
        if ge.cable_tension.size and np.any(ge.cable_tension):
            a, b = ge.cable_tension[0], ff.cable_tension[0]
            row["tension"] = {"correlation": _corr(b, a), "std_ge": float(np.std(a)), "std_ffrf": float(np.std(b)),
                              "mean_ge": float(np.mean(a)), "mean_ffrf": float(np.mean(b))}
            checks.append(_min(f"cable.ffrf_vs_ge.{label}.tension_correlation", row["tension"]["correlation"],
                               "formulation_correlation", "-", "blade 1 cable tension history", ref=1.0))
            checks.append(_rel(f"cable.ffrf_vs_ge.{label}.tension_std", row["tension"]["std_ffrf"],
                               row["tension"]["std_ge"], "formulation_std", "N", "blade 1 cable tension"))
        detail["runs"][label] = row
    ok = all(c.passed for c in checks)
    fq = detail["frequencies"]
    gap = max(abs(v["ffrf"] / v["ge"] - 1) for st in fq.values() for v in st.values())
    corr = {lab: r["in_plane"]["correlation"] for lab, r in detail["runs"].items()}
    detail["default"] = "ffrf" if ok else "ge"
    text = (f"floating-frame blade (linear modes in the hub frame, geometric stiffness added) against the geometrically "
            f"exact beams: blade frequencies within {100 * gap:.2f} % (parked eigenvalues, free decays at {plan.rpm:g} rpm); "
            f"blade-1 in-plane correlation " + ", ".join(f"{lab} {c:.4f}" for lab, c in corr.items())
            + (f"; {np.median(walls):.1f}x faster (median over the runs)" if walls else "")
            + (". It meets issue 13's fidelity (0.1 %, 0.999, 0.5 %), so it could be the default" if ok else
               ". It does not meet issue 13's fidelity (0.1 %, 0.999, 0.5 %) on these turbulent records, so the "
               "geometrically exact blade stays the default and the reference. Free decays at rated speed with "
               "the TMD and the steel-cable CCATMD agree to 0.999 (tests/test_ffrf.py); the uncontrolled 60 s run without gravity "
               "correlates 0.998 at 5 % of the loads, 0.994 at 25 %, 0.901 at full loads (scripts/ffrf_amplitude.py): the gap grows "
               "with the deflection (3.8 m steady, +-2 m flap swings with one-way "
               "aerodynamics), the large-deflection coupling linear modes cannot follow (docs/ffrf.md)"))
    return checks, {"name": "formulation.ffrf_vs_ge", "value": gap, "unit": "-", "detail": detail, "text": text}, detail


# --- the run --------------------------------------------------------------------------------
@dataclass
class ValidationPlan:
    duration_s: float = 600.0
    cases: tuple = ("none", "tmd", "atmd", "ccatmd100", "ccatmd200")
    constant_tension_case: str | None = "ccatmd200"
    campbell_rpm: tuple = (0.0, 5.0, 10.0, 12.1, 15.0)
    multibody_campbell_rpm: tuple = (0.0, 6.0, 12.1, 15.0)
    seed: int = 1
    wind_m_s: float = 12.0
    ti: float = 0.10
    rpm: float = 12.1
    two_way: bool = True            # every case also with two-way aerodynamics, and the damping decays
    formulations: bool = True       # the floating-frame blade against the geometrically exact one (issue 13)
    bands: dict | None = None       # frequency bands (bands_for); set by run_validation

    @classmethod
    def quick(cls):
        return cls(duration_s=60.0, cases=("none", "tmd", "ccatmd200"), constant_tension_case=None,
                   campbell_rpm=(0.0, 6.0, 12.1, 15.0), multibody_campbell_rpm=(0.0, 12.1))


def _case_options(label: str, plan: ValidationPlan, cable: str):
    from validation.runs import RunOptions
    dev, tension = ("ccatmd", float(label[6:]) * 1e3) if label.startswith("ccatmd") else (label, 0.0)
    return RunOptions(device=dev, tension_n=tension or 100e3, wind_m_s=plan.wind_m_s, ti=plan.ti, seed=plan.seed,
                      duration_s=plan.duration_s, rpm=plan.rpm, cable=cable)


def _log(msg, verbose):
    if verbose:
        import sys
        print(f"ccatmd validate: {msg}", file=sys.stderr, flush=True)


def run_validation(turbine, plan: ValidationPlan, mb_options=None, verbose: bool = True, workers: int = 1) -> dict:
    """Run both models on the plan's cases and evaluate every check. Returns a dict with
    'checks', 'findings', 'frequencies', 'campbell', 'metrics', 'runs' (results), 'loads'.

    The multibody runs (eigenvalues, free decays, one run per case) are independent: with
    workers > 1 they run in parallel on a local Dask cluster (validation/parallel.py); the
    reduced runs, which start from each multibody run's state at t = 0, follow here."""
    from multibody_model import MultibodyOptions
    from multibody_model import simulate as mb_sim
    from multibody_model.frequencies import natural_frequencies as mb_freq
    from reduced_model import natural_frequencies as red_freq_of
    from reduced_model import simulate as red_sim
    from reduced_model import system_for
    from reduced_model.modal import MBC_MODES, multiblade_frequencies
    from turbine.case import Case
    from turbine.devices import make_devices
    from turbine.loads import make_loads
    from validation.parallel import run_jobs
    from validation.runs import DESIGN_SEED_OFFSET, build_case

    mbo = mb_options or MultibodyOptions()
    if mbo.blade != "ge":
        from turbine.errors import ModelInputError
        raise ModelInputError(f"blade = {mbo.blade!r}: validate runs the geometrically exact blade ('ge') as the "
                              "multibody reference and checks the floating-frame one against it itself")
    t_start = time.perf_counter()
    nrel = getattr(turbine.operating, "name", "") == "NREL 5 MW"
    if not nrel:
        # the Campbell speeds at the same fractions of this turbine's rated speed as 0..15 rpm of 12.1
        scale = plan.rpm / 12.1
        plan = replace(plan, campbell_rpm=tuple(round(r * scale, 3) for r in plan.campbell_rpm),
                       multibody_campbell_rpm=tuple(round(r * scale, 3) for r in plan.multibody_campbell_rpm))
    plan = replace(plan, bands=bands_for(turbine, plan.rpm))
    checks: list[Check] = []
    findings: list[dict] = []
    calibrations: list[dict] = []     # values that hold by construction: shown with their targets

    # ---- the multibody runs, all independent ----------------------------------------------
    _log(f"loads: {plan.wind_m_s:g} m/s, TI {plan.ti:g}, seed {plan.seed}, {plan.duration_s:g} s", verbose)
    loads = make_loads(turbine, plan.wind_m_s, plan.ti, plan.seed, plan.duration_s, 0.01, plan.rpm)
    design_loads = make_loads(turbine, plan.wind_m_s, plan.ti, plan.seed + DESIGN_SEED_OFFSET, plan.duration_s, 0.01,
                              plan.rpm)
    built = {label: build_case(turbine, _case_options(label, plan, "consistent"), loads=loads, design_loads=design_loads)
             for label in plan.cases}
    serial = workers <= 1
    mbo_run = replace(mbo, progress=verbose and serial)
    if plan.two_way:
        from validation.damping import decay_damping, predicted_damping, steady_case
        damp_case = steady_case(turbine, plan.wind_m_s, plan.rpm, "two-way")
        damp_pred = predicted_damping(damp_case)
        damp_case_unloaded = steady_case(turbine, plan.wind_m_s, plan.rpm, "two-way", mean_loads=False)
    jobs = {}
    for label in plan.cases:       # longest first
        jobs[("run", label)] = (mb_sim, (built[label][0], mbo_run), {})
        if label == plan.constant_tension_case:
            jobs[("run_constant_tension", label)] = (mb_sim, (built[label][0], replace(mbo_run, cable="constant_tension")), {})
    if plan.two_way:
        # the same case, loads and controller with the blades' velocities in the inflow
        for label in plan.cases:
            jobs[("run_two_way", label)] = (mb_sim, (replace(built[label][0], aero="two-way"), mbo_run), {})
        jobs[("decay", "multibody")] = (decay_damping, ("multibody", damp_case, damp_pred, mbo), {})
        jobs[("decay_unloaded", "multibody")] = (decay_damping, ("multibody", damp_case_unloaded, damp_pred, mbo), {})
    for rpm in dict.fromkeys((plan.rpm, *plan.multibody_campbell_rpm, 0.0)):
        jobs[("frequencies", rpm)] = (mb_freq, (turbine, rpm, mbo), {})
    ffrf_cases = [c for c in FORMULATION_CASES if c in plan.cases] if plan.formulations else []
    if plan.formulations:
        # the same one-way cases and frequencies with the floating-frame blade
        for label in ffrf_cases:
            jobs[("run_ffrf", label)] = (mb_sim, (built[label][0], replace(mbo_run, blade="ffrf")), {})
        for rpm in (plan.rpm, 0.0):
            jobs[("frequencies_ffrf", rpm)] = (mb_freq, (turbine, rpm, replace(mbo, blade="ffrf")), {})
    _log(f"{len(jobs)} multibody runs ({plan.duration_s:g} s cases, free decays, eigenvalues) on "
         f"{max(workers, 1)} worker(s)", verbose)
    mb_out = run_jobs(jobs, workers, progress=verbose, label="multibody")

    # ---- frequencies and Campbell table ---------------------------------------------------
    _log("frequencies", verbose)

    def red_freq(rpm):
        return red_freq_of(system_for(Case(turbine, make_devices("none", turbine), rpm=rpm)))
    freqs = {"reduced": {"parked": red_freq(0.0), "rotating": red_freq(plan.rpm)}}
    freqs["multibody"] = {"parked": mb_out[("frequencies", 0.0)], "rotating": mb_out[("frequencies", plan.rpm)]}
    keys = ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz")
    op = turbine.operating
    refs = {"blade_in_plane_hz": (PAPER_BLADE_IN_PLANE_HZ, "freq_vs_paper"),
            "blade_out_of_plane_hz": (PAPER_BLADE_OUT_OF_PLANE_HZ, "freq_vs_paper"),
            "tower_side_side_hz": (turbine.nacelle.target_side_side_hz, None),
            "tower_fore_aft_hz": (turbine.nacelle.target_fore_aft_hz, None)}
    if not nrel:
        findings.append({"name": "turbine.not_the_papers", "value": None, "unit": "",
                         "text": f"{op.name}: the paper's blade frequencies (Table 1), mode shapes (Eq. 49), tuning "
                                 f"(6.67 rad/s) and vertical rotor are the NREL 5 MW's. Here: no checks against the "
                                 f"paper's Table 1; the reduced model's mode shapes: {turbine.blade.phi_in.name}, "
                                 f"{turbine.blade.phi_out.name}; the dampers are "
                                 f"tuned to this blade's own in-plane frequency, their stroke limit scaled by its "
                                 f"chord; precone {turbine.deck.precone_deg:g} deg and tilt {turbine.deck.shaft_tilt_deg:g} "
                                 f"deg are not modelled (vertical rotor, as the paper), nor any pre-bend; bands and "
                                 f"peak ranges scaled to its frequencies (bands_for)"})
        findings.append(_deck_mode_shapes_finding(turbine))
    for model in ("reduced", "multibody"):
        for state in ("parked", "rotating"):
            for k in keys:
                if state == "rotating" and k == "blade_out_of_plane_hz":
                    continue   # the paper's 0.6767 Hz is the parked flap frequency; rotation adds ~7 %
                if k.startswith("blade") and not nrel:
                    continue   # the paper's Table 1 is the NREL blade's
                ref, tk = refs[k]
                if k.startswith("tower"):
                    # kn is solved so the parked reduced model hits the tower targets (turbine/tower.py): a
                    # calibration target, reported as such, not a check
                    calibrations.append({"name": f"frequency.{model}.{state}.{k[:-3]}", "value": freqs[model][state][k],
                                         "unit": "Hz", "target": ref, "how": "kn solved in closed form for the parked "
                                         "tower targets (NREL: Table 9-1; another turbine: turbine/operating.py)"})
                    continue
                src = "paper Table 1" if k.startswith("blade") else "NREL Table 9-1"
                checks.append(_rel(f"frequency.{model}.{state}.{k[:-3]}", freqs[model][state][k], ref, tk, "Hz",
                                   f"vs {src}"))
    def red_mbc(rpm):
        return multiblade_frequencies(system_for(Case(turbine, make_devices("none", turbine), rpm=rpm, gravity=False)))
    mbc = {"reduced": red_mbc(plan.rpm), "multibody": freqs["multibody"]["rotating"]["multiblade"]}
    for state in ("parked", "rotating"):
        for k, tk in (("blade_in_plane_hz", "freq_models_in_plane"), ("blade_out_of_plane_hz", "freq_models_out_of_plane"),
                      ("tower_side_side_hz", "freq_models_tower"), ("tower_fore_aft_hz", "freq_models_tower")):
            if state == "rotating" and k.startswith("blade"):
                # like with like: each multi-blade mode against the same mode of the other model
                d = "in" if k == "blade_in_plane_hz" else "out"
                for mode in MBC_MODES:
                    checks.append(_rel(f"frequency.models_agree.rotating.{k[:-3]}.{mode}",
                                       mbc["reduced"][d][mode]["rotating_hz"], mbc["multibody"][d][mode]["rotating_hz"],
                                       tk, "Hz", "rotating-frame equivalent of the multi-blade mode; reduced (value) "
                                                 "vs multibody (reference)"))
                continue
            checks.append(_rel(f"frequency.models_agree.{state}.{k[:-3]}", freqs["reduced"][state][k],
                               freqs["multibody"][state][k], tk, "Hz", "reduced (value) vs multibody (reference)"))
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
        ch = {m: 100 * (freqs[m]["rotating"][k] / freqs[m]["parked"][k] - 1) for m in freqs}
        checks.append(_rel_floor(f"frequency.stiffening_0_to_{plan.rpm:g}rpm.{k[:-3]}", ch["reduced"], ch["multibody"],
                                 "stiffening_relative", 0.1, "%", "reduced (value) vs multibody (reference)"))
    campbell = {"rpm": list(plan.campbell_rpm), "reduced": {k: [] for k in keys},
                "multibody_rpm": list(plan.multibody_campbell_rpm), "multibody": {k: [] for k in keys}}
    for rpm in plan.campbell_rpm:
        f = red_freq(rpm)
        for k in keys:
            campbell["reduced"][k].append(f[k])
    for rpm in plan.multibody_campbell_rpm:
        f = mb_out[("frequencies", rpm)]
        for k in keys:
            campbell["multibody"][k].append(f[k])
    # the same in multi-blade coordinates (fixed-frame frequencies; the multibody's from its free decays)
    campbell["multiblade"] = {"reduced": {str(r): red_mbc(r) for r in plan.campbell_rpm if r > 0},
                              "multibody": {str(r): mb_out[("frequencies", r)]["multiblade"]
                                            for r in plan.multibody_campbell_rpm if r > 0}}

    # ---- responses under identical loads ------------------------------------------------------
    runs: dict = {}
    metrics: dict = {}
    for label in plan.cases:
        case, _, info = built[label]
        mb = mb_out[("run", label)]
        runs[label] = {"multibody": mb}
        if mb.failed:
            checks.append(Check(f"run.{label}.multibody_completes", 0.0, 1.0, 1.0, False, "min", "", "a run must complete",
                                mb.message))
            continue
        q0, v0 = mb.q[:, 0], mb.qd[:, 0]
        cables = ("paper", "consistent") if label.startswith("ccatmd") else ("consistent",)
        for cab in cables:
            rc = replace(case, cable_model=cab)
            rr_ = red_sim(rc, q0=q0, v0=v0)
            runs[label]["reduced" if cab == "consistent" else "reduced_paper_cable"] = rr_
        if label == plan.constant_tension_case:
            runs[label]["multibody_constant_tension"] = mb_out[("run_constant_tension", label)]
        if plan.two_way:
            mb2 = mb_out[("run_two_way", label)]
            runs[label]["multibody_two_way"] = mb2
            if mb2.failed:
                checks.append(Check(f"run.{label}.multibody_two_way_completes", 0.0, 1.0, 1.0, False, "min", "",
                                    "a run must complete", mb2.message))
            else:
                runs[label]["reduced_two_way"] = red_sim(replace(case, aero="two-way"), q0=mb2.q[:, 0], v0=mb2.qd[:, 0])
        metrics[label] = {m: response_metrics(r, plan.rpm, bands=plan.bands) for m, r in runs[label].items() if not r.failed}
        metrics[label]["_controller"] = info.get("design", "")
        red, m_ = runs[label]["reduced"], mb
        Mr, Mm = metrics[label]["reduced"], metrics[label]["multibody"]
        pre = f"response.{label}"
        checks.extend(_response_checks(pre, red, m_, Mr, Mm, ""))
        if label == "none":
            for model, M_ in (("reduced", Mr), ("multibody", Mm)):
                checks.append(_min(f"{pre}.in_plane_mean_toward_leading_edge.{model}", M_["in_plane"]["mean"],
                                   "mean_in_plane_sign", "m", "blade 1, mean over the run", ref=0.0))
            checks.append(_rel(f"{pre}.in_plane_mean", Mr["in_plane"]["mean"], Mm["in_plane"]["mean"], "mean_in_plane",
                               "m", "reduced (value) vs multibody (reference), blade 1"))
            from reduced_model.static_split import static_in_plane_split
            sp = static_in_plane_split(case)
            metrics[label]["_static_in_plane_split_m"] = sp
            findings.append({"name": "mean_in_plane.split", "value": sp["total_m"], "unit": "m", "detail": sp,
                             "text": f"mean in-plane tip deflection (blade 1, toward the leading edge): reduced "
                                     f"{Mr['in_plane']['mean']:+.3f} m, multibody {Mm['in_plane']['mean']:+.3f} m "
                                     f"({100 * (Mr['in_plane']['mean'] / Mm['in_plane']['mean'] - 1):+.1f} %); the "
                                     f"reduced model's static split under the mean loads: tangential load "
                                     f"{sp['tangential_m']:+.3f} m, flap-edge coupling under the thrust "
                                     f"{sp['coupling_m']:+.3f} m. The coupled part is where one assumed shape per "
                                     f"direction is weakest: against a beam FE its coupled deflection under a uniform "
                                     f"downwind load is 15 % small (docs/frames.md)"})
        checks.append(_rel(f"{pre}.in_plane_1p_amplitude", Mr["in_plane"]["amp_1p"], Mm["in_plane"]["amp_1p"],
                           "peak_1p", "m"))
        checks.append(_rel(f"{pre}.in_plane_mode_peak", Mr["in_plane"]["mode_peak_hz"], Mm["in_plane"]["mode_peak_hz"],
                           "mode_peak_hz", "Hz"))
        metrics[label]["correlation"] = {"in_plane": _corr(red.dof("q1_in"), m_.dof("q1_in")),
                                         "out_of_plane": _corr(red.dof("q1_out"), m_.dof("q1_out"))}
        if "reduced_two_way" in runs[label] and not runs[label]["reduced_two_way"].failed:
            r2, m2 = runs[label]["reduced_two_way"], runs[label]["multibody_two_way"]
            R2, M2 = metrics[label]["reduced_two_way"], metrics[label]["multibody_two_way"]
            checks.extend(_response_checks(f"response.two_way.{label}", r2, m2, R2, M2, "two-way aerodynamics; "))
            metrics[label]["correlation_two_way"] = {"in_plane": _corr(r2.dof("q1_in"), m2.dof("q1_in")),
                                                     "out_of_plane": _corr(r2.dof("q1_out"), m2.dof("q1_out"))}
        if case.devices.has_dampers:
            for model, r in (("reduced", red), ("multibody", m_)):
                lim = case.devices.blade[0].stroke_limit_m
                stroke = max(float(np.max(np.abs(r.dof(n)))) for n in ("d1", "d2", "d3"))
                checks.append(_max(f"stroke.{label}.{model}", stroke / lim, "stroke_margin", "-",
                                   f"max |d| = {stroke:.2f} m over the +-{lim:g} m limit"
                                   + (f"; end-stop hits {r.meta.get('stop_hits')}" if model == "multibody" else "")))
                metrics[label][model]["stroke_max_m"] = stroke
                metrics[label][model]["force_max_N"] = float(np.max(np.abs(r.u[:3]))) if r.u.size else 0.0
        if case.devices.has_cables:
            T = case.devices.blade[0].cable_tension_n
            ten = m_.cable_tension
            calibrations.append({"name": f"cable.{label}.initial_tension", "value": float(np.mean(ten[:, 0])), "unit": "N",
                                 "target": T, "how": "multibody: each cable's reference length is relaxed toward T_cab "
                                 "during the pre-roll and left alone for the last second (mean over blades)",
                                 "reference_length_change_m": m_.meta.get("cable_shortening_m"),
                                 "uncalibrated_preload_N": m_.meta.get("preload_only_tension_N")})
            checks.append(_max(f"cable.{label}.tension_constancy", float(np.max(np.abs(ten / T - 1))), "tension_constancy",
                               "-", f"multibody steel cable: tension {ten.min() / 1e3:.0f}..{ten.max() / 1e3:.0f} kN "
                                    f"for T_cab = {T / 1e3:.0f} kN (the reduced model keeps it constant)"))
            metrics[label]["multibody"]["tension_min_N"] = float(ten.min())
            metrics[label]["multibody"]["tension_max_N"] = float(ten.max())
            if "preload_only_tension_N" in m_.meta:
                t_naive = float(np.mean(m_.meta["preload_only_tension_N"]))
                dl = float(np.mean(m_.meta["cable_shortening_m"]))
                findings.append({"name": f"cable.{label}.reference_length_calibration",
                                 "value": t_naive, "unit": "N",
                                 "text": f"a cable cut to l - T/k on the undeformed, parked blade would carry "
                                         f"{t_naive / 1e3:.0f} kN instead of {T / 1e3:.0f} kN at t = 0 "
                                         f"({'slack' if t_naive <= 0 else 'under-tensioned'}; its reference length "
                                         f"had to be shortened by {1e3 * dl:.1f} mm): the cable "
                                         f"compresses the outer blade and the flapwise bending under the thrust "
                                         f"brings the tip towards the damper. The multibody cable is calibrated to "
                                         f"T_cab at t = 0"})
            # which reduced cable model does the multibody follow?
            rp = runs[label]["reduced_paper_cable"]
            err = {}
            for nm, r in (("paper", rp), ("consistent", red)):
                e_std = abs(response_metrics(r, plan.rpm, bands=plan.bands)["in_plane"]["std"] / Mm["in_plane"]["std"] - 1)
                err[nm] = {"std_error": e_std, "correlation": _corr(r.dof("q1_in"), m_.dof("q1_in")),
                           "p2p": response_metrics(r, plan.rpm, bands=plan.bands)["in_plane"]["p2p"]}
            closer = min(err, key=lambda k: (err[k]["std_error"] - err[k]["correlation"]))
            findings.append({"name": f"cable.{label}.which_reduced_cable_model", "value": closer,
                             "detail": err, "text": f"the multibody CCATMD ({T / 1e3:.0f} kN) in-plane response is "
                             f"closer to the reduced model with the {closer} cable forces (std error paper "
                             f"{100 * err['paper']['std_error']:.1f} %, consistent {100 * err['consistent']['std_error']:.1f} %; "
                             f"correlation paper {err['paper']['correlation']:.3f}, consistent "
                             f"{err['consistent']['correlation']:.3f})"})
        if "multibody_constant_tension" in runs[label] and not runs[label]["multibody_constant_tension"].failed:
            mc = metrics[label]["multibody_constant_tension"]
            findings.append({"name": f"cable.{label}.elasticity", "value": mc["in_plane"]["std"] / Mm["in_plane"]["std"] - 1,
                             "unit": "-", "text": f"constant-tension cable vs steel cable (multibody): in-plane std "
                             f"{mc['in_plane']['std']:.3f} vs {Mm['in_plane']['std']:.3f} m; the steel cable's tension "
                             f"varies {ten.min() / 1e3:.0f}..{ten.max() / 1e3:.0f} kN"})
        findings.append({"name": f"higher_modes.{label}", "value": Mm["in_plane"]["std_above_2hz"], "unit": "m",
                         "text": f"in-plane tip std above 2 Hz: multibody {Mm['in_plane']['std_above_2hz'] * 1e3:.1f} mm, "
                                 f"reduced {Mr['in_plane']['std_above_2hz'] * 1e3:.1f} mm (the reduced model has one mode "
                                 f"per direction)"})

    # ---- control effectiveness ----------------------------------------------------------------
    if "none" in metrics:
        for label in metrics:
            if label == "none":
                continue
            for stat in ("p2p", "std"):
                r_red = reduction_percent(metrics[label]["reduced"], metrics["none"]["reduced"], stat)
                r_mb = reduction_percent(metrics[label]["multibody"], metrics["none"]["multibody"], stat)
                metrics[label].setdefault("reduction_percent", {})[stat] = {"reduced": r_red, "multibody": r_mb}
                checks.append(_rel_floor(f"control.{label}.in_plane_{stat}_reduction", r_red, r_mb, "reduction_relative",
                                         2.0, "%", "reduced (value) vs multibody (reference), vs uncontrolled in the "
                                                   "same model"))
                if label.startswith("ccatmd") and "reduced_paper_cable" in metrics[label]:
                    rp = reduction_percent(metrics[label]["reduced_paper_cable"], metrics["none"]["reduced"], stat)
                    metrics[label]["reduction_percent"][stat]["reduced_paper_cable"] = rp
                if all(f"{m}_two_way" in metrics[label] and f"{m}_two_way" in metrics["none"] for m in ("reduced", "multibody")):
                    r2 = {m: reduction_percent(metrics[label][f"{m}_two_way"], metrics["none"][f"{m}_two_way"], stat)
                          for m in ("reduced", "multibody")}
                    metrics[label].setdefault("reduction_percent_two_way", {})[stat] = r2
                    checks.append(_rel_floor(f"control.two_way.{label}.in_plane_{stat}_reduction", r2["reduced"],
                                             r2["multibody"], "reduction_relative", 2.0, "%",
                                             "two-way aerodynamics; reduced (value) vs multibody (reference)"))
        if plan.two_way:
            findings.extend(_aero_neglect_findings(metrics))

    # ---- damping under two-way aerodynamics: free decays against the linearized prediction ------
    damping = None
    if plan.two_way:
        from validation.damping import decay_damping
        damping = {"predicted": damp_pred, "reduced": decay_damping("reduced", damp_case, damp_pred),
                   "multibody": mb_out[("decay", "multibody")],
                   "multibody_unloaded": mb_out[("decay_unloaded", "multibody")]}
        for model in ("reduced", "multibody", "multibody_unloaded"):
            for mode in ("edge", "flap"):
                how = ("about the undeformed blade (the operating point's damping, not its mean loads)"
                       if model.endswith("unloaded") else "about the steady loaded state")
                checks.append(_rel(f"damping.two_way.{model}.{mode}", damping[model][mode]["damping_ratio"],
                                   damp_pred[mode]["damping_ratio"], "damping_linearized", "-",
                                   f"collective {mode} mode, {plan.wind_m_s:g} m/s, {plan.rpm:g} rpm, pitch "
                                   f"{damp_case.meta['pitch_deg']:g} deg, no gravity, {how}; free decay (value) vs "
                                   f"prediction"))
        findings.append(_damping_finding(damping, plan))

    # ---- detuning: the reduced model's TMD reduction against its tuning frequency ---------------
    detuning = detuning_table(turbine, plan, loads)
    best = max(detuning["rows"], key=lambda r: r["edge_band_std_reduction_pct"])
    paper_row = detuning["paper"]
    findings.append({"name": "tmd_detuning", "value": best["tuning_rad_s"], "unit": "rad/s", "detail": detuning,
                     "text": f"reduced model, TMD tuned (Luft, rotation-corrected) from 0.9 to 1.1 x its own in-plane "
                             f"{detuning['own_rad_s']:.3f} rad/s: edgewise-band std reduction "
                             + ", ".join(f"{r['factor']:g}x {r['edge_band_std_reduction_pct']:+.0f} %" for r in detuning["rows"])
                             + f"; total std {min(r['std_reduction_pct'] for r in detuning['rows']):+.1f}.."
                               f"{max(r['std_reduction_pct'] for r in detuning['rows']):+.1f} %. The paper's "
                               f"{detuning['paper_rad_s']:g} rad/s (no rotation correction, "
                               f"{100 * (detuning['paper_rad_s'] / detuning['own_rad_s'] - 1):+.1f} % off) gives "
                               f"{paper_row['edge_band_std_reduction_pct']:+.0f} % on the edgewise band, "
                               f"{paper_row['std_reduction_pct']:+.1f} % on the total std"})

    # ---- where the in-plane response sits, and what the devices do to each part -----------------
    if "none" in metrics:
        for model in ("reduced", "multibody"):
            b0 = metrics["none"][model]["in_plane"]["band_std"]
            var = metrics["none"][model]["in_plane"]["std"] ** 2
            parts = ", ".join(f"{k} {100 * v**2 / var:.0f} %" for k, v in b0.items())
            red = []
            for label in metrics:
                if label == "none" or model not in metrics[label]:
                    continue
                b = metrics[label][model]["in_plane"]["band_std"]
                red.append(f"{label} " + "/".join(f"{100 * (1 - b[k] / b0[k]):+.0f}" for k in b0))
            findings.append({"name": f"in_plane_bands.{model}", "value": b0["edge"], "unit": "m",
                             "detail": {lab: metrics[lab][model]["in_plane"]["band_std"] for lab in metrics
                                        if model in metrics[lab]},
                             "text": f"{model}: the uncontrolled in-plane tip variance lies in the bands {parts} "
                                     f"(the rest between them); std reduction per band (%, {'/'.join(b0)}): "
                                     + "; ".join(red)})

    # ---- the floating-frame blade against the geometrically exact one ---------------------------
    formulation = None
    if plan.formulations:
        f_checks, f_finding, formulation = _formulation_checks(plan, freqs, mb_out, ffrf_cases)
        checks.extend(f_checks)
        findings.append(f_finding)

    # ---- explanation of a frequency gap --------------------------------------------------------
    findings.append(_frequency_gap_finding(freqs, plan.rpm, turbine.blade.damping_ratio_in, turbine.blade.phi_in.name))
    if plan.duration_s < FULL_RECORD_S:
        for c in checks:
            if c.name.startswith(STATISTICAL_PREFIXES):
                c.indicative = True
                c.note = (c.note + "; " if c.note else "") + (f"indicative: a {plan.duration_s:g} s record is too short for "
                                                              "this statistic (the full plan judges it)")
    passed = all(c.passed or c.indicative for c in checks)
    return dict(checks=checks, findings=findings, calibrations=calibrations, detuning=detuning, frequencies=freqs, campbell=campbell, metrics=metrics,
                damping=damping, formulation=formulation, multibody_sections=freqs["multibody"]["parked"].get("sections"),
                reduced_blade=turbine.blade_description(),
                runs=runs, loads=loads, passed=passed, wall_s=time.perf_counter() - t_start,
                plan=asdict(plan), n_elements=mbo.n_elements, workers=max(workers, 1))
