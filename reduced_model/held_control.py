"""The parts of the reduced model's control that are held over a step from the step's start
(sample and hold, as a digital controller): a periodic gain's departure from its mean, and the
LQG loop's estimator (turbine/kalman.py) with its feedback. Compiled with numba for the
integrator (reduced_model/integrator.py)."""
from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["held_periodic_force", "estimator_force", "no_estimator"]

_N = 12
_FAST = {"contract", "reassoc", "arcp", "nsz"}


@nb.njit(cache=True, fastmath=_FAST)
def held_periodic_force(dG, idx, q, v, out):
    """out = dG[idx] [q; v]: the periodic part of the feedback from the step's start state."""
    for k in range(4):
        out[k] = np.dot(dG[idx, k, :_N], q) + np.dot(dG[idx, k, _N:], v)


@nb.njit(cache=True, fastmath=_FAST)
def estimator_force(est, k, q, v, x_prev, xhat, y, xn, out):
    """One sample of the current estimator at step k and the force it holds until the next.

    est = (Ao, Bo, M, Sx, Sv, G_est, y_off): the signals y = Sx x + Sv (x - x_prev) + y_off[k]
    with x = [q; v] (Sv: the rates and accelerometers over the sample time; y_off: the noise
    less the reference's signals; x_prev is then set to x), x^ <- Ao x^ + Bo u + M y with u = -out the force
    held over the step just ended (the collocated loop is in the filter's plant), then out =
    G_est x^ (the command is u0 - out - G_col x)."""
    Ao, Bo, M, Sx, Sv, G_est, y_off = est
    ny = y.size
    for r in range(ny):
        s = y_off[k, r]
        for j in range(_N):
            s += (Sx[r, j] * q[j] + Sx[r, _N + j] * v[j] + Sv[r, j] * (q[j] - x_prev[j])
                  + Sv[r, _N + j] * (v[j] - x_prev[_N + j]))
        y[r] = s
    x_prev[:_N] = q
    x_prev[_N:] = v
    for i in range(2 * _N):
        s = 0.0
        for j in range(2 * _N):
            s += Ao[i, j] * xhat[j]
        for j in range(4):
            s -= Bo[i, j] * out[j]
        for r in range(ny):
            s += M[i, r] * y[r]
        xn[i] = s
    xhat[:] = xn
    for k4 in range(4):
        s = 0.0
        for j in range(2 * _N):
            s += G_est[k4, j] * xhat[j]
        out[k4] = s


def no_estimator():
    """The integrator's estimator argument for a run without one."""
    z = np.zeros((0, 0))
    return (z, z, z, z, z, z, z)
