"""An independent beam finite-element model of one blade (numpy), for the tests.

Euler-Bernoulli bending in two planes with twisted principal axes, cubic
Hermite elements, consistent translational mass, 3-point Gauss quadrature of linearly
interpolated section data; optional rotation (centrifugal axial force N(x), in-plane softening
-Omega^2 mu). Clamped at the root. Not used by the package.

Section stiffness: the principal tensor diag(EI_edge, EI_flap) rotated into (in-plane v,
out-of-plane w) by the twist, built here from the geometry alone (not from the package's
formula): v toward the leading edge, w downwind, twist toward feather turns the leading edge
upwind, so the chord (edgewise axis) is (cos b, -sin b) and the flap axis (sin b, cos b).
"""
import numpy as np
from scipy.linalg import eigh


def _hermite(xi, le):
    """Shape functions, 1st and 2nd derivatives w.r.t. x, xi in [0, 1]."""
    N = np.array([1 - 3 * xi**2 + 2 * xi**3, le * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, le * (-xi**2 + xi**3)])
    dN = np.array([-6 * xi + 6 * xi**2, le * (1 - 4 * xi + 3 * xi**2), 6 * xi - 6 * xi**2, le * (-2 * xi + 3 * xi**2)]) / le
    ddN = np.array([-6 + 12 * xi, le * (-4 + 6 * xi), 6 - 12 * xi, le * (-2 + 6 * xi)]) / le**2
    return N, dN, ddN


def _section_tensor(ei_edge, ei_flap, twist):
    """2x2 bending stiffness in (v, w): R diag(EI_edge, EI_flap) R^T, R = [chord, flap axis]."""
    chord = np.array([np.cos(twist), -np.sin(twist)])
    flap = np.array([np.sin(twist), np.cos(twist)])
    R = np.column_stack([chord, flap])
    return R @ np.diag([ei_edge, ei_flap]) @ R.T


def _assemble(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, n_el, omega, hub_radius):
    L = x_st[-1]
    xs = np.linspace(0, L, n_el + 1)
    ndof = 4 * (n_el + 1)   # per node: v, v', w, w'
    K = np.zeros((ndof, ndof))
    M = np.zeros((ndof, ndof))
    gp, gw = np.polynomial.legendre.leggauss(3)
    gp = 0.5 * (gp + 1)
    gw = 0.5 * gw
    # centrifugal axial force N(x) = Omega^2 int_x^L mu (R + s) ds on a fine grid
    xf = np.linspace(0, L, 20001)
    muf = np.interp(xf, x_st, mu_st)
    seg = 0.5 * (muf[1:] * (hub_radius + xf[1:]) + muf[:-1] * (hub_radius + xf[:-1])) * np.diff(xf)
    Nf = omega**2 * (np.concatenate(([0.0], np.cumsum(seg)))[-1] - np.concatenate(([0.0], np.cumsum(seg))))
    for e in range(n_el):
        le = xs[e + 1] - xs[e]
        idx = np.r_[4 * e:4 * e + 8]
        v_idx = [0, 1, 4, 5]
        w_idx = [2, 3, 6, 7]
        Ke = np.zeros((8, 8))
        Me = np.zeros((8, 8))
        for g, wgt in zip(gp, gw):
            x = xs[e] + g * le
            mu = np.interp(x, x_st, mu_st)
            ee = np.interp(x, x_st, ei_edge_st)
            ef = np.interp(x, x_st, ei_flap_st)
            b = np.interp(x, x_st, twist_st)
            D = _section_tensor(ee, ef, b)
            eiv, eiw, eivw = D[0, 0], D[1, 1], D[0, 1]
            N, dN, ddN = _hermite(g, le)
            Bv = np.zeros(8)
            Bw = np.zeros(8)
            Bv[v_idx] = ddN
            Bw[w_idx] = ddN
            Ke += wgt * le * (eiv * np.outer(Bv, Bv) + eiw * np.outer(Bw, Bw) + eivw * (np.outer(Bv, Bw) + np.outer(Bw, Bv)))
            Nv = np.zeros(8)
            Nw = np.zeros(8)
            Nv[v_idx] = N
            Nw[w_idx] = N
            Me += wgt * le * mu * (np.outer(Nv, Nv) + np.outer(Nw, Nw))
            if omega:
                Gv = np.zeros(8)
                Gw = np.zeros(8)
                Gv[v_idx] = dN
                Gw[w_idx] = dN
                Nx = np.interp(x, xf, Nf)
                Ke += wgt * le * (Nx * (np.outer(Gv, Gv) + np.outer(Gw, Gw)) - omega**2 * mu * np.outer(Nv, Nv))
        K[np.ix_(idx, idx)] += Ke
        M[np.ix_(idx, idx)] += Me
    return K, M


def static_tip_deflection(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, load_dir="in", g=9.80665, n_el=120):
    """(in-plane v, out-of-plane w) tip deflection [m] of the clamped blade under its own weight
    along the in-plane (load_dir 'in') or out-of-plane ('out') axis (linear statics)."""
    K, M = _assemble(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, n_el, 0.0, 0.0)
    a = np.zeros(K.shape[0])
    a[(0 if load_dir == "in" else 2)::4] = g
    f = M @ a
    free = np.arange(4, K.shape[0])
    u = np.zeros(K.shape[0])
    u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
    return u[-4], u[-2]


def blade_frequencies(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, n_el=120, omega=0.0, hub_radius=0.0,
                      n_modes=6):
    """Natural frequencies [Hz] and mode shapes of the clamped blade (rotating frame if omega)."""
    K, M = _assemble(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, n_el, omega, hub_radius)
    ndof = K.shape[0]
    free = np.arange(4, ndof)
    w2, V = eigh(K[np.ix_(free, free)], M[np.ix_(free, free)])
    f = np.sqrt(np.maximum(w2[:n_modes], 0)) / (2 * np.pi)
    modes = []
    for k in range(n_modes):
        v = V[:, k]
        ev = np.sum(v[0::4] ** 2)
        ew = np.sum(v[2::4] ** 2)
        modes.append("in" if ev > ew else "out")
    return f, modes


def static_tip_deflection_under_load(x_st, ei_edge_st, ei_flap_st, twist_st, load="tip", direction="out",
                                     n_el=120):
    """(in-plane v, out-of-plane w) tip deflection [m] per newton of load: a unit force at the tip
    (load 'tip') or a uniform unit line load [N/m] (load 'uniform') along the out-of-plane
    (direction 'out', downwind) or in-plane ('in', toward the leading edge) axis."""
    mu = np.ones_like(np.asarray(x_st, dtype=float))
    K, M = _assemble(x_st, mu, ei_edge_st, ei_flap_st, twist_st, n_el, 0.0, 0.0)
    f = np.zeros(K.shape[0])
    off = 0 if direction == "in" else 2
    if load == "tip":
        f[-4 + off] = 1.0
    else:
        a = np.zeros(K.shape[0])
        a[off::4] = 1.0
        f = M @ a            # consistent nodal loads of a unit line load (mu = 1)
    free = np.arange(4, K.shape[0])
    u = np.zeros(K.shape[0])
    u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
    return u[-4], u[-2]


def galerkin_tip_deflection(x_st, ei_edge_st, ei_flap_st, twist_st, phi_in, phi_out, load="tip", n_el=120):
    """The same loads as static_tip_deflection_under_load (out-of-plane, per newton), solved in
    the two-function subspace (phi_in along v, phi_out along w) of this FE's stiffness: the
    Ritz approximation a one-mode-per-direction model makes. phi_* are callables of x [m] with
    .slope(x). Returns the (in-plane, out-of-plane) tip deflection [m]."""
    mu = np.ones_like(np.asarray(x_st, dtype=float))
    K, M = _assemble(x_st, mu, ei_edge_st, ei_flap_st, twist_st, n_el, 0.0, 0.0)
    xs = np.linspace(0, x_st[-1], n_el + 1)
    P = np.zeros((K.shape[0], 2))
    P[0::4, 0], P[1::4, 0] = phi_in(xs), phi_in.slope(xs)
    P[2::4, 1], P[3::4, 1] = phi_out(xs), phi_out.slope(xs)
    f = np.zeros(K.shape[0])
    if load == "tip":
        f[-2] = 1.0
    else:
        a = np.zeros(K.shape[0])
        a[2::4] = 1.0
        f = M @ a
    q = np.linalg.solve(P.T @ K @ P, P.T @ f)
    return q[0] * phi_in(xs[-1]), q[1] * phi_out(xs[-1])


def blade_frequencies_with_point_mass(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, mass_kg, x_mass_m, n_el=120,
                                      omega=0.0, hub_radius=0.0):
    """First out-of-plane frequency [Hz] of the clamped blade carrying a point mass [kg] at
    x_mass_m (on the nearest node; translational inertia both ways): in rotation its centrifugal
    force m Omega^2 (R + x) tensions the blade inboard of it (geometric stiffness) and it softens
    in plane by -m Omega^2."""
    K, M = _assemble(x_st, mu_st, ei_edge_st, ei_flap_st, twist_st, n_el, omega, hub_radius)
    L = x_st[-1]
    xs = np.linspace(0, L, n_el + 1)
    k0 = int(np.argmin(np.abs(xs - x_mass_m)))
    M[4 * k0, 4 * k0] += mass_kg
    M[4 * k0 + 2, 4 * k0 + 2] += mass_kg
    if omega:
        F = mass_kg * omega**2 * (hub_radius + xs[k0])
        gp, gw = np.polynomial.legendre.leggauss(3)
        gp, gw = 0.5 * (gp + 1), 0.5 * gw
        for e in range(k0):
            le = xs[e + 1] - xs[e]
            idx = np.r_[4 * e:4 * e + 8]
            Ke = np.zeros((8, 8))
            for g, wgt in zip(gp, gw):
                _, dN, _ = _hermite(g, le)
                Gv = np.zeros(8)
                Gw = np.zeros(8)
                Gv[[0, 1, 4, 5]] = dN
                Gw[[2, 3, 6, 7]] = dN
                Ke += wgt * le * F * (np.outer(Gv, Gv) + np.outer(Gw, Gw))
            K[np.ix_(idx, idx)] += Ke
        K[4 * k0, 4 * k0] -= mass_kg * omega**2
    free = np.arange(4, K.shape[0])
    w2, V = eigh(K[np.ix_(free, free)], M[np.ix_(free, free)])
    for k in range(w2.size):
        v = V[:, k]
        if np.sum(v[2::4] ** 2) > np.sum(v[0::4] ** 2):
            return float(np.sqrt(w2[k]) / (2 * np.pi))
    raise ValueError("no out-of-plane mode")
