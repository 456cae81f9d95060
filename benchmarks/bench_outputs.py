"""Benchmark: the size of validate.parquet and validate.rrd of a full `ccatmd validate`.

A full validate (600 s, 5 cases, 22 multibody runs) takes hours here, so its output is rebuilt
at full size from one `validate --quick` (60 s, 3 cases), run once and pickled:
  - every run the full plan (ValidationPlan()) records, by case and model: multibody, reduced,
    both two-way, the reduced paper cable for the CCATMD cases, the constant-tension multibody
    for ccatmd200 (atmd from ccatmd200 without its cables, ccatmd100 from ccatmd200 with half
    the tension);
  - each 60 s series extended to 600 s by ten phase-randomized surrogates of itself (same mean and
    amplitude spectrum, random phases, an independent random stream per series and tile): no tile
    repeats another, so the compressors find no repeats a real record would not have; constant
    series (zero forces of the passive TMD, the reduced model's cable tension) stay constant;
  - the 3D rotor frames tiled over 600 s with 1 mm of noise on every coordinate.
Both the code before the change (git REV, default below) and the working tree's write the same
input; the sizes, write times and the largest precision loss of the new Parquet are printed
as JSON.
Run:  python benchmarks/bench_outputs.py --quick-pickle /tmp/quick.pkl [--run-quick] [--keep DIR]

Measured 2026-12-17 (x86_64, 2 cores; 23 runs, 374 series of 60001 samples):
  before (46b643e): validate.parquet 202.2 MB, validate.rrd 75.9 MB (the full validate's own
                    files were 202 MB and 76 MB: the rebuilt input is that size);
  after:            validate.parquet 57.6 MB, validate.rrd 57.8 MB; the Parquet series within
                    5.96e-8 of the in-memory values (relative), the 3D blades within 9.0 cm.
The surrogates are slightly harder to compress than real records: the quick run's own 60 s
series make a 2.7 % smaller Parquet than their surrogates and an equal recording. The real
`validate --quick` files: 10.09 -> 2.94 MB and 4.51 -> 3.47 MB.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import json
import pickle
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

import numpy as np

BASELINE_REV = "46b643e62519c1b95482c63cc1fec5cee60c357c"
"""The commit whose validation/recording.py wrote 202 MB + 76 MB for the full validate."""

REPO = Path(__file__).resolve().parents[1]


def run_quick(path: Path, workers: int = 2) -> None:
    """`ccatmd validate --quick` (seed 1, default turbine) in-process; its result pickled to path."""
    from validation import cli
    from validation.checks import ValidationPlan, run_validation
    args = cli._build_parser().parse_args(["validate", "--quick"])
    if getattr(args, "rpm", 0.0) is None:
        args.rpm = cli._turbine(args).operating.rated_rotor_speed_rpm
    plan = cli._replace_plan(ValidationPlan.quick(), seed=1, rpm=cli._rpm(args))
    v = run_validation(cli._turbine(args), plan, cli._mb_options(args), verbose=True, workers=workers)
    with open(path, "wb") as f:
        pickle.dump(v, f)


def surrogate(x: np.ndarray, n: int, rng) -> np.ndarray:
    """n samples made of phase-randomized copies of x (the last sample of x dropped per tile)."""
    x = np.asarray(x, dtype=float)
    if np.ptp(x) == 0.0:
        return np.full(n, x[0])
    seg = x[:-1]
    mean = seg.mean()
    amp = np.abs(np.fft.rfft(seg - mean))
    tiles = []
    while sum(t.size for t in tiles) < n:
        ph = rng.uniform(0.0, 2 * np.pi, amp.size)
        ph[0] = 0.0
        tiles.append(np.fft.irfft(amp * np.exp(1j * ph), seg.size) + mean)
    return np.concatenate(tiles)[:n]


def _extend_frames(fr: dict, t_end: float, rng) -> dict:
    t0 = np.asarray(fr["t"])
    dt = float(t0[1] - t0[0])
    n = int(round(t_end / dt)) + 1
    reps = -(-n // (t0.size - 1))
    out = {"t": np.arange(n) * dt, "has_cables": fr.get("has_cables", False)}
    for key in ("blades", "dampers"):
        a = fr.get(key)
        if a is None:
            out[key] = None
            continue
        a = np.asarray(a, dtype=np.float32)[:-1]
        big = np.concatenate([a] * reps)[:n]
        out[key] = (big + rng.normal(0.0, 1e-3, big.shape)).astype(np.float32)
    return out


def extend_result(res, t_end: float, rng, tension_scale: float = 1.0, cables: bool = True,
                  constant_tension: float | None = None):
    """A SimulationResult over [0, t_end] at res's step, every series a surrogate of res's."""
    dt = float(res.t[1] - res.t[0])
    n = int(round(t_end / dt)) + 1

    def rows(a, scale=1.0):
        a = np.asarray(a)
        return np.array([surrogate(r * scale, n, rng) for r in a]).reshape(a.shape[0], n)
    ten = rows(res.cable_tension, tension_scale) if cables else np.zeros((3, n))
    if constant_tension is not None:
        ten = np.full((3, n), constant_tension)
    meta = dict(res.meta)
    if meta.get("frames") is not None:
        meta["frames"] = _extend_frames(meta["frames"], t_end, rng)
        if not cables:
            meta["frames"]["has_cables"] = False
    return dataclasses.replace(res, t=np.arange(n) * dt, q=rows(res.q), qd=rows(res.qd), u=rows(res.u),
                               cable_force=rows(res.cable_force, tension_scale) if cables else np.zeros((3, n)),
                               cable_tension=ten, meta=meta)


def full_size_runs(v: dict, seed: int = 20261217):
    """{label: {model: result}} and light loads of the full plan, built from the quick run v."""
    from validation.checks import ValidationPlan
    plan = ValidationPlan()
    rng = np.random.default_rng(seed)
    quick = v["runs"]
    runs = {}
    for label in plan.cases:
        src = label if label in quick else "ccatmd200"
        scale = float(label[6:]) / float(src[6:]) if label.startswith("ccatmd") else 1.0
        cables = label.startswith("ccatmd")
        models = ["multibody", "reduced"] + (["reduced_paper_cable"] if cables else [])
        models += ["multibody_constant_tension"] if label == plan.constant_tension_case else []
        models += ["multibody_two_way", "reduced_two_way"] if plan.two_way else []
        runs[label] = {}
        for m in models:
            tpl = quick[src]["multibody" if m == "multibody_constant_tension" else m]
            ct = 1e3 * float(label[6:]) if m == "multibody_constant_tension" else None
            runs[label][m] = extend_result(tpl, plan.duration_s, rng, scale, cables, ct)
    lo = v["loads"]
    dt = float(lo.t[1] - lo.t[0])
    n = int(round(plan.duration_s / dt)) + 1
    loads = types.SimpleNamespace(t=np.arange(n) * dt, hub_wind=surrogate(lo.hub_wind, n, rng),
                                  generalized={k: surrogate(x, n, rng) for k, x in lo.generalized.items()})
    return runs, loads


def baseline_module(rev: str):
    """validation/recording.py as of rev, importable beside the working tree's package."""
    src = subprocess.run(["git", "-C", str(REPO), "show", f"{rev}:validation/recording.py"], check=True,
                         capture_output=True, text=True).stdout
    spec = importlib.util.spec_from_loader("validation._recording_baseline", loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "validation"
    exec(compile(src, f"{rev[:8]}:validation/recording.py", "exec"), mod.__dict__)
    return mod


def write_both(mod, out: Path, runs, loads, markdown: str) -> dict:
    labels = [k for k in runs if "multibody" in runs[k]]
    bp = mod.validation_blueprint(labels, runs=runs)
    t0 = time.perf_counter()
    mod.record_runs(out / "validate.rrd", runs, loads=loads, markdown=markdown, blueprint=bp,
                    documents={"frequencies": markdown, "report_full": markdown})
    wall = time.perf_counter() - t0
    return {"parquet_MB": (out / "validate.parquet").stat().st_size / 1e6,
            "rrd_MB": (out / "validate.rrd").stat().st_size / 1e6, "write_s": wall}


def parquet_error(path: Path, runs, loads) -> dict:
    """Largest relative difference of the file's series from the in-memory arrays."""
    import pyarrow.parquet as pq
    tab = pq.read_table(path)
    worst, n = 0.0, 0
    from validation.recording import result_series
    series = {}
    for label, by_model in runs.items():
        for model, res in by_model.items():
            series.update(result_series(f"runs/{label}/{model}", res))
    series.update({f"loads/generalized_N/{k}": loads.generalized[k] for k in ("q1_in", "q1_out", "qn_in", "qn_out")})
    series["loads/hub_wind_m_s"] = loads.hub_wind
    for e, x in series.items():
        y = tab.column(e).to_numpy()[:len(x)]
        scale = np.maximum(np.abs(x), np.finfo(float).tiny)
        worst = max(worst, float(np.max(np.abs(y - x) / scale)))
        n += 1
    return {"series": n, "max_relative_error": worst}


def rotor_deviation_m(v: dict, step: int) -> float:
    """Largest distance of a left-out beam node from the drawn blade polyline, over every frame
    of the quick run's multibody rotors (through every step-th node and the tip)."""
    worst = 0.0
    for by_model in v["runs"].values():
        fr = by_model.get("multibody").meta.get("frames") if "multibody" in by_model else None
        if fr is None:
            continue
        bl = np.asarray(fr["blades"], dtype=float)
        nn = bl.shape[2]
        kept = np.unique(np.concatenate([np.arange(0, nn, step), [nn - 1]]))
        for j in sorted(set(range(nn)) - set(kept.tolist())):
            a, b = bl[:, :, kept[kept < j].max()], bl[:, :, kept[kept > j].min()]
            d = b - a
            s = np.clip(np.sum((bl[:, :, j] - a) * d, -1) / np.sum(d * d, -1), 0.0, 1.0)
            worst = max(worst, float(np.max(np.linalg.norm(bl[:, :, j] - (a + s[..., None] * d), axis=-1))))
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick-pickle", type=Path, required=True, help="validate --quick result (made with --run-quick)")
    ap.add_argument("--run-quick", action="store_true", help="run validate --quick first and pickle it")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--baseline", default=BASELINE_REV, help="git revision of the code before")
    ap.add_argument("--keep", type=Path, default=None, help="folder to keep the files in")
    a = ap.parse_args()
    if a.run_quick:
        run_quick(a.quick_pickle, a.workers)
    with open(a.quick_pickle, "rb") as f:
        v = pickle.load(f)
    runs, loads = full_size_runs(v)
    from validation import recording
    from validation.report import check_table
    md = "# Checks\n\n" + check_table(v["checks"])
    res = {"runs": sum(len(m) for m in runs.values()),
           "series": sum(len(recording.result_series("x", r)) for m in runs.values() for r in m.values()) + 5,
           "samples_per_series": int(loads.t.size),
           "rotor_node_step": recording.ROTOR_NODE_STEP,
           "rotor_centre_line_deviation_m": rotor_deviation_m(v, recording.ROTOR_NODE_STEP)}
    with tempfile.TemporaryDirectory() as tmp:
        for name, mod in (("before", baseline_module(a.baseline)), ("after", recording)):
            out = (a.keep / name) if a.keep else Path(tmp) / name
            out.mkdir(parents=True, exist_ok=True)
            res[name] = write_both(mod, out, runs, loads, md)
            res[name]["parquet_precision"] = parquet_error(out / "validate.parquet", runs, loads)
            print(name, res[name], file=sys.stderr, flush=True)
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
