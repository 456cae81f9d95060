"""The floating-frame blade (multibody_model/blade_fe.py, ffrf.py; `--multibody-blade ffrf`) against
numbers from outside it: the uniform cantilever's closed form, an independent rotating beam FE
(tests/beam_fe.py) with and without a point mass, and the geometrically exact blade it must
reproduce (frequencies, free decays with the cable)."""
import math

import numpy as np
import pytest
from scipy.linalg import eigh

from beam_fe import blade_frequencies, blade_frequencies_with_point_mass
from multibody_model.blade_fe import axial_force_per_omega2, blade_fe
from multibody_model.sections import BladeBeamSections
from turbine.errors import ModelInputError

L, MU, EI_FLAP, EI_EDGE, EA = 60.0, 300.0, 1.0e10, 2.5e10, 5.0e12
R_HUB = 1.5
BETA = (1.8751040687, 4.6940911330)      # cantilever eigenvalues beta_n L


def _uniform(n=24):
    k6 = np.diag([EA, 1e3 * EA, 1e3 * EA, 1e10, EI_FLAP, EI_EDGE])
    return BladeBeamSections(x_nodes_m=np.linspace(0, L, n + 1), twist_nodes_rad=np.zeros(n + 1),
                             mass=np.full(n, MU), stiffness=np.repeat(k6[None], n, axis=0),
                             inertia=np.zeros((n, 3, 3)), damping_flap_s=0.0, damping_edge_s=0.0,
                             damping_torsion_s=0.0)


def _lowest(fe, K=None, n=6):
    w2, V = eigh(fe.K if K is None else K, np.diag(fe.M))
    f = np.sqrt(w2[:n]) / (2 * math.pi)
    # flap deflects along X (coordinate 0 of each node), edge along Y
    kind = ["flap" if np.sum(V[0::3, k] ** 2) > np.sum(V[1::3, k] ** 2) else "edge" for k in range(n)]
    return f, kind


def test_condensed_blade_matches_the_cantilever_closed_form():
    """Bending frequencies of the condensed FE (lumped mass, 24 elements) against
    (beta L)^2 / (2 pi) sqrt(EI / (mu L^4)): first modes within 0.1 %, second within 0.5 %."""
    f, kind = _lowest(blade_fe(_uniform()))
    for direction, ei in (("flap", EI_FLAP), ("edge", EI_EDGE)):
        got = [x for x, k in zip(f, kind) if k == direction][:2]
        exact = [b**2 / (2 * math.pi) * math.sqrt(ei / (MU * L**4)) for b in BETA]
        assert got[0] == pytest.approx(exact[0], rel=1e-3)
        assert got[1] == pytest.approx(exact[1], rel=5e-3)


def test_centrifugal_geometric_stiffness_matches_an_independent_rotating_fe():
    """Flap frequency of the clamped rotating uniform blade (K + Omega^2 K_G, no spin softening
    out of plane) against tests/beam_fe.py (Hermite FE, its own N(x)) at 12.1 and 20 rpm: 0.2 %."""
    fe = blade_fe(_uniform())
    n_w2 = axial_force_per_omega2(fe.x_nodes_m, fe.node_mass_kg, R_HUB)
    for rpm in (12.1, 20.0):
        om = rpm * math.pi / 30
        f, kind = _lowest(fe, fe.K + om**2 * fe.geometric_stiffness(n_w2))
        ref, ref_kind = blade_frequencies(np.array([0.0, L]), np.full(2, MU), np.full(2, EI_EDGE), np.full(2, EI_FLAP),
                                          np.zeros(2), omega=om, hub_radius=R_HUB)
        got = next(x for x, k in zip(f, kind) if k == "flap")
        exp = next(x for x, k in zip(ref, ref_kind) if k == "out")
        assert got == pytest.approx(exp, rel=2e-3)


def test_foreshortening_of_a_tip_loaded_cantilever_matches_the_closed_form():
    """The outer blade's foreshortening the cable terms use, c = -u^T G_outer u / 2 (G_outer the
    geometric stiffness of a unit axial force from x0 to the tip), for the FE's own static
    deflection under a flapwise tip load P, against -(1/2) int_x0^L w'^2 dx with the
    Euler-Bernoulli w' = P (2 L x - x^2) / (2 EI): within 0.5 %."""
    fe = blade_fe(_uniform())
    P, x0 = 1.0e5, 0.75 * L
    F = np.zeros(fe.K.shape[0])
    F[-3] = P                                             # the tip node, along X (flap)
    u = np.linalg.solve(fe.K, F)
    x_mid = 0.5 * (fe.x_nodes_m[:-1] + fe.x_nodes_m[1:])
    c = -0.5 * u @ fe.geometric_stiffness((x_mid > x0).astype(float)) @ u
    prim = lambda x: 4 * L**2 * x**3 / 3 - L * x**4 + x**5 / 5      # noqa: E731  int (2 L x - x^2)^2 dx
    exact = -0.5 * (P / (2 * EI_FLAP)) ** 2 * (prim(L) - prim(x0))
    assert c == pytest.approx(exact, rel=5e-3)


def test_floating_blade_parked_frequencies_match_the_geometrically_exact_blade(nrel):
    """Same sections, same grid: the two formulations' parked tower and first flap and edge
    frequencies within 0.2 % at 24 elements (the geometrically exact beam's own discretisation
    error there is 0.3-0.4 %, 24 against 48 elements); refined to 48 elements the flap gap
    (0.12 % at 24) falls below 0.05 %: it is the beam's discretisation, not the formulation."""
    from multibody_model.assembly import MultibodyOptions
    from multibody_model.frequencies import parked_modes
    gaps = {}
    for n in (24, 48):
        ge = parked_modes(nrel, MultibodyOptions(blade="ge", n_elements=n), n_modes=8)
        ff = parked_modes(nrel, MultibodyOptions(blade="ffrf", n_elements=n), n_modes=8)
        for a, b in zip(ge, ff):
            assert a["group"] == b["group"]
            assert b["frequency_hz"] == pytest.approx(a["frequency_hz"], rel=2e-3)
        flap = [(a["frequency_hz"], b["frequency_hz"]) for a, b in zip(ge, ff) if a["group"] == "blade_out_of_plane"][0]
        gaps[n] = abs(flap[1] / flap[0] - 1)
    assert gaps[48] < 5e-4 < gaps[24]


def _collective_flap_hz(nrel, blade, rpm, damper_mass):
    from dataclasses import replace
    from multibody_model import MultibodyOptions, simulate
    from multibody_model.frequencies import fit_damped_frequency
    from turbine.case import Case
    from turbine.devices import make_devices
    n = nrel.nacelle
    stiff = replace(nrel, nacelle=replace(n, k_fore_aft_n_m=1e4 * n.k_fore_aft_n_m, k_side_side_n_m=1e4 * n.k_side_side_n_m))
    d = make_devices("tmd", stiff)
    d = replace(d, blade=tuple(replace(b, stiffness_n_m=1e8, mass_kg=damper_mass) for b in d.blade))   # slide locked
    case = Case(stiff, d, rpm=rpm, duration_s=30, gravity=False)
    r = simulate(case, MultibodyOptions(blade=blade, step_multiple=1, spin_up_s=8, settle_s=6),
                 q_pulse=dict(blade_in=2e4, blade_out=2e4, duration_s=0.1, pattern=(1.0, 1.0, 1.0)))
    sl = r.t > 0.2
    return fit_damped_frequency(np.mean([r.dof(f"q{i}_out") for i in (1, 2, 3)], axis=0)[sl], 0.01, 0.5, 0.9)[0]


def test_a_mass_riding_on_the_blade_stiffens_it_as_an_independent_fe_says(nrel):
    """A 530 kg point mass at the damper's station (slide locked, nacelle made rigid): how much
    it adds to the flap mode's centrifugal stiffening from parked to 12.1 rpm, in percentage
    points, against beam_fe with the same point mass (its centrifugal force tensions the inner
    blade): within 0.25 points. (Counting each blade's damper three times once gave +2.5.)"""
    om = 12.1 * math.pi / 30
    d = nrel.deck.blades[0]
    x0 = 0.75 * nrel.blade_length_m
    args = (d.span_fraction * nrel.blade_length_m, d.mass_per_length * d.adj_mass, d.edge_stiffness,
            d.flap_stiffness, d.structural_twist_rad)

    def fe_gain(m):
        f0 = blade_frequencies_with_point_mass(*args, m, x0, omega=0.0, hub_radius=nrel.hub_radius_m)
        f1 = blade_frequencies_with_point_mass(*args, m, x0, omega=om, hub_radius=nrel.hub_radius_m)
        return 100 * (f1 / f0 - 1)

    def mb_gain(m):
        return 100 * (_collective_flap_hz(nrel, "ffrf", 12.1, m) / _collective_flap_hz(nrel, "ffrf", 0.0, m) - 1)
    assert mb_gain(530.0) - mb_gain(1.0) == pytest.approx(fe_gain(530.0) - fe_gain(0.0), abs=0.25)


def test_cable_terms_are_the_gradient_and_hessian_of_the_missing_energy():
    """What set_floating_terms hands Exudyn (the stiffness K and force f on the modal, hub and
    damper coordinates) against central differences of the cable energy the linear blade misses,
    E(z) = sum_i k_i/2 [(L_i + c_i(z) - Lr_i)^2 - (L_i + c_i(z0) - Lr_i)^2], L the straight
    damper-tip length, c the outer blade's foreshortening, at a deformed, turned state: f - K z0 =
    -grad E(z0) and K = hess E(z0). The tip positions behind L against Exudyn's own output of the
    floating-frame body."""
    import exudyn as exu
    from multibody_model.assembly import MultibodyOptions, build_assembly
    from turbine import load_turbine
    from turbine.devices import make_devices
    tb = load_turbine()
    asm = build_assembly(tb, make_devices("ccatmd", tb, cable_tension_n=2e5), psi_start=0.3,
                         options=MultibodyOptions(blade="ffrf"), gravity=False)
    mbs = asm.mbs
    rng = np.random.default_rng(1)
    qv = mbs.systemData.GetODE2Coordinates().copy()
    qv[asm.modal_coord] = rng.normal(size=asm.modal_coord.shape) * 20
    qv[asm.hub_coord[:2]] = [0.1, -0.2]
    qv[asm.hub_coord[3]] = -0.7
    qv[asm.damper_coord] += rng.normal(size=(3, 3)) * 0.3
    mbs.systemData.SetODE2Coordinates(qv)
    P, _ = asm.blade_positions(qv, qv)
    for i, fb in enumerate(asm.floating):
        p_exu = mbs.GetObjectOutputSuperElement(fb.obj, exu.OutputVariableType.Position, fb.tip_mesh_node)
        assert np.allclose(P[i, -1], p_exu, atol=1e-9)
    tension = np.array([2.0e5, 1.8e5, 2.2e5])
    asm.set_floating_terms(qv, 0.0, 0.3, tension, hub_angle_end=float(qv[asm.hub_coord[3]]))
    Km = mbs.GetObjectParameter(asm.modal_extra, "stiffnessMatrix").GetPythonObject()
    K = np.zeros((Km["numberOfRows"], Km["numberOfColumns"]))
    for r, c, v in Km["triplets"]:
        K[int(r), int(c)] += v
    f = np.asarray(mbs.GetObjectParameter(asm.modal_extra, "forceVector"))
    idx = asm.extra_index
    k = asm.cable_stiffness_n_m

    def lengths(z):
        Pz, _ = asm.blade_positions(z, z)
        return np.array([np.linalg.norm(Pz[i, -1] - asm.damper_ref[i] - z[asm.damper_coord[i]]) for i in range(3)])
    c0 = asm.cable_length_offset(qv)
    L_ref = lengths(qv) + c0 - tension / k

    def energy(x):
        z = qv.copy()
        z[idx] = x
        L, c = lengths(z), asm.cable_length_offset(z)
        return float(np.sum(0.5 * k * ((L + c - L_ref) ** 2 - (L + c0 - L_ref) ** 2)))
    x0 = qv[idx]

    def grad(x, h=1e-5):
        return np.array([(energy(x + h * e) - energy(x - h * e)) / (2 * h) for e in np.eye(x.size)])
    g0 = grad(x0)
    assert np.allclose(f - K @ x0, -g0, rtol=0, atol=1e-6 * np.abs(g0).max())
    H = np.array([(grad(x0 + 1e-4 * e) - grad(x0 - 1e-4 * e)) / 2e-4 for e in np.eye(x0.size)])
    assert np.allclose(K, 0.5 * (H + H.T), rtol=0, atol=1e-3 * np.abs(H).max())


@pytest.mark.parametrize("device", ["tmd", "ccatmd"])
def test_free_decays_at_rated_speed_match_the_geometrically_exact_blade(nrel, device):
    """12.1 rpm, no gravity or wind, a tip pulse of a different size on each blade (collective
    and cyclic modes), the steel cable: blade 1's in-plane and out-of-plane tip and its damper
    over 10 s correlate >= 0.999 with the geometrically exact blade's (the floating-frame blade's fidelity goal)."""
    from multibody_model import MultibodyOptions, simulate
    from turbine.case import Case
    from turbine.devices import make_devices
    kw = dict(cable_tension_n=2e5) if device == "ccatmd" else {}
    case = Case(nrel, make_devices(device, nrel, **kw), rpm=12.1, duration_s=10, gravity=False)
    pulse = dict(blade_in=2e4, blade_out=2e4, duration_s=0.1, pattern=(1.0, 0.4, -0.7))
    ge = simulate(case, MultibodyOptions(blade="ge"), q_pulse=pulse)
    ff = simulate(case, MultibodyOptions(blade="ffrf"), q_pulse=pulse)
    assert not ge.failed and not ff.failed
    assert (ge.meta["blade"], ff.meta["blade"]) == ("ge", "ffrf")
    for name in ("q1_in", "q1_out", "d1"):
        assert np.corrcoef(ge.dof(name), ff.dof(name))[0, 1] >= 0.999, name


def test_floating_blade_refuses_two_way_aerodynamics_and_validate_keeps_the_reference(nrel):
    from dataclasses import replace
    from multibody_model import MultibodyOptions, simulate
    from validation.checks import ValidationPlan, run_validation
    from validation.runs import RunOptions, build_case
    case, _, _ = build_case(nrel, RunOptions(device="none", duration_s=10))
    with pytest.raises(ModelInputError, match="one-way"):
        simulate(replace(case, aero="two-way"), MultibodyOptions(blade="ffrf"))
    with pytest.raises(ModelInputError, match="blade = 'ffrf'"):
        run_validation(nrel, ValidationPlan.quick(), MultibodyOptions(blade="ffrf"), verbose=False)
    with pytest.raises(ModelInputError, match="blade = 'xyz'"):
        MultibodyOptions(blade="xyz")
