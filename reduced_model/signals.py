"""What the reduced model's integrator needs to run the LQG loop (reduced_model/held_control.py):
the gain's collocated part (each actuator's own stroke and rate, which its damper measures,
applied in the implicit step), the filter sampled at the run's step, the signals' maps and
the noise less the reference's signals."""
from __future__ import annotations

import numpy as np

from turbine.case import Case
from turbine.sensors import collocated_split, reference_signals, sensor_matrices, sensor_noise

__all__ = ["estimator_arguments"]


def estimator_arguments(case: Case, t: np.ndarray):
    """(G_col, the integrator's estimator tuple, u0 = G_col x_ref(t)) of the case's LQG loop."""
    fb = case.controller
    G_col, G_est = collocated_split(fb.gain)
    de = fb.estimator.discrete(case.dt_s)
    Sx, Sv = sensor_matrices(case)
    y_off = -reference_signals(case, fb, t, case.dt_s)
    if fb.estimator.noise_std is not None:
        y_off += sensor_noise(fb.estimator.noise_std, t.size, fb.estimator.noise_seed)
    est = tuple(np.ascontiguousarray(a, dtype=float) for a in (de.Ao, de.Bo, de.M, Sx, Sv / case.dt_s, G_est, y_off))
    return G_col, est, np.ascontiguousarray(fb.reference_at(t) @ G_col.T)
