"""The parts of the reduced model's control that are held over a step from the step's start
(sample and hold, as a digital controller): a periodic gain's departure from its mean, and the
LQG loop's estimator (turbine/kalman.py) with its feedback. Compiled with numba for the
integrator (reduced_model/integrator.py). numba's on-disk cache of the integrator does not see
edits here or in turbine/sensors.py: after changing them, delete
reduced_model/__pycache__/integrator.*.nb[ci]."""
from __future__ import annotations

import numba as nb
import numpy as np

from turbine.sensors import deviation_from_periodic_mean

__all__ = ["held_periodic_force", "estimator_force", "no_estimator"]

_N = 12
_FAST = {"contract", "reassoc", "arcp", "nsz"}


@nb.njit(cache=True, fastmath=_FAST)
def held_periodic_force(dG, idx, q, v, out):
    """out = dG[idx] [q; v]: the periodic part of the feedback from the step's start state."""
    for k in range(4):
        out[k] = np.dot(dG[idx, k, :_N], q) + np.dot(dG[idx, k, _N:], v)


@nb.njit(cache=True, fastmath=_FAST, inline="always")
def estimator_force(est, k, q, v, x_prev, xhat, xn, out):
    """One sample of the current estimator at step k and the force it holds until the next.

    est = (Ao, Bo, M, Y, G_est, y_off, mean, position, forgetting, work) (reduced_model/
    signals.py): the signals y_k = Y z + y_off[k], z = [q; v; x_prev] (Y's nonzero entries as
    rows of (index in y, index in z, value); y_off the noise less the reference's signals); the
    update x^ <- Ao x^ + Bo u + M y_k with u = -out the force held over the step just ended
    (the collocated loop is in the filter's plant); then out = G_est x^ less its learned
    periodic mean at position[0, k] (turbine/sensors.py, which updates it; the command is
    u0 - out - G_col x) and x_prev = x. Inlined: a call with ten arrays costs as much again."""
    Ao, Bo, M, Y, G_est, y_off, mean, position, forgetting, work = est
    ny = y_off.shape[1]
    y, u = work[0, :ny], work[0, ny:ny + 4]       # scratch: no allocation per step
    for r in range(ny):
        y[r] = y_off[k, r]
    for e in range(Y.shape[0]):
        j = int(Y[e, 1])
        y[int(Y[e, 0])] += Y[e, 2] * (q[j] if j < _N else (v[j - _N] if j < 2 * _N else x_prev[j - 2 * _N]))
    for i in range(2 * _N):
        s = 0.0
        for j in range(2 * _N):
            s += Ao[i, j] * xhat[j]
        for r in range(ny):
            s += M[i, r] * y[r]
        for j in range(4):
            s -= Bo[i, j] * out[j]
        xn[i] = s
    xhat[:] = xn
    for k4 in range(4):
        s = 0.0
        for j in range(2 * _N):
            s += G_est[k4, j] * xhat[j]
        u[k4] = s
    deviation_from_periodic_mean(mean, position[0, k], u, forgetting[0, 0], out)
    x_prev[:_N] = q
    x_prev[_N:] = v


def no_estimator():
    """The integrator's estimator argument for a run without one."""
    z = np.zeros((0, 0))
    return (z,) * 10
