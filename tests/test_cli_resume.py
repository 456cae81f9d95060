"""validate and paper keep their finished runs under <out>/runs: --resume picks them up (a
non-empty --out folder is then allowed), --scheduler sends the runs to an existing Dask scheduler."""

import pytest

import validation.checks
import validation.paper
from validation.cli import main

SCHEDULER = "tcp://127.0.0.1:8786"


class Reached(Exception):
    """The library function was called: the arguments are recorded, nothing is run."""


def _recorder(calls):
    def record(*args, **kwargs):
        calls.append((args, kwargs))
        raise Reached()
    return record


@pytest.mark.parametrize("command,module,function", [("validate", validation.checks, "run_validation"),
                                                     ("paper", validation.paper, "run_paper")])
def test_resume_and_scheduler_reach_the_library(command, module, function, tmp_path, monkeypatch, capsys):
    out = tmp_path / command
    out.mkdir()
    (out / "report.md").write_text("an earlier run")
    calls = []
    monkeypatch.setattr(module, function, _recorder(calls))
    import contextlib

    import validation.parallel
    connected = []
    # the command's first connection to the scheduler (a bad address is refused before any work)
    monkeypatch.setattr(validation.parallel, "dask_client",
                        lambda workers, scheduler=None: contextlib.nullcontext(connected.append(scheduler)))
    # a non-empty folder is allowed with --resume: the command gets as far as the runs
    assert main([command, "--out", str(out), "--resume", "--scheduler", SCHEDULER, "--shear", "0.1"]) == 3
    assert "Reached" in capsys.readouterr().err and connected == [SCHEDULER]
    args, kw = calls[0]
    assert kw["scheduler"] == SCHEDULER and kw["run_store"] == out / "runs" and kw["resume"] is True
    # the shear reaches the loads: the paper's keyword, the validation plan's field
    assert (kw["shear_exponent"] if command == "paper" else args[1].shear_exponent) == 0.1
    assert main([command, "--out", str(out), "--overwrite"]) == 3
    _, kw = calls[1]
    assert kw["resume"] is False and kw["scheduler"] is None and kw["run_store"] == out / "runs"
    assert (out / "report.md").read_text() == "an earlier run"


@pytest.mark.parametrize("command", ["validate", "paper"])
def test_a_non_empty_folder_without_resume_or_overwrite_is_refused(command, tmp_path, capsys):
    out = tmp_path / command
    out.mkdir()
    (out / "report.md").write_text("an earlier run")
    assert main([command, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--overwrite" in err and "--resume" in err
    assert [p.name for p in out.iterdir()] == ["report.md"]


# A validate of a small plan in a fresh process: three multibody jobs (the uncontrolled 4 s run and
# the eigenvalues parked and at 12.1 rpm), one after the other, so a SIGTERM can land after the first.
_SMALL_VALIDATE = """
import sys
from dataclasses import replace
from validation.checks import ValidationPlan
import validation.cli.options as options
SMALL = ValidationPlan(duration_s=4.0, cases=("none",), constant_tension_case=None, campbell_rpm=(0.0, 12.1),
                       multibody_campbell_rpm=(0.0, 12.1), two_way=False, formulations=False, openfast_cases=())
ValidationPlan.quick = classmethod(lambda cls: SMALL)
full_options = options.multibody_options
options.multibody_options = lambda args, progress=False: replace(full_options(args, progress), spin_up_s=4.0,
                                                                   settle_s=4.0)
from validation.cli import main
raise SystemExit(main(sys.argv[1:]))
"""


def _validate(out, *extra):
    import subprocess
    import sys
    return subprocess.Popen([sys.executable, "-c", _SMALL_VALIDATE, "validate", "--quick", "--workers", "1",
                             "--quiet", "--out", str(out), *extra], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def _report_without_timings(out):
    return [line for line in (out / "report.md").read_text().splitlines() if "wall time" not in line.lower()]


@pytest.mark.slow
def test_a_killed_validate_resumes_to_the_same_report(tmp_path):
    import signal
    import time
    reference = _validate(tmp_path / "reference")
    assert reference.wait(timeout=900) in (0, 1), reference.stderr.read()
    out = tmp_path / "killed"
    killed = _validate(out)
    t0 = time.monotonic()
    while not list((out / "runs").glob("*.pkl")):      # the first run finished and was kept
        assert killed.poll() is None, killed.stderr.read()
        assert time.monotonic() - t0 < 900
        time.sleep(0.2)
    killed.send_signal(signal.SIGTERM)
    assert killed.wait(timeout=300) == 143, killed.stderr.read()
    kept = {p: p.stat().st_mtime_ns for p in (out / "runs").glob("*.pkl")}
    assert 1 <= len(kept) < 3 and not (out / "report.md").exists()
    resumed = _validate(out, "--resume", "--keep-runs")
    assert resumed.wait(timeout=900) in (0, 1), resumed.stderr.read()
    assert {p: p.stat().st_mtime_ns for p in kept} == kept          # picked up, not computed again
    assert len(list((out / "runs").glob("*.pkl"))) == 3
    assert _report_without_timings(out) == _report_without_timings(tmp_path / "reference")
    assert not (tmp_path / "reference" / "runs").exists()           # done: the kept runs are removed
