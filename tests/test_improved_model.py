"""The improved reduced model (reduced_model/improved/): its equations against their symbolic
derivation, its blade against an independent beam FE (frequencies rotating and parked, static
deflections), its integrator's invariants, and its start from another model's state."""
import numpy as np
import pytest
import sympy as sp

from beam_fe import blade_frequencies, static_tip_deflection_under_load
from reduced_model.improved.basis import coupled_basis
from reduced_model.improved.derivation import derive
from reduced_model.improved.model import integrate, simulate, static_equilibrium
from reduced_model.improved.system import improved_system
from turbine import load_turbine
from turbine.case import Case, GeneralizedLoads
from turbine.constants import GRAVITY_M_S2, RPM_TO_RAD_S
from turbine.devices import make_devices


@pytest.fixture(scope="module")
def nrel():
    return load_turbine()


def _deck_fe_args(tb):
    d = tb.deck.blades[0]
    return d.span_fraction * tb.blade_length_m, d.mass_per_length, d.edge_stiffness, d.flap_stiffness, \
        d.structural_twist_rad


def _integrals(tb, bs, keys, x0s):
    """Numbers for the derivation's placeholders, integrated here from the shapes on the sections."""
    sec = tb.sections
    x, mu = sec.x_m, sec.mass_per_length
    n = bs.n_modes
    a = np.array([s(x) for s in bs.shapes_in])
    b = np.array([s(x) for s in bs.shapes_out])
    r = sec.hub_radius_m + x
    vals = {}
    for mon, sym in keys.items():
        f = mu.copy()
        for k in range(n):
            f = f * a[k] ** mon[k] * b[k] ** mon[n + k]
        vals[sym] = float(np.trapezoid(f * r ** mon[2 * n], x))
    return vals


@pytest.mark.parametrize("rpm,t", [(12.1, 0.37), (0.0, 0.0)])
def test_matrices_equal_their_symbolic_derivation(nrel, rpm, t):
    n = 2
    dev = make_devices("tmd", nrel)
    s = improved_system(nrel, dev, rpm, n_modes=n)
    bs = s.basis
    d = derive(n)
    sy = d["symbols"]
    vals = {sy["Omega"]: rpm * RPM_TO_RAD_S, sy["g"]: GRAVITY_M_S2, sy["psi0"]: 0.0, sy["Mn"]: nrel.nacelle.mass_kg,
            sy["kns"]: nrel.nacelle.k_side_side_n_m, sy["knf"]: nrel.nacelle.k_fore_aft_n_m,
            sy["cns"]: nrel.nacelle.c_side_side_n_s_m, sy["cnf"]: nrel.nacelle.c_fore_aft_n_s_m,
            sy["mnd"]: dev.nacelle.mass_kg, sy["knd"]: dev.nacelle.stiffness_n_m, sy["cnd"]: dev.nacelle.damping_n_s_m}
    for X, key in ((sy["Kb"], "bending"), (sy["Kg"], "centrifugal"), (sy["Kr"], "gravity"), (sy["Cb"], "damping")):
        for i in range(n):
            for j in range(n):
                vals[X[i, j]] = float(getattr(bs, key)[i, j])
    for i, dp in enumerate(sy["dampers"]):
        bd = dev.blade[i]
        a0, b0 = bs.values(bd.location_m)
        vals.update({dp["m"]: bd.mass_kg, dp["k"]: bd.stiffness_n_m, dp["c"]: bd.damping_n_s_m,
                     dp["r0"]: bs.hub_radius_m + bd.location_m})
        vals.update({dp["a0"][k]: a0[k] for k in range(n)})
        vals.update({dp["b0"][k]: b0[k] for k in range(n)})
        G0 = bs.inner_slope_matrix(bd.location_m)
        vals.update({dp["inner"][k, m]: G0[k, m] for k in range(n) for m in range(n)})
    vals.update(_integrals(nrel, bs, sy["integrals"], None))
    vals[d["t"]] = t
    M, C, K = s.mck(t)
    for sym_m, num in ((d["M"], M), (d["C"], C), (d["K"], K)):
        ref = np.array(sym_m.subs(vals).evalf(), dtype=float)
        scale = np.max(np.abs(ref), axis=1, keepdims=True) + 1e-30
        # the derivation integrates the mass terms on the shapes directly (trapezoid on the sections'
        # grid), system.py through basis.py's Gram matrices: the same quadrature
        assert np.max(np.abs(num - ref) / scale) < 1e-9
    f0 = np.array(sp.Matrix(d["f0"]).subs(vals).evalf(), dtype=float).ravel()
    assert np.allclose(s.forcing(t), f0, rtol=1e-9, atol=1e-9 * np.max(np.abs(f0)))


@pytest.mark.parametrize("rpm", [0.0, 12.1])
def test_blade_frequencies_match_an_independent_beam_fe(nrel, rpm):
    """Nacelle held, no gravity: the four coupled modes give the beam FE's first flap and edge
    frequencies (rotating: centrifugal stiffening and softening) within 0.2 %."""
    s = improved_system(nrel, make_devices("none", nrel), rpm, gravity=False)
    nb = s.basis.n_modes
    M, _, K = s.mck(0.0)
    blade = np.arange(nb)
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(M[np.ix_(blade, blade)], K[np.ix_(blade, blade)])).real)
    f = np.sqrt(w2) / (2 * np.pi)
    ref, kinds = blade_frequencies(*_deck_fe_args(nrel), omega=rpm * RPM_TO_RAD_S,
                                   hub_radius=nrel.deck.hub_radius_m)
    first = {k: ref[kinds.index(k)] for k in ("in", "out")}
    assert abs(f[0] / first["out"] - 1) < 2e-3
    assert abs(f[1] / first["in"] - 1) < 2e-3


@pytest.mark.parametrize("direction", ["out", "in"])
def test_static_tip_under_a_line_load_matches_the_beam_fe(nrel, direction):
    """A uniform line load, out of plane (the flap-edge coupled in-plane part the paper's model
    truncates by 15 %) and in plane: the in-plane tip within 3 % of the beam FE's."""
    s = improved_system(nrel, make_devices("none", nrel), 0.0, gravity=False)
    bs = s.basis
    span = np.linspace(0.0, bs.length_m, 200)
    w_in, w_out = bs.station_weights(span)
    F = np.zeros(s.n)
    for i in range(3):
        F[i * bs.n_modes:(i + 1) * bs.n_modes] = (w_out if direction == "out" else w_in).sum(axis=0)
    q = static_equilibrium(s, 0.0, F, with_forcing=False)
    tip_in = float(s.observe[0] @ q)
    ref_in, _ = static_tip_deflection_under_load(*_deck_fe_args(nrel)[:1], *_deck_fe_args(nrel)[2:],
                                                 load="uniform", direction=direction)
    assert abs(tip_in / ref_in - 1) < 0.03


def test_parked_undamped_free_vibration_keeps_its_energy(nrel):
    """Newmark's average acceleration conserves a linear time-invariant undamped system's energy
    (parked, no gravity, dashpots removed): to round-off over 2000 steps."""
    s = improved_system(nrel, make_devices("tmd", nrel), 0.0, gravity=False)
    s.X0["C"][:] = 0.0
    q0 = np.zeros(s.n)
    q0[:s.basis.n_modes] = [0.3, 0.5, 0.1, 0.05]
    n = 2000
    qh, vh, *_, status, _, _ = integrate(s, 0.01, n, np.zeros((n + 1, s.n)), q0, np.zeros(s.n),
                                         np.zeros((4, s.n)), np.zeros((4, s.n)), np.zeros((n + 1, 4)),
                                         np.full(4, np.inf))
    assert status == 0
    M, _, K = s.mck(0.0)
    e = 0.5 * np.einsum("ti,ij,tj->t", vh, M, vh) + 0.5 * np.einsum("ti,ij,tj->t", qh, K, qh)
    assert np.max(np.abs(e / e[0] - 1)) < 1e-9


def test_started_from_a_state_reports_that_state(nrel):
    """q0, v0 in the paper's DOFs (another model's state) are lifted onto the coupled modes and come
    back exactly at t = 0."""
    dev = make_devices("tmd", nrel)
    case = Case(nrel, dev, rpm=12.1, duration_s=1.0)
    rng = np.random.default_rng(3)
    q0, v0 = rng.normal(0, 0.1, 12), rng.normal(0, 0.1, 12)
    r = simulate(case, q0=q0, v0=v0)
    assert np.allclose(r.q[:, 0], q0, atol=1e-12)
    assert np.allclose(r.qd[:, 0], v0, atol=1e-12)


def test_time_step_convergence_is_second_order(nrel):
    """A gravity-loaded rotating run with a CCATMD cable: the RMS error of the in-plane tip against
    dt = 2.5 ms falls by about 4x per halving of the step (Newmark is second order)."""
    dev = make_devices("ccatmd", nrel, cable_tension_n=100e3)
    tips = {}
    for dt in (0.02, 0.01, 0.005, 0.0025):
        case = Case(nrel, dev, rpm=12.1, duration_s=4.0, dt_s=dt, cable_model="consistent_compressed_tilt")
        r = simulate(case)
        tips[dt] = r.q[r.dof_names.index("q1_in")][:: int(round(0.02 / dt))]
    e = [np.sqrt(np.mean((tips[dt] - tips[0.0025]) ** 2)) for dt in (0.02, 0.01, 0.005)]
    assert 3.0 < e[0] / e[1] < 6.5 and 3.0 < e[1] / e[2] < 6.5


def test_loads_must_come_along_the_span(nrel):
    from turbine.errors import ModelInputError
    t = np.linspace(0, 1, 101)
    loads = GeneralizedLoads(t, {"q1_in": np.ones_like(t)})
    case = Case(nrel, make_devices("none", nrel), rpm=12.1, duration_s=1.0, loads=loads)
    with pytest.raises(ModelInputError, match="along the span"):
        simulate(case)


def test_basis_rejects_an_impossible_size(nrel):
    from turbine.errors import ModelInputError
    with pytest.raises(ModelInputError, match="n_modes"):
        coupled_basis(nrel.sections, 0.005, 0.005, 0)


@pytest.mark.parametrize("ga", [1e12, 5e8, 1e8])
def test_shear_modes_of_a_uniform_cantilever(ga):
    """turbine/shear_modes.py on a uniform cantilever: rigid in shear it gives the Euler-Bernoulli
    closed form (1.8751^2 sqrt(EI / (mu L^4))); flexible in shear it lies above Dunkerley's lower
    bound 1/w^2 = 1/w_bending^2 + 1/w_shear^2 (w_shear = pi/2 sqrt(GA / (mu L^2))) and within 0.1 %
    of it while the shear lowers the frequency by under 1 %."""
    from turbine.sections import BladeSections
    from turbine.shear_modes import shear_fe_modes
    L, mu, EI = 60.0, 300.0, 1e9
    x = np.linspace(0, L, 2001)
    one = np.ones_like(x)
    sec = BladeSections(x, mu * one, EI * one, 4 * EI * one, 0 * one, 0 * one, 1.5, ga_edge=ga * one, ga_flap=ga * one)
    f = shear_fe_modes(sec, 2).frequencies_hz[0] * 2 * np.pi
    wb = 1.875104**2 * np.sqrt(EI / (mu * L**4))
    ws = np.pi / 2 * np.sqrt(ga / (mu * L**2))
    wd = 1 / np.sqrt(1 / wb**2 + 1 / ws**2)
    assert f <= wb * (1 + 1e-4)
    assert f >= wd * (1 - 1e-6)
    assert f / wd - 1 < 1e-3
    if ga >= 1e12:
        assert abs(f / wb - 1) < 1e-4


def test_a_beamdyn_blade_gets_its_shear():
    """The IEA 15 MW's BeamDyn blade: the coupled basis takes the deck's shear stiffness, which lowers
    the first flap and edge frequencies against the same sections rigid in shear (Euler-Bernoulli)."""
    from turbine.blade_modes import blade_fe_modes
    from turbine.definition import packaged_turbines
    path = packaged_turbines()["iea15mw"]
    bd = next(path.rglob("*_BeamDyn.dat"))
    tb = load_turbine("iea15mw", beamdyn=str(bd))
    bs = coupled_basis(tb.sections, 0.005, 0.005)
    eb = blade_fe_modes(tb.sections, n_modes=4)[0]
    assert tb.sections.ga_edge is not None
    assert np.all(bs.frequencies_hz[:2] < eb[:2] * 0.995)
    assert np.allclose(np.sqrt(np.diag(bs.bending) / np.diag(bs.mass)) / (2 * np.pi), bs.frequencies_hz, rtol=2e-3)


def test_two_way_free_decay_matches_the_linearized_damping(nrel):
    """Two-way aerodynamics, 12 m/s steady, no gravity: the improved model's collective edge and flap
    free decays (integrator) give the damping of its own linearization (multi-blade eigenvalues of
    the structural plus aerodynamic damping) within 2 %."""
    from validation.damping import decay_damping, predicted_damping, steady_case
    case = steady_case(nrel, 12.0, 12.1, "two-way")
    pred = predicted_damping(case, "improved")
    got = decay_damping("reduced", case, pred, reduced="improved")
    for mode in ("edge", "flap"):
        assert abs(got[mode]["damping_ratio"] / pred[mode]["damping_ratio"] - 1) < 0.02, (mode, got, pred)
    assert pred["edge"]["damping_ratio"] > pred["edge"]["structural_damping_ratio"] + 0.005


def test_unknown_reduced_model_is_refused():
    from reduced_model.variants import reduced_variant
    from turbine.errors import ModelInputError
    with pytest.raises(ModelInputError, match="--reduced"):
        reduced_variant("exact")


@pytest.mark.parametrize("cable", ["paper", "consistent", "consistent_compressed", "consistent_compressed_tilt"])
def test_cable_tangent_is_the_derivative_of_its_forces(nrel, cable):
    """Each cable model's Jacobian (integrator.cable_forces) against central differences of its own
    forces, at a displaced state: the tangent the step matrix and the stability analysis use."""
    from reduced_model.improved.integrator import cable_forces
    from reduced_model.improved.model import _cable_arrays
    case = Case(nrel, make_devices("ccatmd", nrel, cable_tension_n=200e3), rpm=12.1, cable_model=cable)
    s = improved_system(nrel, case.devices, 12.1, cable_model=cable)
    cab = _cable_arrays(s)
    rng = np.random.default_rng(7)
    q = rng.normal(0.0, 0.3, s.n)

    def forces(x):
        f, J = np.zeros(s.n), np.zeros((s.n, s.n))
        cable_forces(x, *cab, f, J)
        return f, J
    _, J = forces(q)
    h = 1e-6
    fd = np.column_stack([(forces(q + h * e)[0] - forces(q - h * e)[0]) / (2 * h) for e in np.eye(s.n)])
    assert np.max(np.abs(J - fd)) <= 1e-6 * np.max(np.abs(fd))


def test_a_hanging_blade_is_stiffened_by_its_weight_as_the_beam_fe_says(nrel):
    """Parked, blade 1 pointing down, gravity on: its weight tensions it (Eq. 5, -g cos Psi). The
    independent beam FE carries the same axial force as a centrifugal one, Omega^2 (R + x) = g with
    R -> infinity; first flap and edge frequencies within 0.01 % (the weight raises them 1.0 / 0.3 %)."""
    R = 1e9
    ref, kinds = blade_frequencies(*_deck_fe_args(nrel), omega=np.sqrt(GRAVITY_M_S2 / R), hub_radius=R)
    s = improved_system(nrel, make_devices("none", nrel), 0.0, gravity=True, azimuth0_rad=np.pi)
    M, _, K = s.mck(0.0)
    b = np.arange(s.basis.n_modes)
    f = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M[np.ix_(b, b)], K[np.ix_(b, b)])).real)) / (2 * np.pi)
    assert f[0] == pytest.approx(ref[kinds.index("out")], rel=1e-4)
    assert f[1] == pytest.approx(ref[kinds.index("in")], rel=1e-4)


@pytest.mark.parametrize("rpm", [0.0, 12.1])
def test_a_damper_riding_on_the_blade_as_the_beam_fe_says(nrel, rpm):
    """The blade with its damper's mass at 75 % span, the damper held (nacelle held, no gravity): the
    first flap frequency as the beam FE carrying that point mass, rotating with its centrifugal
    pull tensioning the blade inboard (the term the paper's model lacks: 0.7 % of the frequency),
    within 0.05 %."""
    from beam_fe import blade_frequencies_with_point_mass
    dev = make_devices("tmd", nrel)
    bd = dev.blade[0]
    ref = blade_frequencies_with_point_mass(*_deck_fe_args(nrel), bd.mass_kg, bd.location_m,
                                            omega=rpm * RPM_TO_RAD_S, hub_radius=nrel.deck.hub_radius_m)
    s = improved_system(nrel, dev, rpm, gravity=False)
    M, _, K = s.mck(0.0)
    b = np.arange(s.basis.n_modes)
    f = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M[np.ix_(b, b)], K[np.ix_(b, b)])).real)) / (2 * np.pi)
    assert f[0] == pytest.approx(ref, rel=5e-4)


def test_shear_lowers_the_edge_mode_as_beamdyn_says(nrel):
    """The NREL 5 MW's BeamDyn blade, 12.1 rpm: the deck's shear stiffnesses against ten times
    them lower the collective edge mode by the share OpenFAST-BeamDyn's own free decays show
    (1.0877 against 1.1146 Hz, openfast_model/reference_data/edge_decays.json), within 0.3 points."""
    import dataclasses
    from openfast_model.edge_decays import load_edge_decays
    from reduced_model.improved.modal import multiblade_frequencies
    from turbine.definition import packaged_turbines
    bd = next((packaged_turbines()["nrel5mw"] / "beamdyn").glob("*_BeamDyn.dat"))
    tb = load_turbine(beamdyn=str(bd))
    f = {}
    for scale in (1.0, 10.0):
        sec = dataclasses.replace(tb.sections, ga_edge=tb.sections.ga_edge * scale, ga_flap=tb.sections.ga_flap * scale)
        t = dataclasses.replace(tb, sections=sec)
        f[scale] = multiblade_frequencies(improved_system(t, make_devices("none", t), 12.1, gravity=False))[
            "in"]["collective"]["rotating_hz"]
    runs = {(r["step_deg"], r["shear_scale"]): r["frequency_hz"] for r in load_edge_decays()["runs"]
            if r["blade"] == "beamdyn"}
    ours, beamdyn = f[1.0] / f[10.0] - 1, runs[(0.5, 1.0)] / runs[(0.5, 10.0)] - 1
    assert abs(ours - beamdyn) < 0.003 and beamdyn < -0.02
