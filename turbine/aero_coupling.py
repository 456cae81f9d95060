"""Two-way aerodynamic coupling, one definition for both models: the section loads to first
order in the section's own velocity, about the undisturbed quasi-steady state.

The definition of the two-way aerodynamics: at every time and station the induction (a, a') is frozen at the
steady BEM value for the undisturbed wind w that station sees then (the one-way solution); the
section's velocity relative to the rigidly rotating rotor, v_out (downwind) and v_in (direction
of rotation), in the frames of turbine/frames.py, enters the relative inflow, and the loads are
kept to first order in it:

    pN = pN0(w) + dpN/dv_out(w) v_out + dpN/dv_in(w) v_in,     pT likewise,

pN0, pT0 the one-way loads (so zero velocity gives the one-way run exactly). The derivatives
are central differences of the frozen-induction loads (turbine/aero_damping.py), tabulated per
station on a uniform wind grid, so a model looks them up in O(1) per step.

What the first order leaves out (12 m/s, measured against the nonlinear frozen-induction loads,
tests/test_aero_coupling.py; the relative error of an increment grows linearly with the
velocity, as a second-order remainder does): tip velocities of 1 m/s in and out of plane
together make the out-of-plane generalized force increment 1.1 % off and the in-plane one
3.6 %; 3 m/s: 3 % and 12 %; a 5 m/s flap velocity alone an in-plane increment 21 % too large
(the flap velocity turns the inflow angle, and pT is quadratic in it). Under 1 % of the mean
loads, not negligible against the in-plane fluctuation it adds: a second-order or nonlinear
evaluation is the next refinement.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from .aero import RotorAero
from .aero_damping import frozen_induction_loads
from .bem import _span_weights, solve_bem
from .errors import ModelInputError

__all__ = ["AERO_MODES", "DERIVATIVES", "SectionDerivativeTable", "derivative_table", "modal_weights",
           "check_aero_mode", "lookup", "add_generalized_damping", "generalized_damping"]

AERO_MODES = ("one-way", "two-way")
DERIVATIVES = ("dpN_dvout", "dpN_dvin", "dpT_dvout", "dpT_dvin")
"""Order of the last axis of SectionDerivativeTable.values [N/m per m/s]."""

MODAL_WEIGHTS = ("A_in f_in", "A_in f_out", "A_out f_in", "A_out f_out", "A_in", "A_out", "A_1 f_in",
                 "A_1 f_out", "A_1")
"""Order of modal_weights' columns. A_f = int L_s(x) f(x) dx (the weights of the one-way
generalized loads, L_s the hat function of station s) for f = phi_in, phi_out, 1; f_in, f_out the
mode shapes at the station (where the section velocity is taken, as in the multibody model)."""


def check_aero_mode(aero: str) -> str:
    if aero not in AERO_MODES:
        raise ModelInputError(f"aero = {aero!r} is not one of {', '.join(AERO_MODES)}")
    return aero


@dataclass(frozen=True)
class SectionDerivativeTable:
    """d(pN, pT)/d(v_out, v_in) per station on the wind grid wind0 + k dwind, k = 0..n_u-1."""
    span_m: np.ndarray          # (n_s,) stations from the blade root [m]
    wind0_m_s: float
    dwind_m_s: float
    values: np.ndarray          # (n_s, n_u, 4), DERIVATIVES order [N/m per m/s]
    rpm: float
    pitch_deg: float

    def at(self, wind_m_s) -> np.ndarray:
        """(..., n_s, 4): linear interpolation at the winds (..., n_s), clipped to the grid."""
        w = np.asarray(wind_m_s, dtype=float)
        n_u = self.values.shape[1]
        x = np.clip((w - self.wind0_m_s) / self.dwind_m_s, 0.0, n_u - 1.000001)
        k = x.astype(int)
        f = (x - k)[..., None]
        s = np.arange(self.span_m.size)
        return (1 - f) * self.values[s, k] + f * self.values[s, k + 1]


def derivative_table(aero: RotorAero, wind_lo: float, wind_hi: float, omega_rad_s: float,
                     pitch_rad: float, dwind: float = 0.02, dv: float = 1e-3) -> SectionDerivativeTable:
    """Steady BEM on the grid covering [wind_lo, wind_hi], then central differences (step dv
    [m/s]) of the loads with the induction frozen at each grid point's solution."""
    ug = np.arange(max(0.05, wind_lo - 2 * dwind), wind_hi + 3 * dwind, dwind)
    U = np.repeat(ug[:, None], aero.span_m.size, axis=1)
    res = solve_bem(aero, U, omega_rad_s, pitch_rad)
    f = lambda vo, vi: frozen_induction_loads(aero, res.a, res.a_prime, U, omega_rad_s, pitch_rad, vo, vi)
    (nop, top), (nom, tom) = f(dv, 0.0), f(-dv, 0.0)
    (nip, tip_), (nim, tim) = f(0.0, dv), f(0.0, -dv)
    d = np.stack([(nop - nom), (nip - nim), (top - tom), (tip_ - tim)], axis=-1) / (2 * dv)
    return SectionDerivativeTable(aero.span_m.copy(), float(ug[0]), float(dwind),
                                  np.ascontiguousarray(d.transpose(1, 0, 2)), omega_rad_s * 30 / np.pi,
                                  float(np.degrees(pitch_rad)))


def modal_weights(span_m: np.ndarray, phi_in, phi_out) -> np.ndarray:
    """(n_s, 9) in MODAL_WEIGHTS order: the load increment d_s v(x_s) at each station, with v the
    velocity there, integrated like the one-way loads (linear between the stations, turbine/loads.py)."""
    a_in = _span_weights(span_m, phi_in)
    a_out = _span_weights(span_m, phi_out)
    a_1 = _span_weights(span_m, np.ones_like)
    f_in, f_out = phi_in(span_m), phi_out(span_m)
    return np.stack([a_in * f_in, a_in * f_out, a_out * f_in, a_out * f_out, a_in, a_out, a_1 * f_in,
                     a_1 * f_out, a_1], axis=1)


@nb.njit(cache=True)
def lookup(values, wind0, dwind, wind, d):
    """d (n_b, n_s, 4) <- the table's derivatives at the winds (n_b, n_s) [m/s] (as .at)."""
    n_u = values.shape[1]
    for i in range(wind.shape[0]):
        for s in range(wind.shape[1]):
            x = (wind[i, s] - wind0) / dwind
            x = min(max(x, 0.0), n_u - 1.000001)
            k = int(x)
            f = x - k
            for j in range(4):
                d[i, s, j] = (1.0 - f) * values[s, k, j] + f * values[s, k + 1, j]


@nb.njit(cache=True)
def add_generalized_damping(d, w, cos_psi, C):
    """C (12, 12) += the aerodynamic damping matrix [N s/m] (Q_aero = -C q') on the reduced
    model's DOFs (reduced_model.dofs order) for the station derivatives d (3, n_s, 4) of each
    blade and cos(Psi_i) (3,). Station velocities: v_in = phi_in q_i,in' + cos(Psi_i) q_n,in',
    v_out = phi_out q_i,out' + q_n,out' (the virtual work of turbine/loads.py): C = -int B^T D B."""
    ni, no = 6, 11
    nw = w.shape[1]
    for i in range(3):
        s = np.zeros((4, nw))         # derivative x weight (MODAL_WEIGHTS)
        for k in range(d.shape[1]):
            for a in range(4):
                for b in range(nw):
                    s[a, b] += d[i, k, a] * w[k, b]
        Nout, Nin, Tout, Tin = s[0], s[1], s[2], s[3]
        c = cos_psi[i]
        qi, qo = 2 * i, 8 + i
        # rows: Q_i,in = int pT phi_in; Q_i,out = int pN phi_out; Q_n,out = sum int pN; Q_n,in = sum c int pT
        C[qi, qi] -= Tin[0]
        C[qi, ni] -= c * Tin[4]
        C[qi, qo] -= Tout[1]
        C[qi, no] -= Tout[4]
        C[qo, qi] -= Nin[2]
        C[qo, ni] -= c * Nin[5]
        C[qo, qo] -= Nout[3]
        C[qo, no] -= Nout[5]
        C[no, qi] -= Nin[6]
        C[no, ni] -= c * Nin[8]
        C[no, qo] -= Nout[7]
        C[no, no] -= Nout[8]
        C[ni, qi] -= c * Tin[6]
        C[ni, ni] -= c * c * Tin[8]
        C[ni, qo] -= c * Tout[7]
        C[ni, no] -= c * Tout[8]


def generalized_damping(table: SectionDerivativeTable, wind_m_s: np.ndarray, weights: np.ndarray,
                        psi_rad: np.ndarray) -> np.ndarray:
    """The 12 x 12 aerodynamic damping matrix at one instant: winds (3, n_s) [m/s] at the
    stations, blade azimuths psi_rad (3,)."""
    d = np.zeros((3, table.span_m.size, 4))
    lookup(table.values, table.wind0_m_s, table.dwind_m_s, np.asarray(wind_m_s, dtype=float), d)
    C = np.zeros((12, 12))
    add_generalized_damping(d, np.ascontiguousarray(weights, dtype=float), np.cos(np.asarray(psi_rad, float)), C)
    return C
