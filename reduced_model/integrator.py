"""Fixed-step time integration of the periodic reduced model, compiled with numba.

Newmark's average-acceleration rule (trapezoidal, gamma = 1/2, beta = 1/4): second order,
A-stable, and for a linear time-invariant undamped system it conserves the energy exactly, so
a parked conservative run keeps its energy to round-off. The equations are solved at the end
of every step, implicitly, with Newton's method for the nonlinear parts (the cable forces and
actuator saturation), so a stiff LQR gain (R = 1e-10) does not limit the step.

The controller is data: u = u0(t) - G [q; q'] on the four actuators (Eq. 35), saturated at the
force limits, at the same instant as the equations (continuous-time, as in the paper); a periodic
gain's departure from G is held over each step from the step's start state (sample and hold).

Speed: the step matrix S = M + dt/2 C + dt^2/4 K (+ the feedback) changes in time only in the
nacelle side-to-side row and column (the cos/sin Psi couplings) and on the diagonal (gravity
stiffness): S = S0 + a rank-2 update, S0^-1 once, each step by Sherman-Morrison-Woodbury; the
gravity and cable-tangent changes are left to the (modified) Newton iteration. When an actuator
saturates, the step falls back to a dense LU of the exact Jacobian.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from turbine.aero_coupling import add_generalized_damping, lookup

from . import matrices as mx
from .held_control import estimator_force, held_periodic_force

__all__ = ["newmark", "one_way_arguments", "STATUS_OK", "STATUS_NONFINITE", "STATUS_DIVERGED", "STATUS_NEWTON"]

STATUS_OK, STATUS_NONFINITE, STATUS_DIVERGED, STATUS_NEWTON = 0, 1, 2, 3
_GAMMA, _BETA = 0.5, 0.25
_N, _QN = 12, 6      # DOFs; the nacelle side-to-side DOF's index
_FAST = {"contract", "reassoc", "arcp", "nsz"}  # no nnan/ninf: the NaN checks must work


def one_way_arguments():
    """newmark's trailing (wind, tab, tab_w0, tab_dw, wts) for one-way loads."""
    return np.zeros((0, 3, 1)), np.zeros((1, 2, 4)), 0.0, 1.0, np.zeros((1, 9))


@nb.njit(cache=True)
def _lu(A, piv):
    """In-place LU with partial pivoting; returns False if singular."""
    n = A.shape[0]
    for k in range(n):
        m = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                m = i
        if big == 0.0:
            return False
        piv[k] = m
        if m != k:
            for j in range(n):
                tmp = A[k, j]
                A[k, j] = A[m, j]
                A[m, j] = tmp
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            A[i, k] *= inv
            f = A[i, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
    return True


@nb.njit(cache=True)
def _lu_solve(A, piv, b):
    n = A.shape[0]
    for k in range(n):
        m = piv[k]
        if m != k:
            tmp = b[k]
            b[k] = b[m]
            b[m] = tmp
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= A[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= A[i, j] * b[j]
        b[i] = s / A[i, i]


@nb.njit(cache=True)
def _system(t, p, pinned, Mf, Cf, Kf, ff):
    """Assemble at t; pinned DOFs (absent dampers, or a DOF held) become decoupled unit
    oscillators that stay at zero.

    M, C, K must have been zeroed once: mx.fill writes the same entries at every call."""
    mx.fill(t, p, Mf, Cf, Kf)
    mx.forcing(t, p, ff)
    for i in range(_N):
        if pinned[i]:
            for j in range(_N):
                Mf[i, j] = 0.0
                Mf[j, i] = 0.0
                Cf[i, j] = 0.0
                Cf[j, i] = 0.0
                Kf[i, j] = 0.0
                Kf[j, i] = 0.0
            Mf[i, i] = 1.0
            Kf[i, i] = 1.0
            ff[i] = 0.0


@nb.njit(cache=True)
def _system_aero(t, step, p, pinned, Mf, Cf, Kf, ff, wind, tab, tab_w0, tab_dw, wts, d, Ca):
    """_system plus the two-way aerodynamic damping at the step's station winds (turbine/
    aero_coupling.py; wind has no rows when the loads are one-way)."""
    if wind.shape[0] == 0:
        _system(t, p, pinned, Mf, Cf, Kf, ff)
        return
    Cf[:, :] = 0.0      # the aerodynamic entries are not all among those mx.fill rewrites
    _system(t, p, pinned, Mf, Cf, Kf, ff)
    lookup(tab, tab_w0, tab_dw, wind[step], d)
    Ca[:, :] = 0.0
    om = p[mx.P_OMEGA]
    cp = np.empty(3)
    for i in range(3):
        cp[i] = math.cos(om * t + p[mx.P_PSI0] + 2.0 * math.pi * i / 3.0)
    add_generalized_damping(d, wts, cp, Ca)
    for i in range(_N):
        if not pinned[i]:
            for j in range(_N):
                if not pinned[j]:
                    Cf[i, j] += Ca[i, j]


@nb.njit(cache=True)
def _jacobian(Mf, Cf, Kf, Jc, G, u_dof, sat, cq, cv, S):
    """S = M + cv C + cq (K - Jc) + B G for the unsaturated actuators."""
    for i in range(_N):
        for j in range(_N):
            S[i, j] = Mf[i, j] + cv * Cf[i, j] + cq * (Kf[i, j] - Jc[i, j])
    for k in range(4):
        if u_dof[k] >= 0 and not sat[k]:
            for j in range(_N):
                S[u_dof[k], j] += cq * G[k, j] + cv * G[k, _N + j]


@nb.njit(cache=True, fastmath=_FAST)
def newmark(p, pinned, dt, n_steps, F_ext, q0, v0, G, u_limit, u_dof, max_abs, u0,
            wind, tab, tab_w0, tab_dw, wts, dG, dG_idx, est):
    """Integrate n_steps of size dt [s] from t = 0 over the 12 DOFs.

    p: parameter vector; pinned: (12,) bool, DOFs held at zero (absent dampers); F_ext:
    (n_steps+1, 12) external generalized forces [N] at the step times; q0, v0: (12,) initial
    state; G: (4, 24) gain on [q; q'] (zeros = no control); u_limit: (4,) [N]; u_dof: (4,) DOF
    of each actuator (-1 = absent); max_abs: divergence bound on |q| [m]; u0 (n_steps+1, 4): the
    command offset [N], u = sat(u0 - G x) (u0 = G x_ref: about a reference state or orbit);
    dG (n_tab, 4, 24), dG_idx (n_steps+1,): a periodic gain's departure from G, held from the
    step's start state (no rows: none); est: the LQG loop's estimator (held_control.py; no
    rows: none), sampled at each step's start.
    Two-way aerodynamics (turbine/aero_coupling.py): wind (n_steps+1, 3, n_s) the station winds
    [m/s] (no rows: one-way), tab (n_s, n_u, 4) the section derivatives on the wind grid tab_w0 +
    k tab_dw, wts (n_s, 9) the modal weights; the damping is implicit, its change from t = 0
    off the nacelle side-to-side row and column is left to the Newton iteration.
    Returns (q, v (n_steps+1, 12), u (n_steps+1, 4), cable force on each damper (n_steps+1, 3)
    [N, positive = pulls the damper towards -d], status, failing step or -1).
    """
    NT = n_steps + 1
    qh = np.zeros((NT, _N))
    vh = np.zeros((NT, _N))
    uh = np.zeros((NT, 4))
    fch = np.zeros((NT, 3))
    Mf = np.zeros((_N, _N))
    Cf = np.zeros((_N, _N))
    Kf = np.zeros((_N, _N))
    Jc = np.zeros((_N, _N))
    Jc0 = np.zeros((_N, _N))
    ff = np.zeros(_N)
    fc = np.zeros(_N)
    q = q0.copy()
    v = v0.copy()
    a = np.zeros(_N)
    qs = np.zeros(_N)
    vs = np.zeros(_N)
    a1 = np.zeros(_N)
    q1 = np.zeros(_N)
    v1 = np.zeros(_N)
    b = np.zeros(_N)
    r = np.zeros(_N)
    u = np.zeros(4)
    S = np.zeros((_N, _N))
    S0 = np.zeros((_N, _N))
    gdiag = np.zeros(_N)
    da = np.zeros(_N)
    u_raw = np.zeros(4)
    Gc = np.zeros((4, _N))
    a_prev = np.zeros(_N)
    fc_old = np.zeros(_N)
    jc_row = np.zeros(_N, dtype=np.bool_)
    Slin = np.zeros((_N, _N))
    BG = np.zeros((_N, _N))
    S0inv = np.zeros((_N, _N))
    piv = np.zeros(_N, dtype=np.int64)
    nosat = np.zeros(4, dtype=np.bool_)
    sat = np.zeros(4, dtype=np.bool_)
    w_row = np.zeros(_N)
    w_col = np.zeros(_N)
    z_col = np.zeros(_N)
    z_e = np.zeros(_N)
    tmp = np.zeros(_N)
    cq = _BETA * dt * dt
    cv = _GAMMA * dt
    aero = wind.shape[0] > 0
    d_aero = np.zeros((3, wts.shape[0], 4))
    Ca = np.zeros((_N, _N))
    dS = np.zeros((_N, _N))        # two-way: true-minus-used step matrix off the diagonal
    has_est = est[0].shape[0] > 0
    has_ctrl = has_est
    for k in range(4):
        for j in range(2 * _N):
            if G[k, j] != 0.0:
                has_ctrl = True

    # --- t = 0: acceleration from the equations ------------------------------------------
    _system_aero(0.0, 0, p, pinned, Mf, Cf, Kf, ff, wind, tab, tab_w0, tab_dw, wts, d_aero, Ca)
    fc[:] = 0.0
    mx.cable_forces(q, p, fc, Jc, False)
    periodic_gain, u_per = dG.shape[0] > 0, np.zeros(4)
    xhat, xhat_n = np.zeros(2 * _N), np.zeros(2 * _N)
    x_prev = np.concatenate((q - dt * v, v - dt * a))
    if periodic_gain:
        held_periodic_force(dG, dG_idx[0], q, v, u_per)
    for k in range(4):
        u[k] = 0.0
        if has_ctrl and u_dof[k] >= 0:
            s = u0[0, k] - u_per[k]
            for j in range(_N):
                s -= G[k, j] * q[j] + G[k, _N + j] * v[j]
            u[k] = min(max(s, -u_limit[k]), u_limit[k])
    for i in range(_N):
        s = ff[i] + F_ext[0, i] + fc[i]
        for j in range(_N):
            s -= Cf[i, j] * v[j] + Kf[i, j] * q[j]
        r[i] = s
    for k in range(4):
        if u_dof[k] >= 0:
            r[u_dof[k]] += u[k]
    S[:, :] = Mf
    if not _lu(S, piv):
        return qh, vh, uh, fch, STATUS_NEWTON, 0
    _lu_solve(S, piv, r)
    a[:] = r
    qh[0, :] = q
    vh[0, :] = v
    uh[0, :] = u
    for i in range(3):
        fch[0, i] = -fc[2 * i + 1]

    # --- the constant part S0 of the step matrix ------------------------------------------
    # S0: the step matrix at t = 0 with gravity stiffness removed and the cable tangent at rest.
    g_saved = p[mx.P_G]
    p[mx.P_G] = 0.0
    _system_aero(0.0, 0, p, pinned, Mf, Cf, Kf, ff, wind, tab, tab_w0, tab_dw, wts, d_aero, Ca)
    p[mx.P_G] = g_saved
    Jc0[:, :] = 0.0
    fc[:] = 0.0
    mx.cable_forces(np.zeros(_N), p, fc, Jc0, True)
    _jacobian(Mf, Cf, Kf, Jc0, G, u_dof, nosat, cq, cv, S0)
    for i in range(_N):
        for j in range(_N):
            if Jc0[i, j] != 0.0:
                jc_row[i] = True
    for k in range(4):
        for j in range(_N):
            Gc[k, j] = cq * G[k, j] + cv * G[k, _N + j]
        if u_dof[k] >= 0:
            for j in range(_N):
                BG[u_dof[k], j] += Gc[k, j]
    S[:, :] = S0
    if not _lu(S, piv):
        return qh, vh, uh, fch, STATUS_NEWTON, 0
    for j in range(_N):
        tmp[:] = 0.0
        tmp[j] = 1.0
        _lu_solve(S, piv, tmp)
        for i in range(_N):
            S0inv[i, j] = tmp[i]
    for i in range(_N):
        z_e[i] = S0inv[i, _QN]   # S0^-1 e_qn

    # sparsity pattern of M, C, K (union over two generic times, gravity on)
    nz = np.zeros((_N, _N), dtype=np.bool_)
    for tt in (0.1234567, 1.7654321):
        _system_aero(tt, 0, p, pinned, Mf, Cf, Kf, ff, wind, tab, tab_w0, tab_dw, wts, d_aero, Ca)
        for i in range(_N):
            for j in range(_N):
                if Mf[i, j] != 0.0 or Cf[i, j] != 0.0 or Kf[i, j] != 0.0:
                    nz[i, j] = True
    ptr = np.zeros(_N + 1, dtype=np.int64)
    cols = np.zeros(_N * _N, dtype=np.int64)
    kk = 0
    for i in range(_N):
        for j in range(_N):
            if nz[i, j]:
                cols[kk] = j
                kk += 1
        ptr[i + 1] = kk

    status = STATUS_OK
    fail = -1
    for step in range(1, NT):
        t = step * dt
        if periodic_gain:
            held_periodic_force(dG, dG_idx[step - 1], q, v, u_per)
        if has_est:
            estimator_force(est, step - 1, q, v, x_prev, xhat, xhat_n, u_per)
        _system_aero(t, step, p, pinned, Mf, Cf, Kf, ff, wind, tab, tab_w0, tab_dw, wts, d_aero, Ca)
        for i in range(_N):
            qs[i] = q[i] + dt * v[i] + (0.5 - _BETA) * dt * dt * a[i]
            vs[i] = v[i] + (1.0 - _GAMMA) * dt * a[i]
        # b = C vs + K qs - F (the part of the residual not proportional to a1); Slin = M + cv C + cq K
        # (on the sparsity pattern of the model, nnz of 144)
        for i in range(_N):
            s = -ff[i] - F_ext[step, i]
            for kk in range(ptr[i], ptr[i + 1]):
                j = cols[kk]
                s += Cf[i, j] * vs[j] + Kf[i, j] * qs[j]
                Slin[i, j] = Mf[i, j] + cv * Cf[i, j] + cq * Kf[i, j]
            b[i] = s
        # Woodbury pieces: S(t) without gravity = S0 + e_qn w_row^T + w_col e_qn^T
        for j in range(_N):
            w_row[j] = Slin[_QN, j] - cq * Jc0[_QN, j] + BG[_QN, j] - S0[_QN, j]
        for i in range(_N):
            w_col[i] = 0.0 if i == _QN else Slin[i, _QN] - cq * Jc0[i, _QN] + BG[i, _QN] - S0[i, _QN]
        z_col[:] = 0.0
        for j in range(_N):
            wj = w_col[j]
            if wj != 0.0:
                for i in range(_N):
                    z_col[i] += S0inv[i, j] * wj
        # capacitance matrix I + V^T S0^-1 U with U = [e_qn, w_col], V = [w_row, e_qn]
        c11 = 1.0
        c12 = 0.0
        for j in range(_N):
            c11 += w_row[j] * z_e[j]
            c12 += w_row[j] * z_col[j]
        c21 = z_e[_QN]
        c22 = 1.0 + z_col[_QN]
        det = c11 * c22 - c12 * c21
        # true-minus-used Jacobian on the diagonal (the gravity stiffness, left to the iteration)
        for i in range(_N):
            gdiag[i] = 0.0 if i == _QN else Slin[i, i] + BG[i, i] - cq * Jc0[i, i] - S0[i, i]
        if aero:
            for i in range(_N):
                for kk in range(ptr[i], ptr[i + 1]):
                    j = cols[kk]
                    dS[i, j] = 0.0 if (i == j or i == _QN or j == _QN) else \
                        Slin[i, j] + BG[i, j] - cq * Jc0[i, j] - S0[i, j]
        dense = False
        full = True
        for i in range(_N):   # initial guess: linear extrapolation of the acceleration
            a1[i] = 2.0 * a[i] - a_prev[i] if step > 1 else a[i]
        converged = False
        dn_prev = 1.0
        for it in range(80):
            for i in range(_N):
                q1[i] = qs[i] + cq * a1[i]
                v1[i] = vs[i] + cv * a1[i]
            fc_old[:] = fc
            fc[:] = 0.0
            mx.cable_forces(q1, p, fc, Jc, False)
            any_sat = False
            for k in range(4):
                u[k] = 0.0
                sat[k] = False
                if has_ctrl and u_dof[k] >= 0:
                    if it == 0:
                        s = u0[step, k] - u_per[k]
                        for j in range(_N):
                            s -= G[k, j] * q1[j] + G[k, _N + j] * v1[j]
                    else:   # u is linear in a1: update by -Gc da
                        s = u_raw[k]
                        for j in range(_N):
                            s -= Gc[k, j] * da[j]
                    u_raw[k] = s
                    if s > u_limit[k]:
                        s = u_limit[k]
                        sat[k] = True
                    elif s < -u_limit[k]:
                        s = -u_limit[k]
                        sat[k] = True
                    u[k] = s
                    any_sat = any_sat or sat[k]
            if any_sat and not dense:
                dense = True
                full = True
            if full or dense:
                # residual R(a1) = M a1 + C v1 + K q1 - F - f_cable - B u = Slin a1 + b - f_cable - B u
                for i in range(_N):
                    s = b[i] - fc[i]
                    for kk in range(ptr[i], ptr[i + 1]):
                        s += Slin[i, cols[kk]] * a1[cols[kk]]
                    r[i] = -s
                for k in range(4):
                    if u_dof[k] >= 0:
                        r[u_dof[k]] += u[k]
                full = False
            else:
                # after an exact solve with the used Jacobian, only what it leaves out remains:
                # R_new = (gravity diagonal) da + cq Jc0 da - (f_cable,new - f_cable,old)
                for i in range(_N):
                    s = gdiag[i] * da[i] - (fc[i] - fc_old[i])
                    if jc_row[i]:
                        for j in range(_N):
                            s += cq * Jc0[i, j] * da[j]
                    if aero:
                        for kk in range(ptr[i], ptr[i + 1]):
                            s += dS[i, cols[kk]] * da[cols[kk]]
                    r[i] = -s
            if dense:
                Jc[:, :] = 0.0
                fc[:] = 0.0
                mx.cable_forces(q1, p, fc, Jc, True)
                _jacobian(Mf, Cf, Kf, Jc, G, u_dof, sat, cq, cv, S)
                if not _lu(S, piv):
                    status = STATUS_NEWTON
                    break
                _lu_solve(S, piv, r)
            else:
                # x = S0^-1 r - [z_e, z_col] C^-1 [w_row . S0^-1 r, (S0^-1 r)_qn]
                for i in range(_N):
                    s = 0.0
                    for j in range(_N):
                        s += S0inv[i, j] * r[j]
                    tmp[i] = s
                y1 = 0.0
                for j in range(_N):
                    y1 += w_row[j] * tmp[j]
                y2 = tmp[_QN]
                x1 = (c22 * y1 - c12 * y2) / det
                x2 = (-c21 * y1 + c11 * y2) / det
                for i in range(_N):
                    r[i] = tmp[i] - z_e[i] * x1 - z_col[i] * x2
            if dense and it >= 10:
                # a saturation switching back and forth at a kink: damp the semi-smooth step
                for i in range(_N):
                    r[i] *= 0.5
            da[:] = r
            dn = 0.0
            an = 0.0
            for i in range(_N):
                a1[i] += r[i]
                dn += r[i] * r[i]
                an += a1[i] * a1[i]
            # stop when the increment, or the error it implies for a contraction rho, is small
            tol2 = 1e-16 * (an + 1e-8)   # |error in a| <= 1e-8 |a|: far below the O(dt^2) truncation error
            if dn <= tol2:
                converged = True
                break
            if it > 0 and dn < 1e-2 * dn_prev:
                rho2 = dn / dn_prev
                if rho2 * dn <= tol2 * (1.0 - math.sqrt(rho2)) ** 2:
                    converged = True
                    break
            dn_prev = dn
        if status != STATUS_OK:
            fail = step
            break
        if not converged:
            status = STATUS_NEWTON
            fail = step
            break
        bad = False
        big = False
        for i in range(_N):
            q[i] = qs[i] + cq * a1[i]
            v[i] = vs[i] + cv * a1[i]
            a_prev[i] = a[i]
            a[i] = a1[i]
            if not (math.isfinite(q[i]) and math.isfinite(v[i])):
                bad = True
            elif abs(q[i]) > max_abs:
                big = True
        qh[step, :] = q
        vh[step, :] = v
        uh[step, :] = u
        for i in range(3):
            fch[step, i] = -fc[2 * i + 1]
        if bad:
            status = STATUS_NONFINITE
            fail = step
            break
        if big:
            status = STATUS_DIVERGED
            fail = step
            break
    return qh, vh, uh, fch, status, fail
