"""Rerun recordings (rerun-sdk 0.41, file format tied to the viewer) and the full-resolution
Parquet table beside them: one <name>.rrd and one <name>.parquet per command.

<name>.rrd: every run on one `sim_time` timeline (send_columns; per-sample rr.log is ~50x
slower), a group of series (tip in-plane, out-of-plane, strokes, nacelle, actuator forces, cable
tensions) as one entity runs/<label>/<model>/<group> with a series per blade in each row (a row
costs about 16 bytes of row id and time besides its values, so three series a row take half the
bytes of three entities; the lines are named "<model> <series>", blade 1 shown, the others a
click away), the generalized loads under loads/, the multibody rotor in 3D under rotor/<label>,
the reports as text. OpenFAST's results are runs like ours (model "openfast", its 0.02 s
outputs logged at the same viewing rate). The series are logged at the
viewing rate VIEW_RATE_HZ (every k-th sample), each value rounded to float32 (Rerun keeps its
scalars as float64, so the low half of every value is zero and the file's LZ4 compression takes
it away); where a series holds one value over a stretch (the passive TMD's zero actuator forces,
the reduced model's constant cable tension) only the stretch's first and last samples are logged:
the time-series view draws the same line and a latest-at query gives the same value at every
time. The rotor's blade centre lines go through every ROTOR_NODE_STEP-th node and the tip.

<name>.parquet: every series at full resolution (the models' output step, 0.01 s), one column per
series named like its entity (runs/<label>/<model>/<group>/<series>, loads/...; the unit is the
group's suffix: _m, _N, _m_s), NaN after a shorter run's end (and between the samples of a
coarser step: OpenFAST's 0.02 s outputs fill every other row), and `sim_time_s`, the shared time
axis [s], once. `validate` writes the against-OpenFAST cases' series apart, to
<name>_openfast.parquet. Time is float64 (exact); the series are float32, rounded to nearest: a relative
error of at most 2^-24 = 6.0e-8 of each value, 7 significant digits. That is far below what the
numbers carry: the multibody model's Newton tolerance is 3e-4 relative, and the reduced model's
0.01 s step is within 0.4 % of the peak of a 0.001 s step (benchmarks/README.md). The checks use
the in-memory float64 arrays, never the files. Encoding: byte_stream_split and zstd (lossless on
the float32 values); the schema's `ccatmd` metadata says the same.

Both files are written under temporary names and renamed together once both are complete
(validation/output.py): a failure leaves neither, nor a partial file. The recording's footer
is written by disconnect().
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import rerun as rr

from .output import atomic_path

__all__ = ["record_runs", "read_scalars", "SIGNALS", "result_groups", "validation_blueprint", "log_rotor", "ROTOR_ROOT",
           "rerun_executable", "VIEW_RATE_HZ", "view_step", "view_samples", "write_full_parquet", "result_series",
           "full_resolution_table", "SERIES_DTYPE", "ROTOR_NODE_STEP", "PARQUET_ZSTD_LEVEL"]


def rerun_executable() -> str | None:
    """The `rerun` CLI that came with rerun-sdk: on PATH, or beside this interpreter (a venv
    used without activating it)."""
    import shutil
    import sys
    exe = shutil.which("rerun")
    if exe is None:
        cand = Path(sys.executable).parent / "rerun"
        exe = str(cand) if cand.is_file() else None
    return exe

ROTOR_ROOT = "rotor"

VIEW_RATE_HZ = 12.5
"""Rate of the series logged to a recording [Hz]: every mode of interest lies below 3 Hz (blade
flap 0.7, edge 1.1, second flap about 2 Hz, tower 0.3 Hz), under half its Nyquist 6.25 Hz (11
samples per edgewise period). A row costs about 16 bytes of row id, time and list offset after
LZ4, plus its values, so what keeps the full validation's recording (566 series with OpenFAST's)
at 42 MB is a row per group of series, float32 values, constant stretches by their two ends and
the lighter 3D rotor (benchmarks/README.md)."""


ROTOR_RATE_HZ = 5.0
"""Frames per second of the 3D rotor (a turn takes 5 s at 12.1 rpm: 25 frames a turn)."""

ROTOR_NODE_STEP = 3
"""The 3D blade centre lines go through every 3rd beam node and the tip (9 of the 25 points of
the default 24-element blade). The polyline leaves out the bent blade's sag between two kept
nodes: at most 9 cm in the validation's runs (benchmarks/bench_outputs.py measures it), under a
pixel with the 126 m rotor filling a 1000-pixel view and 7 % of the drawn line's 1.2 m width, for 57 % fewer 3D bytes (the
3D rotor was 20 % of the full validation's recording)."""

SERIES_DTYPE = np.float32
"""Value type of every series in the files (time stays float64); see the module docstring."""

PARQUET_ZSTD_LEVEL = 15
"""zstd level of the Parquet table: 4 % smaller than level 9 on the full validation's table for
~20 s more writing (after hours of simulation); higher levels gain nothing more."""


def view_step(dt: float, rate_hz: float = VIEW_RATE_HZ) -> int:
    """Every how many samples of step dt [s] a series is logged for viewing."""
    return max(1, int(round(1.0 / (rate_hz * dt))))

SIGNALS = {
    "tip_in_plane_m": ("q1_in", "q2_in", "q3_in"),
    "tip_out_of_plane_m": ("q1_out", "q2_out", "q3_out"),
    "damper_stroke_m": ("d1", "d2", "d3", "dn_in"),
    "nacelle_m": ("qn_in", "qn_out"),
}


def result_groups(res) -> dict:
    """{group: [(series name, full-resolution array), ...]} of what a result logs (time res.t)."""
    out = {}
    for group, names in SIGNALS.items():
        present = [(n, res.dof(n)) for n in names if n in res.dof_names]
        if present:
            out[group] = present
    if res.actuator_names:
        out["actuator_force_N"] = [(n, res.u[k]) for k, n in enumerate(res.actuator_names)]
    if res.cable_tension.size and np.any(res.cable_tension):
        out["cable_tension_N"] = [(f"blade{i + 1}", res.cable_tension[i]) for i in range(res.cable_tension.shape[0])]
    return out


def result_series(base: str, res) -> dict:
    """{entity path: full-resolution array} of what a result logs (its time is res.t): the
    Parquet columns, and the names read_scalars gives the recording's series."""
    return {f"{base}/{group}/{n}": x for group, series in result_groups(res).items() for n, x in series}


def view_samples(t, x, step: int) -> tuple:
    """(time [s], values) logged for viewing: every step-th sample as SERIES_DTYPE, less the inner
    samples of each stretch of equal values (its first and last stay: the same line, the same
    latest-at value at every time). x: (n,) or (n, k), k series sharing a row (a stretch is
    equal only where all k are)."""
    t = np.asarray(t)[::step]
    x = np.asarray(x)[::step].astype(SERIES_DTYPE)
    if x.shape[0] <= 2:
        return t, x
    same = (x[1:-1] == x[:-2]) & (x[1:-1] == x[2:])
    inner = same if x.ndim == 1 else same.all(axis=1)
    keep = np.concatenate([[True], ~inner, [True]])
    return t[keep], x[keep]


def _send_series(rec, ent: str, t, x, step: int) -> None:
    """One entity: x (n,) a series, or (n, k) k series in one row each sample (a row costs about
    16 bytes of row id and time besides its values: k series a row take half the bytes)."""
    tv, xv = view_samples(t, x, step)
    col = rr.Scalars.columns(scalars=xv if xv.ndim == 1 else xv.reshape(-1))
    if xv.ndim == 2:
        col = col.partition([xv.shape[1]] * xv.shape[0])
    rr.send_columns(ent, indexes=[rr.TimeColumn("sim_time", duration=tv)], columns=col, recording=rec)


def _log_result(rec, base: str, res, step: int) -> None:
    """Each group of a result (tip in-plane, out-of-plane, strokes, nacelle, forces, tensions) as
    one entity, a series per blade; the first series of a group shows in the time-series views,
    the others a click away (the views overlay the models: blade 1 of each by default)."""
    model = base.rsplit("/", 1)[-1]
    for group, series in result_groups(res).items():
        names = [n for n, _ in series]
        rr.log(f"{base}/{group}", rr.SeriesLines(names=[f"{model} {n}" for n in names],
                                                 visible_series=[i == 0 for i in range(len(names))]),
               static=True, recording=rec)
        _send_series(rec, f"{base}/{group}", res.t, np.stack([x for _, x in series], axis=1), step)
    rr.log(f"{base}/params", rr.TextDocument(json.dumps({**res.params, "failed": bool(res.failed), "message": res.message,
                                                         **{k: v for k, v in res.meta.items()
                                                            if isinstance(v, (int, float, str, bool))}},
                                                        indent=1, default=str), media_type="text/plain"),
           static=True, recording=rec)


def log_rotor(rec, base: str, frames: dict) -> None:
    """The multibody rotor in 3D, animated on sim_time: blade centre lines, damper masses and
    cables (damper to tip). frames: t (n,), blades (n, 3, n_nodes, 3), dampers (n, 3, 3) or None."""
    t = np.asarray(frames["t"])
    if t.size == 0:
        return
    k = view_step(float(t[1] - t[0]), ROTOR_RATE_HZ) if t.size > 1 else 1
    t = t[::k]
    idx = [rr.TimeColumn("sim_time", duration=t)]
    bl = np.asarray(frames["blades"], dtype=np.float32)[::k]
    n, nb, nn, _ = bl.shape
    nodes = np.unique(np.concatenate([np.arange(0, nn, ROTOR_NODE_STEP), [nn - 1]]))
    strips = [bl[k, i, nodes] for k in range(n) for i in range(nb)]
    rr.send_columns(f"{base}/blades", indexes=idx,
                    columns=rr.LineStrips3D.columns(strips=strips).partition([nb] * n), recording=rec)
    rr.log(f"{base}/blades", rr.LineStrips3D.from_fields(radii=0.6, colors=[200, 200, 210]), static=True,
           recording=rec)
    dm = frames.get("dampers")
    if dm is not None:
        dm = np.asarray(dm, dtype=np.float32)[::k]
        rr.send_columns(f"{base}/dampers", indexes=idx,
                        columns=rr.Points3D.columns(positions=dm.reshape(-1, 3)).partition([nb] * n), recording=rec)
        rr.log(f"{base}/dampers", rr.Points3D.from_fields(radii=1.2, colors=[230, 120, 40]), static=True,
               recording=rec)
        if frames.get("has_cables"):
            cab = [np.stack([dm[k, i], bl[k, i, -1]]) for k in range(n) for i in range(nb)]
            rr.send_columns(f"{base}/cables", indexes=idx,
                            columns=rr.LineStrips3D.columns(strips=cab).partition([nb] * n), recording=rec)
            rr.log(f"{base}/cables", rr.LineStrips3D.from_fields(radii=0.25, colors=[60, 160, 230]), static=True,
                   recording=rec)


def validation_blueprint(labels, groups=("tip_in_plane_m", "tip_out_of_plane_m", "damper_stroke_m",
                                         "actuator_force_N", "cable_tension_N", "nacelle_m"),
                         report_entity: str = "report", rotor_label: str | None = None, runs: dict | None = None):
    """3D rotor, a time-series view per group with the models overlaid (one tab per case: blade
    1 shows, blades 2 and 3 a click away), and the verdict table. With runs, a case's tab has
    only the groups its results have, for the models it ran (OpenFAST's cases: three)."""
    import rerun.blueprint as rrb

    def models(lab):
        return list(runs[lab]) if runs and lab in runs else ["reduced", "multibody"]

    def has(lab, group):
        return runs is None or lab not in runs or any(group in result_groups(r) for r in runs[lab].values())
    tabs = [rrb.Grid(*[rrb.TimeSeriesView(name=f"{lab}: {group}", contents=[f"runs/{lab}/{m}/{group}" for m in models(lab)])
                       for group in groups if has(lab, group)], name=lab) for lab in labels]
    left = [rrb.Spatial3DView(name="multibody rotor", origin=f"{ROTOR_ROOT}/{rotor_label or labels[-1]}")] if labels else []
    left.append(rrb.TextDocumentView(name="verdict", origin=report_entity))
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*left), rrb.Tabs(*tabs) if tabs else rrb.Vertical(),
                                        column_shares=[2, 3]), collapse_panels=True)


def _loads_series(loads) -> dict:
    out = {f"loads/generalized_N/{n}": loads.generalized[n] for n in ("q1_in", "q1_out", "qn_in", "qn_out")}
    out["loads/hub_wind_m_s"] = loads.hub_wind
    return out


def _rows_on_axis(t_axis, t) -> np.ndarray:
    """The rows of the shared time axis a series' times fall on (a coarser step, such as
    OpenFAST's 0.02 s outputs on the models' 0.01 s, fills every k-th row)."""
    dt = float(t_axis[1] - t_axis[0]) if t_axis.size > 1 else 1.0
    rows = np.rint((np.asarray(t) - t_axis[0]) / dt).astype(np.int64)
    if rows.size and (rows.min() < 0 or rows.max() >= t_axis.size or np.max(np.abs(t_axis[rows] - t)) > 1e-6 * dt):
        raise ValueError("a series' times are not on the shared time axis (a step that is not a multiple of the finest)")
    return rows


def full_resolution_table(runs: dict, loads=None):
    """The pyarrow table of write_full_parquet: `sim_time_s` (float64: the finest step over the
    longest span of any run) and one SERIES_DTYPE column per series, NaN where a series has no
    sample (after a shorter run's end; between the samples of a coarser step)."""
    import pyarrow as pa
    series = []
    for label, by_model in runs.items():
        for model, res in by_model.items():
            series += [(e, res.t, x) for e, x in result_series(f"runs/{label}/{model}", res).items()]
    if loads is not None:
        series += [(e, loads.t, x) for e, x in _loads_series(loads).items()]
    times = [t for _, t, _ in series if len(t) > 1]
    dt = min((float(t[1] - t[0]) for t in times), default=1.0)
    t_end = max((float(t[-1]) for t in times), default=0.0)
    finest = max((t for t in times if abs(float(t[1] - t[0]) - dt) < 1e-9 * dt), key=len, default=np.zeros(0))
    t_axis = np.asarray(finest) if finest.size and finest[-1] >= t_end - 1e-9 * dt else \
        np.arange(int(round(t_end / dt)) + 1) * dt     # a run's own times where one spans them all
    data = {"sim_time_s": pa.array(np.asarray(t_axis, dtype=np.float64))}
    for e, t, x in series:
        col = np.full(t_axis.size, np.nan, dtype=SERIES_DTYPE)
        col[_rows_on_axis(t_axis, t)] = x
        data[e] = pa.array(col)
    about = {"sim_time_s": "shared time axis [s], float64",
             "series": f"{np.dtype(SERIES_DTYPE).name}, rounded to nearest (relative error <= 2^-24 = 6.0e-8); "
                       "the unit is the group's suffix (_m, _N, _m_s); NaN where a series has no sample (after a "
                       "shorter run's end, between the samples of a coarser step)",
             "columns": "runs/<case>/<model>/<group>/<series>, loads/<group>/<series>",
             "encoding": f"byte_stream_split + zstd level {PARQUET_ZSTD_LEVEL}, lossless on the stored values"}
    return pa.table(data).replace_schema_metadata({"ccatmd": json.dumps(about)})


def _write_parquet(tmp, runs: dict, loads) -> None:
    import pyarrow.parquet as pq
    pq.write_table(full_resolution_table(runs, loads), tmp, compression="zstd", compression_level=PARQUET_ZSTD_LEVEL,
                   use_dictionary=False, use_byte_stream_split=True)


def write_full_parquet(path, runs: dict, loads=None) -> Path:
    """The full-resolution series of record_runs in a Parquet table at path (atomically); the
    module docstring says what it holds and at what precision."""
    with atomic_path(path) as tmp:
        _write_parquet(tmp, runs, loads)
    return Path(path)


def _write_recording(tmp, runs: dict, loads, markdown, blueprint, application_id, documents, view_rate_hz,
                     rotor_labels) -> None:
    rec = rr.RecordingStream(application_id)
    rec.save(str(tmp), default_blueprint=blueprint)
    try:
        if markdown:
            rr.log("report", rr.TextDocument(markdown, media_type="text/markdown"), static=True, recording=rec)
        for ent, md in (documents or {}).items():
            rr.log(ent, rr.TextDocument(md, media_type="text/markdown"), static=True, recording=rec)
        if loads is not None:
            k = view_step(float(loads.t[1] - loads.t[0]), view_rate_hz)
            for ent, x in _loads_series(loads).items():
                _send_series(rec, ent, loads.t, x, k)
        for label, by_model in runs.items():
            for model, res in by_model.items():
                k = view_step(float(res.t[1] - res.t[0]), view_rate_hz) if res.t.size > 1 else 1
                _log_result(rec, f"runs/{label}/{model}", res, k)
                if model == "multibody" and res.meta.get("frames") is not None and (
                        rotor_labels is None or label in rotor_labels):
                    log_rotor(rec, f"{ROTOR_ROOT}/{label}", res.meta["frames"])
        rec.flush()
    finally:
        rec.disconnect()     # writes the footer, and closes the file also when logging failed


def record_runs(path, runs: dict, loads=None, markdown: str | None = None, blueprint=None,
                application_id: str = "ccatmd", documents: dict | None = None,
                view_rate_hz: float = VIEW_RATE_HZ, full_parquet: bool = True, rotor_labels=None,
                parquet_apart: dict | None = None) -> None:
    """runs: {label: {model_name: SimulationResult}}; loads: optional LoadSet (generalized loads);
    documents: {entity: markdown} (e.g. the frequency comparison). A multibody result with
    meta['frames'] is also drawn in 3D under rotor/<label> (only for rotor_labels, if given).
    Series are logged at view_rate_hz; with full_parquet the full-resolution ones go to path with
    the suffix .parquet, except the runs of parquet_apart {name suffix: labels}, which go to a
    table of their own, <stem><suffix>.parquet (the against-OpenFAST cases: other cases on
    OpenFAST's output step). All files are renamed into place only once all are written: a
    failure leaves none."""
    from contextlib import ExitStack
    apart = {suffix: {lab: runs[lab] for lab in labels if lab in runs} for suffix, labels in (parquet_apart or {}).items()}
    kept = {lab for part in apart.values() for lab in part}
    with ExitStack() as stack:
        if full_parquet:
            main = {lab: r for lab, r in runs.items() if lab not in kept}
            _write_parquet(stack.enter_context(atomic_path(Path(path).with_suffix(".parquet"))), main, loads)
            for suffix, part in apart.items():
                p = Path(path)
                _write_parquet(stack.enter_context(atomic_path(p.with_name(p.stem + suffix + ".parquet"))), part, None)
        _write_recording(stack.enter_context(atomic_path(path)), runs, loads, markdown, blueprint, application_id,
                         documents, view_rate_hz, rotor_labels)


def read_scalars(path) -> dict:
    """{entity path: (sim_time [s], values)} of every scalar series in a recording (RrdReader); a
    group's series come out one by one, as <entity>/<series name> (the last word of its line's
    name: the Parquet column's name)."""
    from rerun.chunk import RrdReader
    names, rows = {}, {}
    for ch in RrdReader(str(path)).stream():
        rb = ch.to_record_batch()
        cols = rb.schema.names
        if "SeriesLines:names" in cols:
            names[ch.entity_path] = [n.split(" ")[-1] for n in rb.column("SeriesLines:names").to_pylist()[0]]
        if "Scalars:scalars" not in cols or "sim_time" not in cols:
            continue
        t = rb.column("sim_time").to_numpy()
        t_s = t.astype("timedelta64[ns]").astype(np.int64) / 1e9 if t.dtype.kind == "m" else t.astype(float) / 1e9
        v = np.array(rb.column("Scalars:scalars").to_pylist(), dtype=float)
        rows.setdefault(ch.entity_path, []).append((t_s, v.reshape(len(t_s), -1)))
    out = {}
    for ent, parts in rows.items():
        t_s = np.concatenate([p[0] for p in parts])
        v = np.concatenate([p[1] for p in parts])
        order = np.argsort(t_s, kind="stable")
        if ent in names:
            for j, n in enumerate(names[ent]):
                out[f"{ent}/{n}"] = (t_s[order], v[order, j])
        else:
            out[ent] = (t_s[order], v[order, 0])
    return out
