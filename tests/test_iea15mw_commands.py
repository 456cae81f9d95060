"""Every command of the CLI on the IEA 15 MW: frequencies, bem, loads, simulate with every device
(reduced and multibody), stability, validate --quick (slow tier); the paper's command refuses it."""
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_cli_commands_on_the_iea15mw(capsys, tmp_path):
    import json
    from validation.cli import main
    assert main(["frequencies", "--turbine", "iea15mw", "--json"]) == 0
    f = json.loads(capsys.readouterr().out)
    assert f["rpm"] == 7.56 and f["turbine"].startswith("IEA") and "blade_in_plane_hz" not in f["references"]
    assert main(["bem", "--turbine", "iea15mw", "--wind", "10", "--json"]) == 0
    b = json.loads(capsys.readouterr().out)
    assert b["rpm"] == 7.56 and 0.4 < b["cp"] < 0.6
    assert main(["loads", "--turbine", "iea15mw", "--wind", "12", "--duration", "20", "--json"]) == 0
    lo = json.loads(capsys.readouterr().out)
    assert lo["out_of_plane_N"]["mean"] > 0
    assert main(["frequencies", "--turbine", "nowhere-15mw"]) == 2

def test_cli_runs_on_the_iea15mw(capsys, tmp_path):
    """Every computing command once on the IEA 15 MW, short: simulate with every device (reduced),
    the multibody briefly, stability (validate: the slow test below)."""
    import json
    from turbine.deck import read_aerodyn_blade
    from validation.cli import main

    def chord_at_075(blade_file, length):
        b = read_aerodyn_blade(blade_file)
        return float(np.interp(0.75 * length, b.span_m, b.chord_m))
    data = ROOT / "turbine" / "data"
    chord_ratio = (chord_at_075(data / "iea15mw/IEA-15-240-RWT/IEA-15-240-RWT_AeroDyn15_blade.dat", 117.0)
                   / chord_at_075(data / "nrel5mw/aerodyn/NRELOffshrBsline5MW_AeroDyn_blade.dat", 61.5))
    for dev in ("none", "tmd", "atmd", "ccatmd"):
        assert main(["simulate", "--turbine", "iea15mw", "--device", dev, "--duration", "20", "--json"]) == 0, dev
        out = json.loads(capsys.readouterr().out)
        # the paper's +-1.5 m at the NREL 5 MW's chord at 0.75 L, scaled by this blade's chord there
        # (both chords read from the AeroDyn blade files here)
        assert out["rpm"] == 7.56 and out["stroke_limit_m"] == pytest.approx(1.5 * chord_ratio, rel=1e-6)
    assert main(["simulate", "--turbine", "iea15mw", "--model", "multibody", "--device", "tmd", "--duration", "10",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model"] == "multibody"
    assert main(["stability", "--turbine", "iea15mw", "--device", "tmd", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["stable"] is True


@pytest.mark.slow
@pytest.mark.parametrize("reduced", ["paper", "improved"])
def test_the_iea15mw_quick_validation_keeps_its_pinned_verdict(capsys, tmp_path, reduced):
    """validate --quick on 20 s records (15 multibody runs: the slow tier), with either reduced model."""
    import json
    from validation.cli import main
    code = main(["validate", "--turbine", "iea15mw", "--quick", "--duration", "20", "--out", str(tmp_path / "v"),
                 "--quiet", "--json", "--reduced", reduced])
    v = json.loads(capsys.readouterr().out)
    assert code in (0, 1) and (tmp_path / "v" / "report.md").is_file()
    assert not any(c["name"].startswith("frequency.reduced.parked.blade") for c in v["checks"])   # no paper Table 1
    names = {f["name"] for f in v["findings"]}
    assert {"turbine.not_the_papers", "turbine.deck_mode_shapes"} <= names
    # the IEA's quick verdict is pinned by name (validation/known_failures.py): a change of any
    # verdict fails here and has to be looked at
    from validation.known_failures import KNOWN_FAILURES
    failing = {c["name"] for c in v["checks"] if not (c["passed"] or c["indicative"])}
    assert failing == set(KNOWN_FAILURES["iea15mw-quick" + ("" if reduced == "paper" else "-improved")])

def test_paper_refuses_another_turbine(capsys):
    from validation.cli import main
    assert main(["paper", "--turbine", "iea15mw", "--no-multibody", "--seeds", "1"]) == 2
    assert "NREL 5 MW" in capsys.readouterr().err
