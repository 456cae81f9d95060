"""`ccatmd validate` and its recording: checks with values and verdicts, the .rrd read back."""
import json
import subprocess

import numpy as np
import pytest

from multibody_model import MultibodyOptions
from validation.checks import ValidationPlan, run_validation
from validation.cli import main
from validation.recording import read_scalars, record_runs, validation_blueprint, view_step

# both aerodynamics and every family of checks but the floating-frame blade's (its checks:
# tests/test_checks_formulations.py; its physics: tests/test_ffrf.py)
SHORT = ValidationPlan(duration_s=8.0, cases=("none", "ccatmd200"), constant_tension_case=None,
                       campbell_rpm=(0.0, 12.1), multibody_campbell_rpm=(0.0, 12.1), formulations=False,
                       openfast_cases=())
MB = MultibodyOptions(spin_up_s=4.0, settle_s=4.0)
# the smallest plan: one case, one-way (the command's path, kept runs and resume)
TINY = ValidationPlan(duration_s=4.0, cases=("none",), constant_tension_case=None, campbell_rpm=(0.0, 12.1),
                      multibody_campbell_rpm=(0.0, 12.1), two_way=False, formulations=False, openfast_cases=())


@pytest.fixture(scope="module")
def short_validation(nrel):
    # in this process: the parallel path is tests/test_parallel.py's and the sweep tests' business
    return run_validation(nrel, SHORT, MB, verbose=False, workers=1)


def test_every_check_has_value_reference_tolerance_and_verdict(short_validation):
    v = short_validation
    names = [c.name for c in v["checks"]]
    assert len(names) == len(set(names))
    for c in v["checks"]:
        d = c.as_dict()
        assert d["value"] is not None and d["tolerance"] is not None and isinstance(d["passed"], bool)
        assert c.reason and c.source     # each tolerance carries its reason and where it comes from
    for needed in ("frequency.models_agree.parked.blade_in_plane", "frequency.reduced.parked.blade_in_plane",
                   "frequency.multibody.parked.blade_in_plane", "response.none.in_plane_std",
                   "response.none.in_plane_correlation", "control.ccatmd200.in_plane_p2p_reduction",
                   "stroke.ccatmd200.multibody"):
        assert needed in names
    # calibrations (true by construction) are records, not checks
    cal = {c["name"]: c for c in v["calibrations"]}
    assert "cable.ccatmd200.initial_tension" in cal and "cable.ccatmd200.initial_tension" not in names
    assert "frequency.reduced.parked.tower_side_side" in cal
    assert not any(n.startswith("frequency.") and n.endswith("tower_side_side") and "models_agree" not in n for n in names)
    assert v["passed"] == all(c.passed or c.indicative for c in v["checks"])


def test_the_1_06_hz_check_passes_for_both_models(short_validation):
    by = {c.name: c for c in short_validation["checks"]}
    for m in ("reduced", "multibody"):
        c = by[f"frequency.{m}.parked.blade_in_plane"]
        assert c.passed and abs(c.value / 1.0606 - 1) <= 0.05
    assert by["frequency.models_agree.parked.blade_in_plane"].passed


def test_recording_holds_the_simulated_arrays_and_the_layout(short_validation, tmp_path):
    v = short_validation
    path = tmp_path / "v.rrd"
    labels = list(v["runs"])
    record_runs(path, v["runs"], loads=v["loads"], markdown="# checks", blueprint=validation_blueprint(labels))
    sc = read_scalars(path)
    import pandas as pd
    full = pd.read_parquet(path.with_suffix(".parquet"))
    k = view_step(0.01)
    assert k == 8          # 12.5 Hz viewing rate at dt = 0.01 s
    for lab in labels:
        for model, res in v["runs"][lab].items():
            t, x = sc[f"/runs/{lab}/{model}/tip_in_plane_m/q1_in"]
            np.testing.assert_allclose(t, res.t[::k], atol=1e-9)
            np.testing.assert_array_equal(x, res.dof("q1_in")[::k].astype(np.float32))
            n = res.t.size
            np.testing.assert_array_equal(full[f"runs/{lab}/{model}/tip_in_plane_m/q1_in"].to_numpy()[:n], res.dof("q1_in").astype(np.float32))
            if "d1" in res.dof_names:
                np.testing.assert_array_equal(sc[f"/runs/{lab}/{model}/damper_stroke_m/d1"][1], res.dof("d1")[::k].astype(np.float32))
                np.testing.assert_array_equal(full[f"runs/{lab}/{model}/damper_stroke_m/d1"].to_numpy()[:n], res.dof("d1").astype(np.float32))
            if res.u.size:
                np.testing.assert_array_equal(sc[f"/runs/{lab}/{model}/actuator_force_N/ua1"][1], res.u[0][::k].astype(np.float32))
                np.testing.assert_array_equal(full[f"runs/{lab}/{model}/actuator_force_N/ua1"].to_numpy()[:n], res.u[0].astype(np.float32))
    t, T = sc["/runs/ccatmd200/multibody/cable_tension_N/blade1"]
    np.testing.assert_array_equal(T, v["runs"]["ccatmd200"]["multibody"].cable_tension[0][::k].astype(np.float32))
    np.testing.assert_array_equal(full["sim_time_s"].to_numpy()[:v["runs"]["none"]["multibody"].t.size],
                                  v["runs"]["none"]["multibody"].t)
    from rerun.chunk import RrdReader
    entities = {ch.entity_path for ch in RrdReader(str(path)).stream()}
    for e in ("/rotor/ccatmd200/blades", "/rotor/ccatmd200/dampers", "/rotor/ccatmd200/cables", "/report",
              "/loads/hub_wind_m_s", "/runs/none/multibody/nacelle_m"):     # a group of series is one entity
        assert e in entities, e
    from validation.recording import rerun_executable
    exe = rerun_executable()
    assert exe, "the rerun CLI comes with rerun-sdk"
    r = subprocess.run([exe, "rrd", "verify", str(path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # the blueprint is embedded in the file, with the 3D view, time series and the verdict table
    reader = RrdReader(str(path))
    assert len(reader.blueprints()) == 1
    classes = set()
    for ch in reader.stream(store=reader.blueprints()[0]):
        rb = ch.to_record_batch()
        for n in rb.schema.names:
            if "class" in n.lower():
                classes.update(x[0] if isinstance(x, list) else x for x in rb.column(n).to_pylist() if x)
    assert {"3D", "TimeSeries", "TextDocument"} <= classes, classes


def test_validate_cli_writes_report_and_recording(tmp_path, capsys, monkeypatch):
    # the command's own path on the smallest plan (one-way, one case, short pre-roll): the checks
    # themselves are the fixture's and the validation tier's business
    from dataclasses import replace

    import validation.cli.options as options
    monkeypatch.setattr(ValidationPlan, "quick", classmethod(lambda cls: TINY))
    full_options = options.multibody_options
    monkeypatch.setattr(options, "multibody_options",
                        lambda args, progress=False: replace(full_options(args, progress), spin_up_s=4.0, settle_s=4.0))
    out = tmp_path / "val"
    code = main(["validate", "--quick", "--workers", "1", "--out", str(out), "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == (0 if d["passed"] else 1)
    assert (out / "report.md").is_file() and (out / "validate.rrd").is_file() and (out / "campbell.png").is_file()
    assert d["checks"] and all({"name", "value", "reference", "tolerance", "passed"} <= set(c) for c in d["checks"])
    assert "Checks" in (out / "report.md").read_text()
    assert not list(out.glob(".*"))     # no temporary files left
    assert not (out / "runs").exists()  # the kept runs are removed once the outputs are written


def test_validate_bad_duration_exits_2_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "bad"
    assert main(["validate", "--duration", "-5", "--out", str(out)]) == 2
    assert "--duration" in capsys.readouterr().err
    assert not (out / "report.md").exists()


# What Fitzgerald & Basu (2014) Section 6.1 states, read from its text (in-plane tip, % vs the
# uncontrolled blade unless named; force in N):
#   12 m/s, TMD: "peak-to-peak reductions of up to 22.5 percent ... when the passive TMDs are used"
#   12 m/s, 100 kN: "up to 36 percent compared to the uncontrolled blade and ... 24 percent when compared to
#     the passively controlled blade", peak "reduced by 15 percent", standard deviation "by 23 percent",
#     "up to 29 percent when compared to the ATMD", out-of-plane "up to 20 percent", force "10 kN"
#   12 m/s, 200 kN: "41 percent ... and up to 38 percent when compared to the passively controlled blade",
#     peak "10 percent", standard deviation "34 percent", "up to 43 percent when compared to the ATMD",
#     out-of-plane "up to 23 percent", force "5 kN"
#   18 m/s, TMD: "peak-to-peak reductions of 46 percent", peak "by 8 percent"
#   18 m/s, 200 kN: "67 percent ... and 33 percent when compared to the passively controlled blade", peak
#     "15 percent", standard deviation "36 percent", "up to 25 percent when compared to the ATMD",
#     out-of-plane "up to 29 percent"
PAPER_SECTION_6_1 = {
    "12_tmd": {"p2p_reduction_pct": 22.5},
    "12_ccatmd100": {"p2p_reduction_pct": 36, "p2p_vs_tmd_pct": 24, "peak_reduction_pct": 15, "std_reduction_pct": 23,
                     "p2p_vs_atmd_pct": 29, "out_of_plane_p2p_reduction_pct": 20, "peak_force_N": 10e3},
    "12_ccatmd200": {"p2p_reduction_pct": 41, "p2p_vs_tmd_pct": 38, "peak_reduction_pct": 10, "std_reduction_pct": 34,
                     "p2p_vs_atmd_pct": 43, "out_of_plane_p2p_reduction_pct": 23, "peak_force_N": 5e3},
    "18_tmd": {"p2p_reduction_pct": 46, "peak_reduction_pct": 8},
    "18_ccatmd200": {"p2p_reduction_pct": 67, "p2p_vs_tmd_pct": 33, "peak_reduction_pct": 15, "std_reduction_pct": 36,
                     "p2p_vs_atmd_pct": 25, "out_of_plane_p2p_reduction_pct": 29},
}


def test_paper_command_writes_the_side_by_side_table(tmp_path, capsys):
    out = tmp_path / "paper"
    code = main(["paper", "--seeds", "2", "--duration", "10", "--no-multibody", "--out", str(out), "--json", "--quiet"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    cases = {c["case"]: c for c in d["cases"]}
    # the paper's controlled cases: TMD, ATMD, CCATMD 100 and 200 kN at 12 m/s; TMD, ATMD, 200 kN at 18 m/s
    assert set(cases) == {"12_tmd", "12_atmd", "12_ccatmd100", "12_ccatmd200", "18_tmd", "18_atmd", "18_ccatmd200"}
    # the paper column is what Section 6.1 states, nothing more, and the report's table shows it
    report = (out / "report.md").read_text()
    for label, c in cases.items():
        assert c["paper"] == PAPER_SECTION_6_1.get(label, {}), label
        for k, v in c["paper"].items():
            assert f"| {label} | {k} | {v:g} |" in report, (label, k)
    # ours: mean and std over the two seeds of a reduction 100 (1 - x / x_uncontrolled) of positive statistics
    for c in cases.values():
        for variant, stats in c["ours"].items():
            for k, s in stats.items():
                assert s["n"] == 2 and np.isfinite(s["mean"]) and s["std"] >= 0.0, (variant, k)
                if k.endswith("_pct"):
                    assert s["mean"] < 100.0, (variant, k)
    assert (out / "report.md").is_file() and (out / "paper.rrd").is_file()
    assert list(out.glob("paper_12ms_*.png"))
    # TI 30 % dips below cut-in at a few samples; the share is reported, not hidden
    assert all(0.0 <= v < 0.05 for v in d["clipped_fraction"].values())


@pytest.mark.slow
def test_full_validation_600_s(nrel):
    # the README's main job: five cases, 600 s, both models; every check evaluated, each holding or
    # failing with the physics named in the findings
    from validation.parallel import default_workers
    v = run_validation(nrel, ValidationPlan(), verbose=False, workers=default_workers())
    by = {c.name: c for c in v["checks"]}
    assert all(isinstance(c.passed, bool) and np.isfinite(c.value) for c in v["checks"])
    for m in ("reduced", "multibody"):
        assert by[f"frequency.{m}.parked.blade_in_plane"].passed
    assert by["frequency.models_agree.parked.blade_in_plane"].passed
    for lab in ("ccatmd100", "ccatmd200"):
        assert not v["runs"][lab]["multibody"].failed
    names = {f["name"] for f in v["findings"]}
    assert "frequency_gap_vs_bandwidth" in names and "cable.ccatmd200.which_reduced_cable_model" in names
    # the verdict is pinned: which checks fail, by name (validation/known_failures.py); a change of
    # any verdict fails here and has to be looked at
    from validation.known_failures import KNOWN_CHECK_COUNTS, KNOWN_FAILURES
    assert len(v["checks"]) == KNOWN_CHECK_COUNTS["full"]
    failing = {c.name for c in v["checks"] if not c.passed}
    assert failing == set(KNOWN_FAILURES["full"]), (sorted(failing - set(KNOWN_FAILURES["full"])),
                                                    sorted(set(KNOWN_FAILURES["full"]) - failing))


def test_an_interrupted_validation_resumes_from_its_kept_runs(nrel, tmp_path, monkeypatch):
    import functools

    import multibody_model
    import multibody_model.frequencies as mb_frequencies
    reference = run_validation(nrel, TINY, MB, verbose=False)
    simulate, frequencies = multibody_model.simulate, mb_frequencies.natural_frequencies
    calls = []

    def counted(fn, fail=False):
        @functools.wraps(fn)          # the same module and name: the same run-store key
        def job(*a, **kw):
            calls.append(fn.__name__)
            if fail:
                raise KeyboardInterrupt("interrupted after the first run")
            return fn(*a, **kw)
        return job
    store = tmp_path / "runs"
    # the first job (the uncontrolled run) finishes and is kept; the eigenvalues after it are interrupted
    monkeypatch.setattr(multibody_model, "simulate", counted(simulate))
    monkeypatch.setattr(mb_frequencies, "natural_frequencies", counted(frequencies, fail=True))
    with pytest.raises(KeyboardInterrupt):
        run_validation(nrel, TINY, MB, verbose=False, run_store=store, resume=True)
    assert calls == ["simulate", "natural_frequencies"] and len(list(store.glob("*.pkl"))) == 1
    calls.clear()
    monkeypatch.setattr(mb_frequencies, "natural_frequencies", counted(frequencies))
    resumed = run_validation(nrel, TINY, MB, verbose=False, run_store=store, resume=True)
    assert calls == ["natural_frequencies", "natural_frequencies"]       # the kept run is not run again
    assert len(list(store.glob("*.pkl"))) == 3 and not list(store.glob(".*"))
    as_numbers = lambda v: [(c.name, c.value, c.reference, c.passed) for c in v["checks"]]
    assert as_numbers(resumed) == as_numbers(reference)
    assert [f.get("value") for f in resumed["findings"]] == [f.get("value") for f in reference["findings"]]


def test_validate_the_improved_model_beside_the_paper_one(tmp_path, capsys, monkeypatch):
    """`validate --reduced improved`: the improved model in the reduced model's place, its rotating
    in-plane modes within 1 % of the multibody's (the paper's model's fail), and the report's table
    setting the paper's model beside it."""
    from dataclasses import replace

    import validation.cli.options as options
    monkeypatch.setattr(ValidationPlan, "quick", classmethod(lambda cls: TINY))
    full_options = options.multibody_options
    monkeypatch.setattr(options, "multibody_options",
                        lambda args, progress=False: replace(full_options(args, progress), spin_up_s=4.0, settle_s=4.0))
    out = tmp_path / "val"
    code = main(["validate", "--quick", "--reduced", "improved", "--workers", "1", "--out", str(out), "--json",
                 "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == (0 if d["passed"] else 1) and d["reduced"] == "improved"
    by = {c["name"]: c for c in d["checks"]}
    for mode in ("collective", "backward_whirl", "forward_whirl"):
        assert by[f"frequency.models_agree.rotating.blade_in_plane.{mode}"]["passed"]
    rows = {r["quantity"]: r for r in d["gaps_against_the_paper_model"]}
    col = rows["in-plane collective at 12.1 rpm [Hz]"]
    assert abs(col["improved_gap_pct"]) < abs(col["paper_gap_pct"])
    report = (out / "report.md").read_text()
    assert "improved reduced model" in report and "What the improved reduced model closes" in report
