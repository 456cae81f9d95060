"""`ccatmd sweep`: the cartesian product of parameters x seeds x models, one Dask task per case.

Each case is keyed by a hash of its full input (the run options, the model, the turbine deck,
the mode shapes and the package version). The client writes each case's row atomically as it
finishes (<store>/cases/<key>.json), so an interrupted sweep re-run computes only the missing
cases. Every sweep adds the uncontrolled case of each (wind, TI, seed, rpm, model) so the table
can carry reductions. The table (one row per case) is written to <store>/sweep.parquet.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import sys
import time
from dataclasses import asdict
from pathlib import Path

from turbine.errors import ModelInputError
from turbine.result import package_version

__all__ = ["SWEEP_PARAMS", "parse_params", "sweep_cases", "case_key", "run_case", "run_sweep", "results_table"]

SWEEP_PARAMS = {
    # CLI name: (RunOptions field, unit, allowed range)
    "tension": ("tension_n", "N", (0.0, 1e7)),
    "mass_ratio": ("mass_ratio", "-", (0.0, 0.2)),
    "location": ("location_fraction", "-", (0.0, 1.0)),
    "wind": ("wind_m_s", "m/s", (0.0, 25.0)),
    "ti": ("ti", "-", (0.0, 1.0)),
    "rpm": ("rpm", "rpm", (0.0, 20.0)),
    "stroke_limit": ("stroke_limit_m", "m", (0.0, 10.0)),
    "duration": ("duration_s", "s", (0.0, 3600.0)),
    "device": ("device", "", None),
    "cable": ("cable", "", None),
}


def parse_params(items) -> dict:
    """['tension=0,50e3', 'wind=12,18'] -> {'tension': [0.0, 50000.0], 'wind': [12.0, 18.0]}"""
    out = {}
    for it in items or []:
        if "=" not in it:
            raise ModelInputError(f"--param {it!r}: expected NAME=V1,V2,... (names: {', '.join(SWEEP_PARAMS)})")
        name, vals = it.split("=", 1)
        name = name.strip().replace("-", "_")
        if name not in SWEEP_PARAMS:
            raise ModelInputError(f"--param {name!r} is not one of {', '.join(SWEEP_PARAMS)}")
        field_, unit, rng = SWEEP_PARAMS[name]
        parts = [v.strip() for v in vals.split(",") if v.strip()]
        if not parts:
            raise ModelInputError(f"--param {name}: no values")
        if rng is None:
            out[name] = parts
            continue
        vs = []
        for v in parts:
            try:
                x = float(v)
            except ValueError:
                raise ModelInputError(f"--param {name}={v!r} is not a number") from None
            lo, hi = rng
            if not (lo <= x <= hi) or not math.isfinite(x):
                raise ModelInputError(f"--param {name}={x:g} {unit} is outside {lo:g}..{hi:g}")
            vs.append(x)
        out[name] = vs
    return out


def sweep_cases(params: dict, seeds: int, models, base: dict) -> list[dict]:
    """Specs (plain dicts, picklable): run options, model, turbine path, mode shapes."""
    names = list(params)
    specs = []
    for combo in itertools.product(*(params[n] for n in names)):
        for seed in range(1, seeds + 1):
            for model in models:
                opts = dict(base.get("options", {}))
                for n, v in zip(names, combo):
                    opts[SWEEP_PARAMS[n][0]] = v
                opts["seed"] = seed
                specs.append(dict(options=opts, model=model, turbine=base.get("turbine"),
                                  mode_shapes=base.get("mode_shapes", "paper"), reduced=base.get("reduced", "paper"),
                                  swept={n: v for n, v in zip(names, combo)}))
    # the uncontrolled baseline of each (wind, ti, seed, rpm, duration, model), on the same loads
    # (shear, time step)
    seen = set()
    for s in list(specs):
        o = s["options"]
        b = {k: o.get(k) for k in ("wind_m_s", "ti", "seed", "rpm", "duration_s", "dt_s", "shear_exponent")}
        tag = (json.dumps(b, sort_keys=True), s["model"])
        if tag in seen:
            continue
        seen.add(tag)
        bo = {**{k: v for k, v in o.items() if k in b}, "device": "none"}
        specs.append(dict(options=bo, model=s["model"], turbine=s["turbine"], mode_shapes=s["mode_shapes"],
                          reduced=s["reduced"], swept={}, baseline=True))
    out, keys = [], set()
    for s in specs:
        k = case_key(s)
        if k not in keys:
            keys.add(k)
            out.append({**s, "key": k})
    return out


def _resolved_options(spec):
    from validation.runs import RunOptions
    o = dict(spec["options"])
    if o.get("device", "ccatmd") == "ccatmd" and float(o.get("tension_n", 100e3)) == 0.0:
        o["device"] = "atmd"          # a slack cable: the CCATMD without tension is the ATMD
        o["tension_n"] = 100e3
    return RunOptions(**o).validate()


def case_key(spec: dict) -> str:
    o = _resolved_options(spec)
    reduced = spec.get("reduced", "paper")
    h = hashlib.sha256(json.dumps(dict(options=asdict(o), model=spec["model"], turbine=str(spec.get("turbine")),
                                       shapes=spec.get("mode_shapes"), version=package_version(),
                                       **({"reduced": reduced} if reduced != "paper" else {})),
                                  sort_keys=True, default=str).encode())
    return h.hexdigest()[:20]


def run_case(spec: dict) -> dict:
    """One case (runs on a Dask worker): a row of summary statistics, or the error."""
    import platform

    import numpy as np

    from turbine import load_turbine
    from turbine.fatigue import damage_equivalent_load, root_edgewise_moment
    from validation.runs import build_case, run_model
    t0 = time.perf_counter()
    row = dict(key=spec["key"], model=spec["model"], reduced=spec.get("reduced", "paper"), seed=spec["options"].get("seed"),
               baseline=bool(spec.get("baseline", False)), version=package_version(), host=platform.node(),
               **{f"param_{k}": v for k, v in spec.get("swept", {}).items()})
    try:
        o = _resolved_options(spec)
        row.update(device=o.device, tension_n=o.tension_n if o.device == "ccatmd" else 0.0, wind_m_s=o.wind_m_s,
                   ti=o.ti, rpm=o.rpm, mass_ratio=o.mass_ratio, location_fraction=o.location_fraction,
                   cable=o.cable, duration_s=o.duration_s)
        tb = load_turbine(spec.get("turbine"), mode_shape_source=spec.get("mode_shapes", "paper"))
        case, _, info = build_case(tb, o)
        res = run_model(spec["model"], case, reduced=spec.get("reduced", "paper"))
        st = res.stats()
        row.update(failed=bool(res.failed), error=res.message if res.failed else "",
                   tip_in_plane_std_m=st["tip_in_plane_m"]["std"], tip_in_plane_p2p_m=st["tip_in_plane_m"]["p2p"],
                   tip_in_plane_peak_m=st["tip_in_plane_m"]["peak"],
                   tip_in_plane_vibration_std_m=st["tip_in_plane_m"]["vibration_std"],
                   tip_out_of_plane_std_m=st["tip_out_of_plane_m"]["std"],
                   tip_out_of_plane_p2p_m=st["tip_out_of_plane_m"]["p2p"],
                   stroke_max_m=st["stroke_max_m"], force_max_n=st["force_max_N"],
                   sim_wall_s=st["wall_s"], inputs_hash=res.meta.get("inputs_hash", ""))
        m = root_edgewise_moment(tb, res.dof("q1_in"), res.dof("q1_out"))
        row["root_edge_del_nm"] = damage_equivalent_load(m, float(res.t[-1] - res.t[0]))
        row["root_edge_std_nm"] = float(np.std(m))
    except Exception as e:  # recorded, not fatal to the sweep
        row.update(failed=True, error=f"{type(e).__name__}: {e}")
    row["wall_s"] = time.perf_counter() - t0
    return row


def _write_row(store: Path, row: dict):
    from validation.output import atomic_write_text
    atomic_write_text(store / "cases" / f"{row['key']}.json", json.dumps(row, default=str))


def _progress(done, failed, total, t0, reused):
    el = time.perf_counter() - t0
    rate = (done - reused) / el if el > 0 and done > reused else 0.0
    eta = (total - done) / rate if rate > 0 else float("nan")
    bar = "#" * int(25 * done / max(total, 1))
    print(f"\r  sweep [{bar:<25}] {done}/{total} done, {failed} failed, ETA {eta:5.0f} s", end="", file=sys.stderr,
          flush=True)


def run_sweep(specs: list[dict], store: Path, *, workers: int | None = None, scheduler: str | None = None,
              resume: bool = True, progress: bool = True, limit: int | None = None) -> dict:
    """Run the missing cases on Dask, writing each row as it finishes. limit: stop after that many
    new cases (for tests of interruption)."""
    from dask.distributed import as_completed

    from validation.parallel import dask_client, default_workers
    have = {p.stem for p in (store / "cases").glob("*.json")} if resume and (store / "cases").is_dir() else set()
    todo = [s for s in specs if s["key"] not in have]
    if limit is not None:
        todo = todo[:limit]
    reused = len(specs) - len([s for s in specs if s["key"] not in have])
    t0 = time.perf_counter()
    failed = 0
    done = reused
    if todo:
        with dask_client(workers or default_workers(), scheduler) as client:
            store.mkdir(parents=True, exist_ok=True)
            (store / "cases").mkdir(exist_ok=True)
            futs = client.map(run_case, todo, pure=False, key=[f"case-{s['key']}" for s in todo])
            for fut in as_completed(futs):
                try:
                    row = fut.result()
                except Exception as e:   # a worker died: record, go on
                    row = dict(key=fut.key.split("-", 1)[1], failed=True, error=f"{type(e).__name__}: {e}")
                _write_row(store, row)
                done += 1
                failed += bool(row.get("failed"))
                if progress:
                    _progress(done, failed, len(specs), t0, reused)
        if progress:
            print("", file=sys.stderr)
    return dict(total=len(specs), computed=len(todo), reused=reused, failed=failed, wall_s=time.perf_counter() - t0)


def results_table(specs: list[dict], store: Path):
    """The rows of these specs as a DataFrame, with reductions vs the matching uncontrolled row."""
    import pandas as pd
    rows = []
    for s in specs:
        p = store / "cases" / f"{s['key']}.json"
        if p.is_file():
            rows.append(json.loads(p.read_text()))
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    base_cols = ["model", "seed", "wind_m_s", "ti", "rpm", "duration_s"]
    if "baseline" in df and df["baseline"].any() and all(c in df for c in base_cols):
        b = df[df["baseline"] & ~df["failed"].astype(bool)].set_index(base_cols)
        for stat in ("tip_in_plane_p2p_m", "tip_in_plane_std_m", "tip_in_plane_peak_m", "root_edge_del_nm"):
            ref = df.set_index(base_cols).index.map(lambda ix: b[stat].get(ix, float("nan")) if ix in b.index else float("nan"))
            df[f"reduction_{stat}_pct"] = 100.0 * (1.0 - df[stat] / pd.Series(list(ref), index=df.index))
    return df
