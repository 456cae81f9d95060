"""Quasi-steady aerodynamic damping of the blade: the BEM loads linearized in the section's own
velocities, projected on the mode shapes (the two-way aerodynamics' independent check; no model involved).

Per station (frames of turbine/frames.py: v_out downwind, v_in in the direction of rotation),
the induction is frozen at its steady value (a, a' of the undisturbed BEM solution) and the
section velocities enter the relative inflow directly:

    V_n = (1 - a) U - v_out,   V_t = (1 + a') Omega r + v_in,
    pN = 1/2 rho c W^2 (Cl cos phi + Cd sin phi),  pT = 1/2 rho c W^2 (Cl sin phi - Cd cos phi),

with W^2 = V_n^2 + V_t^2, phi = atan2(V_n, V_t), alpha = phi - (twist + pitch). The derivatives
d(pN, pT)/d(v_out, v_in) are central finite differences of these loads. The generalized
aerodynamic damping matrix of one blade in (q_in, q_out) is

    C_aero = - int [[dpT/dv_in phi_in^2,  dpT/dv_out phi_in phi_out],
                    [dpN/dv_in phi_out phi_in, dpN/dv_out phi_out^2]] dx,

(discretized as the one-way loads: the velocity at each station, the load increment linear
between the stations, integrated against the shape),

positive where the load opposes the motion (Hansen, Aerodynamics of Wind Turbines, ch. 12).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .aero import RotorAero
from .bem import _span_weights as _weights, solve_bem

__all__ = ["frozen_induction_loads", "SectionDerivatives", "section_load_derivatives", "modal_aero_damping",
           "blade_mode_damping"]


def frozen_induction_loads(aero: RotorAero, a, ap, wind_m_s, omega_rad_s: float, pitch_rad: float,
                           v_out=0.0, v_in=0.0):
    """(pN, pT) [N/m] per station with the induction (a, a') held and the section velocities
    v_out, v_in [m/s] in the inflow."""
    r = aero.r_m
    vn = (1.0 - a) * np.asarray(wind_m_s, dtype=float) - v_out
    vt = (1.0 + ap) * omega_rad_s * r + v_in
    phi = np.arctan2(vn, vt)
    cl, cd = aero.coefficients(phi - (aero.twist_rad + pitch_rad))
    q = 0.5 * aero.air_density * (vn**2 + vt**2) * aero.chord_m
    pN = q * (cl * np.cos(phi) + cd * np.sin(phi))
    pT = q * (cl * np.sin(phi) - cd * np.cos(phi))
    tip = (aero.tip_radius_m - r) < 1e-2
    return np.where(tip, 0.0, pN), np.where(tip, 0.0, pT)


@dataclass(frozen=True)
class SectionDerivatives:
    """d(load)/d(velocity) per station [N/m per m/s]; span_m from the blade root."""
    span_m: np.ndarray
    dpN_dvout: np.ndarray
    dpN_dvin: np.ndarray
    dpT_dvout: np.ndarray
    dpT_dvin: np.ndarray
    a: np.ndarray
    a_prime: np.ndarray


def section_load_derivatives(aero: RotorAero, wind_m_s: float, rpm: float, pitch_deg: float,
                             dv: float = 1e-3) -> SectionDerivatives:
    """Steady BEM at (wind, rpm, pitch), then central differences of the frozen-induction loads."""
    om = rpm * np.pi / 30.0
    th = np.radians(pitch_deg)
    U = np.full(aero.span_m.shape, float(wind_m_s))
    res = solve_bem(aero, U, om, th)
    f = lambda vo, vi: frozen_induction_loads(aero, res.a, res.a_prime, U, om, th, vo, vi)
    (nop, top), (nom, tom) = f(dv, 0.0), f(-dv, 0.0)
    (nip, tip_), (nim, tim) = f(0.0, dv), f(0.0, -dv)
    return SectionDerivatives(aero.span_m.copy(), (nop - nom) / (2 * dv), (nip - nim) / (2 * dv),
                              (top - tom) / (2 * dv), (tip_ - tim) / (2 * dv), res.a, res.a_prime)


def modal_aero_damping(blade, deriv: SectionDerivatives) -> np.ndarray:
    """C_aero (2, 2) [N s/m] of one blade in (q_in, q_out) for the blade modal properties' shapes:
    the section velocity phi(x_s) q' at each station, the load increment linear between the
    stations and integrated against the shape, as the one-way generalized loads."""
    pi, po = blade.phi_in, blade.phi_out
    x = deriv.span_m
    a_in, a_out = _weights(x, pi), _weights(x, po)
    f_in, f_out = pi(x), po(x)
    return -np.array([[deriv.dpT_dvin @ (a_in * f_in), deriv.dpT_dvout @ (a_in * f_out)],
                      [deriv.dpN_dvin @ (a_out * f_in), deriv.dpN_dvout @ (a_out * f_out)]])


def blade_mode_damping(blade, c_aero: np.ndarray | None, rpm: float) -> dict:
    """Damping ratios of one rotating blade's two coupled modes (q_in, q_out; mass m2, stiffness
    ke + centrifugal kg - rotational softening in-plane, coupling kc; structural damping of the
    reduced model, Eq. 18-19, plus c_aero): {'edge': {...}, 'flap': {...}}, each with
    frequency_hz, damping_ratio and flap_content (|q_out / q_in| of the edgewise mode, signed by
    the phase: > 0 when the tip moves toward the leading edge and downwind together)."""
    om = rpm * np.pi / 30.0
    M = np.diag([blade.m2_in, blade.m2_out])
    K = np.array([[blade.ke_in + om**2 * (blade.kg_per_omega2_in - blade.m2_in), blade.kc],
                  [blade.kc, blade.ke_out + om**2 * blade.kg_per_omega2_out]])
    s = np.array(blade.damping_scales())
    Ke = np.array([[blade.ke_in, blade.kc], [blade.kc, blade.ke_out]])
    C = np.diag(s) @ Ke @ np.diag(s) + (np.zeros((2, 2)) if c_aero is None else c_aero)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam, vec = np.linalg.eig(A)
    out = {}
    for k in np.flatnonzero(lam.imag > 0):
        v = vec[:2, k]
        name = "edge" if abs(v[0]) ** 2 * blade.m2_in > abs(v[1]) ** 2 * blade.m2_out else "flap"
        w = abs(lam[k])
        ratio = v[1] / v[0] if name == "edge" else v[0] / v[1]
        out[name] = {"frequency_hz": float(lam[k].imag / (2 * np.pi)), "damping_ratio": float(-lam[k].real / w),
                     "flap_content": float(np.abs(ratio) * np.sign(np.real(ratio)))}
    return out
