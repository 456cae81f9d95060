"""Blade element momentum theory after Hansen (Aerodynamics of Wind Turbines, 3rd ed., ch. 6).

Per blade element: axial and tangential induction a, a' from the momentum balance with
Prandtl's tip-loss factor F and, above a_c = 0.2, the Glauert correction in Spera's form

    a = 1/2 [2 + K(1 - 2 a_c) - sqrt((K(1 - 2 a_c) + 2)^2 + 4 (K a_c^2 - 1))],
    K = 4 F sin^2(phi) / (sigma Cn)

(note K(1 - 2 a_c), not the common slip K(1 - a_c)), solved by relaxed fixed-point iteration
to |da|, |da'| < tol. Everything is vectorised over (..., station) arrays, so whole time
histories solve at once. Loads per unit length: pN (out of plane, downwind) and pT (in-plane,
in the direction of rotation).

Optional two-way coupling: the element's own velocities v_out (downwind) and v_in (direction
of rotation) [m/s] change the relative inflow; default zero (the paper's one-way loads).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .aero import RotorAero
from .errors import ModelInputError, SolverError, check_range

__all__ = ["BEMResult", "solve_bem", "steady_rotor", "A_CRIT", "HIGH_THRUST_CORRECTIONS"]

A_CRIT = 0.2
"""Hansen's a_c for the Glauert/Spera high-thrust correction."""


@dataclass(frozen=True)
class BEMResult:
    a: np.ndarray
    a_prime: np.ndarray
    phi_rad: np.ndarray
    alpha_rad: np.ndarray
    v_rel: np.ndarray
    pN: np.ndarray   # [N/m]
    pT: np.ndarray   # [N/m]
    iterations: int


def prandtl_tip_loss(r, tip_radius, phi, n_blades):
    """F = 2/pi acos(exp(-B (R - r) / (2 r sin phi)))."""
    s = np.abs(np.sin(phi))
    f = n_blades * (tip_radius - r) / (2.0 * r * np.maximum(s, 1e-9))
    return 2.0 / np.pi * np.arccos(np.clip(np.exp(-f), 0.0, 1.0))


def spera_axial_induction(K, a_c=A_CRIT):
    """Glauert's correction, Spera's form (Hansen Eq. 6.38)."""
    c = K * (1.0 - 2.0 * a_c)
    return 0.5 * (2.0 + c - np.sqrt((c + 2.0) ** 2 + 4.0 * (K * a_c**2 - 1.0)))


def buhl_axial_induction(ct_local, F):
    """Buhl's high-thrust correction (NREL/TP-500-36834, 2005; AeroDyn, CCBlade): for
    CT > 0.96 F, a = (18F - 20 - 3 sqrt(CT (50 - 36F) + 12F (3F - 4))) / (36F - 50)."""
    return (18 * F - 20 - 3 * np.sqrt(np.maximum(ct_local * (50 - 36 * F) + 12 * F * (3 * F - 4), 0.0))) / (36 * F - 50)


HIGH_THRUST_CORRECTIONS = ("spera", "buhl")


ACCEPT_TOL = 1e-3
"""After max_iter, an induction still creeping by less than this per iteration is accepted: it
happens only at the outermost stations at very high tip-speed ratio (turbulent wind near cut-in
on a rotor spinning at rated speed), where a -> 1 (turbulent-wake state) and BEM is at its limit."""


def solve_bem(aero: RotorAero, wind_m_s, omega_rad_s: float, pitch_rad: float = 0.0,
              v_out=0.0, v_in=0.0, tip_loss: bool = True, relax: float = 0.5,
              correction: str = "spera",
              tol: float = 1e-7, max_iter: int = 500, precone_rad: float = 0.0,
              tilt_rad: float = 0.0) -> BEMResult:
    """Solve every element at once; wind_m_s (horizontal, downwind) has shape (..., n_station).

    precone_rad, tilt_rad: optional rotor geometry (the paper's model has a vertical rotor,
    0 and 0). The inflow normal to the coned element is U cos(tilt) cos(precone) (azimuth
    average), its rotational speed Omega r cos(precone) with r along the blade.
    """
    r = aero.r_m
    U = np.asarray(wind_m_s, dtype=float) * (np.cos(tilt_rad) * np.cos(precone_rad)) - v_out
    shape = np.broadcast_shapes(U.shape, r.shape)
    U = np.broadcast_to(U, shape)
    wr = omega_rad_s * r * np.cos(precone_rad) + v_in
    sigma = aero.chord_m * aero.n_blades / (2.0 * np.pi * r)
    theta = aero.twist_rad + pitch_rad
    tip = (aero.tip_radius_m - r) < 1e-2     # Prandtl makes the tip loads vanish: set them to 0
    a = np.zeros(shape)
    ap = np.zeros(shape)
    it = 0
    for it in range(1, max_iter + 1):
        phi = np.arctan2((1.0 - a) * U, (1.0 + ap) * wr)
        alpha = phi - theta
        cl, cd = aero.coefficients(alpha)
        sphi, cphi = np.sin(phi), np.cos(phi)
        cn = cl * cphi + cd * sphi
        ct = cl * sphi - cd * cphi
        F = prandtl_tip_loss(r, aero.tip_radius_m, phi, aero.n_blades) if tip_loss else np.ones(shape)
        F = np.maximum(F, 1e-6)
        K = 4.0 * F * sphi**2 / (sigma * cn + 1e-300 * (cn == 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            a_new = np.where(cn == 0, 0.0, 1.0 / (K + 1.0))
            if correction == "spera":
                a_new = np.where(a_new > A_CRIT, spera_axial_induction(K), a_new)
            else:
                ct_loc = sigma * cn * (1.0 - a) ** 2 / np.maximum(sphi**2, 1e-12)
                a_new = np.where(ct_loc > 0.96 * F, buhl_axial_induction(ct_loc, F), a_new)
            ap_new = np.where(ct == 0, 0.0, 1.0 / (4.0 * F * sphi * cphi / (sigma * ct) - 1.0))
        a_new = np.where(tip, 0.0, a_new)
        ap_new = np.where(tip, 0.0, ap_new)
        da = np.abs(a_new - a)
        dap = np.abs(ap_new - ap)
        a = a + relax * (a_new - a)
        ap = ap + relax * (ap_new - ap)
        if np.all(np.isfinite(a)) and max(da.max(initial=0), dap.max(initial=0)) < tol:
            break
    else:
        worst = max(da.max(initial=0), dap.max(initial=0))
        if not (np.all(np.isfinite(a)) and worst < ACCEPT_TOL):
            bad = np.unravel_index(np.argmax(np.maximum(da, dap)), da.shape)
            k = bad[-1]
            raise SolverError(f"BEM did not converge in {max_iter} iterations at station {k + 1} "
                              f"(r = {r[k]:.2f} m, wind {U[bad]:.2f} m/s): |da| = {da[bad]:.2e}")
    phi = np.arctan2((1.0 - a) * U, (1.0 + ap) * wr)
    alpha = phi - theta
    cl, cd = aero.coefficients(alpha)
    v2 = ((1.0 - a) * U) ** 2 + ((1.0 + ap) * wr) ** 2
    q = 0.5 * aero.air_density * v2 * aero.chord_m
    pN = q * (cl * np.cos(phi) + cd * np.sin(phi))
    pT = q * (cl * np.sin(phi) - cd * np.cos(phi))
    pN = np.where(tip, 0.0, pN)
    pT = np.where(tip, 0.0, pT)
    return BEMResult(a, ap, phi, alpha, np.sqrt(v2), pN, pT, it)


def _span_weights(x: np.ndarray, f) -> np.ndarray:
    """w with sum_k w_k p_k = int p(x) f(x) dx for p piecewise linear between the stations x."""
    w = np.zeros(x.size)
    for k in range(x.size - 1):
        xs = np.linspace(x[k], x[k + 1], 513)
        h = (xs - x[k]) / (x[k + 1] - x[k])
        fx = f(xs)
        w[k] += np.trapezoid((1 - h) * fx, xs)
        w[k + 1] += np.trapezoid(h * fx, xs)
    return w


def steady_rotor(aero: RotorAero, wind_m_s: float, rpm: float, pitch_deg: float,
                 precone_deg: float = 0.0, tilt_deg: float = 0.0, shear_exponent: float = 0.0,
                 hub_height_m: float | None = None, n_sector: int = 1, **kw) -> dict:
    """Power [W], thrust [N] (along the shaft), Cp, Ct of the rotor in steady wind.

    wind_m_s is the hub-height wind; with shear_exponent > 0 it follows the power law
    U (z / hub_height_m)^shear_exponent. The loads are averaged over n_sector equally spaced
    azimuths (azimuth 0 = blade up, measured in the direction of rotation), each element at its
    own height and with the in-plane and out-of-plane wind components the tilted shaft gives it
    at that azimuth; n_sector = 1 (default) is the azimuth average of those components (zero)
    with the hub-height wind, the rotor of the paper. precone_deg > 0 cones the blades upwind,
    tilt_deg > 0 lifts the rotor's upwind side. Cp and Ct refer to the area the coned tips sweep,
    pi (R cos precone)^2.
    """
    if int(n_sector) != n_sector:
        raise ModelInputError(f"n_sector = {n_sector!r} is not a whole number of azimuths")
    n_sector = int(check_range("n_sector", n_sector, 1, 360))
    check_range("shear_exponent", shear_exponent, 0.0, 1.0)
    if shear_exponent and (hub_height_m is None or n_sector < 2):
        raise ModelInputError("shear_exponent needs hub_height_m (the height the wind is given at) "
                              "and n_sector >= 2 (azimuths to average over)")
    om = rpm * np.pi / 30.0
    pc, tl = np.radians(precone_deg), np.radians(tilt_deg)
    r = aero.r_m
    psi = (np.arange(n_sector) * 2.0 * np.pi / n_sector)[:, None]
    wind = np.full((n_sector, r.size), float(wind_m_s))
    if shear_exponent:
        z = hub_height_m + r * (np.cos(pc) * np.cos(tl) * np.cos(psi) + np.sin(pc) * np.sin(tl))
        if np.any(z <= 0.0):
            raise ModelInputError(f"hub_height_m = {hub_height_m:g} m: the blade tip reaches the ground")
        wind = wind * (z / hub_height_m) ** shear_exponent
    # The wind's component across the tilted shaft: along the coned element's normal at
    # azimuth psi it adds U sin(tilt) sin(cone) cos(psi); against the rotation U sin(tilt) sin(psi).
    across = wind * np.sin(tl) * (n_sector > 1)
    v_out = -across * np.sin(pc) * np.cos(psi)
    v_in = across * np.sin(psi)
    res = solve_bem(aero, wind, om, np.radians(pitch_deg), precone_rad=pc, tilt_rad=tl,
                    v_out=v_out, v_in=v_in, **kw)
    pN, pT = res.pN.mean(axis=0), res.pT.mean(axis=0)
    x = aero.span_m
    w1 = _span_weights(x, lambda s: np.full_like(s, np.cos(pc)))
    wr = _span_weights(x, lambda s: (aero.hub_radius_m + s) * np.cos(pc))
    thrust = aero.n_blades * float(pN @ w1)
    torque = aero.n_blades * float(pT @ wr)
    power = torque * om
    radius = aero.tip_radius_m * np.cos(pc)
    area = np.pi * radius**2
    pw = 0.5 * aero.air_density * area * wind_m_s**3
    return {"power_W": power, "thrust_N": thrust, "torque_Nm": torque, "cp": power / pw,
            "ct": thrust / (0.5 * aero.air_density * area * wind_m_s**2),
            "tsr": om * aero.tip_radius_m / wind_m_s, "iterations": res.iterations}
