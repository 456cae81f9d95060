"""The Exudyn multibody model: frequencies against an independent beam FE, the paper and the NREL
report, convergence under refinement, centrifugal stiffening, loads, cables, failure reporting."""
import math
from dataclasses import replace

import numpy as np
import pytest

from multibody_model import MultibodyOptions, simulate
from multibody_model.assembly import load_weights
from multibody_model.frequencies import fit_damped_frequency, natural_frequencies, parked_modes
from turbine.case import Case, StateFeedback
from turbine.constants import NREL_TOWER_FA_HZ, NREL_TOWER_SS_HZ, PAPER_BLADE_IN_PLANE_HZ, PAPER_BLADE_OUT_OF_PLANE_HZ
from turbine.devices import make_devices

from beam_fe import blade_frequencies


def _fe(nrel, rpm=0.0):
    d = nrel.deck.blades[0]
    L = nrel.blade_length_m
    f, kinds = blade_frequencies(d.span_fraction * L, d.mass_per_length, d.edge_stiffness, d.flap_stiffness,
                                 d.structural_twist_rad, n_el=120, omega=rpm * math.pi / 30,
                                 hub_radius=nrel.hub_radius_m)
    return (next(x for x, k in zip(f, kinds) if k == "out"), next(x for x, k in zip(f, kinds) if k == "in"))


@pytest.fixture(scope="module")
def parked(nrel):
    return parked_modes(nrel)


def _lowest(modes, group):
    return min(m["frequency_hz"] for m in modes if m["group"] == group)


def test_parked_blade_modes_match_an_independent_beam_fe(nrel, parked):
    # the lowest blade modes of the assembled rotor are the uncoupled ones (hub rotation held,
    # cyclic flap / collective edge do not move the nacelle): a clamped blade, as in the FE
    flap_fe, edge_fe = _fe(nrel)
    assert _lowest(parked, "blade_out_of_plane") == pytest.approx(flap_fe, rel=0.01)
    assert _lowest(parked, "blade_in_plane") == pytest.approx(edge_fe, rel=0.01)


def test_parked_frequencies_against_paper_and_nrel(nrel):
    f = natural_frequencies(nrel, 0.0)
    assert f["blade_in_plane_hz"] == pytest.approx(PAPER_BLADE_IN_PLANE_HZ, rel=0.05)
    assert f["blade_out_of_plane_hz"] == pytest.approx(PAPER_BLADE_OUT_OF_PLANE_HZ, rel=0.05)
    assert f["tower_side_side_hz"] == pytest.approx(NREL_TOWER_SS_HZ, rel=0.03)
    assert f["tower_fore_aft_hz"] == pytest.approx(NREL_TOWER_FA_HZ, rel=0.03)
    assert len(f["blade_in_plane_all_hz"]) == 3 and len(f["blade_out_of_plane_all_hz"]) == 3


def test_frequencies_converge_under_refinement(nrel, parked):
    fine = parked_modes(nrel, MultibodyOptions(n_elements=48))
    for g in ("blade_in_plane", "blade_out_of_plane"):
        assert _lowest(parked, g) == pytest.approx(_lowest(fine, g), rel=0.005)
    # and the error falls with refinement (lumped mass converges from below)
    coarse = parked_modes(nrel, MultibodyOptions(n_elements=12))
    for g in ("blade_in_plane", "blade_out_of_plane"):
        assert abs(_lowest(coarse, g) - _lowest(fine, g)) > abs(_lowest(parked, g) - _lowest(fine, g))


def test_damped_sinusoid_fit_recovers_a_known_signal():
    dt = 0.01
    t = np.arange(4000) * dt
    x = 0.3 * np.exp(-0.02 * 2 * np.pi * 0.73 * t) * np.cos(2 * np.pi * 0.73 * t + 0.4) \
        + 0.1 * np.exp(-0.01 * 7 * t) * np.cos(7 * t)
    f, z = fit_damped_frequency(x, dt, 0.6, 0.9)
    # decay rate sigma = 0.02 * 2 pi 0.73 at damped frequency 0.73 Hz: zeta = sigma / |lambda|
    assert f == pytest.approx(0.73, rel=1e-4)
    assert z == pytest.approx(0.02 / math.sqrt(1 + 0.02**2), rel=0.02)


def test_load_weights_are_consistent_nodal_loads():
    xn = np.linspace(0.0, 61.5, 25)
    xs = np.array([0.0, 5.0, 13.0, 30.0, 44.0, 55.0, 61.5])
    W = load_weights(xn, xs)
    p = 100.0 + 20.0 * xs           # linear distributed load [N/m]
    F = W @ p
    assert F.sum() == pytest.approx(100.0 * 61.5 + 10.0 * 61.5**2, rel=1e-6)       # resultant
    assert (F * xn).sum() == pytest.approx(50.0 * 61.5**2 + 20.0 / 3 * 61.5**3, rel=2e-3)  # moment


def _short_case(nrel, kind, **kw):
    dev = make_devices(kind, nrel, cable_tension_n=kw.pop("tension", 200e3))
    return Case(nrel, dev, duration_s=kw.pop("duration_s", 2.0), **kw)


FAST = MultibodyOptions(spin_up_s=3.0, settle_s=3.0)


def test_cable_preload_compresses_the_outer_blade_as_its_axial_stiffness_says(nrel):
    # parked, no gravity, no wind: the cable's only effect is to compress the blade between the
    # damper (x0) and the tip by T(0) int_x0^L dx / EA(x), EA from the report's Table 2-1 (a closed
    # form); the calibration brings T(0) to T_cab and then leaves the state alone before t = 0
    from turbine.report_table import read_report_blade_table
    T = 200e3
    dev = make_devices("ccatmd", nrel, cable_tension_n=T)
    res = simulate(Case(nrel, dev, rpm=0.0, duration_s=0.5, gravity=False), MultibodyOptions(spin_up_s=3.0, settle_s=6.0))
    assert not res.failed, res.message
    L = nrel.blade_length_m
    x0 = dev.blade[0].location_m
    rep = read_report_blade_table()
    x = np.linspace(x0, L, 20001)
    compliance = np.trapezoid(1.0 / np.interp(x, rep.span_fraction * L, rep.ea), x)
    fr = res.meta["frames"]
    assert fr["t"][0] == 0.0
    xn = np.linspace(0.0, L, 25)
    k = int(np.argmin(np.abs(xn - x0)))
    span = np.linalg.norm(fr["blades"][0][:, -1] - fr["blades"][0][:, k], axis=1)
    np.testing.assert_allclose((L - x0) - span, res.cable_tension[:, 0] * compliance, rtol=0.02)
    np.testing.assert_allclose(res.cable_tension[:, 0], T, rtol=0.01)
    assert res.cable_tension.shape == (3, res.t.size)
    assert res.dof_names == ("q1_in", "d1", "q2_in", "d2", "q3_in", "d3", "qn_in", "dn_in",
                             "q1_out", "q2_out", "q3_out", "qn_out")


def test_gravity_sag_of_a_parked_horizontal_blade_matches_the_fe(nrel):
    # blade 1 horizontal (azimuth 90 deg: along +Y), parked, gravity only: the in-plane tip
    # deflection (gravity is -Z = -e_j there... e_j = (0, 0, -1), so +q_in) against a static FE solve
    from beam_fe import static_tip_deflection
    case = Case(nrel, make_devices("none", nrel), rpm=0.0, duration_s=0.5, azimuth0_rad=math.pi / 2)
    res = simulate(case, MultibodyOptions(spin_up_s=0.0, settle_s=12.0))
    assert not res.failed, res.message
    d = nrel.deck.blades[0]
    L = nrel.blade_length_m
    w_fe = static_tip_deflection(d.span_fraction * L, d.mass_per_length, d.edge_stiffness, d.flap_stiffness,
                                 d.structural_twist_rad, load_dir="in")
    assert res.dof("q1_in")[-1] == pytest.approx(w_fe[0], rel=0.03)
    assert res.dof("q1_out")[-1] == pytest.approx(w_fe[1], rel=0.10, abs=2e-3)


def test_divergence_is_reported_with_the_time(nrel):
    case = _short_case(nrel, "atmd", duration_s=3.0)
    G = np.zeros((4, 24))
    G[:3, [12, 14, 16]] = -5e6 * np.eye(3)     # positive feedback of tip velocity: pumps energy
    case = replace(case, controller=StateFeedback(G, "destabilising test gain"))
    res = simulate(case, FAST)
    assert res.failed
    assert "t =" in res.message
    assert res.t.size < case.time_s.size


@pytest.mark.slow
def test_centrifugal_stiffening_matches_the_fe(nrel):
    flap0, edge0 = _fe(nrel, 0.0)
    flap1, edge1 = _fe(nrel, 12.1)
    p = natural_frequencies(nrel, 0.0)
    r = natural_frequencies(nrel, 12.1)
    d_flap = 100 * (r["blade_out_of_plane_hz"] / p["blade_out_of_plane_hz"] - 1)
    d_edge = 100 * (r["blade_in_plane_hz"] / p["blade_in_plane_hz"] - 1)
    assert 4.0 < d_flap < 10.0            # flap rises by several percent
    assert 0.2 < d_edge < 1.5             # in-plane by about 1 %
    assert d_flap == pytest.approx(100 * (flap1 / flap0 - 1), abs=1.0)
    assert d_edge == pytest.approx(100 * (edge1 / edge0 - 1), abs=0.5)


@pytest.mark.slow
def test_600_s_ccatmd_run_completes(nrel):
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(nrel, RunOptions(device="ccatmd", tension_n=200e3, duration_s=600.0))
    res = simulate(case)
    assert not res.failed, res.message
    assert res.t[-1] == pytest.approx(600.0)
    # T(0) is a calibration (relaxed toward T_cab, a record in validate; checked parked against the
    # blade's axial compliance above), not asserted here: this test is that 600 s complete
    assert np.all(np.isfinite(res.q)) and np.max(np.abs(res.u)) > 0


def test_structural_damping_matches_the_deck_in_the_first_modes(nrel):
    # BldFlDmp / BldEdDmp = 0.477465 %: free decay of the parked rotor, cyclic flap and edge modes
    case = Case(nrel, make_devices("none", nrel), rpm=0.0, duration_s=30.0, gravity=False)
    res = simulate(case, MultibodyOptions(spin_up_s=2.0, settle_s=4.0),
                   q_pulse=dict(blade_in=2e4, blade_out=2e4, duration_s=0.1, pattern=(1.0, 0.4, -0.7)))
    sl = res.t > 0.3
    qo = np.array([res.dof(f"q{i}_out") for i in (1, 2, 3)])[:, sl]
    qi = np.array([res.dof(f"q{i}_in") for i in (1, 2, 3)])[:, sl]
    _, z_flap = fit_damped_frequency(qo[1] - qo[2], case.dt_s, 0.6, 0.85)
    _, z_edge = fit_damped_frequency(qi[1] - qi[2], case.dt_s, 0.95, 1.25)
    assert z_flap == pytest.approx(0.00477465, rel=0.05)
    assert z_edge == pytest.approx(0.00477465, rel=0.05)


def test_element_damping_matrix_is_a_dashpot_on_the_relative_angular_velocity(rng):
    # invariants of C = B^T D B: symmetric, positive semi-definite, no force for any rigid rotation
    # of the two nodes (their local angular velocities w = R^T Omega), and dissipation dw^T D dw for
    # a relative one
    from exudyn.rigidBodyUtilities import RotationVector2RotationMatrix
    from multibody_model.assembly import blade_damping_matrix, element_rotational_damping
    R0 = RotationVector2RotationMatrix(rng.normal(size=3))
    R1 = R0 @ RotationVector2RotationMatrix([0.05, 0.0, 0.0])        # 0.05 rad of twist between the nodes
    d = np.array([3.0e4, 2.0e5, 7.0e5])
    C = element_rotational_damping(d, R0, R1)
    np.testing.assert_allclose(C, C.T, atol=0)
    assert np.linalg.eigvalsh(C).min() > -1e-9 * d.max()
    for _ in range(5):
        omega = rng.normal(size=3)
        np.testing.assert_allclose(C @ np.concatenate([R0.T @ omega, R1.T @ omega]), 0.0, atol=1e-9 * d.max())
    dw = rng.normal(size=3)                                          # in node 0's frame
    v = np.concatenate([np.zeros(3), R1.T @ R0 @ dw])
    assert v @ C @ v == pytest.approx(dw @ np.diag(d) @ dw, rel=1e-12)
    # assembled over a chain: the element blocks on the angular-velocity coordinates only
    D = blade_damping_matrix([(0, C), (1, C)], 3).toarray()
    assert D.shape == (18, 18)
    assert np.all(D[:3] == 0) and np.all(D[:, 6:9] == 0)
    np.testing.assert_allclose(D[9:12, 9:12], C[3:, 3:] + C[:3, :3])
    # bent by eps, the element spinning rigidly at Omega: the exact relative angular velocity (the
    # connector's, T_bent = T exp(eps)) is zero; the constant matrix leaves dw = (T e^-eps T^T - I)
    # w0, first order: |dw| <= |eps| |Omega| (1 + O(eps)), so a torque of at most d |eps| |Omega|
    eps = np.array([0.0, 0.01, 0.004])
    R1_bent = R1 @ RotationVector2RotationMatrix(eps)
    omega = np.array([1.267, 0.0, 0.0])
    f = C @ np.concatenate([R0.T @ omega, R1_bent.T @ omega])
    bound = d.max() * np.linalg.norm(eps) * np.linalg.norm(omega) * 1.01
    assert np.linalg.norm(f[:3]) <= bound and np.linalg.norm(f[:3]) > 0.1 * bound * d.min() / d.max()


def test_damping_matrix_damps_the_rotating_blade_as_exudyns_own_connectors(nrel):
    # the constant matrix against Exudyn's RigidBodySpringDamper across each element (the exact
    # relative rotation): free decay of the rotor at 12.1 rpm, collective-free flap and edge modes
    out = {}
    for kind in ("connector", "matrix"):
        case = Case(nrel, make_devices("none", nrel), rpm=12.1, duration_s=20.0, gravity=False)
        res = simulate(case, MultibodyOptions(spin_up_s=2.0, settle_s=4.0, element_damping=kind),
                       q_pulse=dict(blade_in=2e4, blade_out=2e4, duration_s=0.1, pattern=(1.0, 0.4, -0.7)))
        sl = res.t > 0.3
        qo = np.array([res.dof(f"q{i}_out") for i in (1, 2, 3)])[:, sl]
        qi = np.array([res.dof(f"q{i}_in") for i in (1, 2, 3)])[:, sl]
        out[kind] = (fit_damped_frequency(qo[1] - qo[2], case.dt_s, 0.6, 0.85),
                     fit_damped_frequency(qi[1] - qi[2], case.dt_s, 0.95, 1.25))
    for (f_c, z_c), (f_m, z_m) in zip(*out.values()):
        assert f_m == pytest.approx(f_c, rel=1e-4)
        assert z_m == pytest.approx(z_c, rel=0.01)


@pytest.mark.slow       # two 20 s multibody runs, one per Exudyn build: run once per change, not on every push
def test_fast_exudyn_build_gives_the_checked_builds_numbers(tmp_path):
    # the CLI loads exudynCPPfast (no range checks, multibody_model/_exudyn.py); the tests run the
    # checked build: a short CCATMD run must give the same tip histories in both, to round-off
    # (the fast build uses AVX2/FMA, so the last bits differ)
    import json
    import os
    import subprocess
    import sys
    code = ("import json, sys; from multibody_model import simulate, MultibodyOptions; "
            "from multibody_model._exudyn import FAST_BUILD; from turbine import load_turbine; "
            "from validation.runs import RunOptions, build_case; tb = load_turbine(); "
            "case, _, _ = build_case(tb, RunOptions(device='ccatmd', tension_n=200e3, duration_s=2.0)); "
            "r = simulate(case, MultibodyOptions(spin_up_s=2.0, settle_s=2.0)); "
            "print(json.dumps({'fast': FAST_BUILD, 'q': r.dof('q1_in').tolist(), 'd': r.dof('d1').tolist()}))")
    out = {}
    for flag in ("1", "0"):
        env = dict(os.environ, CCATMD_EXUDYN_FAST=flag)
        r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        out[flag] = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["1"]["fast"] and not out["0"]["fast"]
    np.testing.assert_allclose(out["1"]["q"], out["0"]["q"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(out["1"]["d"], out["0"]["d"], rtol=0, atol=1e-9)


def test_states_between_long_steps_are_the_cubic_hermite_interpolant():
    # a cubic q(t) and its derivative are reproduced exactly from the step ends (analytic)
    from types import SimpleNamespace
    from multibody_model.driver import StepDriver
    h, n = 0.02, 10
    t = np.arange(n + 1) * 0.01
    q_true = np.outer(2.0 * t**3 - t**2 + 0.5 * t + 0.3, np.ones(12))
    v_true = np.outer(6.0 * t**2 - 2.0 * t + 0.5, np.ones(12))
    d = SimpleNamespace(m=2, n=n, h=h, q=np.full((n + 1, 12), np.nan), qd=np.full((n + 1, 12), np.nan),
                        u=np.zeros((n + 1, 4)), tension=np.zeros((n + 1, 3)), cable_force=np.zeros((n + 1, 3)))
    d.q[::2], d.qd[::2] = q_true[::2], v_true[::2]
    d.u[::2] = t[::2, None]
    StepDriver.fill_between_steps(d)
    np.testing.assert_allclose(d.q, q_true, rtol=0, atol=1e-14)
    np.testing.assert_allclose(d.qd, v_true, rtol=0, atol=1e-12)
    np.testing.assert_allclose(d.u[:, 0], t, atol=1e-15)      # forces: linear between the steps


def test_a_long_step_that_fails_to_converge_is_run_again_at_the_case_dt(nrel, monkeypatch):
    # force Newton to fail at the 0.02 s step only (one iteration allowed): the run is repeated at
    # 0.01 s with the normal settings and says so; its result equals a run made at 0.01 s directly
    import multibody_model.model as mm
    orig = mm.simulation_settings

    def strict_at_long_steps(dt, *a, **k):
        ss = orig(dt, *a, **k)
        if dt > 0.015:
            ss.timeIntegration.newton.maxIterations = 1
            ss.timeIntegration.newton.relativeTolerance = 1e-14
            ss.timeIntegration.newton.absoluteTolerance = 1e-14
        return ss
    monkeypatch.setattr(mm, "simulation_settings", strict_at_long_steps)
    case = Case(nrel, make_devices("none", nrel), duration_s=0.4, gravity=False)
    res = simulate(case, FAST)
    assert not res.failed, res.message
    assert "run again at 0.01 s" in res.meta["step_fallback"]
    direct = simulate(case, replace(FAST, step_multiple=1))
    np.testing.assert_array_equal(res.dof("q1_in"), direct.dof("q1_in"))
