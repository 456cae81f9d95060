"""Rerun recordings (rerun-sdk 0.41, file format tied to the viewer): one .rrd per command.

Every run is logged on one `sim_time` timeline with send_columns (per-sample rr.log is ~50x
slower), under runs/<label>/<model>/..., at the viewing rate VIEW_RATE_HZ (every k-th sample);
the full-resolution arrays go to a Parquet file beside the recording (<name>.parquet, one
column per logged entity plus `sim_time_s`, NaN after a shorter run's end). Both are written
under a temporary name and renamed; the recording's footer is written by disconnect().
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import rerun as rr

from .output import atomic_path

__all__ = ["record_runs", "read_scalars", "SIGNALS", "validation_blueprint", "log_rotor", "ROTOR_ROOT",
           "rerun_executable", "VIEW_RATE_HZ", "view_step", "write_full_parquet", "result_series"]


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
samples per edgewise period). At 20 Hz the full validation's recording was 71 MB (32 bytes a
sample with time and row id); at 12.5 Hz it stays under 60 MB."""


ROTOR_RATE_HZ = 5.0
"""Frames per second of the 3D rotor (a turn takes 5 s at 12.1 rpm: 25 frames a turn)."""


def view_step(dt: float, rate_hz: float = VIEW_RATE_HZ) -> int:
    """Every how many samples of step dt [s] a series is logged for viewing."""
    return max(1, int(round(1.0 / (rate_hz * dt))))

SIGNALS = {
    "tip_in_plane_m": ("q1_in", "q2_in", "q3_in"),
    "tip_out_of_plane_m": ("q1_out", "q2_out", "q3_out"),
    "damper_stroke_m": ("d1", "d2", "d3", "dn_in"),
    "nacelle_m": ("qn_in", "qn_out"),
}


def result_series(base: str, res) -> dict:
    """{entity path: full-resolution array} of what a result logs (its time is res.t)."""
    out = {}
    for group, names in SIGNALS.items():
        for n in names:
            if n in res.dof_names:
                out[f"{base}/{group}/{n}"] = res.dof(n)
    for k, n in enumerate(res.actuator_names):
        out[f"{base}/actuator_force_N/{n}"] = res.u[k]
    if res.cable_tension.size and np.any(res.cable_tension):
        for i in range(res.cable_tension.shape[0]):
            out[f"{base}/cable_tension_N/blade{i + 1}"] = res.cable_tension[i]
    return out


def _log_result(rec, base: str, res, step: int) -> None:
    idx = [rr.TimeColumn("sim_time", duration=res.t[::step])]
    for ent, x in result_series(base, res).items():
        rr.send_columns(ent, indexes=idx, columns=rr.Scalars.columns(scalars=np.asarray(x)[::step]), recording=rec)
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
    strips = [bl[k, i] for k in range(n) for i in range(nb)]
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


def validation_blueprint(labels, signals=("tip_in_plane_m/q1_in", "tip_out_of_plane_m/q1_out", "damper_stroke_m/d1",
                                          "actuator_force_N/ua1", "cable_tension_N/blade1", "nacelle_m/qn_in"),
                         report_entity: str = "report", rotor_label: str | None = None, runs: dict | None = None):
    """3D rotor, per-signal time series with both models overlaid (one tab per case), and the
    verdict table. With runs, a case's tab shows only the signals its results have."""
    import rerun.blueprint as rrb

    def has(lab, sig):
        if runs is None or lab not in runs:
            return True
        name = sig.split("/")[-1]
        for r in runs[lab].values():
            if name in r.dof_names or name in r.actuator_names or (
                    name.startswith("blade") and r.cable_tension.size and np.any(r.cable_tension)):
                return True
        return False
    tabs = []
    for lab in labels:
        views = [rrb.TimeSeriesView(name=f"{lab}: {sig.split('/')[-1]}",
                                    contents=[f"runs/{lab}/{m}/{sig}" for m in
                                              ((runs[lab].keys()) if runs and lab in runs else ("reduced", "multibody"))])
                 for sig in signals if has(lab, sig)]
        tabs.append(rrb.Grid(*views, name=lab))
    left = [rrb.Spatial3DView(name="multibody rotor", origin=f"{ROTOR_ROOT}/{rotor_label or labels[-1]}")] if labels else []
    left.append(rrb.TextDocumentView(name="verdict", origin=report_entity))
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*left), rrb.Tabs(*tabs) if tabs else rrb.Vertical(),
                                        column_shares=[2, 3]), collapse_panels=True)


def _loads_series(loads) -> dict:
    out = {f"loads/generalized_N/{n}": loads.generalized[n] for n in ("q1_in", "q1_out", "qn_in", "qn_out")}
    out["loads/hub_wind_m_s"] = loads.hub_wind
    return out


def write_full_parquet(path, runs: dict, loads=None) -> Path:
    """The full-resolution series of record_runs in a Parquet table at path (atomically)."""
    import pandas as pd
    cols, t_max = {}, np.zeros(0)
    for label, by_model in runs.items():
        for model, res in by_model.items():
            if res.t.size > t_max.size:
                t_max = res.t
            cols.update({e: (res.t, x) for e, x in result_series(f"runs/{label}/{model}", res).items()})
    if loads is not None:
        if loads.t.size > t_max.size:
            t_max = loads.t
        cols.update({e: (loads.t, x) for e, x in _loads_series(loads).items()})
    data = {"sim_time_s": np.asarray(t_max, dtype=float)}
    for e, (t, x) in cols.items():
        col = np.full(t_max.size, np.nan)
        col[:len(x)] = x
        data[e] = col
    with atomic_path(path) as tmp:
        pd.DataFrame(data).to_parquet(tmp, index=False)
    return Path(path)


def record_runs(path, runs: dict, loads=None, markdown: str | None = None, blueprint=None,
                application_id: str = "ccatmd", documents: dict | None = None,
                view_rate_hz: float = VIEW_RATE_HZ, full_parquet: bool = True) -> None:
    """runs: {label: {model_name: SimulationResult}}; loads: optional LoadSet (generalized loads);
    documents: {entity: markdown} (e.g. the frequency comparison). A multibody result with
    meta['frames'] is also drawn in 3D under rotor/<label>. Series are logged at view_rate_hz;
    with full_parquet the full-resolution ones go to path with the suffix .parquet."""
    if full_parquet:
        write_full_parquet(Path(path).with_suffix(".parquet"), runs, loads)
    rec = rr.RecordingStream(application_id)
    with atomic_path(path) as tmp:
        rec.save(str(tmp), default_blueprint=blueprint)
        if markdown:
            rr.log("report", rr.TextDocument(markdown, media_type="text/markdown"), static=True, recording=rec)
        for ent, md in (documents or {}).items():
            rr.log(ent, rr.TextDocument(md, media_type="text/markdown"), static=True, recording=rec)
        if loads is not None:
            k = view_step(float(loads.t[1] - loads.t[0]), view_rate_hz)
            idx = [rr.TimeColumn("sim_time", duration=loads.t[::k])]
            for ent, x in _loads_series(loads).items():
                rr.send_columns(ent, indexes=idx, columns=rr.Scalars.columns(scalars=np.asarray(x)[::k]), recording=rec)
        for label, by_model in runs.items():
            for model, res in by_model.items():
                k = view_step(float(res.t[1] - res.t[0]), view_rate_hz) if res.t.size > 1 else 1
                _log_result(rec, f"runs/{label}/{model}", res, k)
                if model == "multibody" and res.meta.get("frames") is not None:
                    log_rotor(rec, f"{ROTOR_ROOT}/{label}", res.meta["frames"])
        rec.flush()
        rec.disconnect()


def read_scalars(path) -> dict:
    """{entity path: (sim_time [s], values)} of every scalar series in a recording (RrdReader)."""
    from rerun.chunk import RrdReader
    out = {}
    for ch in RrdReader(str(path)).stream():
        rb = ch.to_record_batch()
        names = rb.schema.names
        if "Scalars:scalars" not in names or "sim_time" not in names:
            continue
        t = rb.column("sim_time").to_numpy()
        v = np.array([x[0] for x in rb.column("Scalars:scalars").to_pylist()])
        t_s = t.astype("timedelta64[ns]").astype(np.int64) / 1e9 if t.dtype.kind == "m" else t.astype(float) / 1e9
        key = ch.entity_path
        if key in out:
            t0, v0 = out[key]
            t_s, v = np.concatenate([t0, t_s]), np.concatenate([v0, v])
        order = np.argsort(t_s, kind="stable")
        out[key] = (t_s[order], v[order])
    return out
