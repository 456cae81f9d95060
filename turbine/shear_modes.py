"""The clamped, non-rotating blade's coupled modes with shear flexibility (Timoshenko), for sections
that carry shear stiffnesses (a BeamDyn deck's GA along and normal to the chord).

Two bending planes with twisted principal axes as turbine/blade_modes.py, but displacement u and
section rotation theta interpolated independently (linear elements, the shear strain u' - theta
at one point per element: free of shear locking, and Euler-Bernoulli's limit as GA grows). The
rotations carry no inertia here (as the Euler-Bernoulli blade's), so they are condensed out
exactly before the eigenproblem. Energies per length: 1/2 theta'^T D theta' (D the twisted EI
tensor) + 1/2 (u' - theta)^T S (u' - theta) (S the twisted GA tensor).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from .frames import chord_axis, flap_axis, twisted_stiffness
from .sections import BladeSections

__all__ = ["ShearModes", "shear_fe_modes", "N_SHEAR_ELEMENTS"]

N_SHEAR_ELEMENTS = 400
"""Linear elements converge as h^2: 400 put the first flap and edge frequencies within 1e-5 of
the element-count limit (measured: 200 to 400 elements moves them by 2e-5)."""


@dataclass(frozen=True)
class ShearModes:
    """The modes on the element grid: frequencies [Hz], nodes [m], displacements (n, 2, n_nodes)
    [in, out], the displacements' element slopes (n, 2, n_el), and the modal matrices (n, n) of
    the whole strain energy and of the bending energy in each principal direction (edge, flap)."""
    frequencies_hz: np.ndarray
    nodes_m: np.ndarray
    displacement: np.ndarray
    slope: np.ndarray
    stiffness: np.ndarray
    bending_edge: np.ndarray
    bending_flap: np.ndarray


def _tensor(sec: BladeSections, x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """2 x 2 tensors in (in, out) at x from principal values a (chord) and b (flap), twisted."""
    beta = np.interp(x, sec.x_m, sec.twist_rad)
    t_in, t_out, t_io = twisted_stiffness(np.interp(x, sec.x_m, a), np.interp(x, sec.x_m, b), beta)
    return np.stack([np.stack([t_in, t_io], -1), np.stack([t_io, t_out], -1)], -2)


def shear_fe_modes(sec: BladeSections, n_modes: int, n_el: int = N_SHEAR_ELEMENTS) -> ShearModes:
    if sec.ga_edge is None or sec.ga_flap is None:
        raise ValueError("the sections carry no shear stiffness")
    nodes = np.linspace(0.0, sec.length_m, n_el + 1)
    le = np.diff(nodes)
    xm = 0.5 * (nodes[1:] + nodes[:-1])
    # principal EI from the twisted tensor (turbine/frames.py: chord and flap axes)
    beta = np.interp(xm, sec.x_m, sec.twist_rad)
    ci, co = chord_axis(beta)
    fi, fo = flap_axis(beta)
    ei_in, ei_out, ei_io = (np.interp(xm, sec.x_m, f) for f in (sec.ei_in, sec.ei_out, sec.ei_inout))
    ei_e = ei_in * ci * ci + 2 * ei_io * ci * co + ei_out * co * co
    ei_f = ei_in * fi * fi + 2 * ei_io * fi * fo + ei_out * fo * fo
    D = np.stack([np.stack([ei_in, ei_io], -1), np.stack([ei_io, ei_out], -1)], -2)
    S = _tensor(sec, xm, sec.ga_edge, sec.ga_flap)
    ce, cf = np.stack([ci, co], -1), np.stack([fi, fo], -1)        # unit chord / flap directions
    mu = np.interp(xm, sec.x_m, sec.mass_per_length)
    nn = n_el + 1
    # DOFs: u (2 per node) first, then theta (2 per node)
    nu = 2 * nn
    K = np.zeros((2 * nu, 2 * nu))
    Ke, Kf = np.zeros_like(K), np.zeros_like(K)
    M = np.zeros((nu, nu))
    for e in range(n_el):
        iu = np.array([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3])
        it = nu + iu
        # theta' = (theta_1 - theta_0) / le; gamma = (u_1 - u_0) / le - (theta_0 + theta_1) / 2
        Bk = np.zeros((2, 8))
        Bg = np.zeros((2, 8))
        for d in range(2):
            Bk[d, 4 + d], Bk[d, 6 + d] = -1 / le[e], 1 / le[e]
            Bg[d, d], Bg[d, 2 + d] = -1 / le[e], 1 / le[e]
            Bg[d, 4 + d], Bg[d, 6 + d] = -0.5, -0.5
        idx = np.concatenate([iu, it])
        K[np.ix_(idx, idx)] += le[e] * (Bk.T @ D[e] @ Bk + Bg.T @ S[e] @ Bg)
        Ke[np.ix_(idx, idx)] += le[e] * ei_e[e] * np.outer(ce[e] @ Bk, ce[e] @ Bk)
        Kf[np.ix_(idx, idx)] += le[e] * ei_f[e] * np.outer(cf[e] @ Bk, cf[e] @ Bk)
        m = mu[e] * le[e] / 6 * np.array([[2, 1], [1, 2]])
        for d in range(2):
            j = [2 * e + d, 2 * e + 2 + d]
            M[np.ix_(j, j)] += m
    free_u = np.arange(2, nu)                     # the root clamped: u and theta zero there
    free_t = nu + np.arange(2, nu)
    Kuu, Kut, Ktt = K[np.ix_(free_u, free_u)], K[np.ix_(free_u, free_t)], K[np.ix_(free_t, free_t)]
    T = -np.linalg.solve(Ktt, Kut.T)              # theta = T u (no rotary inertia)
    Kc = Kuu + Kut @ T
    w2, V = eigh(0.5 * (Kc + Kc.T), M[np.ix_(free_u, free_u)], subset_by_index=[0, n_modes - 1])
    full = np.zeros((2 * nu, n_modes))
    full[free_u] = V
    full[free_t] = T @ V
    u = full[:nu].T.reshape(n_modes, nn, 2).transpose(0, 2, 1)
    slope = np.diff(u, axis=-1) / le
    return ShearModes(np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi), nodes, u, slope, full.T @ K @ full,
                      full.T @ Ke @ full, full.T @ Kf @ full)
