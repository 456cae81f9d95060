"""Which Ritz basis a reduced blade needs: each candidate against an independent beam FE of the
same blade (tests/beam_fe.py: Euler-Bernoulli in two planes with twisted principal axes, 120
elements, rotating: centrifugal stiffening and in-plane softening).

Measured for each basis (columns of P on the FE's DOFs; Galerkin: P^T K P, P^T M P):
- the first rotating in-plane and out-of-plane frequencies at --rpm against the FE's;
- the in-plane tip deflection under a downwind line load growing linearly to the tip (the
  flap-edge coupled part the paper's model truncates) and under an in-plane one proportional to
  the blade's mass (its weight), against the FE's statics; the static shapes of the bases are
  made with uniform loads, so they are not the test loads' solutions.
Bases: one shape per direction (the first mode of each direction alone, as `--mode-shapes
computed`); two per direction; one per direction plus the static deflected shape under the
downwind load (coupled: v and w); the first two coupled modes; those and the static shapes
under both loads. docs/model.md quotes the result.
Run:  python scripts/ritz_basis_study.py [--rpm 12.1] [--turbine PATH|iea15mw]"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.linalg import eigh

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from beam_fe import _assemble  # noqa: E402  (the tests' independent FE)
from turbine.constants import PAPER_ROTOR_SPEED_RPM, RPM_TO_RAD_S  # noqa: E402

N_EL = 120


def _fe(tb, omega):
    d = tb.deck.blades[0]
    L = tb.blade_length_m
    K, M = _assemble(d.span_fraction * L, d.mass_per_length, d.edge_stiffness, d.flap_stiffness,
                     d.structural_twist_rad, N_EL, omega, tb.deck.hub_radius_m)
    free = np.arange(4, K.shape[0])
    return K[np.ix_(free, free)], M[np.ix_(free, free)]


def _direction_modes(K, M, offset: int, n: int) -> np.ndarray:
    """The first n modes of one direction alone (v: offset 0, w: offset 2), on all DOFs."""
    idx = np.array([i for i in range(K.shape[0]) if (i % 4) in (offset, offset + 1)])
    _, V = eigh(K[np.ix_(idx, idx)], M[np.ix_(idx, idx)])
    P = np.zeros((K.shape[0], n))
    P[idx] = V[:, :n]
    return P


def _frequencies(K, M, P=None):
    """(first in-plane, first out-of-plane) natural frequency [Hz] of K, M (in the basis P)."""
    if P is not None:
        Kr, Mr = P.T @ K @ P, P.T @ M @ P
    else:
        Kr, Mr = K, M
    w2, V = eigh(Kr, Mr)
    U = V if P is None else P @ V
    out = {}
    for k in range(len(w2)):
        ev, ew = np.sum(U[0::4, k] ** 2), np.sum(U[2::4, k] ** 2)
        key = "in" if ev > ew else "out"
        out.setdefault(key, float(np.sqrt(max(w2[k], 0.0)) / (2 * np.pi)))
    return out


def _line_load(M_unit, direction: str, shape=None) -> np.ndarray:
    """Consistent nodal loads of a line load along v ('in') or w ('out'): 1 N/m, or shape(x) N/m
    at the FE's nodes (x from the root)."""
    a = np.zeros(M_unit.shape[0])
    n = M_unit.shape[0] // 4
    a[(0 if direction == "in" else 2)::4] = 1.0 if shape is None else shape(n)
    return M_unit @ a


def _tip_in_plane(K, f, P=None) -> float:
    u = np.linalg.solve(K, f) if P is None else P @ np.linalg.solve(P.T @ K @ P, P.T @ f)
    return float(u[-4])


def main(argv=None):
    from turbine import load_turbine
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--rpm", type=float, default=PAPER_ROTOR_SPEED_RPM)
    a.add_argument("--turbine", default=None)
    args = a.parse_args(argv)
    tb = load_turbine(args.turbine)
    K0, M0 = _fe(tb, 0.0)
    Kr, Mr = _fe(tb, args.rpm * RPM_TO_RAD_S)
    d = tb.deck.blades[0]
    K1, M1 = _assemble(d.span_fraction * tb.blade_length_m, np.ones_like(d.mass_per_length), d.edge_stiffness,
                       d.flap_stiffness, d.structural_twist_rad, N_EL, 0.0, 0.0)
    M1 = M1[4:, 4:]                                     # unit mass: consistent nodal line loads
    f_out, f_in = _line_load(M1, "out"), _line_load(M1, "in")
    # the test loads differ from the ones the static shapes are made with: downwind growing
    # linearly to the tip (as thrust roughly does), in plane as the blade's own weight
    x_nodes = np.linspace(0, tb.blade_length_m, N_EL + 1)[1:]
    mu_nodes = np.interp(x_nodes, d.span_fraction * tb.blade_length_m, d.mass_per_length)
    t_out = _line_load(M1, "out", lambda n: x_nodes / x_nodes[-1])
    t_in = _line_load(M1, "in", lambda n: mu_nodes / mu_nodes.mean())
    ref_f = _frequencies(Kr, Mr)
    ref_c, ref_d = _tip_in_plane(K0, t_out), _tip_in_plane(K0, t_in)
    one = np.hstack([_direction_modes(K0, M0, 0, 1), _direction_modes(K0, M0, 2, 1)])
    two = np.hstack([_direction_modes(K0, M0, 0, 2), _direction_modes(K0, M0, 2, 2)])
    static = np.linalg.solve(K0, f_out)[:, None]
    static_in = np.linalg.solve(K0, f_in)[:, None]
    _, Vc = eigh(K0, M0)
    bases = {"one shape per direction": one, "two per direction": two,
             "one per direction + static shape": np.hstack([one, static / np.linalg.norm(static)]),
             "first two coupled modes": Vc[:, :2],
             "two coupled modes + both static shapes": np.hstack([Vc[:, :2], static / np.linalg.norm(static),
                                                                  static_in / np.linalg.norm(static_in)]),
             "first three coupled modes": Vc[:, :3], "first four coupled modes": Vc[:, :4]}
    print(f"FE at {args.rpm:g} rpm: in-plane {ref_f['in']:.4f} Hz, out-of-plane {ref_f['out']:.4f} Hz; in-plane tip "
          f"under the downwind test load {ref_c:.4e} m, under the in-plane one {ref_d:.4e} m")
    print("| basis | DOFs | rotating in-plane | rotating out-of-plane | coupled in-plane tip | direct in-plane tip |")
    print("|---|---|---|---|---|---|")
    for name, P in bases.items():
        fr = _frequencies(Kr, Mr, P)
        c, dd = _tip_in_plane(K0, t_out, P), _tip_in_plane(K0, t_in, P)
        print(f"| {name} | {P.shape[1]} | {100 * (fr['in'] / ref_f['in'] - 1):+.2f} % | "
              f"{100 * (fr['out'] / ref_f['out'] - 1):+.2f} % | {100 * (c / ref_c - 1):+.1f} % | "
              f"{100 * (dd / ref_d - 1):+.2f} % |")


if __name__ == "__main__":
    main()
