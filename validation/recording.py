"""Rerun recordings (rerun-sdk 0.41, file format tied to the viewer): one .rrd per command.

Every run is logged on one `sim_time` timeline with send_columns (per-sample rr.log is ~50x
slower), under runs/<label>/<model>/...; the file is written under a temporary name, its
footer written by disconnect(), then renamed.
"""
from __future__ import annotations

import json

import numpy as np
import rerun as rr

from .output import atomic_path

__all__ = ["record_runs", "read_scalars", "SIGNALS", "validation_blueprint", "log_rotor", "ROTOR_ROOT",
           "rerun_executable"]


def rerun_executable() -> str | None:
    """The `rerun` CLI that came with rerun-sdk: on PATH, or beside this interpreter (a venv
    used without activating it)."""
    import shutil
    import sys
    from pathlib import Path
    exe = shutil.which("rerun")
    if exe is None:
        cand = Path(sys.executable).parent / "rerun"
        exe = str(cand) if cand.is_file() else None
    return exe

ROTOR_ROOT = "rotor"

SIGNALS = {
    "tip_in_plane_m": ("q1_in", "q2_in", "q3_in"),
    "tip_out_of_plane_m": ("q1_out", "q2_out", "q3_out"),
    "damper_stroke_m": ("d1", "d2", "d3", "dn_in"),
    "nacelle_m": ("qn_in", "qn_out"),
}


def _log_result(rec, base: str, res) -> None:
    idx = [rr.TimeColumn("sim_time", duration=res.t)]
    for group, names in SIGNALS.items():
        for n in names:
            if n in res.dof_names:
                rr.send_columns(f"{base}/{group}/{n}", indexes=idx,
                                columns=rr.Scalars.columns(scalars=res.dof(n)), recording=rec)
    for k, n in enumerate(res.actuator_names):
        rr.send_columns(f"{base}/actuator_force_N/{n}", indexes=idx,
                        columns=rr.Scalars.columns(scalars=res.u[k]), recording=rec)
    if res.cable_tension.size and np.any(res.cable_tension):
        for i in range(res.cable_tension.shape[0]):
            rr.send_columns(f"{base}/cable_tension_N/blade{i + 1}", indexes=idx,
                            columns=rr.Scalars.columns(scalars=res.cable_tension[i]), recording=rec)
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
    idx = [rr.TimeColumn("sim_time", duration=t)]
    bl = np.asarray(frames["blades"])
    n, nb, nn, _ = bl.shape
    strips = [bl[k, i] for k in range(n) for i in range(nb)]
    rr.send_columns(f"{base}/blades", indexes=idx,
                    columns=rr.LineStrips3D.columns(strips=strips).partition([nb] * n), recording=rec)
    rr.log(f"{base}/blades", rr.LineStrips3D.from_fields(radii=0.6, colors=[200, 200, 210]), static=True,
           recording=rec)
    dm = frames.get("dampers")
    if dm is not None:
        dm = np.asarray(dm)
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


def record_runs(path, runs: dict, loads=None, markdown: str | None = None, blueprint=None,
                application_id: str = "ccatmd", documents: dict | None = None) -> None:
    """runs: {label: {model_name: SimulationResult}}; loads: optional LoadSet (generalized loads);
    documents: {entity: markdown} (e.g. the frequency comparison). A multibody result with
    meta['frames'] is also drawn in 3D under rotor/<label>."""
    rec = rr.RecordingStream(application_id)
    with atomic_path(path) as tmp:
        rec.save(str(tmp), default_blueprint=blueprint)
        if markdown:
            rr.log("report", rr.TextDocument(markdown, media_type="text/markdown"), static=True, recording=rec)
        for ent, md in (documents or {}).items():
            rr.log(ent, rr.TextDocument(md, media_type="text/markdown"), static=True, recording=rec)
        if loads is not None:
            idx = [rr.TimeColumn("sim_time", duration=loads.t)]
            for name in ("q1_in", "q1_out", "qn_in", "qn_out"):
                rr.send_columns(f"loads/generalized_N/{name}", indexes=idx,
                                columns=rr.Scalars.columns(scalars=loads.generalized[name]), recording=rec)
            rr.send_columns("loads/hub_wind_m_s", indexes=idx,
                            columns=rr.Scalars.columns(scalars=loads.hub_wind), recording=rec)
        for label, by_model in runs.items():
            for model, res in by_model.items():
                _log_result(rec, f"runs/{label}/{model}", res)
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
