"""Symbolic derivation of the improved model from its energies (sympy, Lagrange's equation), as
reduced_model/derivation.py does for the paper's model, but with n coupled modes a blade, each
moving the blade in both directions: w_in = sum_k a_k(x) eta_k, w_out = sum_k b_k(x) eta_k.

The blade integrals int mu(x) (.) dx are taken monomial by monomial in the placeholders a_k, b_k, r
(each becomes a named generalized quantity); the strain, centrifugal and gravity energies are
1/2 eta^T X eta with X the named matrices of basis.py. Independent of system.py's assembly: the
tests evaluate both and hold them equal.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

__all__ = ["derive"]


@lru_cache(maxsize=4)
def derive(n: int, with_dampers: bool = True):
    """dict(t, coords, M, C, K, f0, symbols): the equations' matrices in the coordinates
    [eta_1 (n), eta_2, eta_3, d1, d2, d3, qn_in, dn_in, qn_out] (system.py's order)."""
    t = sp.Symbol("t", real=True)
    om, g, psi0 = sp.symbols("Omega g psi0", real=True)
    Mn, kns, knf, cns, cnf, mnd, knd, cnd = sp.symbols("Mn kn_ss kn_fa cn_ss cn_fa mnd knd cnd", real=True)
    a = sp.symbols(f"a0:{n}", real=True)
    b = sp.symbols(f"b0:{n}", real=True)
    r = sp.Symbol("r", real=True)
    Kb = sp.Matrix(n, n, lambda i, j: sp.Symbol(f"Kb_{min(i, j)}{max(i, j)}", real=True))
    Kg = sp.Matrix(n, n, lambda i, j: sp.Symbol(f"Kg_{min(i, j)}{max(i, j)}", real=True))
    Kr = sp.Matrix(n, n, lambda i, j: sp.Symbol(f"Kr_{min(i, j)}{max(i, j)}", real=True))
    Cb = sp.Matrix(n, n, lambda i, j: sp.Symbol(f"Cb_{min(i, j)}{max(i, j)}", real=True))
    dampers = [dict(m=sp.Symbol(f"mbd{i}", real=True), k=sp.Symbol(f"kbd{i}", real=True),
                    c=sp.Symbol(f"cbd{i}", real=True), r0=sp.Symbol(f"r0{i}", real=True),
                    inner=sp.Matrix(n, n, lambda a_, b_: sp.Symbol(f"G{i}_{min(a_, b_)}{max(a_, b_)}", real=True)),
                    a0=sp.symbols(f"a0{i}_0:{n}", real=True), b0=sp.symbols(f"b0{i}_0:{n}", real=True))
               for i in range(3)]
    names = [f"eta{i}_{k}" for i in range(3) for k in range(n)] + ["d1", "d2", "d3", "qn", "dn", "qno"]
    q = [sp.Function(x)(t) for x in names]
    eta = [sp.Matrix(q[i * n:(i + 1) * n]) for i in range(3)]
    d = q[3 * n:3 * n + 3]
    qn, dn, qno = q[3 * n + 3], q[3 * n + 4], q[3 * n + 5]
    integrals = {}

    def integrate(expr):
        poly = sp.Poly(sp.expand(expr), *a, *b, r)
        out = 0
        for mon, coeff in poly.terms():
            if mon not in integrals:
                integrals[mon] = sp.Symbol("I_" + "".join(map(str, mon)), real=True)
            out += coeff * integrals[mon]
        return out

    X, Y, Z = sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1])
    T = V = R = 0
    for i in range(3):
        psi = om * t + psi0 + 2 * sp.pi * i / 3
        ei = sp.Matrix([0, sp.sin(psi), sp.cos(psi)])
        ej = sp.Matrix([0, sp.cos(psi), -sp.sin(psi)])
        w_in = sum(a[k] * eta[i][k] for k in range(n))
        w_out = sum(b[k] * eta[i][k] for k in range(n))
        rb = r * ei + w_in * ej + qn * Y + (w_out + qno) * X
        vb = rb.diff(t)
        T += sp.Rational(1, 2) * integrate(vb.dot(vb))
        V += integrate(g * rb.dot(Z))
        e = eta[i]
        ed = e.diff(t)
        V += sp.Rational(1, 2) * (e.T * (Kb + om**2 * Kg - g * sp.cos(psi) * Kr) * e)[0]
        R += sp.Rational(1, 2) * (ed.T * Cb * ed)[0]
        if with_dampers:
            dp = dampers[i]
            w0_in = sum(dp["a0"][k] * eta[i][k] for k in range(n))
            w0_out = sum(dp["b0"][k] * eta[i][k] for k in range(n))
            rd = dp["r0"] * ei + (w0_in + d[i]) * ej + qn * Y + (w0_out + qno) * X
            vd = rd.diff(t)
            T += sp.Rational(1, 2) * dp["m"] * vd.dot(vd)
            V += dp["m"] * g * rd.dot(Z) + sp.Rational(1, 2) * dp["k"] * d[i] ** 2
            # the damper's axial force m (Omega^2 r0 - g cos Psi) on the blade inboard of x0
            V += sp.Rational(1, 2) * dp["m"] * (om**2 * dp["r0"] - g * sp.cos(psi)) * (e.T * dp["inner"] * e)[0]
            R += sp.Rational(1, 2) * dp["c"] * sp.diff(d[i], t) ** 2
    qnd, qnod, dnd = sp.diff(qn, t), sp.diff(qno, t), sp.diff(dn, t)
    T += sp.Rational(1, 2) * Mn * (qnd**2 + qnod**2)
    V += sp.Rational(1, 2) * (kns * qn**2 + knf * qno**2)
    R += sp.Rational(1, 2) * (cns * qnd**2 + cnf * qnod**2)
    if with_dampers:
        T += sp.Rational(1, 2) * mnd * ((dnd + qnd) ** 2 + qnod**2)
        V += sp.Rational(1, 2) * knd * dn**2
        R += sp.Rational(1, 2) * cnd * dnd**2
    L = T - V
    N = len(q)
    xs, vs, acc = sp.symbols(f"x0:{N}", real=True), sp.symbols(f"v0:{N}", real=True), sp.symbols(f"a0:{N}", real=True)
    subs = {sp.diff(q[k], t, 2): acc[k] for k in range(N)}
    subs.update({sp.diff(q[k], t): vs[k] for k in range(N)})
    subs.update({q[k]: xs[k] for k in range(N)})
    eoms = [sp.expand((sp.diff(sp.diff(L, sp.diff(q[k], t)), t) - sp.diff(L, q[k])
                       + sp.diff(R, sp.diff(q[k], t))).subs(subs)) for k in range(N)]
    E = sp.Matrix(eoms)
    zero = {s_: 0 for s_ in (*xs, *vs, *acc)}
    return dict(t=t, coords=names, M=E.jacobian(acc), C=E.jacobian(vs), K=E.jacobian(xs), f0=-E.subs(zero),
                symbols=dict(Omega=om, g=g, psi0=psi0, Mn=Mn, kns=kns, knf=knf, cns=cns, cnf=cnf, mnd=mnd, knd=knd,
                             cnd=cnd, a=a, b=b, r=r, Kb=Kb, Kg=Kg, Kr=Kr, Cb=Cb, dampers=dampers,
                             integrals=dict(integrals)))
