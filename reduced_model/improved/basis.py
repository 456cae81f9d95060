"""The improved reduced model's blade basis: the first coupled modes of the clamped, non-rotating
blade (turbine/blade_modes.py, FE on the sections), each with its in-plane and out-of-plane
content, and their generalized quantities (docs/improved_model.md).

A blade's displacement is w_in(x) = sum_k a_k(x) eta_k, w_out(x) = sum_k b_k(x) eta_k. Where
the paper's model has one scalar per direction (m2_in, ke_in, kc, ...), this one has n x n
matrices, every entry an integral over both components; with a_k, b_k the FE modes, the bending
matrix is diagonal (they are K-orthogonal) and the flap-edge coupling (the paper's kc, Eq. 13)
lives inside each mode instead of between two coordinates.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from turbine.blade_modes import HermiteModeShape, blade_fe_modes
from turbine.errors import ModelInputError
from turbine.frames import chord_axis, flap_axis
from turbine.sections import BladeSections
from turbine.shear_modes import shear_fe_modes

__all__ = ["CoupledBasis", "coupled_basis", "DEFAULT_N_MODES"]

DEFAULT_N_MODES = 4
"""The first four coupled modes: the smallest basis that holds the static in-plane tip within 3 %
under both test loads on both turbines (scripts/ritz_basis_study.py, docs/improved_model.md)."""


@dataclass(frozen=True)
class CoupledBasis:
    """n coupled blade modes and their integrals over the sections (SI units, x from the root).

    mass          int mu (a a^T + b b^T)               [kg]
    in_plane_mass int mu a a^T (the rotational softening's share) [kg]
    first_in/out  int mu a, int mu b                   [kg]
    bending       int (EI_in a'' a''^T + EI_inout (a'' b''^T + b'' a''^T) + EI_out b'' b''^T) [N/m]
    centrifugal   int N(x)/Omega^2 (a' a'^T + b' b'^T) [kg] (Eq. 4, each direction)
    gravity       int (int_x^L mu) (a' a'^T + b' b'^T) [kg] (Eq. 5: times -g cos Psi)
    damping       int (beta_e EI_e ke ke^T + beta_f EI_f kf kf^T) [N s/m]: stiffness-proportional in the
                  section's principal axes, beta = 2 zeta / omega of the first mode of each direction (as
                  the multibody's beams)
    """
    n_modes: int
    frequencies_hz: np.ndarray
    dominant: tuple            # 'in' or 'out' per mode: the direction holding most of its tip motion
    shapes_in: tuple
    shapes_out: tuple
    mass: np.ndarray
    in_plane_mass: np.ndarray
    first_in: np.ndarray
    first_out: np.ndarray
    bending: np.ndarray
    centrifugal: np.ndarray
    gravity: np.ndarray
    damping: np.ndarray
    m0: float
    first_moment_axis: float
    length_m: float
    hub_radius_m: float
    _cache: dict = field(default_factory=dict, compare=False, repr=False)   # values at points, load weights

    def _memo(self, what: str, x, make):
        key = (what, x)
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def values(self, x: float) -> tuple[np.ndarray, np.ndarray]:
        """(a(x), b(x)) [-] of every mode at x [m]."""
        return self._memo("values", float(x), lambda: (np.array([float(s(x)) for s in self.shapes_in]),
                                                np.array([float(s(x)) for s in self.shapes_out])))

    def in_plane_slopes(self, x: float) -> np.ndarray:
        return self._memo("slopes", float(x), lambda: np.array([float(s.slope(x)) for s in self.shapes_in]))

    def outer_slope_matrix(self, x0: float) -> np.ndarray:
        """int_{x0}^{L} (a' a'^T + b' b'^T) dx [1/m] (the outer blade's shortening, docs/model.md §5)."""
        def make():
            x = np.linspace(x0, self.length_m, 4001)
            da = np.array([s.slope(x) for s in self.shapes_in])
            db = np.array([s.slope(x) for s in self.shapes_out])
            return np.trapezoid(da[:, None] * da[None] + db[:, None] * db[None], x, axis=-1)
        return self._memo("outer", float(x0), make)

    def inner_slope_matrix(self, x0: float) -> np.ndarray:
        """int_0^{x0} (a' a'^T + b' b'^T) dx [1/m]: where a point mass at x0 tensions the blade."""
        return self.outer_slope_matrix(0.0) - self.outer_slope_matrix(x0)

    def station_weights(self, span_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(W_in, W_out) (n_station, n): sum_s W[s, k] p_s = int p(x) a_k(x) dx for loads p linear
        between the stations (as the paper's model's, turbine/loads.py)."""
        from turbine.bem import _span_weights
        return self._memo("weights", np.asarray(span_m, dtype=float).tobytes(), lambda: (
            np.stack([_span_weights(span_m, s) for s in self.shapes_in], axis=1),
            np.stack([_span_weights(span_m, s) for s in self.shapes_out], axis=1)))


def _mode_shapes(sec: BladeSections, n: int):
    f, nodes, modes = blade_fe_modes(sec, n_modes=n)
    shapes_in, shapes_out, dominant = [], [], []
    for k in range(n):
        (u, du), (w, dw) = modes[k, 0], modes[k, 1]
        own = "in" if abs(u[-1]) >= abs(w[-1]) else "out"
        scale = u[-1] if own == "in" else w[-1]      # the dominant tip component is +1
        way = "in-plane" if own == "in" else "out-of-plane"
        name = f"coupled mode {k + 1} of the sections ({f[k]:.4f} Hz, FE, {way} dominated)"
        shapes_in.append(HermiteModeShape(tuple(nodes), tuple(u / scale), tuple(du / scale), sec.length_m, name))
        shapes_out.append(HermiteModeShape(tuple(nodes), tuple(w / scale), tuple(dw / scale), sec.length_m, name))
        dominant.append(own)
    return f, tuple(shapes_in), tuple(shapes_out), tuple(dominant)


def _shear_basis(sec: BladeSections, damping_ratio_in: float, damping_ratio_out: float, n: int) -> CoupledBasis:
    """As coupled_basis, with the sections' shear flexibility (turbine/shear_modes.py): the modes'
    strain energy (bending and shear) and bending parts come from the FE itself, the centrifugal and
    gravity terms from its element slopes; mass and the loads' weights as without shear."""
    fe = shear_fe_modes(sec, n)
    x, le = fe.nodes_m, np.diff(fe.nodes_m)
    shapes_in, shapes_out, dominant, scale = [], [], [], []
    for k in range(n):
        u, sl = fe.displacement[k], fe.slope[k]
        own = "in" if abs(u[0, -1]) >= abs(u[1, -1]) else "out"
        sc = u[0, -1] if own == "in" else u[1, -1]
        nodal = np.concatenate([sl[:, :1], 0.5 * (sl[:, 1:] + sl[:, :-1]), sl[:, -1:]], axis=1) / sc
        way = "in-plane" if own == "in" else "out-of-plane"
        name = f"coupled mode {k + 1} of the sections ({fe.frequencies_hz[k]:.4f} Hz, FE with shear, {way} dominated)"
        shapes_in.append(HermiteModeShape(tuple(x), tuple(u[0] / sc), tuple(nodal[0]), sec.length_m, name))
        shapes_out.append(HermiteModeShape(tuple(x), tuple(u[1] / sc), tuple(nodal[1]), sec.length_m, name))
        dominant.append(own)
        scale.append(sc)
    if "in" not in dominant or "out" not in dominant:
        raise ModelInputError(f"blade sections: the first {n} coupled modes need one of each direction")
    inv = 1.0 / np.outer(scale, scale)
    xm = 0.5 * (x[1:] + x[:-1])
    mu = sec.mass_per_length
    n_hat = np.interp(xm, sec.x_m, sec.outboard_integral(mu * (sec.hub_radius_m + sec.x_m)))
    s_hat = np.interp(xm, sec.x_m, sec.outboard_integral(mu))
    sl = fe.slope / np.asarray(scale)[:, None, None]
    geo = lambda w: np.einsum("e,kde,lde->kl", w * le, sl, sl)
    w_edge = 2 * np.pi * fe.frequencies_hz[dominant.index("in")]
    w_flap = 2 * np.pi * fe.frequencies_hz[dominant.index("out")]
    damping = (2 * damping_ratio_in / w_edge * fe.bending_edge + 2 * damping_ratio_out / w_flap * fe.bending_flap) * inv
    return _with_integrals(sec, fe.frequencies_hz, tuple(dominant), tuple(shapes_in), tuple(shapes_out),
                           bending=0.5 * (fe.stiffness + fe.stiffness.T) * inv, centrifugal=geo(n_hat),
                           gravity=geo(s_hat), damping=0.5 * (damping + damping.T))


def _with_integrals(sec, f, dominant, s_in, s_out, **stiffness) -> CoupledBasis:
    """The basis with its mass integrals over the sections and the given stiffness-like matrices."""
    x, mu = sec.x_m, sec.mass_per_length
    a = np.array([s(x) for s in s_in])
    b = np.array([s(x) for s in s_out])
    gram = lambda w, u, v: np.trapezoid(w * u[:, None] * v[None], x, axis=-1)
    return CoupledBasis(
        n_modes=len(s_in), frequencies_hz=f, dominant=dominant, shapes_in=s_in, shapes_out=s_out,
        mass=gram(mu, a, a) + gram(mu, b, b), in_plane_mass=gram(mu, a, a),
        first_in=np.trapezoid(mu * a, x, axis=-1), first_out=np.trapezoid(mu * b, x, axis=-1),
        m0=float(np.trapezoid(mu, x)), first_moment_axis=float(np.trapezoid(mu * (sec.hub_radius_m + x), x)),
        length_m=sec.length_m, hub_radius_m=sec.hub_radius_m, **stiffness)


def coupled_basis(sec: BladeSections, damping_ratio_in: float, damping_ratio_out: float,
                  n_modes: int = DEFAULT_N_MODES) -> CoupledBasis:
    """The first n_modes coupled modes of the sections and their integrals (see CoupledBasis); with
    the sections' shear flexibility where they carry it (a BeamDyn deck's GA)."""
    if not 1 <= int(n_modes) <= 8:
        raise ModelInputError(f"n_modes = {n_modes} is outside 1..8")
    if sec.ga_edge is not None and sec.ga_flap is not None:
        return _shear_basis(sec, damping_ratio_in, damping_ratio_out, int(n_modes))
    f, s_in, s_out, dominant = _mode_shapes(sec, int(n_modes))
    if "in" not in dominant or "out" not in dominant:
        raise ModelInputError(f"blade sections: the first {n_modes} coupled modes need one of each direction")
    x, mu = sec.x_m, sec.mass_per_length
    da = np.array([s.slope(x) for s in s_in])
    db = np.array([s.slope(x) for s in s_out])
    ca = np.array([s.curvature(x) for s in s_in])
    cb = np.array([s.curvature(x) for s in s_out])

    def gram(w, u, v):
        return np.trapezoid(w * u[:, None] * v[None], x, axis=-1)
    n_hat = sec.outboard_integral(mu * (sec.hub_radius_m + x))     # N(x) / Omega^2
    s_hat = sec.outboard_integral(mu)
    # principal curvatures (turbine/frames.py): along the chord and along the flap axis
    ci, co = chord_axis(sec.twist_rad)
    fi, fo = flap_axis(sec.twist_rad)
    k_edge, k_flap = ci * ca + co * cb, fi * ca + fo * cb
    ei_edge = sec.ei_in * ci * ci + 2 * sec.ei_inout * ci * co + sec.ei_out * co * co
    ei_flap = sec.ei_in * fi * fi + 2 * sec.ei_inout * fi * fo + sec.ei_out * fo * fo
    w_edge = 2 * np.pi * f[dominant.index("in")]
    w_flap = 2 * np.pi * f[dominant.index("out")]
    damping = (2 * damping_ratio_in / w_edge * gram(ei_edge, k_edge, k_edge)
               + 2 * damping_ratio_out / w_flap * gram(ei_flap, k_flap, k_flap))
    bending = (gram(sec.ei_in, ca, ca) + gram(sec.ei_inout, ca, cb) + gram(sec.ei_inout, cb, ca)
               + gram(sec.ei_out, cb, cb))
    return _with_integrals(sec, f, dominant, s_in, s_out, bending=0.5 * (bending + bending.T),
                           centrifugal=gram(n_hat, da, da) + gram(n_hat, db, db),
                           gravity=gram(s_hat, da, da) + gram(s_hat, db, db), damping=0.5 * (damping + damping.T))
