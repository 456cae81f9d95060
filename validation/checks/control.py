"""Control and strokes: each device's in-plane reductions in the reduced model against the
multibody's (one-way and two-way), the damper strokes against the limit, and the reduced model's
TMD reduction against its tuning frequency."""
from __future__ import annotations

import numpy as np

from turbine.constants import PAPER_BLADE_IN_PLANE_RAD_S

from .metrics import reduction_percent, response_metrics
from .tolerances import Check, at_most, relative_with_floor

__all__ = ["stroke_checks", "reduction_checks", "DETUNING_FACTORS", "detuning_table", "detuning_finding"]

REDUCTION_FLOOR_POINTS = 2.0
"""Where 20 % of the multibody's reduction is less than this many percentage points, this."""


def stroke_checks(label: str, runs: dict, metrics: dict, stroke_limit_m: float) -> list[Check]:
    """The largest damper stroke over the limit in both models (runs: {'reduced', 'multibody'});
    the stroke and the largest actuator force are added to metrics[model]."""
    checks = []
    for model in ("reduced", "multibody"):
        r = runs[model]
        stroke = max(float(np.max(np.abs(r.dof(n)))) for n in ("d1", "d2", "d3"))
        checks.append(at_most(f"stroke.{label}.{model}", stroke / stroke_limit_m, "stroke_margin", "-",
                              f"max |d| = {stroke:.2f} m over the +-{stroke_limit_m:g} m limit"
                              + (f"; end-stop hits {r.meta.get('stop_hits')}" if model == "multibody" else "")))
        metrics[model]["stroke_max_m"] = stroke
        metrics[model]["force_max_N"] = float(np.max(np.abs(r.u[:3]))) if r.u.size else 0.0
    return checks


def reduction_checks(metrics: dict) -> list[Check]:
    """Each controlled case's in-plane p2p and std reduction against the uncontrolled case 'none'
    of the same model: reduced (value) vs multibody (reference), one-way and, where both have
    them, two-way. The reductions are added to metrics[label]."""
    checks = []
    none = metrics["none"]
    for label, m in metrics.items():
        if label == "none":
            continue
        for stat in ("vibration_std", "vibration_p2p"):      # reported beside the checked total (no check)
            if any(d.get("in_plane", {}).get(stat) is None for d in (m["reduced"], m["multibody"], none["reduced"],
                                                                      none["multibody"])):
                continue
            m.setdefault("reduction_percent", {})[stat] = {
                x: reduction_percent(m[x], none[x], stat) for x in ("reduced", "multibody")}
            if all(m.get(f"{x}_two_way", {}).get("in_plane", {}).get(stat) is not None and
                   none.get(f"{x}_two_way", {}).get("in_plane", {}).get(stat) is not None for x in ("reduced", "multibody")):
                m.setdefault("reduction_percent_two_way", {})[stat] = {
                    x: reduction_percent(m[f"{x}_two_way"], none[f"{x}_two_way"], stat) for x in ("reduced", "multibody")}
        for stat in ("p2p", "std"):
            r_red = reduction_percent(m["reduced"], none["reduced"], stat)
            r_mb = reduction_percent(m["multibody"], none["multibody"], stat)
            m.setdefault("reduction_percent", {})[stat] = {"reduced": r_red, "multibody": r_mb}
            checks.append(relative_with_floor(f"control.{label}.in_plane_{stat}_reduction", r_red, r_mb,
                                              "reduction_relative", REDUCTION_FLOOR_POINTS, "%",
                                              "reduced (value) vs multibody (reference), vs uncontrolled in the same "
                                              "model"))
            if label.startswith("ccatmd") and "reduced_paper_cable" in m:
                rp = reduction_percent(m["reduced_paper_cable"], none["reduced"], stat)
                m["reduction_percent"][stat]["reduced_paper_cable"] = rp
            if all(f"{x}_two_way" in m and f"{x}_two_way" in none for x in ("reduced", "multibody")):
                r2 = {x: reduction_percent(m[f"{x}_two_way"], none[f"{x}_two_way"], stat) for x in ("reduced", "multibody")}
                m.setdefault("reduction_percent_two_way", {})[stat] = r2
                checks.append(relative_with_floor(f"control.two_way.{label}.in_plane_{stat}_reduction", r2["reduced"],
                                                  r2["multibody"], "reduction_relative", REDUCTION_FLOOR_POINTS, "%",
                                                  "two-way aerodynamics; reduced (value) vs multibody (reference)"))
    return checks


DETUNING_FACTORS = (0.9, 0.95, 0.975, 1.0, 1.025, 1.05, 1.1)


def detuning_table(turbine, plan, loads) -> dict:
    """The reduced model's passive TMD (Luft damping, rotation-corrected) tuned at factors of its
    own rotating in-plane frequency, on the plan's loads: reductions of the blade-1 in-plane tip
    std, p2p and edgewise-band std against the uncontrolled run; and the paper's 6.67 rad/s."""
    from reduced_model.variants import reduced_variant
    from validation.runs import RunOptions, build_case, own_in_plane_rad_s
    red_sim = reduced_variant(plan.reduced).simulate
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


def detuning_finding(detuning: dict) -> dict:
    """The detuning table in words: the best tuning on the edgewise band, and the paper's."""
    best = max(detuning["rows"], key=lambda r: r["edge_band_std_reduction_pct"])
    paper_row = detuning["paper"]
    rows = detuning["rows"]
    return {"name": "tmd_detuning", "value": best["tuning_rad_s"], "unit": "rad/s", "detail": detuning,
            "text": f"reduced model, TMD tuned (Luft, rotation-corrected) from 0.9 to 1.1 x its own in-plane "
                    f"{detuning['own_rad_s']:.3f} rad/s: edgewise-band std reduction "
                    + ", ".join(f"{r['factor']:g}x {r['edge_band_std_reduction_pct']:+.0f} %" for r in rows)
                    + f"; total std {min(r['std_reduction_pct'] for r in rows):+.1f}.."
                      f"{max(r['std_reduction_pct'] for r in rows):+.1f} %. The paper's "
                      f"{detuning['paper_rad_s']:g} rad/s (no rotation correction, "
                      f"{100 * (detuning['paper_rad_s'] / detuning['own_rad_s'] - 1):+.1f} % off) gives "
                      f"{paper_row['edge_band_std_reduction_pct']:+.0f} % on the edgewise band, "
                      f"{paper_row['std_reduction_pct']:+.1f} % on the total std"}
