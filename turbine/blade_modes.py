"""The blade's own first flap and edge modes, computed from its sections (what BModes does for
ElastoDyn), kept as the finite-element shapes themselves.

A deck's mode-shape polynomials are only as good as the fit that produced them: on the IEA 15 MW,
with the deck's own mass and stiffness, the deck's edgewise polynomial gives a one-direction
Rayleigh frequency of 0.7390 Hz, 1.6 % above the 0.7273 Hz of the blade's own first edgewise
shape; a least-squares fit of that shape in ElastoDyn's form (x^2..x^6, tip = 1) still 0.7379 Hz,
while the best polynomial of that form (the Ritz minimum) would give 0.7305 Hz (measured). The
shapes here need no fit: they are the clamped, non-rotating, twisted blade's modes, from
Euler-Bernoulli finite elements (cubic Hermite, two bending directions coupled by the twist) on
the reduced model's own sections (turbine/sections.py: EI_in, EI_out, EI_inout, mass), interpolated
exactly as the elements do.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from .sections import BladeSections
from .errors import ModelInputError

__all__ = ["computed_mode_shapes", "blade_fe_modes", "HermiteModeShape"]

N_ELEMENTS = 60


def _hermite(xi, le):
    """Cubic Hermite functions and their second x-derivatives at xi in [0, 1]."""
    n = np.array([1 - 3 * xi**2 + 2 * xi**3, le * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
                  le * (xi**3 - xi**2)])
    b = np.array([(-6 + 12 * xi) / le**2, (-4 + 6 * xi) / le, (6 - 12 * xi) / le**2, (-2 + 6 * xi) / le])
    return n, b


def _matrices(sec: BladeSections, n_el: int):
    """K, M of the clamped-free blade; DOFs per node (u_in, u_in', u_out, u_out')."""
    nodes = np.linspace(0.0, sec.length_m, n_el + 1)
    gp, gw = np.polynomial.legendre.leggauss(4)
    xi_q, w_q = 0.5 * (gp + 1.0), 0.5 * gw
    ndof = 4 * (n_el + 1)
    K, M = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    for e in range(n_el):
        x0, le = nodes[e], nodes[e + 1] - nodes[e]
        xq = x0 + xi_q * le
        mu = np.interp(xq, sec.x_m, sec.mass_per_length)
        d = [np.interp(xq, sec.x_m, f) for f in (sec.ei_in, sec.ei_inout, sec.ei_out)]
        ke, me = np.zeros((8, 8)), np.zeros((8, 8))
        for q in range(xi_q.size):
            n, b = _hermite(xi_q[q], le)
            Nv, Nw = np.concatenate([n, np.zeros(4)]), np.concatenate([np.zeros(4), n])
            Bv, Bw = np.concatenate([b, np.zeros(4)]), np.concatenate([np.zeros(4), b])
            ke += w_q[q] * le * (d[0][q] * np.outer(Bv, Bv) + d[1][q] * (np.outer(Bv, Bw) + np.outer(Bw, Bv))
                                 + d[2][q] * np.outer(Bw, Bw))
            me += w_q[q] * le * mu[q] * (np.outer(Nv, Nv) + np.outer(Nw, Nw))
        # local (v, v', v, v' | w, w', w, w') -> global (u_in, u_in', u_out, u_out') per node
        idx = np.array([0, 1, 4, 5, 2, 3, 6, 7]) + 4 * e
        K[np.ix_(idx, idx)] += ke
        M[np.ix_(idx, idx)] += me
    return nodes, K, M


def blade_fe_modes(sec: BladeSections, n_el: int = N_ELEMENTS, n_modes: int = 6):
    """(frequencies [Hz], node positions [m], modes (n_modes, direction in/out, value/slope,
    n_nodes)) of the clamped, non-rotating blade."""
    nodes, K, M = _matrices(sec, n_el)
    free = np.arange(4, K.shape[0])
    w2, V = eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], subset_by_index=[0, n_modes - 1])
    full = np.zeros((K.shape[0], n_modes))
    full[free] = V
    modes = full.T.reshape(n_modes, n_el + 1, 2, 2).transpose(0, 2, 3, 1)
    return np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi), nodes, modes


@dataclass(frozen=True)
class HermiteModeShape:
    """phi(x) as nodal values and slopes joined by cubic Hermite functions (a finite-element
    shape); same interface as ModeShape. x [m] from the root; curvature piecewise linear."""
    nodes_m: tuple
    values: tuple
    slopes: tuple      # [1/m]
    length_m: float
    name: str = ""

    def _eval(self, x, derivative: int):
        nodes = np.asarray(self.nodes_m)
        x = np.asarray(x, dtype=float)
        e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
        le = nodes[e + 1] - nodes[e]
        xi = (x - nodes[e]) / le
        v, s = np.asarray(self.values), np.asarray(self.slopes)
        if derivative == 0:
            n = (1 - 3 * xi**2 + 2 * xi**3, le * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, le * (xi**3 - xi**2))
        elif derivative == 1:
            n = ((-6 * xi + 6 * xi**2) / le, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / le, 3 * xi**2 - 2 * xi)
        else:
            n = _hermite(xi, le)[1]
        return n[0] * v[e] + n[1] * s[e] + n[2] * v[e + 1] + n[3] * s[e + 1]

    def __call__(self, x):
        return self._eval(x, 0)

    def slope(self, x):
        """dphi/dx [1/m]."""
        return self._eval(x, 1)

    def curvature(self, x):
        """d2phi/dx2 [1/m^2]."""
        return self._eval(x, 2)


def computed_mode_shapes(sec: BladeSections, n_el: int = N_ELEMENTS) -> tuple[HermiteModeShape, HermiteModeShape]:
    """(in-plane, out-of-plane) shapes: the lowest mode dominated by each direction, its own
    direction's displacement and slope, normalised to 1 at the tip (the other direction's small
    share of the mode is the reduced model's coupling term, Eq. 13)."""
    f, x, modes = blade_fe_modes(sec, n_el)
    out = []
    for own, other, name in ((0, 1, "in-plane"), (1, 0, "out-of-plane")):
        k = next((k for k in range(f.size) if np.sum(modes[k, own, 0]**2) > np.sum(modes[k, other, 0]**2)), None)
        if k is None:
            raise ModelInputError(f"blade sections: no {name} mode among the lowest {f.size}")
        u, du = modes[k, own]
        out.append(HermiteModeShape(tuple(x), tuple(u / u[-1]), tuple(du / u[-1]), sec.length_m,
                                    f"first {name} mode of the sections ({f[k]:.4f} Hz, FE)"))
    return out[0], out[1]
