"""What the reduced model's integrator needs to run the LQG loop (reduced_model/held_control.py):
the gain's collocated part (each actuator's own stroke and rate, which its damper measures,
applied in the implicit step), the filter sampled at the run's step, the signals' maps, the
noise less the reference's signals, and the table of the command's learned periodic mean."""
from __future__ import annotations

import numpy as np

from turbine.case import Case
from turbine.sensors import (PERIODIC_MEAN_FORGETTING, azimuth_bins, azimuth_position, collocated_split,
                             sensor_matrices, sensor_noise)

__all__ = ["estimator_arguments"]


def estimator_arguments(case: Case, t: np.ndarray):
    """(G_col, the integrator's estimator tuple, u0 = G_col x_ref(t)) of the case's LQG loop.

    The signals enter the filter only through its gain M: M y_k = Mx x_k - Mp x_{k-1} + m_off[k]
    with Mx = M (Sx + Sv / h), Mp = M Sv / h and m_off = M (noise - y_ref) (turbine/sensors.py's
    reference signals, x_ref taken once on the run's grid and one step before it); only the
    columns of [Mx, -Mp] the sensors read are kept (their indices in [x; x_prev], as floats)."""
    fb = case.controller
    h = case.dt_s
    G_col, G_est = collocated_split(fb.gain)
    de = fb.estimator.discrete(h)
    Sx, Sv = sensor_matrices(case)
    Mx, Mp = de.M @ (Sx + Sv / h), de.M @ Sv / h
    x_ref = fb.reference_at(np.concatenate([[t[0] - h], t]))
    m_off = -(x_ref[1:] @ Mx.T - x_ref[:-1] @ Mp.T)
    if fb.estimator.noise_std is not None:
        m_off += sensor_noise(fb.estimator.noise_std, t.size, fb.estimator.noise_seed) @ de.M.T
    W = np.hstack([Mx, -Mp])
    cols = np.flatnonzero(np.any(W != 0.0, axis=0))
    n = azimuth_bins(case, h)
    position = azimuth_position(case, t, n)
    est = tuple(np.ascontiguousarray(a, dtype=float) for a in (
        de.Ao, de.Bo, W[:, cols], cols[None, :], G_est, m_off, np.zeros((n + 1, 4)), position[None, :],
        np.array([[PERIODIC_MEAN_FORGETTING]])))
    return G_col, est, np.ascontiguousarray(x_ref[1:] @ G_col.T)
