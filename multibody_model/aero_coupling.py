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
        self.W = weights                                       # (nn, ns)
        self.N = interpolation_matrix(x_nodes, table.span_m)   # (ns, nn)
        self.r = r_nodes
        self.n_load = n_load
        pat = (np.abs(self.W) > 0).astype(float) @ (np.abs(self.N) > 0).astype(float) > 0
        self.k_idx, self.j_idx = np.nonzero(pat)
        lc = load_coord                                        # (3, nn, 3)
        rows = lc[:, self.k_idx, :][:, :, :, None]             # (3, npat, 3, 1)
        cols = lc[:, self.j_idx, :][:, :, None, :]             # (3, npat, 1, 3)
        self.rows = np.broadcast_to(rows, (3, self.k_idx.size, 3, 3)).ravel().astype(float)
        self.cols = np.broadcast_to(cols, (3, self.k_idx.size, 3, 3)).ravel().astype(float)
        self.lc = lc
        self.matrix = exu.MatrixContainer()

    def empty(self) -> exu.MatrixContainer:
        m = exu.MatrixContainer()
        m.Initialize(self.n_load, self.n_load, False)
        return m

    def update(self, wind: np.ndarray, psi: float, omega: float, force: np.ndarray) -> exu.MatrixContainer:
        """wind (3, ns) [m/s] at the stations, blade 1's azimuth psi [rad], rotor speed omega
        [rad/s]; adds the rigid-rotation force to force (the carrier's vector) and returns the
        damping matrix."""
        d = self.table.at(wind)                                 # (3, ns, 4): Nout, Nin, Tout, Tin
        A = np.matmul(self.W[None, None] * d.transpose(0, 2, 1)[:, :, None, :], self.N)   # (3, 4, nn, nn)
        vals = np.empty((3, self.k_idx.size, 3, 3))
        for i in range(3):
            ps = psi + 2 * np.pi * i / 3
            c, s = np.cos(ps), np.sin(ps)
            Ak = A[i][:, self.k_idx, self.j_idx]                # (4, npat)
            Nout, Nin, Tout, Tin = Ak
            out_row = np.stack([Nout, c * Nin, -s * Nin], axis=-1)     # force along X per velocity (x, y, z)
            in_row = np.stack([Tout, c * Tin, -s * Tin], axis=-1)      # force along e_in per velocity
            vals[i, :, 0, :] = -out_row
            vals[i, :, 1, :] = -c * in_row
            vals[i, :, 2, :] = s * in_row
            vr = omega * self.r
            fN, fT = -A[i, 1] @ vr, -A[i, 3] @ vr
            lc = self.lc[i]
            force[lc[:, 0]] += fN
            force[lc[:, 1]] += c * fT
            force[lc[:, 2]] -= s * fT
        trip = np.column_stack((self.rows, self.cols, vals.ravel()))
        self.matrix.SetWithSparseMatrixCSR(self.n_load, self.n_load, trip, useDenseMatrix=False)
        return self.matrix
