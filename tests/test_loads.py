"""Generalized loads: virtual work against direct integration, the paper's Fig. 8, bad input."""
import json

import numpy as np
import pytest

from turbine import ModelInputError
from turbine.loads import gravity_generalized, make_loads
from validation.cli import main


@pytest.fixture(scope="module")
def loads12(nrel):
    return make_loads(nrel, 12.0, 0.10, seed=1, duration_s=120.0)


def test_generalized_loads_equal_direct_integration(nrel, loads12):
    # independent quadrature: interpolate pN, pT on a fine span grid, trapezoid with the shapes
    L = loads12
    x = np.union1d(np.linspace(L.span_m[0], L.span_m[-1], 40001), L.span_m)
    b = nrel.blade
    for k in (0, 777, 5000):
        for i in range(3):
            pT = np.interp(x, L.span_m, L.pT[k, i])
            pN = np.interp(x, L.span_m, L.pN[k, i])
            assert L.generalized[f"q{i + 1}_in"][k] == pytest.approx(np.trapezoid(pT * b.phi_in(x), x), rel=1e-6)
            assert L.generalized[f"q{i + 1}_out"][k] == pytest.approx(np.trapezoid(pN * b.phi_out(x), x), rel=1e-6)
        thrust = sum(np.trapezoid(np.interp(x, L.span_m, L.pN[k, i]), x) for i in range(3))
        assert L.generalized["qn_out"][k] == pytest.approx(thrust, rel=1e-6)


def test_nacelle_side_force_is_the_sum_of_in_plane_forces_along_y(nrel, loads12):
    L = loads12
    psi = 12.1 * np.pi / 30 * L.t[:, None] + 2 * np.pi * np.arange(3) / 3
    x = L.span_m
    fy = 0
    for i in range(3):
        fy = fy + np.trapezoid(L.pT[:, i], x, axis=1) * np.cos(psi[:, i])
    np.testing.assert_allclose(L.generalized["qn_in"], fy, rtol=1e-6, atol=1e-6 * np.abs(fy).max())


def test_gravity_loads_sum_to_zero_on_the_nacelle(nrel):
    t = np.linspace(0, 30, 301)
    g = gravity_generalized(nrel, t, 12.1)
    # Eq. 48: the blades' in-plane gravity loads projected on Y cancel
    psi = 12.1 * np.pi / 30 * t[:, None] + 2 * np.pi * np.arange(3) / 3
    side = sum(g[f"q{i + 1}_in"] / nrel.blade.m1_in * nrel.blade.m0 * np.cos(psi[:, i]) for i in range(3))
    assert np.max(np.abs(side)) < 1e-9 * nrel.blade.m0 * 9.81


def test_magnitudes_consistent_with_paper_fig8_at_zero_pitch(nrel):
    # docs/model.md §7: Fig. 8 shows out-of-plane about 1.0-1.45e5 N, in-plane about 1.5-4.5e4 N.
    # At zero pitch (the paper's fixed-pitch case) our 600 s history spans the same range;
    # with Table 7-1's 3.83 deg the out-of-plane load is a third lower.
    L = make_loads(nrel, 12.0, 0.10, seed=2, pitch_deg=0.0)
    g = gravity_generalized(nrel, L.t, 12.1)
    out_p = np.percentile(L.generalized["q1_out"], [50, 99])
    in_p = np.percentile(L.generalized["q1_in"] + g["q1_in"], [50, 99])
    assert 0.9e5 < out_p[0] < 1.2e5 and 1.0e5 < out_p[1] < 1.45e5
    assert 1.0e4 < in_p[0] < 2.5e4 and 3.0e4 < in_p[1] < 6.0e4
    L2 = make_loads(nrel, 12.0, 0.10, seed=2)
    assert L2.pitch_deg == pytest.approx(3.83)
    assert np.mean(L2.generalized["q1_out"]) < 0.8 * np.mean(L.generalized["q1_out"])


def test_same_seed_identical_loads(nrel):
    a = make_loads(nrel, 12.0, 0.1, seed=8, duration_s=30.0)
    b = make_loads(nrel, 12.0, 0.1, seed=8, duration_s=30.0)
    np.testing.assert_array_equal(a.pN, b.pN)
    np.testing.assert_array_equal(a.generalized["q2_in"], b.generalized["q2_in"])


def test_loads_cli_json_and_plot(tmp_path, capsys):
    png = tmp_path / "fig8.png"
    assert main(["loads", "--wind", "12", "--ti", "0.1", "--seed", "1", "--duration", "60",
                 "--plot", str(png), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("in_plane_N", "out_of_plane_N", "hub_wind_m_s"):
        assert {"mean", "std"} <= set(out[k])
    assert out["wall_s"] > 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert [p.name for p in tmp_path.iterdir()] == ["fig8.png"]


def test_bem_cli(capsys):
    assert main(["bem", "--wind", "12", "--pitch", "3.83", "--rpm", "12.1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"power_W", "thrust_N", "cp", "ct"} <= set(out)


def test_bem_cli_defaults_are_the_loads(capsys):
    # as every command that makes loads: the steady pitch schedule (NREL report Table 7-1: 3.83 deg
    # at 12 m/s) and the 0.2 power-law shear, averaged over 8 azimuth sectors
    assert main(["bem", "--wind", "12", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pitch_deg"] == pytest.approx(3.83) and out["shear_exponent"] == 0.2 and out["n_sector"] == 8
    assert main(["bem", "--wind", "12", "--shear", "0", "--json"]) == 0        # uniform wind: one sector
    uniform = json.loads(capsys.readouterr().out)
    assert uniform["n_sector"] == 1 and "hub_height_m" not in uniform


def test_bad_bts_exits_2(tmp_path, capsys):
    p = tmp_path / "x.bts"
    p.write_bytes(b"\x07\x00" + b"\x00" * 100)
    assert main(["loads", "--bts", str(p), "--wind", "12"]) == 2
    assert "x.bts" in capsys.readouterr().err


def test_beyond_cut_out_needs_override(nrel):
    with pytest.raises(ModelInputError, match="cut-out"):
        make_loads(nrel, 26.0, 0.1, 1, duration_s=10.0)
    L = make_loads(nrel, 26.0, 0.1, 1, duration_s=10.0, allow_beyond_cut_out=True, pitch_deg=25.0)
    assert np.all(np.isfinite(L.pN))
