"""Symbolic derivation of the reduced model from its energies (sympy, Lagrange's equation, Eq. 1).

Independent of :mod:`reduced_model.matrices`: positions are written in inertial components,
differentiated by sympy, the blade integrals int mu(x) (.) dx are taken monomial by monomial
(int mu phi^a phi_out^b r^c dx becomes a named generalized quantity), and

    d/dt dL/dq' - dL/dq + dR/dq' = Q,    L = T - V,  R = Rayleigh dissipation (Eq. 18-19),

is linearised into M q'' + C q' + K q = f0(t) (+ cable forces). Frames (docs/model.md §1):
X downwind, Y side-to-side, Z up; i = (0, sin Psi, cos Psi), j = (0, cos Psi, -sin Psi), k = X.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from . import matrices as mx
from .dofs import ALL_DOFS

__all__ = ["derive", "numeric_system", "numeric_cable_forces"]


def _blade_symbols():
    return [sp.symbols(f"mbd{i} kbd{i} cbd{i} phi0{i} phio0{i} r0{i} T{i} l{i} Ii2{i} Io2{i} slope0{i}", real=True)
            for i in range(3)]


def _coordinates():
    return sp.symbols("x0:12", real=True)


@lru_cache(maxsize=1)
def derive():
    """(params, coords, M, C, K, f0 and the cable forces Q_paper, Q_consistent,
    Q_consistent_compressed, Q_consistent_compressed_tilt) as sympy objects."""
    t = sp.Symbol("t", real=True)
    om, g, psi0 = sp.symbols("Omega g psi0", real=True)
    m0, S1, m1i, m2i, m1o, m2o = sp.symbols("m0 S1 m1_in m2_in m1_out m2_out", real=True)
    kei, keo, kc, kgi, kgo, kgri, kgro, sbi, sbo = sp.symbols(
        "ke_in ke_out kc kghat_in kghat_out kgrhat_in kgrhat_out s_in s_out", real=True)
    Mn, kns, knf, cns, cnf, mnd, knd, cnd, dg = sp.symbols(
        "Mn kn_ss kn_fa cn_ss cn_fa mnd knd cnd dgrav", real=True)
    blade_syms = _blade_symbols()
    params = dict(Omega=om, g=g, psi0=psi0, m0=m0, S1=S1, m1i=m1i, m2i=m2i, m1o=m1o, m2o=m2o,
                  kei=kei, keo=keo, kc=kc, kgi=kgi, kgo=kgo, kgri=kgri, kgro=kgro, sbi=sbi, sbo=sbo,
                  Mn=Mn, kns=kns, knf=knf, cns=cns, cnf=cnf, mnd=mnd, knd=knd, cnd=cnd, dg=dg,
                  blades=blade_syms)

    q = [sp.Function(n)(t) for n in ALL_DOFS]
    qd = [sp.diff(x, t) for x in q]
    qi, di = [q[0], q[2], q[4]], [q[1], q[3], q[5]]
    qn, dn = q[6], q[7]
    qo, qno = [q[8], q[9], q[10]], q[11]

    phi, phio, r = sp.symbols("phi phio r", real=True)   # integrand placeholders
    X = sp.Matrix([1, 0, 0])
    Y = sp.Matrix([0, 1, 0])
    Z = sp.Matrix([0, 0, 1])
    integrals = {(0, 0, 0): m0, (1, 0, 0): m1i, (2, 0, 0): m2i, (0, 1, 0): m1o, (0, 2, 0): m2o,
                 (0, 0, 1): S1}

    def integrate(expr):
        """int mu(x) expr dx, expr polynomial in phi, phio, r."""
        poly = sp.Poly(sp.expand(expr), phi, phio, r)
        out = 0
        for mon, coeff in poly.terms():
            sym = integrals.get(mon)
            if sym is None:
                sym = sp.Symbol(f"I_{mon[0]}{mon[1]}{mon[2]}", real=True)
                integrals[mon] = sym
            out += coeff * sym
        return out

    T = 0
    V = 0
    R = 0
    for i in range(3):
        mbd, kbd, cbd, phi0, phio0, r0 = blade_syms[i][:6]
        psi = om * t + psi0 + 2 * sp.pi * i / 3
        ei = sp.Matrix([0, sp.sin(psi), sp.cos(psi)])
        ej = sp.Matrix([0, sp.cos(psi), -sp.sin(psi)])
        # blade point (Eq. 15) and damper (Eq. 20), inertial components
        rb = r * ei + phi * qi[i] * ej + qn * Y + (phio * qo[i] + qno) * X
        vb = rb.diff(t)
        T += sp.Rational(1, 2) * integrate(vb.dot(vb))
        V += integrate(g * rb.dot(Z))
        rd = r0 * ei + (phi0 * qi[i] + di[i]) * ej + qn * Y + (phio0 * qo[i] + qno) * X
        vd = rd.diff(t)
        T += sp.Rational(1, 2) * mbd * vd.dot(vd)
        V += dg * mbd * g * rd.dot(Z)
        # bending with the twisted section (Eq. 3, 8-13), centrifugal (Eq. 4) and gravity (Eq. 5)
        V += sp.Rational(1, 2) * (kei * qi[i] ** 2 + 2 * kc * qi[i] * qo[i] + keo * qo[i] ** 2)
        V += sp.Rational(1, 2) * (om**2 * kgi - g * sp.cos(psi) * kgri) * qi[i] ** 2
        V += sp.Rational(1, 2) * (om**2 * kgo - g * sp.cos(psi) * kgro) * qo[i] ** 2
        V += sp.Rational(1, 2) * kbd * di[i] ** 2
        # Rayleigh dissipation: stiffness-proportional blade damping (Eq. 18), damper dashpot
        qdi, qdo, ddi = sp.diff(qi[i], t), sp.diff(qo[i], t), sp.diff(di[i], t)
        R += sp.Rational(1, 2) * (sbi**2 * kei * qdi**2 + 2 * sbi * sbo * kc * qdi * qdo
                                  + sbo**2 * keo * qdo**2 + cbd * ddi**2)
    # nacelle/tower and its damper (Eq. 14, 22)
    qnd, qnod, dnd = sp.diff(qn, t), sp.diff(qno, t), sp.diff(dn, t)
    T += sp.Rational(1, 2) * Mn * (qnd**2 + qnod**2) + sp.Rational(1, 2) * mnd * ((dnd + qnd) ** 2 + qnod**2)
    V += sp.Rational(1, 2) * (kns * qn**2 + knf * qno**2 + knd * dn**2)
    R += sp.Rational(1, 2) * (cns * qnd**2 + cnf * qnod**2 + cnd * dnd**2)

    Lg = T - V
    xs = _coordinates()
    vs = sp.symbols("v0:12", real=True)
    acc = sp.symbols("a0:12", real=True)
    subs_d = {}
    for k in range(12):
        subs_d[sp.diff(q[k], t, 2)] = acc[k]
    for k in range(12):
        subs_d[sp.diff(q[k], t)] = vs[k]
    for k in range(12):
        subs_d[q[k]] = xs[k]
    eoms = []
    for k in range(12):
        e = sp.diff(sp.diff(Lg, qd[k]), t) - sp.diff(Lg, q[k]) + sp.diff(R, qd[k])
        eoms.append(sp.expand(e.subs(subs_d)))
    E = sp.Matrix(eoms)
    Msym = E.jacobian(acc)
    Csym = E.jacobian(vs)
    Ksym = E.jacobian(xs)
    zero = {s: 0 for s in (*xs, *vs, *acc)}
    f0 = -E.subs(zero)
    resid = sp.simplify(E - Msym * sp.Matrix(acc) - Csym * sp.Matrix(vs) - Ksym * sp.Matrix(xs) + f0)
    if resid != sp.zeros(12, 1):
        raise AssertionError("equations of motion are not linear in the coordinates")
    leftover = (Msym.free_symbols | Csym.free_symbols | Ksym.free_symbols | f0.free_symbols) & {
        s for key, s in integrals.items() if key not in
        [(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (0, 2, 0), (0, 0, 1)]}
    if leftover:
        raise AssertionError(f"unexpected blade integrals in the equations: {leftover}")
    return dict(t=t, params=params, x=xs, M=Msym, C=Csym, K=Ksym, f0=f0, **_cable_forces(xs, blade_syms))


def _cable_forces(xs, blade_syms) -> dict:
    """The cables' generalized forces (12,) at displacement xs, for each cable model: the paper's
    (Eq. 32-34) and the potentials T * length of a straight cable of constant tension T."""
    Qp, Qc, Qcc, Qct = (sp.zeros(12, 1) for _ in range(4))
    for i in range(3):
        _, _, _, phi0, phio0, _, Tc, lc, ii2, io2, sl0 = blade_syms[i]
        q, d, qo = xs[2 * i], xs[2 * i + 1], xs[8 + i]
        th = d / lc
        Qp[2 * i] += Tc * sp.sin(th)
        Qp[2 * i + 1] += -Tc * sp.sin(th)
        # consistent: damper (x0, phi0 q + d), tip (x0 + l, q), in-plane offset only
        Vc = Tc * sp.sqrt(lc**2 + (q - phi0 * q - d) ** 2)
        # compressed: blade frame (axial, in-plane, out-of-plane) from x0 on the undeformed axis; the
        # outer blade shortens by u = 1/2 int_{x0}^{L} (w_in'^2 + w_out'^2), the damper rides the
        # blade at x0 out of plane; tilt: its guide turns with the slope phi_in'(x0) q, so the
        # damper sits -d phi_in'(x0) along the axis. Length: the lateral part exact, the axial linear.
        u = (ii2 * q**2 + io2 * qo**2) / 2
        tip = sp.Matrix([lc - u, q, qo])
        for tilt, Q in ((0, Qcc), (1, Qct)):
            damper = sp.Matrix([-tilt * d * sl0 * q, phi0 * q + d, phio0 * qo])
            dl = tip - damper
            V = Tc * (sp.sqrt(lc**2 + dl[1] ** 2 + dl[2] ** 2) + dl[0] - lc)
            for k in range(12):
                Q[k] += -sp.diff(V, xs[k])
        for k in range(12):
            Qc[k] += -sp.diff(Vc, xs[k])
    return dict(Q_paper=Qp, Q_consistent=Qc, Q_consistent_compressed=Qcc, Q_consistent_compressed_tilt=Qct)


def _symbol_values(p: np.ndarray, d) -> dict:
    s = d["params"]
    vals = {s["Omega"]: p[mx.P_OMEGA], s["g"]: p[mx.P_G], s["psi0"]: p[mx.P_PSI0],
            s["m0"]: p[mx.P_M0], s["S1"]: p[mx.P_S1], s["m1i"]: p[mx.P_M1I], s["m2i"]: p[mx.P_M2I],
            s["m1o"]: p[mx.P_M1O], s["m2o"]: p[mx.P_M2O], s["kei"]: p[mx.P_KEI], s["keo"]: p[mx.P_KEO],
            s["kc"]: p[mx.P_KC], s["kgi"]: p[mx.P_KGI], s["kgo"]: p[mx.P_KGO], s["kgri"]: p[mx.P_KGRI],
            s["kgro"]: p[mx.P_KGRO], s["sbi"]: p[mx.P_SBI], s["sbo"]: p[mx.P_SBO], s["Mn"]: p[mx.P_MN],
            s["kns"]: p[mx.P_KNS], s["knf"]: p[mx.P_KNF], s["cns"]: p[mx.P_CNS], s["cnf"]: p[mx.P_CNF],
            s["mnd"]: p[mx.P_MND], s["knd"]: p[mx.P_KND], s["cnd"]: p[mx.P_CND], s["dg"]: p[mx.P_DGRAV]}
    for i, syms in enumerate(s["blades"]):
        o = mx.P_BLADE0 + mx.P_BLADE_STRIDE * i
        for k, sym in enumerate(syms):
            vals[sym] = p[o + k]
    return vals


@lru_cache(maxsize=1)
def _lambdified():
    d = derive()
    s = d["params"]
    args = [d["t"], *d["x"], *[v for k, v in s.items() if k != "blades"],
            *[x for syms in s["blades"] for x in syms]]
    fns = {k: sp.lambdify(args, d[k], modules="numpy") for k in (
        "M", "C", "K", "f0", "Q_paper", "Q_consistent", "Q_consistent_compressed", "Q_consistent_compressed_tilt")}
    return d, args, fns


def numeric_system(t: float, p: np.ndarray, x: np.ndarray | None = None) -> dict:
    """The derivation evaluated at time t, parameter vector p and displacement x (for the cables)."""
    d, args, fns = _lambdified()
    vals = _symbol_values(p, d)
    x = np.zeros(12) if x is None else x
    argv = [t, *x]
    s = d["params"]
    argv += [vals[v] for k, v in s.items() if k != "blades"]
    argv += [vals[xx] for syms in s["blades"] for xx in syms]
    return {k: np.array(f(*argv), dtype=float) for k, f in fns.items()}


_CABLE_KEYS = ("Q_paper", "Q_consistent", "Q_consistent_compressed", "Q_consistent_compressed_tilt")


@lru_cache(maxsize=1)
def _lambdified_cables():
    xs, syms = _coordinates(), _blade_symbols()
    q = _cable_forces(xs, syms)
    args = [*xs, *[x for s in syms for x in s]]
    return {k: sp.lambdify(args, q[k], modules="numpy") for k in _CABLE_KEYS}


def numeric_cable_forces(p: np.ndarray, x: np.ndarray) -> dict:
    """The cables' generalized forces of the derivation alone (without deriving the rest): fast."""
    argv = [*x, *[p[mx.P_BLADE0 + mx.P_BLADE_STRIDE * i + k] for i in range(3) for k in range(mx.P_BLADE_STRIDE)]]
    return {k: np.array(f(*argv), dtype=float).ravel() for k, f in _lambdified_cables().items()}
