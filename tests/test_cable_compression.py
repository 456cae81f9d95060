"""The cable's compression of the outer blade (cable models consistent_compressed[_tilt],
docs/model.md §5) against closed forms: the geometric stiffness -P int phi'^2 of a cantilever,
Euler's buckling load, the Cauchy-Schwarz bound of a straight tendon, and the potential's own
gradient and Hessian."""
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

from reduced_model import matrices as mx
from reduced_model.derivation import numeric_cable_forces
from reduced_model.parameters import ModelOptions, build_parameters, outer_slope_integral
from turbine.devices import make_devices
from turbine.modeshapes import ModeShape

T = 200e3
MODELS = {"consistent_compressed": mx.CABLE_CONSISTENT_COMPRESSED,
          "consistent_compressed_tilt": mx.CABLE_CONSISTENT_COMPRESSED_TILT}
QI, DI, QO = 0, 1, 8     # blade 1: in-plane, damper stroke, out-of-plane


class _CosineShape:
    """phi = 1 - cos(pi x / 2L): the buckling shape of a uniform cantilever."""

    def __init__(self, length_m):
        self.length_m = length_m

    def slope(self, x):
        return np.pi / (2 * self.length_m) * np.sin(np.pi * np.asarray(x) / (2 * self.length_m))


def _params(turbine, cable, phi_in=None, phi_out=None, tension=T):
    if phi_in is not None:
        turbine = replace(turbine, blade=replace(turbine.blade, phi_in=phi_in, phi_out=phi_out or phi_in))
    return build_parameters(turbine, make_devices("ccatmd", turbine, cable_tension_n=tension), 12.1,
                            ModelOptions(cable=cable))


def _stiffness(p, q=None):
    """The cables' tangent stiffness -d(f_cable)/dq (12 x 12) at q (default rest)."""
    J = np.zeros((12, 12))
    mx.cable_forces(np.zeros(12) if q is None else q, p, np.zeros(12), J, True)
    return -J


def test_geometric_stiffness_of_the_outer_blade_is_minus_p_int_phi_slope_squared(nrel):
    # the tip-load static shape of a uniform cantilever, phi = (x/L)^2 (3 - x/L) / 2; int phi'^2 by hand
    L = nrel.blade.length_m
    x0 = 0.75 * L
    x = sp.Symbol("x")
    phi = (x / L) ** 2 * (3 - x / L) / 2
    closed = float(sp.integrate(sp.diff(phi, x) ** 2, (x, sp.Rational(3, 4) * L, L)))
    shape = ModeShape((0.0, 0.0, 1.5, -0.5), L)
    assert outer_slope_integral(shape, x0, L) == pytest.approx(closed, rel=1e-13)
    # over the whole span: 6 / (5 L), whence Rayleigh's buckling estimate 3 EI/L^3 / (6/5L) = 2.5 EI/L^2
    assert outer_slope_integral(shape, 0.0, L) == pytest.approx(6 / (5 * L), rel=1e-13)
    # the model's generalized stiffness on q changes by -T int_{x0}^{L} phi'^2, in both directions
    k_cons = _stiffness(_params(nrel, "consistent", shape))
    k_comp = _stiffness(_params(nrel, "consistent_compressed", shape))
    assert k_comp[QI, QI] - k_cons[QI, QI] == pytest.approx(-T * closed, rel=1e-12)
    a_out = 1 - float(shape(x0))
    assert k_comp[QO, QO] == pytest.approx(T * a_out**2 / (L - x0) - T * closed, abs=1e-12 * T / (L - x0))


def test_rayleigh_quotient_of_the_cosine_shape_is_eulers_buckling_load():
    EI, L = 4.0e9, 61.5
    # EI int phi''^2 and int phi'^2 of phi = 1 - cos(pi x / 2L), by hand: EI (pi/2L)^4 L/2, (pi/2L)^2 L/2
    ke = EI * (np.pi / (2 * L)) ** 4 * L / 2
    p_cr = ke / outer_slope_integral(_CosineShape(L), 0.0, L)
    assert p_cr == pytest.approx(np.pi**2 * EI / (4 * L**2), rel=1e-12)


def test_straight_tendon_net_stiffness_is_never_positive_and_zero_on_a_straight_segment(nrel):
    L = nrel.blade.length_m
    l, x0 = 0.25 * L, 0.75 * L
    shapes = {"paper": None, "quadratic": ModeShape((0.0, 0.0, 1.0), L), "linear": ModeShape((0.0, 1.0), L)}
    for name, shape in shapes.items():
        k = _stiffness(_params(nrel, "consistent_compressed", shape))
        for qq in (QI, QO):
            assert k[qq, qq] <= 1e-9 * T / l, (name, qq)
    # quadratic: -T [int_{x0}^{L} (2x/L^2)^2 dx - (1 - x0^2/L^2)^2 / l]
    k = _stiffness(_params(nrel, "consistent_compressed", shapes["quadratic"]))
    expect = -T * (4 * (L**3 - x0**3) / (3 * L**4) - (1 - x0**2 / L**2) ** 2 / l)
    assert k[QI, QI] == pytest.approx(expect, abs=1e-12 * T / l) and expect < -10.0
    # linear: the cable restores T/L on q exactly what it compresses
    for cable in MODELS:
        k = _stiffness(_params(nrel, cable, shapes["linear"]))
        assert abs(k[QI, QI]) <= 1e-12 * T / l and abs(k[QO, QO]) <= 1e-12 * T / l
    # ... and with the guide turning with the straight segment the cable acts on the stroke alone
    k = _stiffness(_params(nrel, "consistent_compressed_tilt", shapes["linear"]))
    assert abs(k[QI, DI]) <= 1e-12 * T / l and k[DI, DI] == pytest.approx(T / l, rel=1e-12)
    # on the NREL 5 MW blade the two nearly cancel: 2,287 N/m restoring, 2,290 N/m compression
    k = _stiffness(_params(nrel, "consistent_compressed"))
    assert -10.0 < k[QI, QI] < 0.0


@pytest.mark.parametrize("cable", list(MODELS))
def test_forces_are_the_energy_gradient_and_the_jacobian_is_symmetric(nrel, rng, cable):
    p = _params(nrel, cable)
    for _ in range(4):
        q = rng.normal(0, 1.0, 12)
        f, J = np.zeros(12), np.zeros((12, 12))
        mx.cable_forces(q, p, f, J, True)
        h = 1e-5
        grad, Jfd = np.zeros(12), np.zeros((12, 12))
        for k in range(12):
            e = np.zeros(12)
            e[k] = h
            fp, fm = np.zeros(12), np.zeros(12)
            mx.cable_forces(q + e, p, fp, np.zeros((12, 12)), False)
            mx.cable_forces(q - e, p, fm, np.zeros((12, 12)), False)
            Jfd[:, k] = (fp - fm) / (2 * h)
            grad[k] = (mx.cable_energy(q + e, p) - mx.cable_energy(q - e, p)) / (2 * h)
        scale = np.abs(f).max()
        assert np.abs(f + grad).max() <= 1e-6 * scale
        assert np.abs(J - Jfd).max() <= 1e-7 * np.abs(J).max()
        np.testing.assert_array_equal(J, J.T)
        # and the sympy derivation's forces (reduced_model/derivation.py)
        sym = numeric_cable_forces(p, q)["Q_" + cable]
        assert np.abs(f - sym).max() <= 1e-12 * scale


def test_rest_stiffness_is_the_hessian_of_the_exact_cable_length(nrel):
    # T |tip - damper| with the exact length (no expansion), the tip's axial position L - x0 - u
    p = _params(nrel, "consistent_compressed_tilt")
    b = mx.P_BLADE0
    q, d, qo = sp.symbols("q d qo")
    phi0, phio0, l = p[b + mx.B_PHI0], p[b + mx.B_PHIO0], p[b + mx.B_L]
    u = (p[b + mx.B_II2] * q**2 + p[b + mx.B_IO2] * qo**2) / 2
    dl = sp.Matrix([l - u + d * p[b + mx.B_SLOPE0] * q, q - phi0 * q - d, qo - phio0 * qo])
    H = sp.hessian(T * sp.sqrt(dl.dot(dl)), (q, d, qo)).subs({q: 0, d: 0, qo: 0})
    k = _stiffness(p)[np.ix_([QI, DI, QO], [QI, DI, QO])]
    np.testing.assert_allclose(k, np.array(H, dtype=float), rtol=1e-12, atol=1e-9)
