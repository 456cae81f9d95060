"""What the reduced model's integrator needs to run the LQG loop (reduced_model/held_control.py):
the gain's collocated part (each actuator's own stroke and rate, which its damper measures,
applied in the implicit step), the filter sampled at the run's step, the signals' maps, the
noise less the reference's signals, and the table of the command's learned periodic mean."""
from __future__ import annotations

import numpy as np

from turbine.case import Case
from turbine.sensors import (azimuth_bins, azimuth_position, collocated_split,
                             periodic_mean_forgetting, sensor_matrices, sensor_noise, signals_of)

__all__ = ["estimator_arguments"]


def estimator_arguments(case: Case, t: np.ndarray):
    """(G_col, the integrator's estimator tuple, u0 = G_col x_ref(t)) of the case's LQG loop.

    The signals y_k = Y [x_k; x_{k-1}] + y_off[k] with Y = [Sx + Sv / h, -Sv / h] (its nonzero
    entries) and y_off = noise - y_ref (turbine/sensors.py's reference signals, x_ref taken
    once on the run's grid and one step before it)."""
    fb = case.controller
    h = case.dt_s
    G_col, G_est = collocated_split(fb.gain)
    de = fb.estimator.discrete(h)
    Sx, Sv = sensor_matrices(case)
    Y = np.hstack([Sx + Sv / h, -Sv / h])
    rows, cols = np.nonzero(Y)
    x_ref = fb.reference_at(np.concatenate([[t[0] - h], t]))
    y_off, part = np.empty((t.size, Y.shape[0])), np.empty((t.size, Y.shape[0]))
    signals_of(Sx, Sv, x_ref[1:], x_ref[:-1], h, out=y_off, work=part)      # the reference's signals
    np.negative(y_off, out=y_off)
    if fb.estimator.noise_std is not None:
        y_off += sensor_noise(fb.estimator.noise_std, fb.estimator.noise_seed, part)
    n = azimuth_bins(case, h)
    position = azimuth_position(case, t, n)
    est = tuple(np.ascontiguousarray(a, dtype=float) for a in (
        de.Ao, de.Bo, de.M, np.column_stack([rows, cols, Y[rows, cols]]), G_est, y_off, np.zeros((n + 1, 4)),
        position[None, :], np.array([[periodic_mean_forgetting(case)]]), np.zeros((1, Y.shape[0] + 4))))
    return G_col, est, x_ref[1:] @ G_col.T
