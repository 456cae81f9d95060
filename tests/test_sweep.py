"""Sweeps on Dask: resumable after a kill, through an external scheduler, fatigue DELs."""
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from turbine.fatigue import damage_equivalent_load
from validation.sweep import parse_params, sweep_cases

CCATMD = [sys.executable, "-m", "validation.cli"]


def test_del_of_a_sinusoid_is_its_range():
    # one full cycle of range 2A per period: DEL^m = f T (2A)^m / (1 Hz T)
    t = np.arange(0, 600, 0.01)
    x = 3.0 * np.sin(2 * np.pi * 0.5 * t)
    assert damage_equivalent_load(x, 600.0) == pytest.approx((0.5 * 6.0**10) ** 0.1, rel=1e-3)


def test_cases_are_the_cartesian_product_plus_baselines():
    specs = sweep_cases(parse_params(["tension=0,100e3", "wind=12,18"]), 3, ["reduced"], {"options": {"duration_s": 10}})
    controlled = [s for s in specs if not s.get("baseline")]
    assert len(controlled) == 2 * 2 * 3
    assert len([s for s in specs if s.get("baseline")]) == 2 * 3     # one per wind and seed
    assert len({s["key"] for s in specs}) == len(specs)


def test_the_baseline_of_a_case_runs_on_the_same_loads():
    # the uncontrolled run a reduction is taken against: the same wind, shear and time step
    base = {"options": {"duration_s": 10, "shear_exponent": 0.1, "dt_s": 0.005, "cable": "consistent"}}
    specs = sweep_cases(parse_params(["tension=1e5"]), 1, ["reduced"], base)
    b = next(s for s in specs if s.get("baseline"))
    assert b["options"]["device"] == "none"
    assert b["options"]["shear_exponent"] == 0.1 and b["options"]["dt_s"] == 0.005 and b["options"]["duration_s"] == 10


def _cases(out):
    return {p.name for p in (out / "cases").glob("*.json")} if (out / "cases").is_dir() else set()


def test_a_killed_sweep_recomputes_only_the_missing_cases(tmp_path):
    out = tmp_path / "sw"
    args = ["sweep", "--param", "tension=0,100e3,200e3", "--seeds", "2", "--duration", "10",
            "--workers", "1", "--out", str(out), "--json"]
    p = subprocess.Popen(CCATMD + args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, start_new_session=True)
    t0 = time.time()
    while len(_cases(out)) < 3 and time.time() - t0 < 240 and p.poll() is None:
        time.sleep(0.2)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    before = _cases(out)
    assert 0 < len(before) < 8, "the sweep should have been killed half-way"
    assert not list((out / "cases").glob(".*")), "no half-written case files"
    r = subprocess.run(CCATMD + args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    d = json.loads(r.stdout)
    assert d["runs"] == 8 and d["reused"] == len(before) and d["computed"] == 8 - len(before)
    assert len(_cases(out)) == 8


def _free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def test_sweep_through_an_external_dask_scheduler(tmp_path):
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    sched = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                              "--port", str(port), "--dashboard-address", ":0"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    worker = None
    try:
        time.sleep(3)
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", addr, "--nworkers", "1",
                                   "--nthreads", "1", "--host", "127.0.0.1", "--dashboard-address", ":0"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        out = tmp_path / "ext"
        r = subprocess.run(CCATMD + ["sweep", "--param", "tension=100e3,200e3", "--seeds", "1", "--duration", "10",
                                     "--scheduler", addr, "--out", str(out), "--json"],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        d = json.loads(r.stdout)
        assert d["runs"] == 3 and d["computed"] == 3 and d["failed"] == 0
        import pandas as pd
        df = pd.read_parquet(out / "sweep.parquet")
        assert len(df) == 3 and set(df["model"]) == {"reduced"} and df["root_edge_del_nm"].gt(0).all()
    finally:
        for proc in (worker, sched):
            if proc is not None:
                os.killpg(proc.pid, signal.SIGTERM)
                proc.wait(timeout=30)
