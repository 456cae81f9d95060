"""validate and paper keep their finished runs under <out>/runs: --resume picks them up (a
non-empty --out folder is then allowed), --scheduler sends the runs to an existing Dask scheduler."""
import json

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
    # a non-empty folder is allowed with --resume: the command gets as far as the runs
    assert main([command, "--out", str(out), "--resume", "--scheduler", SCHEDULER, "--shear", "0.1"]) == 3
    assert "Reached" in capsys.readouterr().err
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


@pytest.mark.slow
def test_validate_resumed_reuses_its_runs_and_gives_the_same_checks(tmp_path, capsys):
    out = tmp_path / "v"
    argv = ["validate", "--quick", "--duration", "10", "--workers", "1", "--quiet", "--out", str(out), "--json"]
    main(argv)
    first = json.loads(capsys.readouterr().out)
    kept = {p: p.stat().st_mtime_ns for p in (out / "runs").rglob("*") if p.is_file()}
    assert kept, "the finished runs are kept under <out>/runs"
    main(argv + ["--resume"])
    second = json.loads(capsys.readouterr().out)
    assert {p: p.stat().st_mtime_ns for p in kept} == kept          # picked up, not computed again
    assert [(c["name"], c["value"], c["passed"]) for c in second["checks"]] == \
           [(c["name"], c["value"], c["passed"]) for c in first["checks"]]
