"""The blade's signals (turbine/sensors.py) read on the multibody state: the beams' own nodes,
not the reduced model's coordinates, so the LQG loop's estimator sees what the beam does.

Per blade, with the hub at p_h, the blade frame e_i (span), e_j (in-plane) at its azimuth and
X out of plane: the stroke d (observe.py); the host node at x0 relative to the hub, its in-plane
velocity (V - v_h).e_j - psi' (P - p_h).e_i and out-of-plane velocity (V - v_h).X, whose change
over the sample is the accelerometer's reading; the root's curvature from the first two nodes
off the clamped root, w = c2 x^2 + c3 x^3 through them (w(0) = w'(0) = 0), kappa = 2 c2, times
the root section's bending stiffness as in turbine/sensors.py. Rates and accelerations are
changes over the controller's sample h, as turbine/kalman.py models them."""
from __future__ import annotations

import numpy as np

from turbine.case import Case
from turbine.sensors import SENSOR_NAMES

from .observe import Observer

__all__ = ["BladeSignals"]


class BladeSignals:
    def __init__(self, case: Case, obs: Observer, x_nodes_m: np.ndarray):
        sec = case.turbine.sections
        self.ei = [float(np.interp(0.0, sec.x_m, e)) for e in (sec.ei_in, sec.ei_out, sec.ei_inout)]
        x1, x2 = float(x_nodes_m[1] - x_nodes_m[0]), float(x_nodes_m[2] - x_nodes_m[0])
        # kappa(0) = 2 c2 with [x1^2 x1^3; x2^2 x2^3] c = w: the first row of the inverse, times 2
        self.curv = 2.0 * np.linalg.inv(np.array([[x1**2, x1**3], [x2**2, x2**3]]))[0]
        self.obs = obs
        self.k0 = obs.k0
        self.prev = None
        self.y = np.zeros(len(SENSOR_NAMES))

    def read(self, qv, vv, x, psi, psi_dot, h: float) -> np.ndarray:
        """y (n_sensor,) at this state; x, psi, psi_dot from Observer.state of the same qv, vv
        (its blade positions are reused). The first call has no previous sample: zero change."""
        ei, ej = self.obs.frames(psi)
        P, V = self.obs.pv
        hc = self.obs.h
        ph, vh = qv[hc[:3]], vv[hc[:3]]
        r = P[:, self.k0] - ph
        v = V[:, self.k0] - vh
        v_in = np.einsum("ij,ij->i", v, ej) - psi_dot * np.einsum("ij,ij->i", r, ei)
        now = np.concatenate([x[[1, 3, 5]], v_in, v[:, 0], [x[7]], vh[1:2], vh[0:1]])
        prev = now if self.prev is None else self.prev
        self.prev = now
        rate = (now - prev) / h
        w = P[:, 1:3] - P[:, :1]                                     # (3, 2, 3) the two nodes off the root
        k_in = np.einsum("bkj,bj->bk", w, ej) @ self.curv
        k_out = w[:, :, 0] @ self.curv
        y = self.y
        for i in range(3):
            r0 = 6 * i
            y[r0], y[r0 + 1], y[r0 + 2], y[r0 + 3] = x[1 + 2 * i], rate[i], rate[3 + i], rate[6 + i]
            y[r0 + 4] = self.ei[0] * k_in[i] + self.ei[2] * k_out[i]
            y[r0 + 5] = self.ei[1] * k_out[i] + self.ei[2] * k_in[i]
        y[18], y[19], y[20], y[21] = x[7], rate[9], rate[10], rate[11]
        return y.copy()
