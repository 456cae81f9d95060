"""`ccatmd paper`: the paper's case table (docs/model.md §8) run on both models, ours beside theirs.

The reduced model runs every case on every seed, with the paper's cable forces (to reproduce its
numbers) and with the consistent ones; the multibody model runs every case on the first seed
(600 s of it costs minutes). Both also run every case with two-way aerodynamics (the consistent
cable, the same controller): the paper's one-way loads leave out the blades' aerodynamic damping. Our numbers are mean ± std over seeds; the paper's seeds are unknown.
A reduction compares a controlled run with the uncontrolled run on the same seed and model.
"""
from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from turbine.constants import NREL_CUT_IN_WIND_M_S
from turbine.loads import DEFAULT_SHEAR_EXPONENT
from turbine.vibration import vibration_stats

from .paper_results import PAPER_CASES, PAPER_RESULTS

__all__ = ["run_paper", "case_metrics", "PAPER_MIN_WIND_M_S", "VARIANTS"]

VARIANTS = ("reduced_paper_cable", "reduced_consistent_cable", "reduced_own_tuning", "multibody", "reduced_two_way",
            "multibody_two_way")
"""Columns of the table: the reduced model with each cable model (one-way, the paper's loads), with its
own tuning, the multibody; then both with two-way aerodynamics (turbine/aero_coupling.py)."""

PAPER_MIN_WIND_M_S = NREL_CUT_IN_WIND_M_S
"""At 18 m/s, TI 30 % the Gaussian field dips below zero at a few stations; the sampled wind is
clipped at the NREL cut-in (BEM needs inflow; below it the rotor is outside its envelope) and the
clipped share of samples is reported."""


def _stats(res, blade=1):
    a, b = res.dof(f"q{blade}_in"), res.dof(f"q{blade}_out")
    rpm = float(res.params.get("rpm", 0.0) or 0.0)
    out = {"p2p": float(np.ptp(a)), "peak": float(np.max(np.abs(a))), "std": float(np.std(a)),
           "out_p2p": float(np.ptp(b)), "vibration_std": vibration_stats(a, res.t, rpm)["vibration_std"]}
    if "d1" in res.dof_names:
        d = np.array([res.dof(n) for n in ("d1", "d2", "d3")])
        out["stroke_min_m"], out["stroke_max_m"] = float(d.min()), float(d.max())
    out["peak_force_N"] = float(np.max(np.abs(res.u[:3]))) if res.u.size else 0.0
    return out


def case_metrics(s: dict, none: dict, tmd: dict | None, atmd: dict | None) -> dict:
    red = lambda x, y: 100.0 * (1.0 - x / y)
    m = {"p2p_reduction_pct": red(s["p2p"], none["p2p"]), "peak_reduction_pct": red(s["peak"], none["peak"]),
         "std_reduction_pct": red(s["std"], none["std"]),
         "out_of_plane_p2p_reduction_pct": red(s["out_p2p"], none["out_p2p"]), "peak_force_N": s["peak_force_N"]}
    if s["vibration_std"] is not None and none["vibration_std"] is not None:   # records of 10 turns and more
        m["vibration_std_reduction_pct"] = red(s["vibration_std"], none["vibration_std"])
    if tmd is not None:
        m["p2p_vs_tmd_pct"] = red(s["p2p"], tmd["p2p"])
    if atmd is not None:
        m["p2p_vs_atmd_pct"] = red(s["p2p"], atmd["p2p"])
    for k in ("stroke_min_m", "stroke_max_m"):
        if k in s:
            m[k] = s[k]
    return m


def run_paper(turbine, seeds: int, duration_s: float = 600.0, multibody: bool = True, pitch_deg: float | None = 0.0,
              mb_options=None, verbose: bool = True, multibody_seeds: int = 1, workers: int = 1,
              scheduler: str | None = None, run_store: Path | None = None, resume: bool = False,
              shear_exponent: float = DEFAULT_SHEAR_EXPONENT, reduced: str = "paper") -> dict:
    """The paper's cases on `seeds` seeds (reduced model, both cable models) and on the first
    `multibody_seeds` of them in the multibody model (independent runs: in parallel on
    `workers` local processes or on the Dask scheduler at `scheduler`; with a run_store each
    finished multibody run is kept there and resume=True loads the kept ones, validation/parallel.py)."""
    import sys

    from validation.parallel import run_jobs

    from reduced_model.variants import reduced_variant
    from turbine.loads import make_loads
    red_sim = reduced_variant(reduced).simulate      # the paper's model (default) or the improved one
    from validation.runs import RunOptions, build_case

    def log(msg):
        if verbose:
            print(f"ccatmd paper: {msg}", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    per_seed = {}        # (variant, seed) -> label -> stats
    runs = {}            # seed 1 results for the recording: label -> model -> result
    loads_by = {}
    clipped = {}
    mb_jobs = {}
    design_by = {}      # loads the stroke-aware weights are tuned on (seed + DESIGN_SEED_OFFSET)
    for seed in range(1, seeds + 1):
        for wind, ti in sorted({(c[3], c[4]) for c in PAPER_CASES}):
            log(f"loads {wind:g} m/s TI {ti:g} seed {seed}")
            # TI 30 %: the Gaussian field dips below zero at a few stations (PAPER_MIN_WIND_M_S)
            loads_by[(wind, seed)] = make_loads(turbine, wind, ti, seed, duration_s, 0.01, 12.1, pitch_deg,
                                                shear_exponent=shear_exponent, min_wind_m_s=PAPER_MIN_WIND_M_S)
            clipped[(wind, seed)] = loads_by[(wind, seed)].meta["clipped_fraction"]
        for label, dev, tension, wind, ti in PAPER_CASES:
            o = RunOptions(device=dev, tension_n=tension or 100e3, wind_m_s=wind, ti=ti, seed=seed,
                           duration_s=duration_s, pitch_deg=pitch_deg, cable="paper", shear_exponent=shear_exponent,
                           weights="stroke-aware", lqr_reference="mean_static")     # the paper's control
            if (wind, seed) not in design_by:
                design_by[(wind, seed)] = make_loads(turbine, wind, ti, o.design_seed_used, duration_s, 0.01, 12.1,
                                                     pitch_deg, shear_exponent=shear_exponent, min_wind_m_s=PAPER_MIN_WIND_M_S)
            case, _, info = build_case(turbine, o, loads=loads_by[(wind, seed)], design_loads=design_by[(wind, seed)])
            cables = ("paper", "consistent") if dev == "ccatmd" else ("paper",)
            for cab in cables:
                r = red_sim(replace(case, cable_model=cab))
                for variant in ("reduced_paper_cable", "reduced_consistent_cable") if dev != "ccatmd" else (
                        "reduced_paper_cable" if cab == "paper" else "reduced_consistent_cable",):
                    per_seed.setdefault((variant, seed), {})[label] = _stats(r)
                if seed == 1:
                    runs.setdefault(label, {})["reduced" if cab == "consistent" or dev != "ccatmd" else
                                               "reduced_paper_cable"] = r
            # two-way aerodynamics (consistent cable, the same controller): what the one-way loads hide
            r2 = red_sim(replace(case, cable_model="consistent", aero="two-way"))
            per_seed.setdefault(("reduced_two_way", seed), {})[label] = _stats(r2)
            if seed == 1:
                runs.setdefault(label, {})["reduced_two_way"] = r2
            # the same device tuned to this model's own in-plane frequency (the paper tuned to its own)
            if dev == "none":
                per_seed.setdefault(("reduced_own_tuning", seed), {})[label] = per_seed[("reduced_consistent_cable", seed)][label]
            else:
                case_own, _, _ = build_case(turbine, replace(o, tuning="own"), loads=loads_by[(wind, seed)],
                                            design_loads=design_by[(wind, seed)])
                per_seed.setdefault(("reduced_own_tuning", seed), {})[label] = _stats(
                    red_sim(replace(case_own, cable_model="consistent")))
            if multibody and seed <= multibody_seeds:
                from multibody_model import MultibodyOptions
                from multibody_model import simulate as mb_sim
                mbo = mb_options or MultibodyOptions()
                for aero in ("one-way", "two-way"):
                    mb_jobs[(label, seed, aero)] = (mb_sim, (replace(case, aero=aero),
                                                             replace(mbo, progress=verbose and workers <= 1
                                                                     and not scheduler)), {})
    if mb_jobs:
        log(f"{len(mb_jobs)} multibody runs ({duration_s:g} s) on "
            f"{'the scheduler at ' + scheduler if scheduler else f'{max(workers, 1)} worker(s)'}")
        done = run_jobs(mb_jobs, workers, progress=verbose, label="multibody", scheduler=scheduler, run_store=run_store,
                        resume=resume)
        for (label, seed, aero), m in done.items():
            variant = "multibody" if aero == "one-way" else "multibody_two_way"
            if seed == 1:
                runs[label][variant] = m
            if not m.failed:
                per_seed.setdefault((variant, seed), {})[label] = _stats(m)
    table = []
    for label, dev, tension, wind, ti in PAPER_CASES:
        if dev == "none":
            continue
        row = {"case": label, "device": dev, "tension_N": tension, "wind_m_s": wind, "ti": ti,
               "paper": PAPER_RESULTS.get(label, {}), "ours": {}}
        for variant in VARIANTS:
            vals = {}
            for (v, seed), st in per_seed.items():
                if v != variant or label not in st:
                    continue
                base = f"{int(wind)}_"
                if base + "none" not in st:
                    continue
                m = case_metrics(st[label], st[base + "none"], st.get(base + "tmd") if dev != "tmd" else None,
                                 st.get(base + "atmd") if dev == "ccatmd" else None)
                for k, x in m.items():
                    vals.setdefault(k, []).append(x)
            row["ours"][variant] = {k: {"mean": float(np.mean(x)), "std": float(np.std(x)), "n": len(x)}
                                    for k, x in vals.items()}
        table.append(row)
    return {"cases": table, "runs": runs, "loads": loads_by.get((12.0, 1)), "seeds": seeds, "duration_s": duration_s,
            "pitch_deg": pitch_deg, "multibody": multibody, "wall_s": time.perf_counter() - t0,
            "multibody_seeds": min(multibody_seeds, seeds) if multibody else 0, "workers": max(workers, 1),
            "clipped_fraction": {f"{w:g}_seed{s}": c for (w, s), c in clipped.items()}}


def paper_markdown(p: dict, figures: dict, recording: str | None) -> str:
    from .report import versions
    out = ["# ccatmd paper: Fitzgerald & Basu (2014) Section 6, reproduced", "",
           f"{p['seeds']} seed(s) per case for the reduced model, the multibody model on "
           f"{p.get('multibody_seeds', 1)} seed(s)"
           f"{'' if p['multibody'] else ' (not run: --no-multibody)'}; {p['duration_s']:g} s per run, 12.1 rpm, "
           f"pitch {p['pitch_deg'] if p['pitch_deg'] is not None else 'NREL schedule'} deg, stroke-aware LQR. "
           f"Ours: mean ± std over seeds. Wall time {p['wall_s']:.0f} s. Share of wind samples clipped at "
           f"{PAPER_MIN_WIND_M_S:g} m/s: " + ", ".join(f"{k} {100 * v:.3f} %" for k, v in p["clipped_fraction"].items()), ""]
    if recording:
        out += [f"Recording: `{recording}`.", ""]
    keys = ("p2p_reduction_pct", "p2p_vs_tmd_pct", "p2p_vs_atmd_pct", "peak_reduction_pct", "std_reduction_pct",
            "vibration_std_reduction_pct", "out_of_plane_p2p_reduction_pct", "peak_force_N")
    out += ["| case | quantity | paper | reduced, paper cable | reduced, consistent cable | reduced, own tuning "
            "(consistent cable) | multibody | reduced, two-way (consistent cable) | multibody, two-way |",
            "|---|---|---|---|---|---|---|---|---|"]
    for row in p["cases"]:
        for k in keys:
            cells = []
            for variant in VARIANTS:
                s = row["ours"].get(variant, {}).get(k)
                cells.append("-" if s is None else (f"{s['mean']:.1f} ± {s['std']:.1f}" if s["n"] > 1 else f"{s['mean']:.1f}"))
            if all(c == "-" for c in cells) and k not in row["paper"]:
                continue
            pv = row["paper"].get(k)
            out.append(f"| {row['case']} | {k} | {'-' if pv is None else f'{pv:g}'} | " + " | ".join(cells) + " |")
    out += ["", "Reductions in %, forces in N. Strokes (min/max over the three dampers, m):", ""]
    for row in p["cases"]:
        for variant, s in row["ours"].items():
            if "stroke_max_m" in s:
                out.append(f"- {row['case']} {variant}: {s['stroke_min_m']['mean']:.2f} .. {s['stroke_max_m']['mean']:.2f}")
    if figures:
        out += ["", "## Figures", ""] + [f"![{c}]({f})" for c, f in figures.items()]
    out += ["", "## Versions", ""] + [f"- {k} {v}" for k, v in versions().items()]
    return "\n".join(out) + "\n"
