"""Fixed-step integration of the improved model, compiled with numba: Newmark's average-acceleration
rule (trapezoidal, gamma = 1/2, beta = 1/4), implicit, Newton's method on the cables and the
actuators' saturation, as the paper's model's integrator (reduced_model/integrator.py).

The matrices are rebuilt at every step from their azimuth harmonics (system.py) and the step is a
dense LU of the n x n iteration matrix: with 18 coordinates that costs less than keeping a
factorization up to date.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .aero import aero_damping
from ..matrices import _COS3, _SIN3
from ..integrator import _FAST, STATUS_DIVERGED, STATUS_NEWTON, STATUS_NONFINITE, _lu, _lu_solve

__all__ = ["newmark_improved", "cable_forces", "step_tables"]

_MAX_NEWTON = 30
_TOL = 1e-10


@nb.njit(cache=True)
def cable_forces(q, model, tension, length, tip, dy, dz, outer, slope0, d0, f, J, add_jacobian=True):
    """Add each cable's generalized force -dV/dq to f and its derivative to J (model codes of
    system.CABLE_CODES). A straight cable of constant tension T from the damper to the tip:
    V = T (sqrt(l^2 + Dy^2 + Dz^2) + Dx - l) with Dy = (a(L) - a(x0)) eta - d in plane, Dz the same
    out of plane (compressed models), Dx = -1/2 eta^T O eta the outer blade's shortening
    (compressed) + d a'(x0) eta (tilt: the damper's guide turns with the blade). paper (Eq. 32-34):
    T sin(d/l) on the tip, -T sin(d/l) on the damper."""
    if model == 0:
        return
    nb_ = dy.shape[1]
    for i in range(3):
        T, l = tension[i], length[i]
        if T == 0.0:
            continue
        o = i * nb_
        di = d0 + i
        if model == 1:
            th = q[di] / l
            s = T * math.sin(th)
            ds = T * math.cos(th) / l
            for k in range(nb_):
                f[o + k] += tip[k] * s
            f[di] -= s
            if add_jacobian:
                for k in range(nb_):
                    J[o + k, di] += tip[k] * ds
                J[di, di] -= ds
            continue
        Dy = -q[di]
        Dz = 0.0
        for k in range(nb_):
            Dy += dy[i, k] * q[o + k]
            if model >= 3:
                Dz += dz[i, k] * q[o + k]
        r = math.sqrt(l * l + Dy * Dy + Dz * Dz)
        sy, sz = T * Dy / r, T * Dz / r
        r3 = r * r * r
        hyy = T * (l * l + Dz * Dz) / r3
        hyz = -T * Dy * Dz / r3
        hzz = T * (l * l + Dy * Dy) / r3
        tilt = T if model == 4 else 0.0
        s0q = 0.0
        for k in range(nb_):
            s0q += slope0[i, k] * q[o + k]
        # gradient of V: gy = (dy, -1), gz = (dz, 0); Dx's part
        for k in range(nb_):
            g = sy * dy[i, k] + sz * dz[i, k]
            if model >= 3:
                for m in range(nb_):
                    g -= T * outer[i, k, m] * q[o + m]
                g += tilt * slope0[i, k] * q[di]
            f[o + k] -= g
        f[di] -= -sy + tilt * s0q
        if not add_jacobian:
            continue
        out = model >= 3              # the out-of-plane offset is the compressed models' only
        for k in range(nb_):
            gyk, gzk = dy[i, k], (dz[i, k] if out else 0.0)
            for m in range(nb_):
                gym, gzm = dy[i, m], (dz[i, m] if out else 0.0)
                h = hyy * gyk * gym + hyz * (gyk * gzm + gzk * gym) + hzz * gzk * gzm
                if model >= 3:
                    h -= T * outer[i, k, m]
                J[o + k, o + m] -= h
            h = -hyy * gyk - hyz * gzk + tilt * slope0[i, k]
            J[o + k, di] -= h
            J[di, o + k] -= h
        J[di, di] -= hyy


@nb.njit(cache=True)
def _assemble(t, omega, psi0, X0, Xc, Xs, fs, M, C, K, f0):
    n = M.shape[0]
    for a in range(n):
        f0[a] = 0.0
        for b in range(n):
            M[a, b] = X0[0, a, b]
            C[a, b] = X0[1, a, b]
            K[a, b] = X0[2, a, b]
    for i in range(3):
        psi = omega * t + psi0 + 2.0 * math.pi * i / 3.0
        c, s = math.cos(psi), math.sin(psi)
        for a in range(n):
            f0[a] += s * fs[i, a]
            for b in range(n):
                M[a, b] += c * Xc[0, i, a, b] + s * Xs[0, i, a, b]
                C[a, b] += c * Xc[1, i, a, b] + s * Xs[1, i, a, b]
                K[a, b] += c * Xc[2, i, a, b] + s * Xs[2, i, a, b]


@nb.njit(cache=True)
def _controls(q, v, u0, Gq, Gv, u_lim, u, sat):
    for k in range(4):
        x = u0[k]
        for j in range(q.size):
            x -= Gq[k, j] * q[j] + Gv[k, j] * v[j]
        sat[k] = abs(x) > u_lim[k]
        u[k] = max(-u_lim[k], min(u_lim[k], x))


@nb.njit(cache=True)
def _dense_step(t, qn, vn, an, h, X0, Xc, Xs, fs, omega, psi0, B, F_step, Gq, Gv, u0_step, u_lim,
                cable_model, tension, length, tip, dy, dz, outer, slope0, d0, q, M, C, K, f0, fc, J, S, piv, u, sat, Ca):
    """One step by Newton's method on the exact Jacobian (saturating actuators): q in place; True if
    it converged."""
    n = qn.size
    c1, c2 = 4.0 / (h * h), 2.0 / h
    _assemble(t, omega, psi0, X0, Xc, Xs, fs, M, C, K, f0)
    C += Ca
    for it in range(_MAX_NEWTON):
        v = c2 * (q - qn) - vn
        a = c1 * (q - qn) - 2.0 * c2 * vn - an
        fc[:] = 0.0
        J[:, :] = 0.0
        cable_forces(q, cable_model, tension, length, tip, dy, dz, outer, slope0, d0, fc, J)
        _controls(q, v, u0_step, Gq, Gv, u_lim, u, sat)
        r = M @ a + C @ v + K @ q - f0 - F_step - fc - B @ u
        for x in range(n):
            for y in range(n):
                S[x, y] = c1 * M[x, y] + c2 * C[x, y] + K[x, y] - J[x, y]
        for k in range(4):
            if not sat[k]:
                for x in range(n):
                    if B[x, k] != 0.0:
                        for y in range(n):
                            S[x, y] += B[x, k] * (Gq[k, y] + c2 * Gv[k, y])
        if not _lu(S, piv):
            return False
        dq = -r
        _lu_solve(S, piv, dq)
        q += dq
        big, small = 0.0, 0.0
        for x in range(n):
            big = max(big, abs(q[x]))
            small = max(small, abs(dq[x]))
        if small <= _TOL * (1.0 + big):
            return True
    return False


@nb.njit(cache=True, fastmath=_FAST)
def _solve(Sinv, z1, w, r, qn_i, y, x):
    """x = (S0 + e_qn r^T + c e_qn^T)^-1 y by Sherman-Morrison-Woodbury: S0^-1 z1 = e_qn, w = S0^-1 c."""
    n = y.size
    for a in range(n):
        acc = 0.0
        for b in range(n):
            acc += Sinv[a, b] * y[b]
        x[a] = acc
    rz, rw, rx = 0.0, 0.0, 0.0
    for a in range(n):
        rz += r[a] * z1[a]
        rw += r[a] * w[a]
        rx += r[a] * x[a]
    # (I + V^T Z) beta = V^T x with V = [r, e_qn], Z = [z1, w]
    m00, m01, m10, m11 = 1.0 + rz, rw, z1[qn_i], 1.0 + w[qn_i]
    b0, b1 = rx, x[qn_i]
    det = m00 * m11 - m01 * m10
    beta0 = (m11 * b0 - m01 * b1) / det
    beta1 = (m00 * b1 - m10 * b0) / det
    for a in range(n):
        x[a] -= z1[a] * beta0 + w[a] * beta1


@nb.njit(cache=True)
def _lagged_product(lag_idx, lag_val, cs, x, out):
    """out = L(t) x, L the part of the exact iteration matrix S~ leaves out: the blades' gravity
    stiffness -g cos(Psi_i) H (blade i) and the cables' tangent at rest J0 (blade -1: constant);
    rows (row, col, blade, value)."""
    out[:] = 0.0
    for e in range(lag_val.size):
        i = lag_idx[e, 2]
        out[lag_idx[e, 0]] += (1.0 if i < 0 else cs[i]) * lag_val[e] * x[lag_idx[e, 1]]


@nb.njit(cache=True, fastmath=_FAST)
def _right_hand_side(F_step, sn, cs, fs, M0, C0, y1, y2, mc_idx, mc_val, u0_step, Gv, B, y):
    """y = M(t) y1 + C(t) y2 + f0(t) + F + B (u0 + Gv y2): the constant parts dense, the harmonics as
    their few non-zero entries (rows, cols, blade, cos 0 / sin 1, M 0 / C 1)."""
    n = y.size
    for i_ in range(n):
        acc = F_step[i_]
        for i in range(3):
            acc += sn[i] * fs[i, i_]
        for j in range(n):
            acc += M0[i_, j] * y1[j] + C0[i_, j] * y2[j]
        y[i_] = acc
    for e in range(mc_val.size):
        i = mc_idx[e, 2]
        f = (cs[i] if mc_idx[e, 3] == 0 else sn[i]) * mc_val[e]
        y[mc_idx[e, 0]] += f * (y1[mc_idx[e, 1]] if mc_idx[e, 4] == 0 else y2[mc_idx[e, 1]])
    for k in range(4):
        uk = u0_step[k]
        for j in range(n):
            uk += Gv[k, j] * y2[j]
        for i_ in range(n):
            if B[i_, k] != 0.0:
                y[i_] += B[i_, k] * uk


@nb.njit(cache=True, fastmath=_FAST)
def newmark_improved(X0, Xc, Xs, fs, omega, psi0, B, h, n_steps, F, q0, v0, Gq, Gv, u0, u_lim,
                     cable_model, tension, length, tip, dy, dz, outer, slope0, d0, observe, max_disp,
                     Sinv, qn_i, Z1, Wc, Ws, Rc, Rs, mc_idx, mc_val, lag_idx, lag_val, inv_bound,
                     wind, tab, tab_w0, tab_dw, Qa, aidx, Cbar):
    """Histories (q, v, u, cable force on each damper) over n_steps + 1 times, status and the
    failing step (status codes of reduced_model/integrator.py), the number of corrective solves.

    Each step solves S(t) q = rhs with S = 4/h^2 M + 2/h C + K + B (Gq + 2/h Gv): the constant part's
    inverse Sinv, the nacelle side-to-side row and column (the cos/sin Psi couplings) exactly by
    Sherman-Morrison-Woodbury, the blades' gravity stiffness and the cables by the iteration
    q <- q - S~^-1 R(q), whose residual after each update is exactly dKg dq - d(f_cable). A
    saturating actuator makes its step fall back to Newton on the exact Jacobian. Two-way
    aerodynamics (wind with rows, aero.py): the damping at the step's winds, its mean part Cbar in
    the constant matrix, the rest in the iteration."""
    n = q0.size
    nt = n_steps + 1
    qh, vh = np.zeros((nt, n)), np.zeros((nt, n))
    uh, fch = np.zeros((nt, 4)), np.zeros((nt, 3))
    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    f0, fc, fc1 = np.zeros(n), np.zeros(n), np.zeros(n)
    J, S = np.zeros((n, n)), np.zeros((n, n))
    piv = np.zeros(n, dtype=np.int64)
    u, sat = np.zeros(4), np.zeros(4, dtype=np.bool_)
    cs, sn = np.zeros(3), np.zeros(3)
    y, x, w, r, g, dq = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    qn, vn, an, qp, y1, y2 = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    q, v = q0.copy(), v0.copy()
    aero = wind.shape[0] > 0
    Ca, dCa = np.zeros((n, n)), np.zeros((n, n))
    _assemble(0.0, omega, psi0, X0, Xc, Xs, fs, M, C, K, f0)
    if aero:
        for i in range(3):
            cs[i] = math.cos(psi0 + 2.0 * math.pi * i / 3.0)
        aero_damping(wind, 0, tab, tab_w0, tab_dw, Qa, aidx, cs, Ca)
        C += Ca
    cable_forces(q, cable_model, tension, length, tip, dy, dz, outer, slope0, d0, fc, J, False)
    _controls(q, v, u0[0], Gq, Gv, u_lim, u, sat)
    a = f0 + F[0] + fc + B @ u - C @ v - K @ q
    S[:, :] = M
    if not _lu(S, piv):
        return qh, vh, uh, fch, STATUS_NONFINITE, 0, 0
    _lu_solve(S, piv, a)
    qh[0], vh[0], uh[0] = q, v, u
    for i in range(3):
        fch[0, i] = -fc[d0 + i]
    c1, c2 = 4.0 / (h * h), 2.0 / h
    M0, C0 = X0[0], X0[1]
    n_solves = 0
    # |y_o| <= max_o sum_z |P_oz| max_z |q_z|: below this no reported DOF can exceed max_disp
    coordinate_limit = max_disp / max(np.max(np.sum(np.abs(observe), axis=1)), 1e-300)
    for step in range(1, nt):
        t = step * h
        c0, s0 = math.cos(omega * t + psi0), math.sin(omega * t + psi0)
        for i in range(3):
            cs[i], sn[i] = c0 * _COS3[i] - s0 * _SIN3[i], s0 * _COS3[i] + c0 * _SIN3[i]
        for i_ in range(n):
            qn[i_], vn[i_], an[i_] = q[i_], v[i_], a[i_]
            y1[i_] = c1 * q[i_] + 2.0 * c2 * v[i_] + a[i_]
            y2[i_] = c2 * q[i_] + v[i_]
            qp[i_] = q[i_] + h * v[i_] + 0.5 * h * h * a[i_]
        _right_hand_side(F[step], sn, cs, fs, M0, C0, y1, y2, mc_idx, mc_val, u0[step], Gv, B, y)
        if aero:
            aero_damping(wind, step, tab, tab_w0, tab_dw, Qa, aidx, cs, Ca)
            for i_ in range(n):
                acc = 0.0
                for j in range(n):
                    acc += Ca[i_, j] * y2[j]
                    dCa[i_, j] = c2 * (Ca[i_, j] - Cbar[i_, j])
                y[i_] += acc
        # the nacelle row r(t) and column's S0^-1 image w(t)
        for j in range(n):
            rj, wj = 0.0, 0.0
            for i in range(3):
                rj += cs[i] * Rc[i, j] + sn[i] * Rs[i, j]
                wj += cs[i] * Wc[i, j] + sn[i] * Ws[i, j]
            r[j], w[j] = rj, wj
        # first update from the predictor (constant acceleration), then the exact residual's iteration
        fc[:] = 0.0
        cable_forces(qp, cable_model, tension, length, tip, dy, dz, outer, slope0, d0, fc, J, False)
        _lagged_product(lag_idx, lag_val, cs, qp, g)
        if aero:
            g += dCa @ qp
        for i_ in range(n):
            x[i_] = y[i_] + fc[i_] - g[i_]
        _solve(Sinv, Z1, w, r, qn_i, x, q)
        converged = False
        for it in range(_MAX_NEWTON):
            fc1[:] = 0.0
            cable_forces(q, cable_model, tension, length, tip, dy, dz, outer, slope0, d0, fc1, J, False)
            for i_ in range(n):
                dq[i_] = q[i_] - qp[i_]
            _lagged_product(lag_idx, lag_val, cs, dq, g)
            if aero:
                g += dCa @ dq
            big, res = 0.0, 0.0
            for i_ in range(n):
                x[i_] = -(g[i_] - (fc1[i_] - fc[i_]))     # -R(q): exact after the last update
                big = max(big, abs(q[i_]))
                res = max(res, abs(x[i_]))
            if res * inv_bound <= _TOL * (1.0 + big):     # the next update would be below the tolerance
                converged = True
                break
            n_solves += 1
            _solve(Sinv, Z1, w, r, qn_i, x, dq)
            for i_ in range(n):
                qp[i_] = q[i_]
                fc[i_] = fc1[i_]
                q[i_] += dq[i_]
        for i_ in range(n):
            v[i_] = c2 * (q[i_] - qn[i_]) - vn[i_]
        _controls(q, v, u0[step], Gq, Gv, u_lim, u, sat)
        if sat.any():
            converged = _dense_step(t, qn, vn, an, h, X0, Xc, Xs, fs, omega, psi0, B, F[step], Gq, Gv, u0[step],
                                    u_lim, cable_model, tension, length, tip, dy, dz, outer, slope0, d0, q, M, C, K,
                                    f0, fc, J, S, piv, u, sat, Ca)
            for i_ in range(n):
                v[i_] = c2 * (q[i_] - qn[i_]) - vn[i_]
            _controls(q, v, u0[step], Gq, Gv, u_lim, u, sat)
            fc1[:] = 0.0
            cable_forces(q, cable_model, tension, length, tip, dy, dz, outer, slope0, d0, fc1, J, False)
        for i_ in range(n):
            a[i_] = c1 * (q[i_] - qn[i_]) - 2.0 * c2 * vn[i_] - an[i_]
            qh[step, i_], vh[step, i_] = q[i_], v[i_]
        for k in range(4):
            uh[step, k] = u[k]
        for i in range(3):
            fch[step, i] = -fc1[d0 + i]      # fc1: the cables' forces at the accepted q
        if not converged:
            return qh, vh, uh, fch, STATUS_NEWTON, step, n_solves
        worst = 0.0
        for z in range(n):
            if not math.isfinite(q[z]):
                return qh, vh, uh, fch, STATUS_NONFINITE, step, n_solves
            worst = max(worst, abs(q[z]))
        if worst > coordinate_limit:
            # a coordinate may be large only if the paper's DOFs are: check them exactly
            for o in range(observe.shape[0]):
                val = 0.0
                for z in range(n):
                    val += observe[o, z] * q[z]
                if abs(val) > max_disp:
                    return qh, vh, uh, fch, STATUS_DIVERGED, step, n_solves
    return qh, vh, uh, fch, 0, -1, n_solves


def step_tables(s, h: float, Gq: np.ndarray, Gv: np.ndarray, J0: np.ndarray, Cbar: np.ndarray):
    """The constant iteration matrix's inverse and the harmonic parts (see newmark_improved):
    (Sinv, qn index, Z1, Wc, Ws, Rc, Rs, the harmonics' entries, the lagged entries, inv_bound). J0: the
    cables' tangent at rest; Cbar: the mean two-way aerodynamic damping (zeros for one-way)."""
    c1, c2 = 4.0 / h**2, 2.0 / h
    S0 = c1 * s.X0["M"] + c2 * (s.X0["C"] + Cbar) + s.X0["K"] + s.B @ (Gq + c2 * Gv) - J0
    Sinv = np.linalg.inv(S0)
    qn = s.names.index("qn_in")
    n = s.n
    Rc, Rs, Cc, Cs = (np.zeros((3, n)) for _ in range(4))
    coo_g = [(a, b, -1, J0[a, b]) for a, b in zip(*np.nonzero(J0))]
    coo_mc = []
    for i in range(3):
        for trig, X, R_, C_ in ((0, s.Xc, Rc, Cc), (1, s.Xs, Rs, Cs)):
            dS = c1 * X["M"][i] + c2 * X["C"][i] + X["K"][i]
            R_[i] = dS[qn]
            R_[i, qn] = 0.0
            C_[i] = dS[:, qn]
            C_[i, qn] = 0.0
            if dS[qn, qn] != 0.0:
                raise ValueError("the nacelle's own entry must not vary with the azimuth")
            rest = dS.copy()
            rest[qn, :] = 0.0
            rest[:, qn] = 0.0
            rest_k = X["K"][i].copy()
            rest_k[qn, :] = 0.0
            rest_k[:, qn] = 0.0
            if trig == 1 and np.any(rest != 0.0) or np.any(np.abs(rest - rest_k) > 0):
                raise ValueError("outside the nacelle row and column only the gravity stiffness may vary")
            for a, b in zip(*np.nonzero(rest)):
                coo_g.append((a, b, i, rest[a, b]))
            for which, key in ((0, "M"), (1, "C")):
                for a, b in zip(*np.nonzero(X[key][i])):
                    coo_mc.append((a, b, i, trig, X[key][i][a, b], which))
    Wc, Ws = Cc @ Sinv.T, Cs @ Sinv.T
    # a bound on |S~(t)^-1|_inf over the revolution (36 azimuths, a margin of 2): the update an
    # iteration would make is at most this times the residual
    T = s.period_s if s.omega > 0 else 1.0
    worst = 0.0
    for t in np.arange(36) * T / 36:
        M, C, K = s.mck(t)
        # S~(t) = the exact iteration matrix less the lagged part (which holds the cables' J0 too)
        worst = max(worst, np.linalg.norm(np.linalg.inv(c1 * M + c2 * (C + Cbar) + K + s.B @ (Gq + c2 * Gv)
                                                        - _lagged_matrix(coo_g, s, t)), np.inf))
    mc = np.array(coo_mc, dtype=float).reshape(-1, 6)
    lag = np.array(coo_g, dtype=float).reshape(-1, 4)
    ints = lambda a, cols: np.ascontiguousarray(a[:, cols].astype(np.int64))
    return (np.ascontiguousarray(Sinv), qn, np.ascontiguousarray(Sinv[:, qn]), Wc, Ws, Rc, Rs,
            ints(mc, [0, 1, 2, 3, 5]), np.ascontiguousarray(mc[:, 4]), ints(lag, [0, 1, 2]),
            np.ascontiguousarray(lag[:, 3]), 2.0 * worst)


def _lagged_matrix(coo_g, s, t):
    L = np.zeros((s.n, s.n))
    cs = np.cos(s.azimuths(t))
    for a, b, i, val in coo_g:
        L[a, b] += (1.0 if i < 0 else cs[i]) * val
    return L
