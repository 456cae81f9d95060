"""The exit status of `ccatmd`: 1 a check failed, 3 a solver failed, 130 Ctrl-C; one line, no traceback."""
import json

import pytest

import turbine.loads
from turbine.errors import SolverError
from validation.cli import main

LOADS = ["loads", "--wind", "12", "--duration", "10"]


def _raising(exc):
    def make_loads(*args, **kwargs):
        raise exc
    return make_loads


def test_a_solver_error_exits_3_with_one_line(monkeypatch, capsys):
    monkeypatch.setattr(turbine.loads, "make_loads",
                        _raising(SolverError("BEM did not converge in 100 iterations at station 7\nsecond line", 1.5)))
    assert main(LOADS) == 3
    err = capsys.readouterr().err.strip()
    assert err == "ccatmd: solver failure: BEM did not converge in 100 iterations at station 7"


def test_an_unexpected_error_exits_3_without_a_traceback(monkeypatch, capsys):
    monkeypatch.setattr(turbine.loads, "make_loads", _raising(ZeroDivisionError("float division by zero")))
    assert main(LOADS) == 3
    err = capsys.readouterr().err.strip()
    assert err == "ccatmd: computation failed: ZeroDivisionError: float division by zero"


def test_ctrl_c_exits_130(monkeypatch, capsys):
    monkeypatch.setattr(turbine.loads, "make_loads", _raising(KeyboardInterrupt()))
    assert main(LOADS) == 130
    assert "interrupted" in capsys.readouterr().err


def test_a_diverging_run_exits_3_and_still_reports(capsys):
    # a TMD tuned at 1P without the rotation correction has no stiffness left in the rotating
    # frame (k - m Omega^2 = 0, docs/model.md §5): the run diverges at once
    assert main(["simulate", "--device", "tmd", "--tmd-frequency", "1P", "--allow-unstable", "--duration", "10",
                 "--json"]) == 3
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["failed_at_s"] < 10.0
    assert "ccatmd: solver failure:" in cap.err and "divergence" in cap.err and "Traceback" not in cap.err


def test_a_failed_sweep_case_exits_1(tmp_path, capsys):
    # a stroke limit of 5 m does not fit in the chord at 0.75 L (2.83 m, AeroDyn): that case fails, the others run
    out = tmp_path / "sw"
    assert main(["sweep", "--param", "stroke_limit=5", "--seeds", "1", "--duration", "10", "--workers", "1",
                 "--out", str(out), "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["runs"] == 2 and d["failed"] == 1
    import pandas as pd
    df = pd.read_parquet(out / "sweep.parquet")
    assert "chord" in df.loc[df["failed"].astype(bool), "error"].iloc[0]


@pytest.mark.parametrize("argv", [[], ["simulate", "--bogus"]])
def test_no_command_or_an_unknown_option_exits_2(argv, capsys):
    assert main(argv) == 2
