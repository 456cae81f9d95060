"""Two-way aerodynamics on the multibody model: the section derivatives of turbine/aero_coupling.py
as a damping matrix on the blade nodes, set on the load carrier before every step.

The distributed load is linear between the AeroDyn stations and the section velocity at a station
is interpolated from its element's nodes, so the consistent nodal damping is
A_ab = W diag(dp_a/dv_b) N (W: assembly.load_weights, N: station-from-node interpolation),
per blade in the hub-frame directions e_out = X (downwind) and e_in (direction of rotation).
The velocity that enters the inflow is relative to the rigidly rotating rotor: v_in = e_in . v
- Omega r, so the rigid part -A_{.,in} Omega r goes into the force vector and -A (in global
coordinates) into the damping matrix (implicit: Exudyn includes it in its Jacobian).
"""
from __future__ import annotations

import numpy as np

import exudyn as exu

__all__ = ["NodalAeroDamping", "interpolation_matrix"]


def interpolation_matrix(x_nodes: np.ndarray, x_stations: np.ndarray) -> np.ndarray:
    """N (n_station, n_node): v(x_s) = sum_j N[s, j] v_j, linear between the nodes."""
    eye = np.eye(x_nodes.size)
    return np.array([np.interp(x_stations, x_nodes, eye[j]) for j in range(x_nodes.size)]).T


class NodalAeroDamping:
    """Builds, per step, the load carrier's damping matrix and the rigid-rotation force."""

    def __init__(self, table, x_nodes: np.ndarray, r_nodes: np.ndarray, weights: np.ndarray,
                 load_coord: np.ndarray, n_load: int):
        self.table = table
        W = weights                                            # (nn, ns)
        N = interpolation_matrix(x_nodes, table.span_m)        # (ns, nn)
        self.n_load = n_load
        pat = (np.abs(W) > 0).astype(float) @ (np.abs(N) > 0).astype(float) > 0
        k_idx, j_idx = np.nonzero(pat)
        # A_ab[k, j] = sum_s P[p, s] d_ab[s] on the pattern p = (k, j)
        self.P = W[k_idx, :] * N[:, j_idx].T                   # (npat, ns)
        self.W = W
        self.r_st = N @ r_nodes                                # station radius [m]
        lc = load_coord                                        # (3, nn, 3)
        rows = np.broadcast_to(lc[:, k_idx, :][:, :, :, None], (3, k_idx.size, 3, 3))
        cols = np.broadcast_to(lc[:, j_idx, :][:, :, None, :], (3, k_idx.size, 3, 3))
        self.trip = np.zeros((rows.size, 3))
        self.trip[:, 0] = rows.ravel()
        self.trip[:, 1] = cols.ravel()
        self.vals = np.zeros((3, k_idx.size, 3, 3))
        self.lc = lc
        self.matrix = exu.MatrixContainer()

    def update(self, wind: np.ndarray, psi: float, omega: float, force: np.ndarray) -> exu.MatrixContainer:
        """wind (3, ns) [m/s] at the stations, blade 1's azimuth psi [rad], rotor speed omega
        [rad/s]; adds the rigid-rotation force to force (the carrier's vector) and returns the
        damping matrix."""
        d = self.table.at(wind)                                 # (3, ns, 4): Nout, Nin, Tout, Tin
        ns = d.shape[1]
        Nout, Nin, Tout, Tin = (self.P @ d.transpose(1, 0, 2).reshape(ns, 12)).reshape(-1, 3, 4).transpose(2, 1, 0)
        ps = psi + 2 * np.pi * np.arange(3) / 3
        c, s = np.cos(ps)[:, None], np.sin(ps)[:, None]
        v = self.vals
        v[:, :, 0, 0], v[:, :, 0, 1], v[:, :, 0, 2] = -Nout, -c * Nin, s * Nin
        v[:, :, 1, 0], v[:, :, 1, 1], v[:, :, 1, 2] = -c * Tout, -c * c * Tin, c * s * Tin
        v[:, :, 2, 0], v[:, :, 2, 1], v[:, :, 2, 2] = s * Tout, s * c * Tin, -s * s * Tin
        # the rigid rotation's in-plane velocity omega r is not a section velocity
        fN = -omega * (d[:, :, 1] * self.r_st) @ self.W.T       # (3, nn)
        fT = -omega * (d[:, :, 3] * self.r_st) @ self.W.T
        lc = self.lc
        force[lc[:, :, 0]] += fN
        force[lc[:, :, 1]] += c * fT
        force[lc[:, :, 2]] -= s * fT
        self.trip[:, 2] = v.ravel()
        self.matrix.SetWithSparseMatrixCSR(self.n_load, self.n_load, self.trip, useDenseMatrix=False)
        return self.matrix
