"""Findings that are no single family's: numbers reported beside the checks, without a verdict
(the one-way loads' neglect of aerodynamic damping, where the in-plane response sits in
frequency, the higher modes the reduced model lacks)."""
from __future__ import annotations

__all__ = ["aero_neglect_findings", "in_plane_bands_findings", "higher_modes_finding"]


def _aero_neglect_row(label: str, m: dict, model: str, none: dict) -> dict:
    """One model's in-plane statistics and reductions of one case, one-way beside two-way."""
    one, two = m[model]["in_plane"], m[f"{model}_two_way"]["in_plane"]
    row = {"std_one_way_m": one["std"], "std_two_way_m": two["std"], "p2p_one_way_m": one["p2p"],
           "p2p_two_way_m": two["p2p"], "edge_band_std_one_way_m": one["band_std"]["edge"],
           "edge_band_std_two_way_m": two["band_std"]["edge"],
           "out_of_plane_std_one_way_m": m[model]["out_of_plane"]["std"],
           "out_of_plane_std_two_way_m": m[f"{model}_two_way"]["out_of_plane"]["std"]}
    for stat in ("std", "p2p"):
        row[f"{stat}_reduction_one_way_pct"] = m.get("reduction_percent", {}).get(stat, {}).get(model)
        row[f"{stat}_reduction_two_way_pct"] = m.get("reduction_percent_two_way", {}).get(stat, {}).get(model)
    if label != "none" and model in none and f"{model}_two_way" in none:
        # the device's own effect: the edgewise band it is tuned to
        for aero, key in (("one_way", model), ("two_way", f"{model}_two_way")):
            b0 = none[key]["in_plane"]["band_std"]["edge"]
            row[f"edge_band_reduction_{aero}_pct"] = 100 * (1 - m[key]["in_plane"]["band_std"]["edge"] / b0)
    return row


def aero_neglect_findings(metrics: dict) -> list[dict]:
    """What the one-way loads hide: each model's in-plane tip std and p2p, and each device's
    reductions, one-way beside two-way; how much of each reduction survives."""
    out = []
    rows = {}
    for label, m in metrics.items():
        for model in ("reduced", "multibody"):
            if model in m and f"{model}_two_way" in m:
                rows.setdefault(label, {})[model] = _aero_neglect_row(label, m, model, metrics.get("none", {}))
    if "none" in rows:
        parts = []
        for model, r in rows["none"].items():
            def share(b, t):
                return 100 * (b / t) ** 2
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


def in_plane_bands_findings(metrics: dict) -> list[dict]:
    """Where the uncontrolled in-plane response sits (its variance in the bands), and what each
    device does to each band, per model."""
    out = []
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
        out.append({"name": f"in_plane_bands.{model}", "value": b0["edge"], "unit": "m",
                    "detail": {lab: metrics[lab][model]["in_plane"]["band_std"] for lab in metrics
                               if model in metrics[lab]},
                    "text": f"{model}: the uncontrolled in-plane tip variance lies in the bands {parts} "
                            f"(the rest between them); std reduction per band (%, {'/'.join(b0)}): "
                            + "; ".join(red)})
    return out


def higher_modes_finding(label: str, Mr: dict, Mm: dict) -> dict:
    """The in-plane tip std above 2 Hz in both models (the reduced model has one mode per direction)."""
    return {"name": f"higher_modes.{label}", "value": Mm["in_plane"]["std_above_2hz"], "unit": "m",
            "text": f"in-plane tip std above 2 Hz: multibody {Mm['in_plane']['std_above_2hz'] * 1e3:.1f} mm, "
                    f"reduced {Mr['in_plane']['std_above_2hz'] * 1e3:.1f} mm (the reduced model has one mode "
                    f"per direction)"}
