"""The coded matrices against the sympy derivation from the energies, and their invariants."""
import numpy as np
import pytest

from reduced_model import matrices as mx
from reduced_model.derivation import numeric_system
from reduced_model.dofs import ALL_DOFS
from reduced_model.parameters import ModelOptions, build_parameters
from reduced_model.statespace import ReducedSystem
from turbine.devices import make_devices


def _coded(t, p, x):
    M, C, K = (np.zeros((12, 12)) for _ in range(3))
    mx.assemble(t, p, M, C, K)
    f = np.zeros(12)
    mx.forcing(t, p, f)
    fc = np.zeros(12)
    mx.cable_forces(x, p, fc, np.zeros((12, 12)), False)
    return M, C, K, f, fc


def _random_parameters(nrel, rng, cable):
    p = build_parameters(nrel, make_devices("ccatmd", nrel), 12.1, ModelOptions(cable=cable))
    # scatter every parameter by up to +-50 %, so no term can hide behind a coincidence;
    # per-blade damper parameters differ between the blades
    p = p * rng.uniform(0.5, 1.5, p.size)
    p[mx.P_CABLE] = mx.CABLE_PAPER if cable == "paper" else mx.CABLE_CONSISTENT
    p[mx.P_DGRAV] = 1.0
    p[mx.P_PSI0] = rng.uniform(0, 2 * np.pi)
    return p


@pytest.mark.parametrize("cable", ["paper", "consistent"])
def test_coded_matrices_equal_the_derivation(nrel, rng, cable):
    for _ in range(6):
        p = _random_parameters(nrel, rng, cable)
        t = rng.uniform(0, 100)
        x = rng.normal(0, 0.5, 12)
        sym = numeric_system(t, p, x)
        M, C, K, f, fc = _coded(t, p, x)
        for name, a, b in (("M", M, sym["M"]), ("C", C, sym["C"]), ("K", K, sym["K"])):
            assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), name
        assert np.max(np.abs(f - sym["f0"].ravel())) <= 1e-12 * np.max(np.abs(f))
        key = "Q_paper" if cable == "paper" else "Q_consistent"
        assert np.max(np.abs(fc - sym[key].ravel())) <= 1e-12 * np.max(np.abs(fc))


@pytest.mark.parametrize("kind", ["none", "tmd", "ccatmd"])
def test_mass_matrix_symmetric_positive_definite_at_every_azimuth(nrel, kind):
    p = build_parameters(nrel, make_devices(kind, nrel), 12.1)
    s = ReducedSystem(p, kind != "none")
    for t in np.linspace(0, s.period_s, 73):
        M, _, _ = s.mck(t)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0


def test_parked_stiffness_is_symmetric_and_gravity_nets_zero_on_the_nacelle(nrel):
    p = build_parameters(nrel, make_devices("tmd", nrel), 0.0)
    s = ReducedSystem(p, True)
    for t in (0.0, 3.3):
        _, C, K = s.mck(t)
        np.testing.assert_allclose(K, K.T, atol=1e-9)
        np.testing.assert_allclose(C, C.T, atol=1e-12)
    # Eq. 48: no gravity on the side-to-side and fore-aft nacelle DOFs, parked or rotating
    for rpm in (0.0, 12.1):
        s = ReducedSystem(build_parameters(nrel, make_devices("tmd", nrel), rpm), True)
        for t in np.linspace(0, 10, 7):
            f = s.forcing(t)
            assert abs(f[ALL_DOFS.index("qn_out")]) == 0.0
            assert abs(f[ALL_DOFS.index("qn_in")]) < 1e-9 * np.abs(f).max()


def test_consistent_cable_stiffness_is_symmetric_and_paper_cable_is_not(nrel):
    dev = make_devices("ccatmd", nrel, cable_tension_n=200e3)
    for cable, symmetric in (("consistent", True), ("paper", False)):
        s = ReducedSystem(build_parameters(nrel, dev, 12.1, ModelOptions(cable=cable)), True)
        Kc = s.cable_stiffness(np.full(12, 0.1))
        assert np.allclose(Kc, Kc.T, atol=1e-9) == symmetric
    # the consistent one is a geometric spring T/l on the cable's lateral offset D = d - (1-phi0) q
    s = ReducedSystem(build_parameters(nrel, dev, 12.1, ModelOptions(cable="consistent")), True)
    Kc = s.cable_stiffness()
    l = nrel.blade.length_m * 0.25
    a = 1 - float(nrel.blade.phi_in(0.75 * nrel.blade.length_m))
    assert Kc[1, 1] == pytest.approx(200e3 / l)
    assert Kc[0, 0] == pytest.approx(a * a * 200e3 / l)
    assert Kc[0, 1] == pytest.approx(-a * 200e3 / l)


def test_cable_force_is_odd_in_the_damper_displacement(nrel, rng):
    dev = make_devices("ccatmd", nrel, cable_tension_n=150e3)
    for cable in ("paper", "consistent"):
        p = build_parameters(nrel, dev, 12.1, ModelOptions(cable=cable))
        for _ in range(5):
            x = rng.normal(0, 1, 12)
            f1, f2 = np.zeros(12), np.zeros(12)
            mx.cable_forces(x, p, f1, np.zeros((12, 12)), False)
            mx.cable_forces(-x, p, f2, np.zeros((12, 12)), False)
            np.testing.assert_allclose(f1, -f2, rtol=1e-14, atol=0)


def test_time_variation_is_confined_to_the_nacelle_row_column_and_diagonal(nrel, rng):
    # the integrator's Woodbury solve relies on this structure of M + dt/2 C + dt^2/4 K
    p = build_parameters(nrel, make_devices("ccatmd", nrel), 12.1)
    s = ReducedSystem(p, True)
    M0, C0, K0 = s.mck(0.0)
    S0 = M0 + 0.005 * C0 + 2.5e-5 * K0
    for t in rng.uniform(0, 50, 10):
        M, C, K = s.mck(t)
        d = M + 0.005 * C + 2.5e-5 * K - S0
        d[6, :] = 0.0
        d[:, 6] = 0.0
        np.testing.assert_array_equal(d, np.diag(np.diag(d)))
