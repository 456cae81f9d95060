"""The time integrator: invariants, convergence order, an independent integration, failures."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from reduced_model import matrices as mx
from reduced_model.dofs import ALL_DOFS
from reduced_model.held_control import no_estimator
from reduced_model.integrator import newmark, one_way_arguments
from reduced_model.model import simulate, system_for
from reduced_model.parameters import ModelOptions, build_parameters
from reduced_model.statespace import ReducedSystem
from turbine.case import Case, GeneralizedLoads, StateFeedback
from turbine.devices import make_devices
from turbine.lqr import lqr_design

NO_U = (np.zeros((4, 24)), np.full(4, np.inf), np.array([1, 3, 5, 7]))


def _run(p, pinned, dt, T, q0, v0=None, F=None, G=None):
    n = int(round(T / dt))
    F = np.zeros((n + 1, 12)) if F is None else F
    G = NO_U[0] if G is None else G
    return newmark(p, pinned, dt, n, F, q0, np.zeros(12) if v0 is None else v0, G, NO_U[1], NO_U[2], 1e3,
                   np.zeros((n + 1, 4)), *one_way_arguments(), np.zeros((0, 4, 24)), np.zeros(n + 1, np.int64), no_estimator())


def _energy(p, pinned, q, v):
    M, C, K = (np.zeros((12, 12)) for _ in range(3))
    mx.assemble(0.0, p, M, C, K)
    f = np.zeros(12)
    mx.forcing(0.0, p, f)
    a = ~pinned
    M, K, f = M[np.ix_(a, a)], K[np.ix_(a, a)], f[a]
    qa, va = q[:, a], v[:, a]
    cab = np.array([mx.cable_energy(np.where(a, 0, 0) + qq_full, p) for qq_full in q])
    return (0.5 * np.einsum("ti,ij,tj->t", va, M, va) + 0.5 * np.einsum("ti,ij,tj->t", qa, K, qa)
            - qa @ f + cab)


def _q0():
    q0 = np.zeros(12)
    q0[[0, 2, 4]] = [0.8, -0.4, 0.3]
    q0[[1, 3, 5, 7]] = [0.3, -0.2, 0.1, 0.05]
    q0[[8, 9, 10]] = [1.5, 0.5, -1.0]
    q0[6], q0[11] = 0.05, 0.1
    return q0


def test_parked_undamped_energy_is_conserved_over_600_s(nrel):
    p = ReducedSystem(build_parameters(nrel, make_devices("tmd", nrel), 0.0), True).gyroscopic_only().p
    pinned = np.zeros(12, bool)
    q, v, u, fc, status, _ = _run(p, pinned, 0.01, 600.0, _q0())
    assert status == 0
    E = _energy(p, pinned, q, v)
    assert np.max(np.abs(E - E[0])) / abs(E[0]) < 1e-6


def test_rotating_jacobi_integral_with_nacelle_held_and_no_gravity(nrel):
    # docs/model.md §4: at constant Omega with the nacelle held and no gravity, T2 - T0 + V is conserved
    dev = make_devices("ccatmd", nrel, cable_tension_n=200e3)
    p = ReducedSystem(build_parameters(nrel, dev, 12.1, ModelOptions(cable="consistent", gravity=False)),
                      True).gyroscopic_only().p
    pinned = np.zeros(12, bool)
    pinned[[6, 11]] = True
    q0 = _q0()
    q0[[6, 11]] = 0.0
    q, v, *_ , status, _ = _run(p, pinned, 0.01, 600.0, q0)
    assert status == 0
    E = _energy(p, pinned, q, v)
    # the cable's potential is not quadratic, so the trapezoidal rule keeps it to O(dt^2), bounded
    assert np.max(np.abs(E - E[0])) / abs(E[0]) < 1e-6


def _forced_case(nrel, duration, dt):
    dev = make_devices("ccatmd", nrel, cable_tension_n=200e3)
    t = np.arange(0, duration + 1e-9, 1e-3)
    loads = GeneralizedLoads(t, {
        "q1_in": 2e4 + 5e3 * np.sin(1.3 * t), "q2_in": 2e4 + 5e3 * np.sin(1.3 * t + 2.1),
        "q3_in": 2e4 + 5e3 * np.sin(1.3 * t + 4.2), "q1_out": 1.2e5 + 1e4 * np.sin(0.7 * t),
        "q2_out": 1.2e5 + 1e4 * np.cos(0.9 * t), "q3_out": np.full_like(t, 1.2e5), "qn_out": 3.6e5 + 2e4 * np.sin(0.5 * t)})
    base = Case(nrel, dev, rpm=12.1, duration_s=duration, dt_s=dt, loads=loads)
    s = system_for(base)
    d = lqr_design(s.state_matrix(0.0), s.input_state_matrix(0.0))
    return Case(nrel, dev, rpm=12.1, duration_s=duration, dt_s=dt, loads=loads,
                controller=StateFeedback(s.embed_gain(d.gain), "frozen t=0"))


def test_second_order_convergence_under_dt_refinement(nrel):
    T = 20.0
    ref = simulate(_forced_case(nrel, T, 0.000625))
    errs = []
    for dt in (0.02, 0.01, 0.005):
        r = simulate(_forced_case(nrel, T, dt))
        stride = int(round(dt / 0.000625))
        errs.append(np.max(np.abs(r.q - ref.q[:, ::stride])))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.85) & (orders < 2.15)), orders


def test_agrees_with_an_independent_scipy_integration(nrel):
    """Same equations, integrated by DOP853 from the sympy-free first-order form."""
    T = 10.0
    case = _forced_case(nrel, T, 0.001)
    r = simulate(case)
    s = system_for(case)
    G = case.controller.gain
    lt = case.loads

    def rhs(t, x):
        q = x[:12]
        v = x[12:]
        M, C, K = (np.zeros((12, 12)) for _ in range(3))
        mx.assemble(t, s.p, M, C, K)
        f = np.zeros(12)
        mx.forcing(t, s.p, f)
        for k, vals in lt.values.items():
            f[ALL_DOFS.index(k)] += np.interp(t, lt.time_s, vals)
        mx.cable_forces(q, s.p, f, np.zeros((12, 12)), False)
        u = -G @ x
        f[[1, 3, 5, 7]] += u
        return np.concatenate([v, np.linalg.solve(M, f - C @ v - K @ q)])

    sol = solve_ivp(rhs, (0, T), np.zeros(24), method="Radau", rtol=1e-9, atol=1e-11,
                    t_eval=r.t[::1000])
    assert sol.success
    err = np.max(np.abs(sol.y[:12] - r.q[:, ::1000]), axis=1)
    scale = np.max(np.abs(r.q), axis=1)
    assert np.all(err <= 2e-4 * scale + 1e-7), err / scale


def test_a_diverging_run_is_marked_failed_with_time_and_dof(nrel):
    dev = make_devices("atmd", nrel)
    G = np.zeros((4, 24))
    G[0, 1] = -1e6   # a negative spring of 1 MN/m on damper 1: grows at about 43 rad/s
    t = np.arange(0, 60.01, 0.01)
    case = Case(nrel, dev, rpm=12.1, duration_s=60, loads=GeneralizedLoads(t, {"q1_in": np.full_like(t, 1e3)}),
                controller=StateFeedback(G))
    r = simulate(case)
    assert r.failed
    assert "t = " in r.message and ("d1" in r.message or "q1_in" in r.message)
    assert r.t[-1] < 60.0
    with pytest.raises(Exception, match="divergence|NaN"):
        simulate(case, raise_on_failure=True)
