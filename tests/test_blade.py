"""Blade and tower properties against REFERENCE_VALUES.md (numbers computed outside this code)."""
from dataclasses import replace

import numpy as np
import pytest

from turbine.blade import blade_modal_properties, blade_sections, twisted_stiffness
from turbine.constants import PAPER_PHI_IN, PAPER_PHI_OUT
from turbine.deck import read_elastodyn_blade
from turbine.definition import packaged_deck_dir
from turbine.modeshapes import mode_shapes

BLADE = packaged_deck_dir() / "elastodyn" / "NRELOffshrBsline5MW_Blade.dat"
L, R = 61.5, 1.5


def test_blade_mass_and_moments_continuous_integral(nrel):
    # REFERENCE_VALUES.md §2, continuous piecewise-linear integral x AdjBlMs = 1.04536 [C]
    b = nrel.blade
    assert b.m0 == pytest.approx(17608.8, rel=2e-5)
    assert b.first_moment_root == pytest.approx(361352, rel=2e-5)
    s = nrel.sections
    assert np.trapezoid(s.mass_per_length * s.x_m**2, s.x_m) == pytest.approx(11695850, rel=2e-5)
    assert b.first_moment_root / b.m0 == pytest.approx(20.521, abs=2e-3)


def test_mode_shape_tip_values_and_clamped_root():
    # paper Eq. 49: phi(1) = 1; REFERENCE_VALUES.md §2: ElastoDyn shapes sum to 1.0000
    deck = read_elastodyn_blade(BLADE)
    for src in ("paper", "elastodyn"):
        for phi in mode_shapes(src, L, deck):
            assert phi(L) == pytest.approx(1.0, abs=1e-4)
            assert phi(0.0) == 0.0 and phi.slope(0.0) == 0.0
    assert sum(PAPER_PHI_IN) == pytest.approx(1.0, abs=1e-4)
    assert sum(PAPER_PHI_OUT) == pytest.approx(1.0, abs=1e-4)


def test_rayleigh_frequencies_untwisted_match_reference():
    # REFERENCE_VALUES.md §8 [C]: ElastoDyn shapes, principal stiffness, no coupling, AdjBlMs:
    # 1st flap M_gen 910.8 kg, f 0.6825 Hz; 1st edge M_gen 1416.1 kg, f 1.0958 Hz.
    deck = read_elastodyn_blade(BLADE)
    flat = replace(deck, structural_twist_rad=np.zeros_like(deck.structural_twist_rad))
    sec = blade_sections(flat, L, R)
    phi_in, phi_out = mode_shapes("elastodyn", L, deck)
    b = blade_modal_properties(sec, phi_in, phi_out, 0.0, 0.0)
    assert b.m2_out == pytest.approx(910.8, rel=1e-4)
    assert b.m2_in == pytest.approx(1416.1, rel=1e-4)
    assert b.nonrotating_frequency_hz("out") == pytest.approx(0.6825, rel=2e-4)
    assert b.nonrotating_frequency_hz("in") == pytest.approx(1.0958, rel=2e-4)
    assert b.kc == 0.0
    # and K_gen with AdjBlMs = 1 is unchanged by the mass factor: 16,750.4 / 67,129.3 N/m
    assert b.ke_out == pytest.approx(16750.4, rel=1e-4)
    assert b.ke_in == pytest.approx(67129.3, rel=1e-4)


def test_twisted_section_invariants(rng):
    # Eq. 8 is a rotation of the section's stiffness tensor: trace and determinant are invariant
    ee, ef = rng.uniform(1e8, 2e10, 50), rng.uniform(1e8, 2e10, 50)
    beta = rng.uniform(-0.5, 0.5, 50)
    ei_in, ei_out, ei_io = twisted_stiffness(ee, ef, beta)
    np.testing.assert_allclose(ei_in + ei_out, ee + ef, rtol=1e-13)
    np.testing.assert_allclose(ei_in * ei_out - ei_io**2, ee * ef, rtol=1e-10)
    e0 = twisted_stiffness(ee, ef, 0.0)
    np.testing.assert_allclose(e0[0], ee)
    np.testing.assert_allclose(e0[2], 0.0)


def test_centrifugal_axial_force_of_a_uniform_blade():
    # uniform mu: N(x)/Omega^2 = mu [(R+L)^2 - (R+x)^2]/2 (Eq. 4, distance from the axis),
    # and for phi = (x/L)^2: int N phi'^2 dx / Omega^2 = mu (4/L^4) int_0^L x^2 [..]/2 dx
    deck = read_elastodyn_blade(BLADE)
    mu = 500.0
    uni = replace(deck, mass_per_length=np.full_like(deck.mass_per_length, mu),
                  structural_twist_rad=np.zeros_like(deck.structural_twist_rad))
    sec = blade_sections(uni, L, R)
    from turbine.modeshapes import ModeShape
    phi = ModeShape((0, 0, 1.0), L)
    b = blade_modal_properties(sec, phi, phi, 0.0, 0.0)
    exact = mu * 4 / L**4 * 0.5 * (((R + L) ** 2 - R**2) * L**3 / 3 - 2 * R * L**4 / 4 - L**5 / 5)
    assert b.kg_per_omega2_in == pytest.approx(exact, rel=1e-6)
    # gravity: int_x^L mu = mu (L - x): int mu (L-x) 4x^2/L^4 dx = mu 4/L^4 (L^4/3 - L^4/4) = mu/3
    assert b.kgr_per_g_in == pytest.approx(mu / 3, rel=1e-6)
    assert b.m2_in == pytest.approx(mu * L / 5, rel=1e-6)


def test_tower_targets_are_the_reports_and_kn_solves_the_two_mode_problem(nrel):
    """kn is tuned (turbine/tower.py), so the parked tower frequencies are a calibration. Checked
    instead: the targets are the NREL report's Table 9-1 full-system values (0.3120 Hz
    side-to-side, 0.3240 Hz fore-aft); kn solves the nacelle + blade problem it is derived from,
    set up here from the kinematics and solved as a generalized eigenvalue problem: the nacelle x
    (mass Nm = Mn + 3 m0) moves the n blades' coordinate q in phase (fore-aft: the collective
    flap, n = 3; side-to-side: the cyclic edge, n = sum cos^2 Psi_i = 3/2), M = [[Nm, n m1],
    [n m1, n m2]], K = diag(kn, n ke), its lower mode at the target; and the full parked model,
    with what that problem leaves out (the flap-edge coupling kc, the other blade modes), keeps
    its tower modes within 0.2 % of it."""
    from scipy.linalg import eigh
    from reduced_model import natural_frequencies, system_for
    from turbine.case import Case
    from turbine.devices import make_devices
    nac, b = nrel.nacelle, nrel.blade
    assert nac.target_side_side_hz == 0.3120 and nac.target_fore_aft_hz == 0.3240
    nm = nac.mass_kg + 3 * b.m0
    for kn, m1, m2, ke, n, target in ((nac.k_side_side_n_m, b.m1_in, b.m2_in, b.ke_in, 1.5, 0.3120),
                                      (nac.k_fore_aft_n_m, b.m1_out, b.m2_out, b.ke_out, 3.0, 0.3240)):
        M = np.array([[nm, n * m1], [n * m1, n * m2]])
        K = np.diag([kn, n * ke])
        lowest = np.sqrt(eigh(K, M, eigvals_only=True)[0]) / (2 * np.pi)
        assert lowest == pytest.approx(target, rel=1e-9)
    f = natural_frequencies(system_for(Case(nrel, make_devices("none", nrel), rpm=0.0)))
    assert f["tower_side_side_hz"] == pytest.approx(0.3120, rel=2e-3)
    assert f["tower_fore_aft_hz"] == pytest.approx(0.3240, rel=2e-3)
