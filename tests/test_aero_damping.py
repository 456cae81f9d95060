"""The quasi-steady aerodynamic damping (turbine/aero_damping.py) against the closed form of a
single blade section (Hansen, Aerodynamics of Wind Turbines, ch. 12), and its invariants."""
import numpy as np
import pytest

from turbine.aero_damping import (blade_mode_damping, frozen_induction_loads, modal_aero_damping,
                                  section_load_derivatives)
from turbine.loads import aero_for


def _closed_form(rho, c, vn, vt, theta, cl, cd, dcl, dcd):
    """d(pN, pT)/d(v_out, v_in) of a section with frozen induction: with W^2 = Vn^2 + Vt^2,
    phi = atan2(Vn, Vt), dVn/dv_out = -1, dVt/dv_in = +1, dphi/dVn = Vt/W^2, dphi/dVt = -Vn/W^2."""
    phi = np.arctan2(vn, vt)
    s, co = np.sin(phi), np.cos(phi)
    cn, ct = cl * co + cd * s, cl * s - cd * co
    dcn = dcl * co - cl * s + dcd * s + cd * co          # d Cn / d phi (alpha = phi - theta)
    dct = dcl * s + cl * co - dcd * co + cd * s
    # d(1/2 rho c W^2 C)/dVn = rho c (Vn C + 1/2 Vt dC/dphi); /dVt = rho c (Vt C - 1/2 Vn dC/dphi)
    dN_dvn, dN_dvt = rho * c * (vn * cn + 0.5 * vt * dcn), rho * c * (vt * cn - 0.5 * vn * dcn)
    dT_dvn, dT_dvt = rho * c * (vn * ct + 0.5 * vt * dct), rho * c * (vt * ct - 0.5 * vn * dct)
    return -dN_dvn, dN_dvt, -dT_dvn, dT_dvt


@pytest.mark.parametrize("wind,pitch", [(8.0, 0.0), (12.0, 0.0), (12.0, 3.83), (18.0, 14.92)])
def test_section_derivatives_match_the_closed_form(nrel, wind, pitch):
    aero = aero_for(nrel)
    d = section_load_derivatives(aero, wind, 12.1, pitch)
    om = 12.1 * np.pi / 30
    th = np.radians(pitch)
    r = aero.r_m
    vn = (1 - d.a) * wind
    vt = (1 + d.a_prime) * om * r
    alpha = np.arctan2(vn, vt) - (aero.twist_rad + th)
    h = 1e-4
    cl, cd = aero.coefficients(alpha)
    clp, cdp = aero.coefficients(alpha + h)
    clm, cdm = aero.coefficients(alpha - h)
    ref = _closed_form(aero.air_density, aero.chord_m, vn, vt, th, cl, cd, (clp - clm) / (2 * h), (cdp - cdm) / (2 * h))
    inner = (aero.tip_radius_m - r) > 1e-2
    for got, want in zip((d.dpN_dvout, d.dpN_dvin, d.dpT_dvout, d.dpT_dvin), ref):
        np.testing.assert_allclose(got[inner], want[inner], rtol=1e-3, atol=1e-3 * np.max(np.abs(want)))


def test_zero_section_velocity_gives_the_steady_bem_loads(nrel):
    # two-way equal to one-way when the velocities are zero: the frozen-induction loads at v = 0
    # are the steady BEM solution's
    from turbine.bem import solve_bem
    aero = aero_for(nrel)
    U = np.full(aero.span_m.shape, 11.0)
    res = solve_bem(aero, U, 12.1 * np.pi / 30, 0.0)
    pN, pT = frozen_induction_loads(aero, res.a, res.a_prime, U, 12.1 * np.pi / 30, 0.0)
    np.testing.assert_allclose(pN, res.pN, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(pT, res.pT, rtol=1e-12, atol=1e-9)


def test_flap_is_strongly_and_edge_weakly_damped_in_power_production(nrel):
    # below rated (attached flow): the flap mode gets tens of percent, the edgewise mode a few
    # times its 0.48 % structural damping (Hansen ch. 12; the paper's Section 1)
    aero = aero_for(nrel)
    C = modal_aero_damping(nrel.blade, section_load_derivatives(aero, 8.0, 12.1, 0.0))
    m = blade_mode_damping(nrel.blade, C, 12.1)
    m0 = blade_mode_damping(nrel.blade, None, 12.1)
    assert m["flap"]["damping_ratio"] > 0.2
    assert 1.5 * m0["edge"]["damping_ratio"] < m["edge"]["damping_ratio"] < 0.05
    # without the aerodynamic damping the structural ratios are the deck's (Eq. 18-19)
    assert m0["edge"]["damping_ratio"] == pytest.approx(0.00477465, rel=0.05)


def test_floquet_with_aerodynamic_damping_decays_faster(nrel):
    # the option adds C_aero to every blade: the uncontrolled periodic system's slowest decay
    # gets faster at 12 m/s (the flap mode's tens of percent)
    from reduced_model.stability import floquet_stability
    from turbine.case import Case
    from turbine.devices import make_devices
    C = modal_aero_damping(nrel.blade, section_load_derivatives(aero_for(nrel), 12.0, 12.1, 3.83))
    case = Case(nrel, make_devices("none", nrel), rpm=12.1)
    r0 = floquet_stability(case)
    r1 = floquet_stability(case, aero_damping=C)
    assert r1["stable"] and r1["max_floquet_multiplier"] < r0["max_floquet_multiplier"]
    # with zero aerodynamic damping the option changes nothing
    assert floquet_stability(case, aero_damping=np.zeros((2, 2)))["max_floquet_multiplier"] == pytest.approx(
        r0["max_floquet_multiplier"], rel=1e-12)
