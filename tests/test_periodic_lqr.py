"""The periodic LQR (turbine/periodic_lqr.py) against outside solutions: python-control's dlqr and
lqr on a time-invariant system, and a scalar periodic Riccati equation solved independently
through its Hamiltonian system."""
import math

import control as ct
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from turbine.constants import PAPER_ROTOR_SPEED_RPM, RPM_TO_RAD_S
from turbine.periodic_lqr import discretize_step, periodic_lqr


def _lti(seed=3, n=4, m=2):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) - 0.2 * np.eye(n)       # some unstable modes
    B = rng.normal(size=(n, m))
    Q = np.diag(rng.uniform(0.5, 2.0, n))
    R = np.diag(rng.uniform(0.1, 1.0, m))
    return A, B, Q, R


def test_a_time_invariant_system_gives_dlqr_of_the_same_sampling_and_tends_to_lqr():
    A, B, Q, R = _lti()
    T = 2.0
    res = periodic_lqr(lambda t: A, lambda t: B, Q, R, T, steps=100)
    Phi, G, Qd, Nd, Rd = discretize_step(A, B, Q, R, T / 100)
    Kd, Sd, _ = ct.dlqr(Phi, G, Qd, Rd, Nd)
    for k in (0, 37, 99):
        np.testing.assert_allclose(res.gain[k], Kd, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(res.riccati[0], Sd, rtol=1e-8)
    Kc, Sc, Ec = ct.lqr(A, B, Q, R)
    errs = []
    for steps in (100, 200, 400):
        r = periodic_lqr(lambda t: A, lambda t: B, Q, R, T, steps=steps)
        errs.append(np.linalg.norm(r.riccati[0] - Sc) / np.linalg.norm(Sc))
    assert errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5      # second order: A, B at the midpoints
    assert errs[-1] < 1e-4
    mult = np.sort(np.abs(r.floquet_multipliers))
    np.testing.assert_allclose(mult, np.sort(np.abs(np.exp(Ec * T))), rtol=5e-3)


def _scalar_periodic_solution(a, b, q, r, T):
    """p(0) of -p' = 2 a(t) p - (b^2/r) p^2 + q, periodic and stabilizing: p = y/x on the stable
    solution of the Hamiltonian system [x, y]' = [[a, -b^2/r], [-q, -a]] [x, y] (its monodromy's
    eigenvector of the multiplier inside the unit circle)."""
    c = b * b / r

    def f(t, z):
        x = z.reshape(2, 2)
        H = np.array([[a(t), -c], [-q, -a(t)]])
        return (H @ x).ravel()
    M = solve_ivp(f, (0.0, T), np.eye(2).ravel(), rtol=1e-12, atol=1e-12, method="DOP853").y[:, -1].reshape(2, 2)
    w, v = np.linalg.eig(M)
    s = v[:, int(np.argmin(np.abs(w)))]
    return float(np.real(s[1] / s[0]))


def test_a_scalar_periodic_riccati_equation_matches_its_hamiltonian_solution():
    T = 2 * math.pi / (PAPER_ROTOR_SPEED_RPM * RPM_TO_RAD_S)             # one revolution at 12.1 rpm
    om = 2 * math.pi / T
    a = lambda t: 0.3 + 0.8 * math.cos(om * t)               # unstable on average, sign-changing
    b, q, r = 1.5, 2.0, 0.5
    p0 = _scalar_periodic_solution(a, b, q, r, T)
    errs = []
    for steps in (200, 400, 800):
        res = periodic_lqr(lambda t: np.array([[a(t)]]), lambda t: np.array([[b]]), np.array([[q]]), np.array([[r]]),
                           T, steps=steps)
        errs.append(abs(res.riccati[0][0, 0] - p0) / p0)
        assert np.all(np.abs(res.floquet_multipliers) < 1.0)
    assert errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5
    assert errs[-1] < 1e-4
    # the gain is periodic and follows a(t): larger where the open loop is less stable
    K = res.gain[:, 0, 0]
    assert K[0] > K[len(K) // 2]
    assert res.gain_at(T + 1e-9)[0, 0] == pytest.approx(K[0])


def test_on_the_rotor_the_periodic_lqr_tends_to_the_multiblade_one(nrel):
    """The reduced model's ATMD system at 12.1 rpm, Q = I, R = 1e-6 I: the periodic LQR (a
    sampled-data design, held over each step) approaches the LQR designed in multi-blade
    coordinates on the averaged system as its step shrinks (Stol et al. 2009 found the two
    almost identical on a three-bladed rotor); at the paper's R = 1e-10 the closed loop is
    faster than a 200-step hold and the two part (docs/vibration.md)."""
    from reduced_model.model import system_for
    from reduced_model.periodic_design import mbc_lqr_gain
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(nrel, RunOptions(device="atmd", duration_s=10.0, ti=0.0, weights="paper",
                                             cable="consistent"))
    s = system_for(case)
    Q, R = np.eye(2 * s.n), 1e-6 * np.eye(4)
    _, K_mbc = mbc_lqr_gain(s, Q, R)
    ts = np.arange(24) * s.period_s / 24
    diff = []
    for steps in (200, 800):
        per = periodic_lqr(s.state_matrix, s.input_state_matrix, Q, R, s.period_s, steps=steps)
        assert np.all(np.abs(per.floquet_multipliers) < 1.0)
        diff.append(max(np.linalg.norm(per.gain_at(t) - K_mbc(t)) / np.linalg.norm(K_mbc(t)) for t in ts))
    assert diff[1] < 0.5 * diff[0] and diff[1] < 0.1


def test_a_constant_gain_table_runs_as_the_constant_gain(nrel):
    """The periodic-gain path of both models' feedback: a table equal to the gain at every step
    leaves the reduced model's run as the constant gain's, to the last bit."""
    from dataclasses import replace

    from reduced_model import simulate
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(nrel, RunOptions(device="atmd", duration_s=20.0, ti=0.1, weights="paper"))
    fb = case.controller
    table = np.repeat(np.asarray(fb.gain)[None], 50, axis=0)
    a = simulate(case)
    b = simulate(replace(case, controller=replace(fb, gain_table=table, gain_period_s=60.0 / PAPER_ROTOR_SPEED_RPM)))
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.u, b.u)


def test_periodic_and_multiblade_lqr_reduce_the_vibration_alike(nrel):
    """The periodic LQR and the multi-blade LQR (Stol et al. 2009 found them almost identical),
    run in the reduced model on the same turbulent case about the same periodic orbit, reduce
    the in-plane vibration within 2 points of each other (Q = I, R = 1e-6 I; 120 s, TI 10 %)."""
    from dataclasses import replace

    from reduced_model import simulate
    from reduced_model.design import periodic_orbit
    from reduced_model.periodic_design import periodic_feedback
    from turbine.vibration import vibration_stats
    from validation.runs import RunOptions, build_case
    o = RunOptions(device="atmd", wind_m_s=12.0, ti=0.1, seed=7, pitch_deg=0.0, duration_s=120.0, aero="two-way",
                   cable="consistent", weights="paper")
    case, _, _ = build_case(nrel, o)
    none, _, _ = build_case(nrel, replace(o, device="none"))

    def vib(res):
        k = res.t >= 30.0
        return vibration_stats(res.dof("q1_in")[k], res.t[k], 12.1)["vibration_std"]
    v0 = vib(simulate(none))
    orbit = periodic_orbit(case)
    red = {kind: 100 * (1 - vib(simulate(replace(case, controller=periodic_feedback(case, kind, beta=1e-6,
                                                                                   orbit=orbit)))) / v0)
           for kind in ("mbc", "periodic")}
    assert abs(red["mbc"] - red["periodic"]) < 2.0, red


def test_about_the_orbit_a_periodic_gain_spends_no_force_in_steady_wind(nrel):
    """In steady wind the passive orbit is the whole response, so a controller about it, with a
    constant or a periodic gain, has nothing to act on: its 1P force is under 0.1 % of the same
    design's about the static deflection (which fights the sag)."""
    import math
    from dataclasses import replace

    from reduced_model import simulate
    from reduced_model.design import design_lqr, periodic_orbit
    from reduced_model.periodic_design import periodic_feedback
    from turbine.vibration import harmonic_1p
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(nrel, RunOptions(device="atmd", wind_m_s=12.0, ti=0.0, pitch_deg=0.0, duration_s=60.0,
                                             aero="two-way", cable="consistent", weights="paper"))
    orbit = periodic_orbit(case)

    def force_1p(fb):
        r = simulate(replace(case, controller=fb))
        k = r.t >= 30.0
        return harmonic_1p(r.u[0][k], PAPER_ROTOR_SPEED_RPM * RPM_TO_RAD_S * r.t[k])[1]
    static = force_1p(design_lqr(case, "averaged", beta=1e-6)[0])
    for kind in ("mbc", "periodic"):
        assert force_1p(periodic_feedback(case, kind, beta=1e-6, orbit=orbit)) < 1e-3 * static, kind
