"""Two-way aerodynamics on the coupled modes: the section loads to first order in the section's own
velocity (turbine/aero_coupling.py, the definition both other models use), as a damping matrix.

At station s of blade i the section moves with v_out = sum_k b_k(x_s) eta_k' + qn_out' and
v_in = sum_k a_k(x_s) eta_k' + cos(Psi_i) qn_in'; the load increments dpN, dpT (the tabulated
derivatives at the station's wind) do work through the one-way loads' weights (hat functions,
turbine/loads.py): on eta_k int (pT a_k + pN b_k), on the nacelle int pN and cos(Psi_i) int pT.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from turbine.aero_coupling import lookup

from .system import ImprovedSystem

__all__ = ["aero_tables", "no_aero", "aero_damping", "mean_wind_damping"]


def no_aero(n: int):
    """aero_damping's arguments for one-way loads."""
    return (np.zeros((0, 3, 1)), np.zeros((1, 2, 4)), 0.0, 1.0, np.zeros((1, 4, 1, 1)), np.zeros((3, 1), np.int64),
            np.zeros((n, n)))


def aero_tables(s: ImprovedSystem, table, wind: np.ndarray):
    """(wind, derivative table, its wind0, dwind, Q (n_s, 4, m, m), index (3, m), C at the mean winds
    without the nacelle side-to-side row and column): the per-station unit damping blocks of one
    blade on its local coordinates (eta (n), qn_in, qn_out), cos(Psi) left out."""
    bs = s.basis
    n = bs.n_modes
    span = np.asarray(table.span_m, dtype=float)
    w_in, w_out = bs.station_weights(span)
    from turbine.bem import _span_weights
    a1 = _span_weights(span, np.ones_like)
    a_s = np.array([[float(sh(x)) for sh in bs.shapes_in] for x in span])
    b_s = np.array([[float(sh(x)) for sh in bs.shapes_out] for x in span])
    m = n + 2
    Q = np.zeros((span.size, 4, m, m))
    for k in range(span.size):
        h_out = np.concatenate([b_s[k], [0.0, 1.0]])
        h_in = np.concatenate([a_s[k], [1.0, 0.0]])
        g_n = np.concatenate([w_out[k], [0.0, a1[k]]])
        g_t = np.concatenate([w_in[k], [a1[k], 0.0]])
        for j, (g, h) in enumerate(((g_n, h_out), (g_n, h_in), (g_t, h_out), (g_t, h_in))):
            Q[k, j] = -np.outer(g, h)          # Q_aero = -C q'
    idx = np.array([[*range(i * n, (i + 1) * n), s.names.index("qn_in"), s.names.index("qn_out")] for i in range(3)],
                   dtype=np.int64)
    wind = np.ascontiguousarray(wind, dtype=float)
    mean = np.ascontiguousarray(np.repeat(wind.mean(axis=(0, 1))[None, None], 3, axis=1))   # (1, 3, n_s)
    C_bar = np.zeros((s.n, s.n))
    aero_damping(mean, 0, table.values, table.wind0_m_s, table.dwind_m_s, Q, idx, np.ones(3), C_bar)
    qn = s.names.index("qn_in")
    C_bar[qn, :] = 0.0
    C_bar[:, qn] = 0.0
    return (wind, np.ascontiguousarray(table.values, dtype=float), float(table.wind0_m_s), float(table.dwind_m_s),
            np.ascontiguousarray(Q), idx, C_bar)


def mean_wind_damping(s: ImprovedSystem, case):
    """C(t) [N s/m] on the active coordinates: the two-way damping at each station's time-mean wind
    (the same on every blade: an isotropic rotor), the nacelle coupling at the azimuths at t."""
    tabs = aero_tables(s, case.loads.derivatives, np.asarray(case.loads.distributed["wind"]))
    wind = np.ascontiguousarray(np.repeat(tabs[0].mean(axis=(0, 1))[None, None], 3, axis=1))

    def at(t):
        C = np.zeros((s.n, s.n))
        aero_damping(wind, 0, *tabs[1:6], np.cos(s.azimuths(t)), C)
        return C
    return at


@nb.njit(cache=True, fastmath={"contract", "reassoc", "arcp", "nsz"})
def aero_damping(wind, step, values, wind0, dwind, Q, idx, cos_psi, C):
    """C (n, n) <- the two-way aerodynamic damping at the step's station winds (overwrites)."""
    C[:, :] = 0.0
    n_s = Q.shape[0]
    m = Q.shape[2]
    d = np.zeros((3, n_s, 4))
    lookup(values, wind0, dwind, wind[step], d)
    Qf = Q.reshape(n_s * 4, m * m)          # contiguous rows: the inner loop runs over a block's entries
    acc = np.zeros(m * m)
    qn = m - 2
    for i in range(3):
        acc[:] = 0.0
        for k in range(n_s):
            for j in range(4):
                w = d[i, k, j]
                row = k * 4 + j
                for e in range(m * m):
                    acc[e] += w * Qf[row, e]
        c = cos_psi[i]
        for a in range(m):
            fa = c if a == qn else 1.0
            for b in range(m):
                fb = c if b == qn else 1.0
                C[idx[i, a], idx[i, b]] += fa * fb * acc[a * m + b]
