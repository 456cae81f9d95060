"""The steady Kalman filter against python-control and the continuous limit, the LQG loop's
closed-loop multipliers, and a reduced run with the loop from the blade's signals."""
from dataclasses import replace

import control as ct
import numpy as np
import pytest

from reduced_model.design import design_lqr, design_matrices
from reduced_model.model import simulate
from reduced_model.observer_design import lqg_feedback, lqg_floquet
from turbine.case import Case
from turbine.devices import make_devices
from turbine.errors import ModelInputError
from turbine.kalman import Estimator, process_noise_covariance
from turbine.result import DOF_NAMES
from turbine.sensors import SENSOR_NAMES, collocated_split, noise_std, sensor_matrices


def _small_plant():
    """A lightly damped two-mass chain: x = [x1, x2, v1, v2], a force on mass 2, signals the
    position of mass 1 and the velocity change of mass 2."""
    k, c, m = 4.0, 0.05, 1.0
    K = np.array([[2 * k, -k], [-k, k]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-K / m, -c * np.eye(2)]])
    B = np.array([[0.0], [0.0], [0.0], [1.0]])
    G = np.array([[0.0], [0.0], [1.0], [0.0]])
    Sx = np.array([[1.0, 0, 0, 0], [0, 0, 0, 0]])
    Sv = np.array([[0.0, 0, 0, 0], [0, 0, 0, 1.0]])
    return A, B, G, Sx, Sv


def test_filter_is_control_dlqe_of_the_held_model():
    """The a-priori covariance is control.dlqe's: the predictor gain Phi M equals its L."""
    A, B, G, Sx, Sv = _small_plant()
    h = 0.01
    est = Estimator(A, B, G, np.eye(1) * 0.3, Sx, Sv, np.diag([1e-4, 4e-2]))
    de = est.discrete(h)
    Qd = process_noise_covariance(A, G @ est.W @ G.T, h)
    L, _, _ = ct.dlqe(de.Phi, np.eye(4), de.C, Qd, est.V)
    assert np.allclose(de.Phi @ de.M, L, rtol=1e-8, atol=1e-12)
    assert np.max(np.abs(de.error_eigs)) < 1.0


def test_filter_tends_to_control_lqe_as_the_sample_shrinks():
    """With V = Vc / h the sampled filter is the Kalman-Bucy filter of (A, G, Sx + Sv A, W, Vc)
    in the limit: M / h -> control.lqe's gain, the error shrinking with h."""
    A, B, G, Sx, Sv = _small_plant()
    W, Vc = np.eye(1) * 0.3, np.diag([1e-4, 4e-2])
    C = Sx + Sv @ A
    Lc, _, _ = ct.lqe(A, G, C, W, Vc)
    err = []
    for h in (1e-2, 1e-3):
        de = Estimator(A, B, G, W, Sx, Sv, Vc / h).discrete(h)
        err.append(np.max(np.abs(de.M / h - Lc)) / np.max(np.abs(Lc)))
    assert err[1] < 0.02
    assert err[1] < 0.2 * err[0]


def test_process_noise_covariance_of_a_scalar_mode():
    """x' = -a x + w: Qd = q (1 - e^{-2ah}) / (2a) (the closed form of Van Loan's integral)."""
    a, q, h = 0.7, 2.0, 0.3
    Qd = process_noise_covariance(np.array([[-a]]), np.array([[q]]), h)
    assert Qd[0, 0] == pytest.approx(q * (1 - np.exp(-2 * a * h)) / (2 * a), rel=1e-12)


def test_sensor_maps_read_the_blade():
    """Accelerometer at x0: phi_in(x0); stroke rate: the stroke's change; root moment: EI phi''(0)."""
    from turbine import load_turbine
    tb = load_turbine()
    c = Case(tb, make_devices("atmd", tb), rpm=12.1)
    Sx, Sv = sensor_matrices(c)
    assert Sx.shape == Sv.shape == (len(SENSOR_NAMES), 24)
    x0 = c.devices.blade[0].location_m
    assert Sv[SENSOR_NAMES.index("a2_in"), 12 + 2] == pytest.approx(float(tb.blade.phi_in(x0)))
    assert Sv[SENSOR_NAMES.index("d3_rate"), 5] == 1.0
    ei = float(np.interp(0.0, tb.sections.x_m, tb.sections.ei_in))
    assert Sx[SENSOR_NAMES.index("m1_edge"), 0] == pytest.approx(ei * float(tb.blade.phi_in.curvature(0.0)))
    # signals_of on a known motion: a stroke growing at 0.3 m/s reads that rate over any sample,
    # the accelerometer reads the tip's velocity change times phi_in(x0), the stroke itself
    from turbine.sensors import signals_of
    h, d1, q1 = 0.01, DOF_NAMES.index("d1"), DOF_NAMES.index("q1_in")
    x_before, x = np.zeros(24), np.zeros(24)
    x_before[d1], x[d1] = 0.2, 0.2 + 0.3 * h
    x_before[12 + q1], x[12 + q1] = 1.0, 1.5
    y = signals_of(Sx, Sv, x, x_before, h)
    assert y[SENSOR_NAMES.index("d1_rate")] == pytest.approx(0.3, rel=1e-12)
    assert y[SENSOR_NAMES.index("d1")] == pytest.approx(0.2 + 0.3 * h, rel=1e-12)
    assert y[SENSOR_NAMES.index("a1_in")] == pytest.approx(0.5 / h * float(tb.blade.phi_in(x0)), rel=1e-12)
    assert np.all(noise_std() > 0)
    with pytest.raises(ModelInputError, match="sensor noise scale"):
        noise_std(0.0)


@pytest.fixture(scope="module")
def atmd_free_decay():
    """The reduced ATMD, no loads and no gravity (a free decay), LQR at R = 1e-6 I, its LQG loop."""
    from turbine import load_turbine
    tb = load_turbine()
    c = Case(tb, make_devices("atmd", tb), rpm=12.1, duration_s=20.0, initial="rest", gravity=False)
    fb, _ = design_lqr(c, "averaged", beta=1e-6)
    c = replace(c, controller=fb)
    return c, replace(c, controller=lqg_feedback(c, fb, seed=3))


def test_lqg_loop_is_stable_with_margins(atmd_free_decay):
    """The LQG loop's multipliers on the periodic plant inside the unit circle, with a gain
    margin at least 2 each way; the open loop is already stable, so does a loop of zero gain."""
    _, c = atmd_free_decay
    r = lqg_floquet(c, c.controller, gain_factors=(1.0,))
    assert r["stable"] and r["max_multiplier"][1.0] < 1.0
    assert r["gain_margin_upper"] >= 2.0 and r["gain_margin_lower"] <= 0.5


def test_lqg_run_tracks_the_full_state_run(atmd_free_decay):
    """A free decay from an in-plane tip velocity, run through the filter from the signals
    (with their noise) decays like the full-state loop: the blade-1 tip after 10 s is within
    25 % of it in std, and far below the initial swing."""
    full, lqg = atmd_free_decay
    v0 = np.zeros(12)
    v0[0] = 0.5
    a, b = simulate(full, v0=v0), simulate(lqg, v0=v0)
    assert not b.failed
    late = a.t > 10
    sa, sb = np.std(a.dof("q1_in")[late]), np.std(b.dof("q1_in")[late])
    assert sb == pytest.approx(sa, rel=0.25)
    assert np.max(np.abs(b.dof("q1_in")[late])) < 0.5 * np.max(np.abs(b.dof("q1_in")))


def test_collocated_split_is_the_own_stroke_and_rate():
    A = np.arange(96.0).reshape(4, 24) + 1
    G_col, G_est = collocated_split(A)
    assert np.array_equal(G_col + G_est, A)
    assert np.count_nonzero(G_col) == 8 and G_col[2, 5] == A[2, 5] and G_col[3, 19] == A[3, 19]


def test_estimator_needs_a_constant_gain():
    from turbine import load_turbine
    tb = load_turbine()
    c = Case(tb, make_devices("atmd", tb), rpm=12.1)
    _, A, B = design_matrices(c, "averaged")
    fb, _ = design_lqr(c, "averaged", beta=1e-6)
    fb = replace(fb, gain_table=np.tile(fb.gain, (4, 1, 1)), gain_period_s=5.0)
    with pytest.raises(ModelInputError, match="constant gain"):
        lqg_feedback(c, fb)


def test_learned_periodic_mean_takes_the_1p_out_of_the_command():
    """Gravity and no wind, regulated about the unloaded point: the filter reads the 1P sag as
    a deviation and the estimate's force starts pushing at 1P; its learned azimuth-synchronous
    mean (turbine/sensors.py) removes that in a few revolutions (lambda = 0.2 a revolution).
    The estimate's force is the command less the collocated part, u + G_col x (x_ref = 0)."""
    from turbine import load_turbine
    from turbine.constants import RPM_TO_RAD_S
    from turbine.vibration import harmonic_1p
    tb = load_turbine()
    c = Case(tb, make_devices("atmd", tb), rpm=12.1, duration_s=150.0, initial="rest", gravity=True)
    fb, _ = design_lqr(c, "averaged", beta=1e-6)
    c = replace(c, controller=lqg_feedback(c, fb, seed=3))
    r = simulate(c)
    assert not r.failed
    T = 60 / 12.1
    G_col, _ = collocated_split(c.controller.gain)
    u_est = r.u + G_col @ np.vstack([r.q, r.qd])

    def force_1p(a, b):
        k = (r.t >= a * T) & (r.t < b * T)
        return harmonic_1p(u_est[0][k], 12.1 * RPM_TO_RAD_S * r.t[k])[1]
    first, last = force_1p(1, 3), force_1p(26, 30)
    assert first > 100.0
    assert last < 0.05 * first

