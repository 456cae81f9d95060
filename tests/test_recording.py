"""The files a user keeps (<name>.parquet, <name>.rrd) read back against the in-memory arrays:
every series at the precision the module states, the recording's entities and values (Rerun
strict mode), and no file at all when writing fails."""
import inspect
import json
import re
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import rerun as rr
from rerun.chunk import RrdReader

import validation.recording as recording
from turbine.result import ACTUATOR_NAMES, DOF_NAMES, UNCONTROLLED_DOF_NAMES, SimulationResult
from validation.recording import (ROTOR_NODE_STEP, read_scalars, record_runs, result_series, view_samples,
                                  view_step, write_full_parquet)

DT = 0.01
FLOAT32_REL = 2.0 ** -24       # round to nearest: half an ulp of float32's 24-bit significand


def _result(rng, model, n, devices=True, passive=False, cable="steel", frames=False):
    """A result with the shapes both models return: random walks around offsets of 1e-3..1e5."""
    t = np.arange(n) * DT
    names = DOF_NAMES if devices else UNCONTROLLED_DOF_NAMES
    q = np.cumsum(rng.normal(size=(len(names), n)), axis=1) * 1e-2 + rng.uniform(-5, 5, (len(names), 1))
    q[0] *= 1e-3                                                  # a small series: relative precision holds there too
    u = np.zeros((4, n)) if passive else rng.normal(size=(4, n)) * 3e4
    if not devices:
        u = np.zeros((0, n))
    ten = {"steel": 2e5 + np.cumsum(rng.normal(size=(3, n)), axis=1) * 50.0,
           "constant": np.full((3, n), 2e5), None: np.zeros((3, n))}[cable]
    meta = {"seed": 1}
    if frames:
        nf = (n - 1) // 10 + 1                                   # 10 Hz frames, as the multibody model stores
        bl = rng.normal(size=(nf, 3, 25, 3)) + np.linspace(0, 61.4, 25)[None, None, :, None]
        meta["frames"] = {"t": np.arange(nf) * 0.1, "blades": bl, "dampers": bl[:, :, 20] + 0.5,
                          "has_cables": cable is not None}
    return SimulationResult(model, t, q, np.zeros_like(q), names, u, ACTUATOR_NAMES if devices else (),
                            np.zeros((3, n)), ten, params={"device": "x"}, meta=meta)


@pytest.fixture(scope="module")
def runs_and_loads():
    rng = np.random.default_rng(20261217)
    n = 1201                                                       # 12 s at 0.01 s
    runs = {"none": {"multibody": _result(rng, "multibody", n, devices=False, cable=None, frames=True),
                     "reduced": _result(rng, "reduced", 1001, devices=False, cable=None)},   # stopped early
            "tmd": {"multibody": _result(rng, "multibody", n, passive=True, cable=None)},
            "ccatmd200": {"multibody": _result(rng, "multibody", n, frames=True),
                          "reduced": _result(rng, "reduced", n, cable="constant")}}
    t = np.arange(n) * DT
    loads = SimpleNamespace(t=t, hub_wind=12 + rng.normal(size=n),
                            generalized={k: rng.normal(size=n) * 1e5 for k in ("q1_in", "q1_out", "qn_in", "qn_out")})
    return runs, loads


def _all_series(runs, loads):
    out = {}
    for label, by_model in runs.items():
        for model, res in by_model.items():
            out.update({e: (res.t, x) for e, x in result_series(f"runs/{label}/{model}", res).items()})
    out.update({f"loads/generalized_N/{k}": (loads.t, loads.generalized[k]) for k in ("q1_in", "q1_out", "qn_in", "qn_out")})
    out["loads/hub_wind_m_s"] = (loads.t, loads.hub_wind)
    return out


@pytest.fixture
def strict():
    was = rr.strict_mode()
    rr.set_strict_mode(True)
    yield
    rr.set_strict_mode(was)


def test_parquet_holds_every_series_to_float32_precision(runs_and_loads, tmp_path):
    runs, loads = runs_and_loads
    path = write_full_parquet(tmp_path / "v.parquet", runs, loads)
    df = pd.read_parquet(path)
    series = _all_series(runs, loads)
    assert set(df.columns) == {"sim_time_s"} | set(series)
    t = runs["none"]["multibody"].t
    assert df["sim_time_s"].dtype == np.float64 and np.array_equal(df["sim_time_s"].to_numpy(), t)
    for e, (_, x) in series.items():
        col = df[e].to_numpy()
        assert col.dtype == np.float32, e
        n = len(x)
        np.testing.assert_array_equal(col[:n], np.asarray(x).astype(np.float32), err_msg=e)
        assert np.all(np.abs(col[:n] - x) <= FLOAT32_REL * np.abs(x)), e     # the stated precision
        assert np.all(np.isnan(col[n:])), e                                   # NaN after a shorter run's end
    assert np.all(np.isnan(df["runs/none/reduced/tip_in_plane_m/q1_in"].to_numpy()[1001:]))
    # pyarrow: the file says what it holds; byte_stream_split + zstd on every column
    f = pq.ParquetFile(path)
    about = json.loads(f.schema_arrow.metadata[b"ccatmd"])
    assert "float32" in about["series"] and "float64" in about["sim_time_s"]
    rg = f.metadata.row_group(0)
    for i in range(rg.num_columns):
        c = rg.column(i)
        assert c.compression == "ZSTD" and "BYTE_STREAM_SPLIT" in c.encodings, c.path_in_schema


def _held(t_logged, x_logged, t_query):
    """The latest-at value at each query time (what the viewer shows when scrubbing)."""
    i = np.searchsorted(t_logged, t_query + 1e-9, side="right") - 1
    return x_logged[i]


def test_recording_holds_the_entities_and_values(runs_and_loads, tmp_path, strict):
    runs, loads = runs_and_loads
    path = tmp_path / "v.rrd"
    record_runs(path, runs, loads=loads, markdown="# checks", documents={"frequencies": "# f"})
    k = view_step(DT)
    assert k == 8                                                   # 12.5 Hz at 0.01 s
    sc = read_scalars(path)
    series = _all_series(runs, loads)
    assert set(sc) == {"/" + e for e in series}
    for e, (t, x) in series.items():
        tl, xl = sc["/" + e]
        want = np.asarray(x)[::k].astype(np.float32)
        np.testing.assert_array_equal(_held(tl, xl, t[::k]), want, err_msg=e)
        if np.ptp(x) > 0:
            np.testing.assert_allclose(tl, t[::k], atol=1e-9, err_msg=e)     # every k-th sample, none left out
        else:
            np.testing.assert_allclose(tl, t[::k][[0, -1]], atol=1e-9, err_msg=e)   # a constant: its two ends
    # the passive TMD's zero forces and the reduced model's constant tension are such constants
    assert sc["/runs/tmd/multibody/actuator_force_N/ua1"][1].tolist() == [0.0, 0.0]
    assert sc["/runs/ccatmd200/reduced/cable_tension_N/blade2"][1].tolist() == [2e5, 2e5]
    entities = {ch.entity_path for ch in RrdReader(str(path)).stream()}
    for e in ("/report", "/frequencies", "/runs/none/reduced/params", "/rotor/none/blades", "/rotor/ccatmd200/blades",
              "/rotor/ccatmd200/dampers", "/rotor/ccatmd200/cables"):
        assert e in entities, e
    assert "/rotor/none/cables" not in entities and "/rotor/tmd/blades" not in entities   # no frames, no rotor


def test_rotor_blades_go_through_every_few_nodes_and_the_tip(runs_and_loads, tmp_path, strict):
    runs, _ = runs_and_loads
    path = tmp_path / "v.rrd"
    record_runs(path, {"ccatmd200": runs["ccatmd200"]}, full_parquet=False)
    fr = runs["ccatmd200"]["multibody"].meta["frames"]
    step = view_step(0.1, recording.ROTOR_RATE_HZ)
    nodes = list(range(0, 25, ROTOR_NODE_STEP))
    assert nodes[-1] == 24                       # the tip is always kept
    rows = []
    for ch in RrdReader(str(path)).stream():
        if ch.entity_path == "/rotor/ccatmd200/blades":
            rb = ch.to_record_batch()
            if "sim_time" in rb.schema.names:
                rows += rb.column("LineStrips3D:strips").to_pylist()
    blades = np.asarray(fr["blades"], dtype=np.float32)[::step]
    assert len(rows) == blades.shape[0]
    for j in (0, len(rows) // 2, len(rows) - 1):
        np.testing.assert_array_equal(np.asarray(rows[j], dtype=np.float32), blades[j][:, nodes])


def test_a_failed_write_leaves_no_file(runs_and_loads, tmp_path, monkeypatch):
    runs, loads = runs_and_loads
    (tmp_path / "v.rrd").write_bytes(b"an older recording")
    calls = []

    def failing(*a, **kw):
        calls.append(1)
        if len(calls) == 20:
            raise RuntimeError("disk full")
        return real(*a, **kw)
    real = recording._send_series
    monkeypatch.setattr(recording, "_send_series", failing)
    with pytest.raises(RuntimeError, match="disk full"):
        record_runs(tmp_path / "v.rrd", runs, loads=loads)
    # the recording failed half-way: the older file is untouched, no parquet, no temporary files
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.rrd"]
    assert (tmp_path / "v.rrd").read_bytes() == b"an older recording"
    monkeypatch.undo()

    def partial(table, where, **kw):
        with open(where, "wb") as f:
            f.write(b"PAR1 half a table")
        raise OSError("disk full")
    monkeypatch.setattr(pq, "write_table", partial)
    with pytest.raises(OSError):
        write_full_parquet(tmp_path / "w.parquet", runs, loads)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.rrd"]


def test_view_samples_leave_out_only_the_inside_of_equal_stretches():
    t = np.arange(12) * 0.1
    x = np.array([0, 0, 0, 1, 2, 2, 2, 2, 3, np.nan, np.nan, 4.0])
    tv, xv = view_samples(t, x, 1)
    np.testing.assert_array_equal(tv, t[[0, 2, 3, 4, 7, 8, 9, 10, 11]])
    np.testing.assert_array_equal(_held(tv, xv, t), x.astype(np.float32))    # NaN compares equal here
    tv, xv = view_samples(t, np.full(12, 7.0), 3)
    assert tv.tolist() == [t[0], t[9]] and xv.tolist() == [7.0, 7.0]
    assert view_samples(t[:2], x[:2], 1)[1].size == 2


def test_check_table_renders_the_tolerance_source_as_given():
    from validation import report
    row = {"name": "a.b", "value": 1.0, "reference": 1.01, "tolerance": 0.05, "passed": True, "kind": "rel",
           "unit": "Hz", "note": "", "source": "the paper's Table 1 | NREL\nTable 9-1"}
    table = report.check_table([row, dict(row, name="c.d", source="")])
    lines = table.splitlines()
    assert "| the paper's Table 1 \\| NREL Table 9-1 |" in lines[2]
    assert all(len(re.split(r"(?<!\\)\|", line)) == 9 for line in lines)   # 7 cells whatever the strings hold
    assert "| - | - |" in lines[3]                                               # empty source and note
    assert "issue" not in inspect.getsource(report).lower()                      # no wording of its own


def test_a_coarser_series_fills_every_kth_row_of_the_shared_axis(tmp_path):
    """OpenFAST's 0.02 s outputs beside the models' 0.01 s: on the same times, NaN between."""
    rng = np.random.default_rng(5)
    fine, coarse = _result(rng, "reduced", 201, devices=False, cable=None), _result(rng, "openfast", 101, devices=False,
                                                                                   cable=None)
    coarse = SimulationResult("openfast", np.arange(101) * 0.02, coarse.q, coarse.qd, coarse.dof_names, coarse.u,
                              coarse.actuator_names, coarse.cable_force, coarse.cable_tension, params={}, meta={})
    df = pd.read_parquet(write_full_parquet(tmp_path / "c.parquet", {"c": {"reduced": fine, "openfast": coarse}}))
    np.testing.assert_array_equal(df["sim_time_s"].to_numpy(), fine.t)
    col = df["runs/c/openfast/tip_in_plane_m/q1_in"].to_numpy()
    np.testing.assert_array_equal(col[::2], coarse.dof("q1_in").astype(np.float32))
    assert np.all(np.isnan(col[1::2]))
    sc = read_scalars(_recorded(tmp_path, {"c": {"reduced": fine, "openfast": coarse}}))
    t, x = sc["/runs/c/openfast/tip_in_plane_m/q1_in"]
    np.testing.assert_allclose(t, coarse.t[::view_step(0.02)], atol=1e-9)     # 12.5 Hz from 0.02 s: every 4th


def _recorded(tmp_path, runs):
    path = tmp_path / "c.rrd"
    record_runs(path, runs, full_parquet=False)
    return path


def test_a_groups_series_share_an_entity_and_blade_1_shows(runs_and_loads, tmp_path, strict):
    runs, _ = runs_and_loads
    path = _recorded(tmp_path, {"ccatmd200": runs["ccatmd200"]})
    lines = {}
    for ch in RrdReader(str(path)).stream():
        rb = ch.to_record_batch()
        if "SeriesLines:names" in rb.schema.names:
            lines[ch.entity_path] = (rb.column("SeriesLines:names").to_pylist()[0],
                                     rb.column("SeriesLines:visible_series").to_pylist()[0])
    names, visible = lines["/runs/ccatmd200/multibody/tip_in_plane_m"]
    assert names == ["multibody q1_in", "multibody q2_in", "multibody q3_in"] and visible == [True, False, False]
    assert lines["/runs/ccatmd200/reduced/damper_stroke_m"][0][-1] == "reduced dn_in"
