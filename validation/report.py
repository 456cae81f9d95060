"""report.md beside a recording: the check table, findings, frequencies, responses, versions."""
from __future__ import annotations

import platform

__all__ = ["versions", "check_table", "validation_markdown"]


def versions() -> dict:
    import control
    import exudyn
    import numpy
    import rerun
    import scipy
    from turbine.result import package_version
    return {"ccatmd": package_version(), "python": platform.python_version(), "numpy": numpy.__version__,
            "scipy": scipy.__version__, "control": control.__version__, "exudyn": exudyn.__version__,
            "rerun-sdk": rerun.__version__}


def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    a = abs(v)
    return f"{v:.4g}" if a == 0 or 1e-3 <= a < 1e5 else f"{v:.3e}"


def _cell(text) -> str:
    """A markdown table cell of any string: '|' escaped, line breaks as spaces, '-' when empty."""
    s = " ".join(str(text or "").split())
    return s.replace("|", "\\|") if s else "-"


def check_table(checks) -> str:
    """The checks as a markdown table; "tolerance from" is each check's source string as given
    (validation/checks/tolerances.py TOLERANCES), escaped for the table and never reworded here."""
    rows = ["| check | value | reference | tolerance | verdict | tolerance from | note |",
            "|---|---|---|---|---|---|---|"]
    for c in checks:
        d = c if isinstance(c, dict) else c.as_dict()
        tol = {"rel": f"±{100 * d['tolerance']:g} %", "abs": f"±{d['tolerance']:g}", "rel_floor": f"±{100 * d['tolerance']:g} %",
               "min": f"≥ {d['tolerance']:g}", "max": f"≤ {d['tolerance']:g}"}[d["kind"]]
        verdict = "pass" if d["passed"] else "**FAIL**"
        if d.get("indicative"):
            verdict = f"({'pass' if d['passed'] else 'fail'}, indicative)"
        rows.append(f"| `{d['name']}` | {_fmt(d['value'])} {d['unit']} | {_fmt(d['reference'])} | {tol} | "
                    f"{verdict} | {_cell(d.get('source'))} | {_cell(d.get('note'))} |")
    return "\n".join(rows)


def multiblade_lines(campbell) -> list:
    mb = (campbell or {}).get("multiblade")
    if not mb:
        return []
    out = ["## Blade modes in multi-blade coordinates (fixed-frame Hz; rotating-frame equivalent in brackets)", "",
           "| rpm | model | in collective | in backward whirl | in forward whirl | out collective | out backward whirl | "
           "out forward whirl |", "|---|---|---|---|---|---|---|---|"]
    for model in ("reduced", "multibody"):
        for r, f in mb.get(model, {}).items():
            cells = [f"{f[d][m]['fixed_hz']:.4f} ({f[d][m]['rotating_hz']:.4f})" if m in f.get(d, {}) else "-"
                     for d in ("in", "out") for m in ("collective", "backward_whirl", "forward_whirl")]
            out.append(f"| {r} | {model} | " + " | ".join(cells) + " |")
    return out + [""]


def detuning_lines(d) -> list:
    if not d:
        return []
    out = [f"## TMD detuning (reduced model; own in-plane frequency {d['own_rad_s']:.3f} rad/s)", "",
           "| tuning | rad/s | in-plane std reduction | p2p reduction | edgewise-band std reduction |",
           "|---|---|---|---|---|"]
    for r in d["rows"]:
        out.append(f"| {r['factor']:g} x own | {r['tuning_rad_s']:.3f} | {r['std_reduction_pct']:+.1f} % | "
                   f"{r['p2p_reduction_pct']:+.1f} % | {r['edge_band_std_reduction_pct']:+.1f} % |")
    p = d["paper"]
    out.append(f"| paper (no rotation correction) | {d['paper_rad_s']:.3f} | {p['std_reduction_pct']:+.1f} % | "
               f"{p['p2p_reduction_pct']:+.1f} % | {p['edge_band_std_reduction_pct']:+.1f} % |")
    return out + [""]


def aero_lines(v: dict) -> list:
    """One-way beside two-way aerodynamics: responses, reductions, and the damping decays."""
    rows = next((f["detail"] for f in v["findings"] if f["name"] == "aero_neglect.reductions"), None)
    none = next((f["detail"] for f in v["findings"] if f["name"] == "aero_neglect.uncontrolled"), None)
    if rows is None and none is None:
        return []
    allrows = dict(rows or {})
    if none:
        allrows["none"] = none
    out = ["", "## One-way vs two-way aerodynamics (blade 1 in-plane tip)", "",
           "| case | model | std one-way (m) | std two-way (m) | p2p one-way (m) | p2p two-way (m) | std reduction "
           "one-way | std reduction two-way | p2p reduction one-way | p2p reduction two-way | edgewise-band reduction "
           "one-way | edgewise-band reduction two-way |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    pct = lambda x: "-" if x is None else f"{x:+.1f} %"
    for label in ["none"] + [k for k in allrows if k != "none"]:
        for model, r in allrows.get(label, {}).items():
            out.append(f"| {label} | {model} | {r['std_one_way_m']:.3f} | {r['std_two_way_m']:.3f} | "
                       f"{r['p2p_one_way_m']:.3f} | {r['p2p_two_way_m']:.3f} | {pct(r.get('std_reduction_one_way_pct'))} | "
                       f"{pct(r.get('std_reduction_two_way_pct'))} | {pct(r.get('p2p_reduction_one_way_pct'))} | "
                       f"{pct(r.get('p2p_reduction_two_way_pct'))} | {pct(r.get('edge_band_reduction_one_way_pct'))} | "
                       f"{pct(r.get('edge_band_reduction_two_way_pct'))} |")
    d = v.get("damping")
    if d:
        out += ["", "### Damping ratios, two-way (collective modes, free decay vs linearized prediction)", "",
                "| mode | structural | predicted (structural + linearized BEM) | reduced decay | multibody decay, "
                "loaded | multibody decay, undeformed |", "|---|---|---|---|---|---|"]
        for mode in ("edge", "flap"):
            p = d["predicted"][mode]
            un = d.get("multibody_unloaded", {}).get(mode, {}).get("damping_ratio")
            out.append(f"| {mode} | {100 * p['structural_damping_ratio']:.3f} % | {100 * p['damping_ratio']:.3f} % | "
                       f"{100 * d['reduced'][mode]['damping_ratio']:.3f} % | {100 * d['multibody'][mode]['damping_ratio']:.3f} % | "
                       f"{'-' if un is None else f'{100 * un:.3f} %'} |")
    fm = v.get("formulation")
    if fm:
        out += ["", "### The floating-frame blade against the geometrically exact one (multibody, one-way)", "",
                "| quantity | geometrically exact | floating frame | difference |", "|---|---|---|---|"]
        for state, fs in fm["frequencies"].items():
            for k, x in fs.items():
                out.append(f"| {state} {k[:-3].replace('_', ' ')} (Hz) | {x['ge']:.4f} | {x['ffrf']:.4f} | "
                           f"{100 * (x['ffrf'] / x['ge'] - 1):+.3f} % |")
        for label, r in fm["runs"].items():
            for key in ("in_plane", "out_of_plane", "tension"):
                if key in r:
                    x = r[key]
                    unit = "N" if key == "tension" else "m"
                    out.append(f"| {label}: blade-1 {key.replace('_', ' ')} std ({unit}) | {x['std_ge']:.4g} | "
                               f"{x['std_ffrf']:.4g} | {100 * (x['std_ffrf'] / x['std_ge'] - 1):+.2f} %, correlation "
                               f"{x['correlation']:.4f} |")
            w = r["wall_s"]
            out.append(f"| {label}: wall time (s) | {w['ge']:.1f} | {w['ffrf']:.1f} | {w['ge'] / w['ffrf']:.2f}x faster |")
    return out


def openfast_lines(v: dict) -> list:
    """Our two models beside OpenFAST (the shipped results or a rerun), blade tip statistics."""
    ms = v.get("openfast_metrics") or {}
    if not ms:
        return []
    out = ["", "## Against OpenFAST (tip: mean of the three blades; 1P amplitude and phase of blade 1)", "",
           "| case | model | in-plane mean [m] | in-plane 1P [m] | phase [deg] | out-of-plane mean [m] | "
           "out-of-plane 1P [m] | phase [deg] | damper 1P stroke [m] |", "|---|---|---|---|---|---|---|---|---|"]
    for label, by_model in ms.items():
        for model, m in by_model.items():
            a, b = m["in_plane"], m["out_of_plane"]
            out.append(f"| {label} | {model} | {a['mean']:+.4f} | {a['amp_1p']:.4f} | {a['phase_1p_deg']:+.1f} | "
                       f"{b['mean']:+.4f} | {b['amp_1p']:.4f} | {b['phase_1p_deg']:+.1f} | "
                       f"{_fmt(m['stroke']['amp_1p']) if 'stroke' in m else '-'} |")
    of = next((r["openfast"] for r in (v.get("openfast_runs") or {}).values() if "openfast" in r), None)
    if of is not None:
        out += ["", f"OpenFAST: {of.meta.get('openfast', '?')}, "
                    f"{'rerun here' if 'reference' not in of.meta else 'the results shipped with the package'}."]
    return out


def calibration_table(cals) -> str:
    rows = ["| calibrated quantity | value | target | how |", "|---|---|---|---|"]
    for c in cals:
        rows.append(f"| `{c['name']}` | {_fmt(c['value'])} {c['unit']} | {_fmt(c['target'])} | {_cell(c['how'])} |")
    return "\n".join(rows)


def gap_lines(v: dict) -> list:
    """The paper's and the improved reduced model beside the multibody, on the paper's model's gaps."""
    from validation.checks.improved_gaps import gap_rows
    rows = gap_rows(v)
    if not rows:
        return []
    pct = lambda x: "" if x is None else f"{x:+.2f} %"
    out = ["## What the improved reduced model closes (the paper's model beside it, against the multibody)", "",
           "| quantity | paper's model | improved | multibody | paper's gap | improved gap | target |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        pts = r["quantity"].startswith("in-plane stiffening")
        gap = (lambda x: f"{x:+.2f} points") if pts else pct
        out.append(f"| {r['quantity']} | {r['paper']:.5g} | {r['improved']:.5g} | {r['multibody']:.5g} | "
                   f"{gap(r['paper_gap_pct'])} | {gap(r['improved_gap_pct'])} | {r['target']} |")
    return out + [""]


def validation_markdown(v: dict, figures: dict, seed: int, recording: str | None) -> str:
    checks = [c for c in v["checks"] if not c.indicative]
    n_ind = len(v["checks"]) - len(checks)
    n_fail = sum(not c.passed for c in checks)
    reduced = v["plan"].get("reduced", "paper")
    title = "reduced model" if reduced == "paper" else "improved reduced model (four coupled modes a blade)"
    out = [f"# ccatmd validate: {title} vs multibody model", "",
           f"**{len(checks) - n_fail} of {len(checks)} checks pass** "
           f"({'all passed' if n_fail == 0 else f'{n_fail} failed'}"
           f"{f'; {n_ind} more are indicative on this short record' if n_ind else ''}). Wind {v['plan']['wind_m_s']:g} m/s, "
           f"TI {100 * v['plan']['ti']:g} %, seed {seed}, {v['plan']['duration_s']:g} s per run, "
           f"{v['plan']['rpm']:g} rpm, multibody {v['n_elements']} elements per blade. "
           f"Wall time {v['wall_s']:.0f} s.", ""]
    if recording:
        out += [f"Recording: `{recording}` (open with `ccatmd view {recording}`).", ""]
    sec = v.get("multibody_sections")
    if sec:
        out += [f"Multibody blade sections: **{sec['source']}** — " + "; ".join(sec["notes"]) + ".", ""]
    red = v.get("reduced_blade")
    if red:
        out += [f"Reduced model blade sections: **{red['sections']}**; mode shapes: " + ", ".join(red["mode_shapes"]) + ".", ""]
    out += gap_lines(v)
    out += ["## Findings", ""]
    for f in v["findings"]:
        out.append(f"- **{f['name']}**: {f['text']}")
    out += ["", "## Checks", "", "Each tolerance has its reason and source in `validation/checks/tolerances.py` (TOLERANCES).", "",
            check_table(v["checks"]), "", "## Calibrations (hold by construction, not checks)", "",
            calibration_table(v.get("calibrations", [])), "", *detuning_lines(v.get("detuning")),
            *multiblade_lines(v.get("campbell")), "## Frequencies (Hz)", "",
            "| mode | reduced parked | multibody parked | reduced rotating | multibody rotating |", "|---|---|---|---|---|"]
    fr = v["frequencies"]
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz"):
        out.append(f"| {k[:-3]} | {fr['reduced']['parked'][k]:.4f} | {fr['multibody']['parked'][k]:.4f} | "
                   f"{fr['reduced']['rotating'][k]:.4f} | {fr['multibody']['rotating'][k]:.4f} |")
    out += ["", "Reduced: eigenvalues parked, Floquet exponents rotating. Multibody: Exudyn eigenvalues parked, "
            "free decay rotating. Blade values are the mean of the three blade modes.", "",
            "### Campbell table (Hz)", "", "| rpm | model | in-plane | out-of-plane | tower s-s | tower f-a |",
            "|---|---|---|---|---|---|"]
    cb = v["campbell"]
    for model, rpms in (("reduced", cb["rpm"]), ("multibody", cb["multibody_rpm"])):
        for j, r in enumerate(rpms):
            vals = [cb[model][k][j] for k in ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz",
                                              "tower_fore_aft_hz")]
            out.append(f"| {r:g} | {model} | " + " | ".join(f"{x:.4f}" for x in vals) + " |")
    out += ["", "## Responses (blade 1 tip)", "",
            "| case | model | in-plane mean (m, + toward LE) | in-plane std (m) | in-plane vibration std (m) | "
            "in-plane p2p (m) | in-plane peak (m) | out-of-plane mean (m, + downwind) | out-of-plane std (m) | "
            "stroke max (m) | force max (kN) | corr. with multibody |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, m in v["metrics"].items():
        for model, s in m.items():
            if model.startswith("_") or not isinstance(s, dict) or not isinstance(s.get("in_plane"), dict):
                continue
            corr = ""
            ref = "multibody_two_way" if model.endswith("_two_way") else "multibody"
            if model != ref and label in v["runs"] and model in v["runs"][label] and ref in v["runs"][label]:
                import numpy as np
                a, b = v["runs"][label][model].dof("q1_in"), v["runs"][label][ref].dof("q1_in")
                corr = f"{np.corrcoef(a, b)[0, 1]:.3f}"
            out.append(f"| {label} | {model} | {s['in_plane']['mean']:+.3f} | {s['in_plane']['std']:.3f} | "
                       f"{_fmt(s['in_plane'].get('vibration_std'))} | {s['in_plane']['p2p']:.3f} | {s['in_plane']['peak']:.3f} | {s['out_of_plane']['mean']:+.3f} | "
                       f"{s['out_of_plane']['std']:.3f} | "
                       f"{_fmt(s.get('stroke_max_m'))} | {_fmt(s.get('force_max_N', 0) / 1e3) if 'force_max_N' in s else '-'} | {corr} |")
    out += ["", "### Reductions vs uncontrolled, in-plane (%)", "",
            "`std`, `p2p`: the whole response (checked); `vibration_std`, `vibration_p2p`: the response less its "
            "azimuth-synchronous mean (the periodic part gravity, shear and the mean wind make, which a damper's "
            "spring and damping cannot move; turbine/vibration.py), reported beside them.", "",
            "| case | stat | reduced | multibody | reduced, paper cable |", "|---|---|---|---|---|"]
    for label, m in v["metrics"].items():
        for stat, r in m.get("reduction_percent", {}).items():
            out.append(f"| {label} | {stat} | {r['reduced']:.1f} | {r['multibody']:.1f} | "
                       f"{_fmt(r.get('reduced_paper_cable'))} |")
    out += aero_lines(v)
    out += openfast_lines(v)
    if figures:
        out += ["", "## Figures", ""]
        for cap, path in figures.items():
            out.append(f"![{cap}]({path})")
    out += ["", "## Versions", ""] + [f"- {k} {v_}" for k, v_ in versions().items()]
    return "\n".join(out) + "\n"
