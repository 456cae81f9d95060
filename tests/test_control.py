"""Devices, tuning, LQR, limits, Floquet stability and the Coleman transform."""
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from turbine.constants import PAPER_BLADE_IN_PLANE_RAD_S

from reduced_model.design import design_lqr
from reduced_model.modal import floquet_multipliers
from reduced_model.model import simulate, system_for
from reduced_model.stability import floquet_stability, mbc_state_matrix
from turbine.case import Case, GeneralizedLoads
from turbine.devices import cable_diameter_m, den_hartog, h2_optimal_tmd, make_devices
from turbine.lqr import lqr_design, riccati_residual
from validation.cli import main

W = 12.1 * math.pi / 30


def test_scalar_lqr_closed_form():
    # x' = u, cost q x^2 + r u^2: S = sqrt(q r), K = sqrt(q / r)
    for q, r in ((1.0, 1.0), (1.0, 1e-10), (4.0, 0.25)):
        d = lqr_design(np.zeros((1, 1)), np.ones((1, 1)), np.eye(1) * q, np.eye(1) * r)
        assert d.riccati[0, 0] == pytest.approx(math.sqrt(q * r), rel=1e-9)
        assert d.gain[0, 0] == pytest.approx(math.sqrt(q / r), rel=1e-9)


def test_paper_lqr_on_the_frozen_model(nrel):
    case = Case(nrel, make_devices("ccatmd", nrel))
    s = system_for(case)
    A, B = s.state_matrix(0.0), s.input_state_matrix(0.0)
    d = lqr_design(A, B)                       # Q = I(24), R = 1e-10 I(4), Eq. 50
    assert A.shape == (24, 24) and d.gain.shape == (4, 24)
    assert riccati_residual(A, B, d.Q, d.R, d.riccati) < 1e-6
    cl = np.linalg.eigvals(A - B @ d.gain)
    assert np.max(cl.real) < 0
    np.testing.assert_allclose(np.sort_complex(cl), np.sort_complex(d.closed_loop_eigs), rtol=1e-6)
    d2 = lqr_design(A, B)
    np.testing.assert_array_equal(d.gain, d2.gain)   # reproducible to the bit


def test_h2_optimum_matches_warburtons_closed_form():
    # undamped primary, white-noise force: ratio sqrt(1 + mu/2)/(1 + mu),
    # zeta = sqrt(mu (1 + 3mu/4) / (4 (1 + mu)(1 + mu/2)))  (Warburton 1982)
    for mu in (0.01, 0.03, 0.05):
        f, z = h2_optimal_tmd(1000.0, 1e5, mu)
        assert f == pytest.approx(math.sqrt(1 + mu / 2) / (1 + mu), rel=1e-6)
        assert z == pytest.approx(math.sqrt(mu * (1 + 3 * mu / 4) / (4 * (1 + mu) * (1 + mu / 2))), rel=1e-5)


def _frf_peak_ratio(mu, f, z):
    m1, k1 = 1.0, 1.0
    m2 = mu * m1
    w2 = f
    k2, c2 = m2 * w2**2, 2 * z * m2 * w2
    w = np.linspace(0.7, 1.3, 20001)
    H = []
    for om in w:
        K = np.array([[k1 + k2 - m1 * om**2 + 1j * om * c2, -k2 - 1j * om * c2],
                      [-k2 - 1j * om * c2, k2 - m2 * om**2 + 1j * om * c2]])
        H.append(abs(np.linalg.solve(K, [1.0, 0.0])[0]))
    H = np.array(H)
    i = np.argmin(np.abs(w - 1.0))
    return H[:i].max(), H[i:].max()


def test_den_hartog_gives_equal_peaks_and_beats_the_h2_tuning_on_the_peak():
    mu = 0.03
    f, z = den_hartog(mu)
    lo, hi = _frf_peak_ratio(mu, f, z)
    assert lo == pytest.approx(hi, rel=0.03)                         # the equal-peak design
    assert max(lo, hi) == pytest.approx(math.sqrt(1 + 2 / mu), rel=0.03)   # Den Hartog's peak
    fh, zh = h2_optimal_tmd(1.0, 1.0, mu)
    assert abs(fh / f - 1) < 0.01                                    # the optima differ by < 1 %
    assert max(_frf_peak_ratio(mu, fh, zh)) > max(lo, hi)


def _damper_mode_rad_s(turbine, devices) -> float:
    """The blade dampers' rotating frequency [rad/s] from the reduced model's own frozen-time
    modes at 12.1 rpm, with the blades made 1e6 times stiffer in-plane so the dampers decouple."""
    from reduced_model import ReducedSystem, build_parameters, frozen_modes
    from reduced_model import matrices as mx
    p = build_parameters(turbine, devices, 12.1)
    p[mx.P_KEI] *= 1e6
    modes = [m for m in frozen_modes(ReducedSystem(p, True), 0.0) if m.group == "dampers" and m.frequency_hz < 2.0]
    blade = [m for m in modes if m.shares["dampers"] > 0.99]
    return 2 * math.pi * float(np.median([m.frequency_hz for m in blade]))


def test_rotation_correction_restores_the_rotating_damper_frequency(nrel):
    # tuned at 6.67 rad/s: the model's own rotating dynamics (the -Omega^2 m of each damper, Eq. 57)
    # put the damper at sqrt(6.67^2 - Omega^2) without the correction, and at 6.67 with it
    w_plain = _damper_mode_rad_s(nrel, make_devices("tmd", nrel))
    w_corr = _damper_mode_rad_s(nrel, make_devices("tmd", nrel, rotation_corrected=True))
    w_t = PAPER_BLADE_IN_PLANE_RAD_S
    assert w_plain == pytest.approx(math.sqrt(w_t**2 - W**2), rel=2e-3)
    assert w_corr == pytest.approx(w_t, rel=2e-3)


def test_cable_diameters_of_the_paper():
    # Section 6.2: 250 MPa mild steel, 100 kN -> 22 mm, 200 kN -> 32 mm
    assert cable_diameter_m(100e3) == pytest.approx(0.0226, abs=6e-4)
    assert cable_diameter_m(200e3) == pytest.approx(0.0319, abs=6e-4)


def test_tmd_tuned_at_1p_is_unstable_and_the_tuned_one_is_stable(nrel):
    assert not floquet_stability(Case(nrel, make_devices("tmd", nrel, tuning_rad_s=W)))["stable"]
    assert floquet_stability(Case(nrel, make_devices("tmd", nrel)))["stable"]


@pytest.mark.parametrize("tension,cable,stable", [(100e3, "paper", True), (200e3, "paper", False),
                                                  (100e3, "consistent", True), (200e3, "consistent", True)])
def test_lqr_closed_loop_stability_with_each_cable_model(nrel, tension, cable, stable):
    # Q = I, R = 1e-10, designed without the cable; the cable linearised about rest. The verdict
    # of the Floquet multipliers (Magnus monodromy) is checked by a second method: the growth
    # rate of a small free response integrated in time (Newmark, the nonlinear cable, no loads,
    # no gravity) must equal ln(max |mu|) / T.
    case = Case(nrel, make_devices("ccatmd", nrel, cable_tension_n=tension), cable_model=cable,
                gravity=False, duration_s=120.0 if not stable else 600.0)
    fb, _ = design_lqr(case, reference="zero")
    cl = replace(case, controller=fb)
    r = floquet_stability(cl)
    assert r["stable"] == stable
    rate_floquet = math.log(r["max_floquet_multiplier"]) / r["period_s"]
    from reduced_model import simulate, system_for
    n = system_for(cl).n
    rng = np.random.default_rng(7)
    a0 = 1e-9 if not stable else 1e-4
    res = simulate(cl, q0=a0 * rng.standard_normal(n), v0=a0 * rng.standard_normal(n))
    x = np.sqrt(np.sum(res.q**2, axis=0) + np.sum(res.qd**2, axis=0) / 40.0)
    per = int(round(r["period_s"] / cl.dt_s))
    env = np.array([x[k:k + per].max() for k in range(0, x.size - per, per)])
    t_env = np.arange(env.size) * r["period_s"]
    # linear range (below 1 cm), after the faster modes have died out
    sl = (env < 1e-2) & (t_env > (30.0 if not stable else 300.0))
    rate_sim = np.polyfit(t_env[sl], np.log(env[sl]), 1)[0]
    assert rate_sim == pytest.approx(rate_floquet, rel=0.1, abs=3e-3), (rate_sim, rate_floquet)


def test_floquet_of_an_isotropic_rotor_equals_the_coleman_eigenvalues(nrel):
    s = system_for(Case(nrel, make_devices("tmd", nrel), gravity=False))
    A1, A2 = mbc_state_matrix(s, 0.37), mbc_state_matrix(s, 2.91)
    assert np.max(np.abs(A1 - A2)) < 1e-9 * np.max(np.abs(A1))       # time invariant after MBC
    mu = floquet_multipliers(s, damped=True)
    expected = np.exp(np.linalg.eigvals(A1) * s.period_s)
    assert max(np.min(np.abs(expected - m)) for m in mu) < 1e-6


def test_actuator_saturation_is_respected(nrel):
    t = np.arange(0, 60.001, 0.01)
    loads = GeneralizedLoads(t, {"q1_in": 2e4 * np.sin(1.27 * t), "q2_in": 2e4 * np.sin(1.27 * t + 2)})
    dev = make_devices("atmd", nrel, force_limit_n=5e3)
    case = Case(nrel, dev, duration_s=60.0, loads=loads)
    fb, _ = design_lqr(case)
    r = simulate(replace(case, controller=fb))
    assert not r.failed
    assert np.max(np.abs(r.u)) <= 5e3 * (1 + 1e-12)
    assert np.max(np.abs(r.u)) == pytest.approx(5e3)   # it did saturate
    free = simulate(replace(replace(case, devices=make_devices("atmd", nrel)), controller=fb))
    assert np.max(np.abs(free.u)) > 5e3


def test_stroke_exceedance_is_reported(nrel):
    t = np.arange(0, 30.001, 0.01)
    loads = GeneralizedLoads(t, {"q1_in": 4e4 * np.sin(6.67 * t)})
    r = simulate(Case(nrel, make_devices("tmd", nrel, stroke_limit_m=0.05), duration_s=30.0, loads=loads))
    assert r.meta["stroke_exceeded"] and r.meta["stroke_exceeded_first_s"] >= 0


def test_stability_cli(capsys):
    assert main(["stability", "--device", "tmd", "--tmd-frequency", "1P", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["stable"] is False and out["max_floquet_multiplier"] > 1
    assert main(["stability", "--device", "tmd", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["stable"] is True


def test_den_hartog_tuning_through_the_cli(capsys):
    # --tuning den-hartog: the frequency ratio 1 / (1 + mu) of Luft's 1 (paper Eq. 51), the same damper mass
    k = {}
    for tuning in ("paper", "den-hartog"):
        assert main(["stability", "--device", "tmd", "--tuning", tuning, "--mass-ratio", "0.03", "--json"]) == 0
        k[tuning] = json.loads(capsys.readouterr().out)["blade_damper_stiffness_N_m"]
    assert k["den-hartog"] / k["paper"] == pytest.approx(1 / 1.03**2, rel=1e-12)


def test_simulate_cli_json_and_recording(tmp_path, capsys):
    from validation.recording import read_scalars
    rrd = tmp_path / "run.rrd"
    assert main(["simulate", "--device", "atmd", "--duration", "40", "--seed", "2", "--pitch", "0",
                 "--weights", "stroke-aware", "--rrd", str(rrd), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("tip_in_plane_m", "tip_out_of_plane_m"):
        assert set(out[k]) >= {"peak", "p2p", "std", "mean"}
    for k in ("stroke_max_m", "force_max_N", "sim_s", "wall_s", "loads_wall_s"):
        assert k in out
    assert out["cable_tension_N"] == {"min": 0.0, "max": 0.0}
    assert out["sim_s"] == pytest.approx(40.0)
    # the weights are tuned on another realization (seed + 1000), so this run's stroke is a check, not
    # a construction: on 40 s records it can land above the limit, and the output says so
    assert out["stroke_aware"]["design_seed"] == 1002
    assert out["stroke_exceeded"] == (out["stroke_max_m"] > 1.5)
    series = read_scalars(rrd)
    t, q = series["/runs/atmd/reduced/tip_in_plane_m/q1_in"]
    assert t[-1] == pytest.approx(40.0) and q.size == 501          # logged at 12.5 Hz
    import pandas as pd
    full = pd.read_parquet(tmp_path / "run.parquet")["runs/atmd/reduced/tip_in_plane_m/q1_in"].to_numpy()
    assert full.size == 4001 and np.array_equal(full[::8], q)
    assert np.max(np.abs(full)) == pytest.approx(out["tip_in_plane_m"]["peak"], rel=1e-12)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.parquet", "run.rrd"]


def test_own_tuning_puts_the_rotating_damper_at_the_models_own_in_plane_frequency(nrel):
    # --tuning own: Luft damping at the reduced model's own rotating in-plane frequency (Floquet,
    # 12.1 rpm), rotation-corrected; the damper's mode (the model's own frozen-time modes, blades
    # stiffened so it decouples) sits there
    from reduced_model import natural_frequencies, system_for
    from validation.runs import RunOptions, devices_for
    f_own = natural_frequencies(system_for(Case(nrel, make_devices("none", nrel), rpm=12.1)))["blade_in_plane_hz"]
    dev = devices_for(nrel, RunOptions(device="tmd", tuning="own"))
    w = _damper_mode_rad_s(nrel, dev)
    assert w == pytest.approx(2 * math.pi * f_own, rel=2e-3)
