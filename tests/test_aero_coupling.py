"""Two-way aerodynamics (turbine/aero_coupling.py) in both models: the generalized damping against
finite differences of the nonlinear frozen-induction loads pushed through the loads' own
generalization, the first-order error, zero velocity = one-way, free decays against the
linearized prediction."""
from dataclasses import replace

import numpy as np
import pytest

from reduced_model import simulate
from turbine.aero_coupling import MODAL_WEIGHTS, derivative_table, generalized_damping, modal_weights
from turbine.aero_damping import frozen_induction_loads
from turbine.bem import solve_bem
from turbine.case import Case
from turbine.devices import make_devices
from turbine.errors import ModelInputError
from turbine.loads import aero_for, generalized_loads, make_loads
from validation.damping import decay_damping, predicted_damping, steady_case

OM = 12.1 * np.pi / 30
PITCH = 3.83


def _steady(nrel, wind=12.0, pitch=PITCH):
    aero = aero_for(nrel)
    th = np.radians(pitch)
    U = np.full(aero.span_m.size, wind)
    res = solve_bem(aero, U, OM, th)
    return aero, th, U, res


def test_generalized_damping_is_the_derivative_of_the_generalized_loads(nrel):
    """-dQ/dq' of every DOF by central differences of the nonlinear frozen-induction loads, the
    section velocities built from the DOF velocity by the mode shapes and the nacelle's motion,
    generalized by turbine.loads.generalized_loads (not by the code under test)."""
    aero, th, U, res = _steady(nrel)
    tab = derivative_table(aero, 11.0, 13.0, OM, th)
    b = nrel.blade
    x = aero.span_m
    psi = np.array([0.3, 0.3 + 2 * np.pi / 3, 0.3 + 4 * np.pi / 3])
    C = generalized_damping(tab, np.tile(U, (3, 1)), modal_weights(x, b.phi_in, b.phi_out), psi)
    t = np.array([0.3 / OM])       # generalized_loads takes psi = OM t for blade 1
    names = [f"q{i}_in" for i in (1, 2, 3)] + [f"q{i}_out" for i in (1, 2, 3)] + ["qn_in", "qn_out"]
    from reduced_model.dofs import ALL_DOFS

    def Q(dof, v):
        vin = np.zeros((3, x.size))
        vout = np.zeros((3, x.size))
        if dof == "qn_in":
            vin += np.cos(psi)[:, None] * v
        elif dof == "qn_out":
            vout += v
        else:
            i = int(dof[1]) - 1
            (vin if dof.endswith("_in") else vout)[i] = v * (b.phi_in(x) if dof.endswith("_in") else b.phi_out(x))
        pN, pT = frozen_induction_loads(aero, res.a, res.a_prime, U, OM, th, vout, vin)
        g = generalized_loads(nrel, x, pN[None], pT[None], t, OM)
        return np.array([g[n][0] if n in g else 0.0 for n in ALL_DOFS])
    h = 1e-3
    for dof in names:
        ref = -(Q(dof, h) - Q(dof, -h)) / (2 * h)
        got = C[:, ALL_DOFS.index(dof)]
        assert np.allclose(got, ref, rtol=2e-4, atol=1e-3 * np.max(np.abs(ref))), dof


def test_first_order_error_is_second_order_in_the_velocity(nrel):
    """Linear vs nonlinear frozen-induction generalized force increments for tip velocities along
    the mode shapes: the relative error of the increment halves with the velocity (a second-order
    remainder)."""
    aero, th, U, res = _steady(nrel)
    tab = derivative_table(aero, 11.0, 13.0, OM, th)
    b = nrel.blade
    x = aero.span_m
    p0 = frozen_induction_loads(aero, res.a, res.a_prime, U, OM, th)
    d = tab.at(U)
    W = modal_weights(x, b.phi_in, b.phi_out)
    w_in, w_out = W[:, MODAL_WEIGHTS.index("A_in")], W[:, MODAL_WEIGHTS.index("A_out")]   # int L_s phi dx

    def rel_err(v):
        vi, vo = v * b.phi_in(x), v * b.phi_out(x)
        pn, pt = frozen_induction_loads(aero, res.a, res.a_prime, U, OM, th, vo, vi)
        ln, lt = p0[0] + d[:, 0] * vo + d[:, 1] * vi, p0[1] + d[:, 2] * vo + d[:, 3] * vi
        return np.array([((ln - p0[0]) @ w_out) / ((pn - p0[0]) @ w_out) - 1,
                         ((lt - p0[1]) @ w_in) / ((pt - p0[1]) @ w_in) - 1])
    e1, e2 = rel_err(0.25), rel_err(0.5)
    assert np.allclose(e2 / e1, 2.0, rtol=0.05)


def _loads(nrel, duration=20.0, ti=0.1):
    return make_loads(nrel, 12.0, ti, 3, duration_s=duration, rpm=12.1)


def test_two_way_with_zero_derivatives_is_one_way(nrel):
    """Velocities that change nothing (zero derivative table) give the one-way run exactly."""
    ls = _loads(nrel)
    zero = replace(ls, derivatives=replace(ls.derivatives, values=np.zeros_like(ls.derivatives.values)))
    base = Case(nrel, make_devices("ccatmd", nrel, cable_tension_n=200e3), duration_s=20.0, loads=ls.as_case_loads())
    r1 = simulate(base)
    r2 = simulate(replace(base, aero="two-way", loads=zero.as_case_loads()))
    assert not r1.failed and not r2.failed
    assert np.max(np.abs(r1.q - r2.q)) < 1e-12 * max(1.0, np.max(np.abs(r1.q)))


def test_two_way_is_deterministic_and_damps_the_flap_motion(nrel):
    ls = _loads(nrel)
    case = Case(nrel, make_devices("none", nrel), duration_s=20.0, loads=ls.as_case_loads(), aero="two-way")
    a, b = simulate(case), simulate(case)
    assert np.array_equal(a.q, b.q)
    one = simulate(replace(case, aero="one-way"))
    late = a.t > 5
    # the flap mode's aerodynamic damping (zeta ~ 0.5) removes most of its resonant motion
    assert np.std(a.dof("q1_out")[late]) < 0.9 * np.std(one.dof("q1_out")[late])


def test_two_way_needs_loads_with_derivatives(nrel):
    with pytest.raises(ModelInputError, match="two-way"):
        Case(nrel, make_devices("none", nrel), aero="two-way")
    with pytest.raises(ModelInputError, match="aero"):
        Case(nrel, make_devices("none", nrel), aero="both")


def test_reduced_free_decay_matches_the_linearized_damping(nrel):
    """The reduced model's free decay (12 m/s, two-way) against the damped MBC eigenvalues of its
    linearization with the BEM damping: the integrator, the per-step damping and the nacelle
    coupling together (the two-way aerodynamics' goal is 10 %; the integrator at 0.01 s is far better)."""
    case = steady_case(nrel, 12.0, 12.1, "two-way")
    pred = predicted_damping(case)
    got = decay_damping("reduced", case, pred)
    for mode in ("edge", "flap"):
        assert got[mode]["damping_ratio"] == pytest.approx(pred[mode]["damping_ratio"], rel=0.02), mode
        assert got[mode]["frequency_hz"] == pytest.approx(pred[mode]["frequency_hz"], rel=0.002), mode
    # aerodynamic damping several times the structural on the edge mode, dominant on the flap one
    assert pred["edge"]["damping_ratio"] > 2 * pred["edge"]["structural_damping_ratio"]
    assert pred["flap"]["damping_ratio"] > 0.3


# slow tier: two free decays, 40 s of CPU (the fast tier's short validation checks the flap and edge
# decays against the same prediction, tests/test_validation.py)
@pytest.mark.slow
def test_multibody_free_decay_against_the_linearized_damping(nrel):
    """The multibody model's free decays (12 m/s, two-way): the flap mode's damping within 3 % of
    the prediction; the nodal in-plane damping on its own (the table's dpT/dv_in x 20, the rest
    zero) within 3 % on the edge mode: the nodal assembly, the rigid-rotation velocity and the
    hub-frame directions. (With the full table the edge mode is 15 % below the prediction: the
    flap-edge coupled terms on the beam's own edge mode, a finding validate reports.)"""
    from multibody_model import MultibodyOptions
    opt = MultibodyOptions(spin_up_s=8.0, settle_s=6.0, step_multiple=1)
    case = steady_case(nrel, 12.0, 12.1, "two-way")
    pred = predicted_damping(case)
    got = decay_damping("multibody", case, pred, opt, modes=("flap",))
    assert got["flap"]["damping_ratio"] == pytest.approx(pred["flap"]["damping_ratio"], rel=0.03)
    ls = case.meta["loads_set"]
    v = np.zeros_like(ls.derivatives.values)
    v[..., 3] = 20.0 * ls.derivatives.values[..., 3]
    ls = replace(ls, derivatives=replace(ls.derivatives, values=v))
    case = replace(case, loads=ls.as_case_loads(), meta=dict(case.meta, loads_set=ls))
    pred = predicted_damping(case)
    assert pred["edge"]["damping_ratio"] > 5 * pred["edge"]["structural_damping_ratio"]
    got = decay_damping("multibody", case, pred, opt, modes=("edge",))
    assert got["edge"]["damping_ratio"] == pytest.approx(pred["edge"]["damping_ratio"], rel=0.03)


def test_multibody_nodal_damping_reproduces_the_bem_load_change(nrel):
    """The load carrier's damping matrix and rigid-rotation force (multibody_model/aero_coupling.py)
    for a node velocity field (rigid rotation + a small in- and out-of-plane field on each blade):
    the nodal forces equal the consistent nodal loads of the nonlinear frozen-induction BEM load
    change at the stations (velocities interpolated from the nodes), directions and signs included."""
    from multibody_model.aero_coupling import NodalAeroDamping, interpolation_matrix
    from multibody_model.assembly import MultibodyOptions, build_assembly, load_weights
    aero, th, U, res = _steady(nrel)
    tab = derivative_table(aero, 11.0, 13.0, OM, th)
    asm = build_assembly(nrel, make_devices("none", nrel), psi_start=0.0, options=MultibodyOptions(),
                         station_r_m=aero.span_m, two_way=True)
    x = asm.sections.x_nodes_m
    r = nrel.hub_radius_m + x
    W = load_weights(x, aero.span_m)
    nd = NodalAeroDamping(tab, x, r, W, asm.load_coord, asm.n_load)
    psi = 0.4
    f = np.zeros(asm.n_load)
    D = nd.update(np.tile(U, (3, 1)), psi, OM, f).Convert2DenseMatrix()
    h = 1e-3
    v = np.zeros(asm.n_load)
    shapes = [(np.sin(np.pi * x / x[-1]), x / x[-1]), (x**2 / x[-1] ** 2, -0.5 * x / x[-1]), (0.3 * x / x[-1], np.ones_like(x))]
    N = interpolation_matrix(x, aero.span_m)
    lc = asm.load_coord
    for i, (vin, vout) in enumerate(shapes):
        ps = psi + 2 * np.pi * i / 3
        e_in = np.array([0.0, np.cos(ps), -np.sin(ps)])
        vel = (h * vin + OM * r)[:, None] * e_in + (h * vout)[:, None] * np.array([1.0, 0.0, 0.0])
        v[lc[i]] = vel
    F = -D @ v + f
    p0 = frozen_induction_loads(aero, res.a, res.a_prime, U, OM, th)
    for i, (vin, vout) in enumerate(shapes):
        ps = psi + 2 * np.pi * i / 3
        e_in = np.array([0.0, np.cos(ps), -np.sin(ps)])
        pn, pt = frozen_induction_loads(aero, res.a, res.a_prime, U, OM, th, h * (N @ vout), h * (N @ vin))
        ref_out, ref_in = W @ (pn - p0[0]), W @ (pt - p0[1])
        got = F[lc[i]]                                  # (nn, 3) global
        assert np.allclose(got[:, 0], ref_out, rtol=1e-3, atol=1e-4 * np.max(np.abs(ref_out)))
        assert np.allclose(got @ e_in, ref_in, rtol=1e-3, atol=1e-4 * np.max(np.abs(ref_in)))
        # nothing radial
        e_r = np.array([0.0, np.sin(ps), np.cos(ps)])
        assert np.max(np.abs(got @ e_r)) < 1e-9 * np.max(np.abs(ref_out))


def test_cli_two_way(capsys):
    import json
    from validation.cli import main
    assert main(["frequencies", "--aero", "two-way", "--json"]) == 2          # needs --wind
    assert "--wind" in capsys.readouterr().err
    assert main(["frequencies", "--model", "reduced", "--wind", "12", "--aero", "two-way", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    d = out["models"]["reduced"]["damping"]
    assert out["aero"] == "two-way" and d["pitch_deg"] == pytest.approx(3.83)
    for state in ("parked", "rotating"):
        for mode in ("edge", "flap"):
            assert d[state][mode]["damping_ratio"] > d[state][mode]["structural_damping_ratio"]
    assert main(["simulate", "--device", "none", "--duration", "20", "--aero", "two-way", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["aero"] == "two-way"
    assert main(["stability", "--device", "tmd", "--aero", "two-way", "--wind", "12", "--json"]) == 0
    st = json.loads(capsys.readouterr().out)
    assert st["aero"] == "two-way" and st["stable"] is True
    assert main(["simulate", "--aero", "three-way"]) == 2


def test_two_way_damping_moves_every_floquet_multiplier_inward(nrel):
    """At 12 m/s, pitch 3.83 deg (attached flow) the aerodynamic damping of every blade mode is
    positive (the README's table), so with it the largest multiplier of each device case (open
    loop: none, TMD; closed loop: ATMD) does not grow. (Not a theorem: stalled at 18 m/s, pitch 0,
    the edgewise aerodynamic damping is negative.)"""
    from reduced_model.design import design_lqr
    from reduced_model.stability import floquet_stability
    case = steady_case(nrel, 12.0, 12.1, "two-way", duration_s=1.0)
    for kind in ("none", "tmd", "atmd"):
        c = Case(nrel, make_devices(kind, nrel), loads=case.loads)
        if kind == "atmd":
            c = replace(c, controller=design_lqr(c, "frozen", reference="zero")[0])
        one = floquet_stability(c)["max_floquet_multiplier"]
        two = floquet_stability(replace(c, aero="two-way"))
        assert two["stable"]
        assert two["max_floquet_multiplier"] <= one + 1e-12, kind
