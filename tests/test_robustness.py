"""Robustness: bad input (CLI and API), faults, determinism, atomic outputs, properties, security."""
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reduced_model import matrices as mx
from reduced_model.model import simulate, system_for
from turbine.case import Case, GeneralizedLoads
from turbine.devices import BladeDamper, make_devices
from turbine.errors import ModelInputError
from validation.cli import main

ROOT = Path(__file__).resolve().parents[1]

# (argv, a string the one-line message must contain). Every one: exit 2, nothing written.
BAD_CLI = [
    (["simulate", "--rpm", "-1"], "--rpm"),
    (["simulate", "--rpm", "25"], "--rpm"),
    (["simulate", "--wind", "0"], "wind"),
    (["simulate", "--wind", "30"], "cut-out"),
    (["simulate", "--ti", "1.5"], "ti"),
    (["simulate", "--ti", "-0.1"], "ti"),
    (["simulate", "--duration", "0"], "duration"),
    (["simulate", "--duration", "-5"], "duration"),
    (["simulate", "--tension", "-1"], "--tension"),
    (["simulate", "--device", "ccatmd", "--tension", "0"], "--tension"),
    (["simulate", "--mass-ratio", "0.25"], "--mass-ratio"),
    (["simulate", "--mass-ratio", "0"], "--mass-ratio"),
    (["simulate", "--location", "1.2"], "location"),
    (["simulate", "--location", "0"], "location"),
    (["simulate", "--stroke-limit", "4"], "chord"),
    (["simulate", "--stroke-limit", "0"], "--stroke-limit"),
    (["simulate", "--force-limit", "0"], "--force-limit"),
    (["simulate", "--dt", "0.1", "--duration", "10"], "--dt"),
    (["simulate", "--device", "tmd", "--tmd-frequency", "1P", "--duration", "10"], "--allow-unstable"),
    (["simulate", "--tmd-frequency", "fast"], "--tmd-frequency"),
    (["simulate", "--device", "bogus"], "device"),
    (["simulate", "--model", "bogus"], "model"),
    (["simulate", "--pitch", "100"], "pitch"),
    (["simulate", "--shear", "1.5"], "--shear"),
    (["simulate", "--reduced-cable", "rope"], "--reduced-cable"),
    (["simulate", "--tuning", "den_hartog"], "--tuning"),            # the CLI spells choices with hyphens
    (["simulate", "--turbine", "/nonexistent/deck.dat"], "/nonexistent"),
    (["simulate", "--rrd", "/nonexistent/dir/run.rrd", "--duration", "10"], "/nonexistent/dir"),
    (["simulate", "--cable", "paper"], "--cable"),                   # the reduced cable is --reduced-cable
    (["simulate", "--dur", "10"], "--dur"),                          # options are spelt out in full
    (["frequencies", "--rpm", "30"], "--rpm"),
    (["frequencies", "--rpm", "-1"], "[0, 20]"),
    (["frequencies", "--model", "nonsense"], "--model"),
    (["frequencies", "--multibody-cable", "steel"], "--multibody-cable"),   # no devices, no cable
    (["loads", "--wind", "-3", "--duration", "10"], "wind"),
    (["loads", "--wind", "0", "--duration", "10"], "wind"),
    (["loads", "--wind", "30", "--duration", "10"], "cut-out"),
    (["loads", "--wind", "12", "--ti", "1.5", "--duration", "10"], "ti"),
    (["loads", "--wind", "12", "--duration", "0"], "duration"),
    (["loads", "--wind", "12", "--shear", "-0.1", "--duration", "10"], "--shear"),
    (["sweep", "--param", "tension=-5"], "tension"),
    (["sweep", "--param", "colour=red"], "colour"),
    (["sweep", "--param", "tension=1e5", "--seeds", "1", "--duration", "10", "--scheduler", "nonsense://x"], "--scheduler"),
    (["sweep", "--param", "tension=1e5", "--model", "both"], "--model"),
    (["sweep", "--param", "tension=1e5", "--shear", "2"], "--shear"),
    (["sweep", "--param", "tension=1e5", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
    (["sweep", "--param", "tension=1e5", "--beamdyn", "none"], "--beamdyn"),
    (["paper", "--seeds", "0", "--out", "p"], "--seeds"),
    (["paper", "--pitch", "steep", "--out", "p"], "--pitch"),
    (["paper", "--shear", "2", "--out", "p"], "--shear"),
    (["paper", "--rpm", "10", "--out", "p"], "--rpm"),                 # the paper's cases are at 12.1 rpm
    (["validate", "--duration", "-5", "--out", "v"], "--duration"),
    (["validate", "--shear", "2", "--out", "v"], "--shear"),
    (["validate", "--scheduler", "nonsense://x", "--out", "v"], "--scheduler"),   # refused before anything is made
    (["paper", "--scheduler", "nonsense://x", "--out", "p"], "--scheduler"),
    (["validate", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1", "--out", "v"], "--scheduler"),
    (["bem", "--wind", "-1"], "wind"),
    (["bem", "--wind", "10", "--shear", "1.5"], "--shear"),
    (["bem", "--wind", "10", "--shear", "0.2", "--sectors", "1"], "--sectors"),
    (["bem", "--wind", "10", "--pitch", "95"], "--pitch"),
    (["bem", "--wind", "10", "--mode-shapes", "paper"], "--mode-shapes"),   # the BEM has no structural blade
    (["bem", "--wind", "10", "--beamdyn", "none"], "--beamdyn"),
    (["matrices", "--time", "-1"], "--time"),
    (["matrices", "--device", "laser"], "--device"),
    (["matrices", "--reduced-cable", "rope"], "--reduced-cable"),
    (["stability", "--weights", "paper"], "--weights"),               # a linear analysis: the paper's weights
    (["stability", "--stroke-limit", "1"], "--stroke-limit"),
    (["simulate", "--seed", "-1"], "--seed"),
    (["loads", "--wind", "12", "--seed", "-1", "--duration", "10"], "--seed"),
    (["validate", "--quick", "--out", "/proc/x"], "/proc/x"),
    (["simulate", "--model", "multibody", "--multibody-elements", "0"], "--multibody-elements"),
    (["simulate", "--model", "multibody", "--multibody-elements", "1"], "--multibody-elements"),
    (["simulate", "--model", "multibody", "--multibody-elements", "100000"], "--multibody-elements"),
    (["simulate", "--model", "multibody", "--multibody-cable", "constant_tension"], "--multibody-cable"),
    (["simulate", "--model", "multibody", "--multibody-sections", "beam"], "--multibody-sections"),
    (["validate", "--workers", "0", "--out", "v"], "--workers"),
    (["paper", "--seeds", "2", "--multibody-seeds", "3", "--out", "p"], "--multibody-seeds"),
    (["simulate", "--model", "multibody", "--multibody-blade", "xyz"], "--multibody-blade"),
    # validate and paper run the geometrically exact blade as the multibody reference
    (["validate", "--quick", "--multibody-blade", "ffrf", "--out", "v"], "--multibody-blade"),
    (["paper", "--seeds", "1", "--multibody-blade", "ffrf", "--out", "p"], "--multibody-blade"),
    (["simulate", "--model", "multibody", "--multibody-blade", "ffrf", "--aero", "two-way", "--duration", "10"], "two-way"),
    (["simulate", "--device", "atmd", "--lqr-reference", "orbit"], "--lqr-reference"),
    (["simulate", "--device", "atmd", "--lqr-reference", "periodic", "--rpm", "0", "--duration", "10"], "--rpm"),
]


@pytest.mark.parametrize("argv,needle", BAD_CLI, ids=[" ".join(a) for a, _ in BAD_CLI])
def test_bad_cli_input_exits_2_names_the_field_and_writes_nothing(argv, needle, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err
    assert len(err.splitlines()) == 1, err
    assert not any(tmp_path.rglob("*")), f"files written: {list(tmp_path.rglob('*'))}"


def test_existing_output_folder_is_refused_without_overwrite(tmp_path, capsys):
    out = tmp_path / "val"
    out.mkdir()
    (out / "report.md").write_text("old")
    assert main(["validate", "--out", str(out)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (out / "report.md").read_text() == "old"


def test_json_output_stays_one_object_when_a_library_prints(monkeypatch, capsys):
    """With --json, stdout is the JSON object alone: what a library prints on the way (Exudyn's
    solver warnings on a large multibody system) goes to stderr."""
    import json

    from validation.cli import bem

    def noisy(args):
        print("Python WARNING: a library talking")
        return 0, {"ok": 1}
    monkeypatch.setattr(bem, "run", noisy)
    assert main(["bem", "--wind", "12", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out) == {"ok": 1}
    assert "a library talking" in captured.err


def test_truncated_bts_exits_2(tmp_path, capsys):
    f = tmp_path / "wind.bts"
    f.write_bytes(b"\x07\x00" + b"\x00" * 50)
    assert main(["simulate", "--bts", str(f), "--duration", "10"]) == 2
    assert "bts" in capsys.readouterr().err.lower()


@pytest.mark.parametrize("kw,needle", [
    (dict(mass_kg=0.0), "mass_kg"), (dict(mass_kg=-5.0), "mass_kg"), (dict(stiffness_n_m=-1.0), "stiffness_n_m"),
    (dict(damping_n_s_m=-1.0), "damping_n_s_m"), (dict(cable_tension_n=-1.0), "cable_tension_n"),
    (dict(location_m=70.0), "location_m"), (dict(stroke_limit_m=0.0), "stroke_limit_m")])
def test_bad_device_data_through_the_api(nrel, kw, needle):
    base = dict(location_m=46.0, mass_kg=528.0, stiffness_n_m=2.35e4, damping_n_s_m=863.0)
    with pytest.raises(ModelInputError, match=needle):
        BladeDamper(**{**base, **kw}).validate(nrel.blade_length_m)


@pytest.mark.parametrize("kw,needle", [(dict(rpm=-1.0), "rpm"), (dict(duration_s=-1.0), "duration"),
                                       (dict(dt_s=0.5), "dt"), (dict(cable_model="rope"), "cable")])
def test_bad_case_through_the_api(nrel, kw, needle):
    with pytest.raises(ModelInputError, match=needle):
        Case(nrel, make_devices("tmd", nrel), **kw)


def test_same_inputs_give_bit_identical_results_in_both_models(nrel):
    from multibody_model import MultibodyOptions
    from multibody_model import simulate as mb_sim
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(nrel, RunOptions(device="ccatmd", tension_n=200e3, duration_s=3.0, seed=5))
    case2, _, _ = build_case(nrel, RunOptions(device="ccatmd", tension_n=200e3, duration_s=3.0, seed=5))
    a, b = simulate(case), simulate(case2)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.u, b.u)
    o = MultibodyOptions(spin_up_s=2.0, settle_s=2.0)
    c, d = mb_sim(case, o), mb_sim(case2, o)
    assert np.array_equal(c.q, d.q) and np.array_equal(c.cable_tension, d.cable_tension)
    for r in (a, c):
        assert r.meta["version"] and r.meta["inputs_hash"] == case.inputs_hash() and r.meta["seed"] == 5


def test_sigterm_mid_run_leaves_no_half_file(tmp_path):
    # a run killed at any moment leaves either nothing or a complete recording, never a temp file
    from validation.recording import rerun_executable
    exe = rerun_executable()
    for delay in (1.0, 3.0, 5.0, 7.0):       # importing, making the loads, running, recording
        out = tmp_path / f"run{delay:g}.rrd"
        p = subprocess.Popen([sys.executable, "-m", "validation.cli", "simulate", "--duration", "600",
                              "--device", "ccatmd", "--rrd", str(out)],
                             cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(delay)
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=60)
        leftovers = [f for f in tmp_path.iterdir() if f.name.startswith(".")]
        assert not leftovers, leftovers
        if out.exists():
            assert subprocess.run([exe, "rrd", "verify", str(out)], capture_output=True).returncode == 0


# --- properties ------------------------------------------------------------------------------
params = st.fixed_dictionaries(dict(mass_ratio=st.floats(0.005, 0.2), location=st.floats(0.3, 0.95),
                                    tension=st.floats(1e3, 5e5), rpm=st.floats(0.0, 20.0), t=st.floats(0.0, 30.0)))


@settings(max_examples=40, deadline=None)
@given(params)
def test_mass_matrix_is_symmetric_positive_definite(nrel, p):
    dev = make_devices("ccatmd", nrel, mass_ratio=p["mass_ratio"], location_fraction=p["location"],
                       cable_tension_n=p["tension"])
    M, _, _ = system_for(Case(nrel, dev, rpm=p["rpm"])).mck(p["t"])
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-9 * np.abs(M).max())
    assert np.linalg.eigvalsh(0.5 * (M + M.T)).min() > 0


@settings(max_examples=40, deadline=None)
@given(params, st.floats(-2.0, 2.0), st.sampled_from(["paper", "consistent"]))
def test_cable_force_is_odd_in_the_damper_displacement(nrel, p, d, cable):
    dev = make_devices("ccatmd", nrel, mass_ratio=p["mass_ratio"], location_fraction=p["location"],
                       cable_tension_n=p["tension"])
    s = system_for(Case(nrel, dev, rpm=p["rpm"], cable_model=cable))
    q = np.zeros(12)
    q[[1, 3, 5]] = d
    f1, f2 = np.zeros(12), np.zeros(12)
    mx.cable_forces(q, s.p, f1, np.zeros((12, 12)), False)
    mx.cable_forces(-q, s.p, f2, np.zeros((12, 12)), False)
    np.testing.assert_allclose(f1, -f2, rtol=1e-12, atol=1e-9)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.005, 0.1), st.sampled_from(["none", "tmd"]))
def test_energy_balance_closes(nrel, seed, mass_ratio, kind):
    # parked (time-invariant): input work = dissipation + change of stored energy, the trapezoidal
    # rule's discrete balance, to 1e-6 of the energy exchanged
    rng = np.random.default_rng(seed)
    dev = make_devices(kind, nrel, mass_ratio=mass_ratio)
    t = np.arange(0, 2001) * 0.01
    vals = {n: 2e4 * np.cumsum(rng.standard_normal(t.size)) / np.sqrt(t.size) for n in ("q1_in", "q2_out", "qn_in")}
    case = Case(nrel, dev, rpm=0.0, duration_s=20.0, loads=GeneralizedLoads(t, vals), initial="rest")
    res = simulate(case)
    s = system_for(case)
    M, C, K = s.mck(0.0)          # over the active DOFs, in the result's order
    f0 = s.forcing(0.0)
    F = np.zeros((t.size, s.n))
    names = list(s.dof_names)
    for n, v in vals.items():
        F[:, names.index(n)] = v
    F += f0
    q, v = res.q.T, res.qd.T
    E = 0.5 * np.einsum("ti,ij,tj->t", v, M, v) + 0.5 * np.einsum("ti,ij,tj->t", q, K, q)
    dq = np.diff(q, axis=0)
    vm = 0.5 * (v[1:] + v[:-1])
    work = np.cumsum(np.einsum("ti,ti->t", dq, 0.5 * (F[1:] + F[:-1])))
    diss = np.cumsum(0.01 * np.einsum("ti,ij,tj->t", vm, C, vm))
    resid = E[1:] - E[0] - work + diss
    scale = np.max(np.abs(work)) + np.max(np.abs(diss)) + np.max(np.abs(E))
    assert np.max(np.abs(resid)) / scale < 1e-6


# --- security -------------------------------------------------------------------------------
def test_no_pickle_eval_or_open_listeners_in_the_package():
    pkgs = [ROOT / d for d in ("turbine", "reduced_model", "multibody_model", "validation")]
    for f in (p for d in pkgs for p in d.rglob("*.py")):
        src = f.read_text()
        assert not re.search(r"\bpickle\.loads?\(|\bpickle\.Unpickler\(|\beval\(|\bexec\(", src), f
        # kept runs are read back only through the restricted unpickler (validation/parallel.py)
        assert not re.search(r"\bimport pickle\b", src) or f.name == "parallel.py", f
        assert "0.0.0.0" not in src, f
    cli = (ROOT / "validation" / "cli" / "view.py").read_text()
    assert '"--bind", "127.0.0.1"' in cli                      # the web viewer
    # the local Dask cluster (sweep, validate, paper share validation/parallel.py) listens on loopback only
    from validation.parallel import local_client
    with local_client(1) as client:
        assert client.scheduler.address.startswith("tcp://127.0.0.1:"), client.scheduler.address
        assert all(w.startswith("tcp://127.0.0.1:") for w in client.scheduler_info()["workers"])


def test_view_refuses_a_file_that_is_not_a_recording(tmp_path, capsys):
    f = tmp_path / "notes.rrd"
    f.write_text("not a recording")
    assert main(["view", str(f)]) == 2
    err = capsys.readouterr().err
    assert "not a Rerun recording" in err and len(err.strip().splitlines()) == 1


def test_view_without_a_display_points_to_web(tmp_path, capsys, monkeypatch):
    f = tmp_path / "run.rrd"
    f.write_bytes(b"RRF2" + b"\0" * 60)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", str(f)]) == 2
    err = capsys.readouterr().err
    assert "no display" in err and "--web" in err


def test_multibody_commands_leave_the_working_folder_empty(tmp_path):
    # Exudyn writes solution/ files unless every output is switched off (multibody_model/model.py)
    env = dict(os.environ)
    for argv in (["frequencies", "--model", "multibody", "--rpm", "0", "--json"],
                 ["simulate", "--model", "multibody", "--duration", "1", "--json"]):
        r = subprocess.run([sys.executable, "-m", "validation.cli", *argv], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        assert not any(tmp_path.iterdir()), list(tmp_path.rglob("*"))


def test_sigterm_stops_a_multibody_run_as_interrupted(tmp_path):
    p = subprocess.Popen([sys.executable, "-m", "validation.cli", "simulate", "--model", "multibody", "--duration", "600"],
                         cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(12.0)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 128 + signal.SIGTERM, err
    assert "interrupted by signal 15" in err, err
    assert "solver failure" not in err and "PreStepUserFunction" not in err, err
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("make,needle", [
    (lambda: __import__("multibody_model").MultibodyOptions(step_multiple=4), "step_multiple"),
    (lambda: __import__("multibody_model").MultibodyOptions(load_jacobian="guess"), "load_jacobian"),
    (lambda: __import__("multibody_model").MultibodyOptions(element_damping="rayleigh"), "element_damping"),
    (lambda: __import__("validation.runs", fromlist=["RunOptions"]).RunOptions(design_seed=-3).validate(), "design_seed"),
])
def test_bad_new_options_through_the_api(make, needle):
    with pytest.raises(ModelInputError, match=needle):
        make()


def test_bad_aero_damping_matrix_is_refused(nrel):
    from reduced_model.stability import floquet_stability
    with pytest.raises(ModelInputError, match="aero_damping"):
        floquet_stability(Case(nrel, make_devices("none", nrel)), aero_damping=np.ones(3))


def test_sigterm_outside_a_multibody_run_says_so(monkeypatch, capsys):
    """A SIGTERM while the loads or the design are computed (not in a multibody step): exit 143
    with the message, not a silent exit (on a slow machine the subprocess test above can signal
    before the solver starts)."""
    import turbine.errors as errors
    import turbine.loads

    def slow_loads(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5.0)
        raise AssertionError("the signal did not stop the command")
    monkeypatch.setattr(turbine.loads, "make_loads", slow_loads)
    previous = signal.getsignal(signal.SIGTERM)
    try:
        assert main(["loads", "--wind", "12", "--duration", "10"]) == 128 + signal.SIGTERM
    finally:
        signal.signal(signal.SIGTERM, previous)
        errors._INTERRUPT["signal"] = None
    assert "interrupted by signal 15" in capsys.readouterr().err
