"""M(t), C(t), K(t), the state-independent forcing and the cable forces of the 12-DOF model.

Fitzgerald & Basu (2014), Eq. 17-27 and the appendix (Eq. 52-57), as re-derived from the
energies in :mod:`reduced_model.derivation` (the tests hold the two equal to 1e-12). Where
the derivation and the extracted appendix differ we follow the derivation (docs/derivation.md):
out-of-plane blade-nacelle coupling m1_out without cos(Psi); gyroscopic terms only in the
nacelle in-plane row; rotational softening on blade, damper and their coupling.

All functions are numba-compiled and work on a flat parameter vector ``p`` whose layout is
given by the ``P_*`` indices (built by :mod:`reduced_model.parameters`). The same compiled
functions serve the Python API and the integrator, so there is one implementation.
"""
from __future__ import annotations

import math

import numba as nb

__all__ = ["N_PARAM", "assemble", "fill", "forcing", "cable_forces", "cable_energy", "CABLE_NONE",
           "CABLE_PAPER", "CABLE_CONSISTENT", "CABLE_CONSISTENT_COMPRESSED", "CABLE_CONSISTENT_COMPRESSED_TILT"]

# --- parameter vector layout ----------------------------------------------------------------
P_OMEGA, P_G, P_PSI0 = 0, 1, 2
P_M0, P_S1, P_M1I, P_M2I, P_M1O, P_M2O = 3, 4, 5, 6, 7, 8
P_KEI, P_KEO, P_KC, P_KGI, P_KGO, P_KGRI, P_KGRO, P_SBI, P_SBO = 9, 10, 11, 12, 13, 14, 15, 16, 17
P_MN, P_KNS, P_KNF, P_CNS, P_CNF, P_MND, P_KND, P_CND = 18, 19, 20, 21, 22, 23, 24, 25
P_CABLE, P_DGRAV = 26, 27
P_BLADE0, P_BLADE_STRIDE = 28, 11
B_MBD, B_KBD, B_CBD, B_PHI0, B_PHIO0, B_R0, B_T, B_L = 0, 1, 2, 3, 4, 5, 6, 7
# the outer blade x0..L under the cable: int phi_in'^2, int phi_out'^2 [1/m], phi_in'(x0) [1/m]
B_II2, B_IO2, B_SLOPE0 = 8, 9, 10
N_PARAM = P_BLADE0 + 3 * P_BLADE_STRIDE

CABLE_NONE, CABLE_PAPER, CABLE_CONSISTENT = 0, 1, 2
CABLE_CONSISTENT_COMPRESSED, CABLE_CONSISTENT_COMPRESSED_TILT = 3, 4

_QI = (0, 2, 4)
_DI = (1, 3, 5)
_QO = (8, 9, 10)
_QN, _DN, _QNO = 6, 7, 11
_COS3 = (1.0, math.cos(2 * math.pi / 3), math.cos(4 * math.pi / 3))
_SIN3 = (0.0, math.sin(2 * math.pi / 3), math.sin(4 * math.pi / 3))


@nb.njit(cache=True)
def assemble(t, p, M, C, K):
    """Fill the 12x12 M, C, K at time t [s] (overwrites)."""
    M[:, :] = 0.0
    C[:, :] = 0.0
    K[:, :] = 0.0
    fill(t, p, M, C, K)


@nb.njit(cache=True)
def fill(t, p, M, C, K):
    """Write the non-zero entries of M, C, K at t; every call writes the same entries."""
    om = p[P_OMEGA]
    g = p[P_G]
    om2 = om * om
    mn_tot = p[P_M0] * 3.0 + p[P_MN] + p[P_MND]
    c0 = math.cos(om * t + p[P_PSI0])
    s0 = math.sin(om * t + p[P_PSI0])
    for i in range(3):
        b = P_BLADE0 + P_BLADE_STRIDE * i
        mbd, kbd, cbd = p[b + B_MBD], p[b + B_KBD], p[b + B_CBD]
        phi0, phio0 = p[b + B_PHI0], p[b + B_PHIO0]
        cs = c0 * _COS3[i] - s0 * _SIN3[i]   # cos(Psi_i), Psi_i = Psi_1 + 2 pi (i-1)/3
        sn = s0 * _COS3[i] + c0 * _SIN3[i]
        q, d, qo = _QI[i], _DI[i], _QO[i]
        mn_tot += mbd
        # mass (Eq. 52, 55): blade, damper, blade-nacelle coupling a_i, b_i
        M[q, q] = p[P_M2I] + mbd * phi0 * phi0
        M[q, d] = mbd * phi0
        M[d, q] = mbd * phi0
        M[d, d] = mbd
        ai = (p[P_M1I] + mbd * phi0) * cs
        M[q, _QN] = ai
        M[_QN, q] = ai
        M[d, _QN] = mbd * cs
        M[_QN, d] = mbd * cs
        M[qo, qo] = p[P_M2O] + mbd * phio0 * phio0
        co = p[P_M1O] + mbd * phio0
        M[qo, _QNO] = co
        M[_QNO, qo] = co
        # gyroscopic terms, nacelle in-plane row only (Eq. 53, 56)
        C[_QN, q] = -2.0 * om * (p[P_M1I] + mbd * phi0) * sn
        C[_QN, d] = -2.0 * om * mbd * sn
        # structural damping, stiffness proportional (Eq. 18): S Kb S, S = diag(s_in, s_out)
        sbi, sbo = p[P_SBI], p[P_SBO]
        C[q, q] = sbi * sbi * p[P_KEI]
        C[qo, qo] = sbo * sbo * p[P_KEO]
        C[q, qo] = sbi * sbo * p[P_KC]
        C[qo, q] = sbi * sbo * p[P_KC]
        C[d, d] = cbd
        # stiffness (Eq. 54, 57): bending, centrifugal (Eq. 4), gravity (Eq. 5), rotational softening
        K[q, q] = (p[P_KEI] + om2 * p[P_KGI] - g * cs * p[P_KGRI]
                   - om2 * (p[P_M2I] + mbd * phi0 * phi0))
        K[q, d] = -om2 * mbd * phi0
        K[d, q] = -om2 * mbd * phi0
        K[d, d] = kbd - om2 * mbd
        K[q, qo] = p[P_KC]
        K[qo, q] = p[P_KC]
        K[qo, qo] = p[P_KEO] + om2 * p[P_KGO] - g * cs * p[P_KGRO]
        K[_QN, q] = -om2 * (p[P_M1I] + mbd * phi0) * cs
        K[_QN, d] = -om2 * mbd * cs
    M[_QN, _QN] = mn_tot
    M[_QN, _DN] = p[P_MND]
    M[_DN, _QN] = p[P_MND]
    M[_DN, _DN] = p[P_MND]
    M[_QNO, _QNO] = mn_tot
    K[_QN, _QN] = p[P_KNS]
    K[_QNO, _QNO] = p[P_KNF]
    K[_DN, _DN] = p[P_KND]
    C[_QN, _QN] = p[P_CNS]
    C[_QNO, _QNO] = p[P_CNF]
    C[_DN, _DN] = p[P_CND]


@nb.njit(cache=True)
def forcing(t, p, f):
    """State-independent generalized forces at t: gravity (Eq. 47-48) and rotor imbalance (overwrites)."""
    f[:] = 0.0
    om = p[P_OMEGA]
    g = p[P_G]
    dg = p[P_DGRAV]
    c0 = math.cos(om * t + p[P_PSI0])
    s0 = math.sin(om * t + p[P_PSI0])
    for i in range(3):
        b = P_BLADE0 + P_BLADE_STRIDE * i
        mbd, phi0 = p[b + B_MBD], p[b + B_PHI0]
        sn = s0 * _COS3[i] + c0 * _SIN3[i]
        f[_QI[i]] = g * sn * (p[P_M1I] + dg * mbd * phi0)
        f[_DI[i]] = g * sn * dg * mbd
        # centrifugal pull of each blade (and damper) on the hub; sums to zero for a balanced rotor
        f[_QN] += om * om * sn * (p[P_S1] + mbd * p[b + B_R0])


@nb.njit(cache=True)
def cable_forces(q, p, f, J, add_jacobian):
    """Add the cables' generalized forces to f (12) and, if add_jacobian, df/dq to J (12x12).

    paper (Eq. 32-34):  theta = d/l, Q_q = +T sin(theta), Q_d = -T sin(theta).
    consistent (docs/model.md §5): a straight cable under constant tension T between the damper
    (x0, phi0 q + d) and the tip (L, q): V = T sqrt(l^2 + D^2), D = d - (1 - phi0) q, so
    Q_d = -T D / sqrt(l^2 + D^2), Q_q = +T (1 - phi0) D / sqrt(l^2 + D^2).
    consistent_compressed[_tilt]: the forces of :func:`cable_energy` (-dV/dq).
    """
    model = int(p[P_CABLE])
    if model == CABLE_NONE:
        return
    for i in range(3):
        b = P_BLADE0 + P_BLADE_STRIDE * i
        T, l = p[b + B_T], p[b + B_L]
        if T == 0.0:
            continue
        qi, di = _QI[i], _DI[i]
        if model == CABLE_PAPER:
            th = q[di] / l
            s = T * math.sin(th)
            f[qi] += s
            f[di] -= s
            if add_jacobian:
                ds = T * math.cos(th) / l
                J[qi, di] += ds
                J[di, di] -= ds
        elif model == CABLE_CONSISTENT:
            a = 1.0 - p[b + B_PHI0]
            Dl = q[di] - a * q[qi]
            r = math.sqrt(l * l + Dl * Dl)
            s = T * Dl / r
            f[qi] += a * s
            f[di] -= s
            if add_jacobian:
                ds = T * l * l / (r * r * r)  # d(T D / r)/dD
                J[qi, qi] += -a * a * ds
                J[qi, di] += a * ds
                J[di, qi] += a * ds
                J[di, di] -= ds
        else:
            _compressed_forces(q, p, b, qi, di, _QO[i], model == CABLE_CONSISTENT_COMPRESSED_TILT,
                               f, J, add_jacobian)


@nb.njit(cache=True)
def _compressed_forces(q, p, b, qi, di, qo, tilt, f, J, add_jacobian):
    """-grad and -Hessian of one blade's term of :func:`cable_energy` (compressed models)."""
    T, l = p[b + B_T], p[b + B_L]
    a, ao = 1.0 - p[b + B_PHI0], 1.0 - p[b + B_PHIO0]
    Dl = q[di] - a * q[qi]
    Do = -ao * q[qo]
    r = math.sqrt(l * l + Dl * Dl + Do * Do)
    s, so = T * Dl / r, T * Do / r          # dV/dD, dV/dDo
    kc = T * p[b + B_SLOPE0] if tilt else 0.0
    f[qi] += a * s + T * p[b + B_II2] * q[qi] - kc * q[di]
    f[di] += -s - kc * q[qi]
    f[qo] += ao * so + T * p[b + B_IO2] * q[qo]
    if add_jacobian:
        r3 = r * r * r
        hdd = T * (l * l + Do * Do) / r3     # d2V/dD2, d2V/dD dDo, d2V/dDo2
        hdo = -T * Dl * Do / r3
        hoo = T * (l * l + Dl * Dl) / r3
        J[qi, qi] += -a * a * hdd + T * p[b + B_II2]
        J[qi, di] += a * hdd - kc
        J[di, qi] += a * hdd - kc
        J[di, di] -= hdd
        J[qi, qo] += -a * ao * hdo
        J[qo, qi] += -a * ao * hdo
        J[di, qo] += ao * hdo
        J[qo, di] += ao * hdo
        J[qo, qo] += -ao * ao * hoo + T * p[b + B_IO2]


@nb.njit(cache=True)
def cable_energy(q, p):
    """Potential of the reciprocal cables [J]; 0 for the others (paper, none).

    consistent: sum T (sqrt(l^2 + D^2) - l).
    consistent_compressed (docs/model.md §5): the cable also spans the out-of-plane offset
    Do = -(1 - phio0) q_out, and its tension compresses the outer blade x0..L:
    T (sqrt(l^2 + D^2 + Do^2) - l) - T/2 (q^2 int phi_in'^2 + q_out^2 int phi_out'^2).
    consistent_compressed_tilt: + T phi_in'(x0) q d, the damper's guide turning with the blade.
    """
    model = int(p[P_CABLE])
    if model == CABLE_NONE or model == CABLE_PAPER:
        return 0.0
    e = 0.0
    for i in range(3):
        b = P_BLADE0 + P_BLADE_STRIDE * i
        T, l = p[b + B_T], p[b + B_L]
        Dl = q[_DI[i]] - (1.0 - p[b + B_PHI0]) * q[_QI[i]]
        if model == CABLE_CONSISTENT:
            e += T * (math.sqrt(l * l + Dl * Dl) - l)
            continue
        Do = -(1.0 - p[b + B_PHIO0]) * q[_QO[i]]
        qq, qo = q[_QI[i]], q[_QO[i]]
        e += T * (math.sqrt(l * l + Dl * Dl + Do * Do) - l)
        e -= 0.5 * T * (p[b + B_II2] * qq * qq + p[b + B_IO2] * qo * qo)
        if model == CABLE_CONSISTENT_COMPRESSED_TILT:
            e += T * p[b + B_SLOPE0] * qq * q[_DI[i]]
    return e
