"""The step driver of a multibody run (multibody_model/model.py simulate): before every solver
step it sets the loads, the controller forces through the dampers' springs and dashpots, the end
stops, the cable calibration and the pre-roll dashpots; after it, it records the state.
"""
from __future__ import annotations

import math
import sys

import numpy as np

from turbine.case import Case
from turbine.constants import RPM_TO_RAD_S
from turbine.errors import ModelInputError, interrupt_signal
from turbine.result import DOF_NAMES
from turbine.sensors import (azimuth_bins, azimuth_position, deviation_from_periodic_mean, periodic_mean_forgetting,
                             sensor_matrices, signals_of)

from .aero_coupling import NodalAeroDamping
from .options import MultibodyOptions
from .observe import Observer
from .sensors import BladeSignals
from .system import Assembly

__all__ = ["StepDriver", "MAX_DISPLACEMENT_M", "CALIBRATION_FREE_S"]

CALIBRATION_FREE_S = 1.0
"""The cable reference lengths stop moving this long before t = 0 [s]."""

MAX_DISPLACEMENT_M = 200.0
"""A displacement above this (three blade lengths) is divergence, not a response."""


class StepDriver:
    """Sets loads, controller forces, end stops and cable calibration before every step and
    records the state after it."""

    def __init__(self, case: Case, asm: Assembly, options: MultibodyOptions, t_pre: float):
        self.case, self.asm, self.opt = case, asm, options
        self.obs = Observer(asm)
        sec = asm.sections
        m_el = sec.mass * np.diff(sec.x_nodes_m)
        node_mass = np.concatenate((m_el, [0.0])) * 0.5 + np.concatenate(([0.0], m_el)) * 0.5
        tb = case.turbine.blade
        self.obs.set_modal_filter(sec.x_nodes_m, node_mass, tb.phi_in, tb.phi_out)
        self.t_pre = t_pre
        self.omega = case.rpm * RPM_TO_RAD_S
        self.dt = case.dt_s
        self.m = options.step_multiple
        self.h = self.dt * self.m          # the solver's step [s]; states recorded every m samples
        self.n = case.n_steps
        n_t = self.n + 1
        self.dev = case.devices
        self.has_d = case.devices.has_dampers
        self.q = np.full((n_t, 12), np.nan)
        self.qd = np.full((n_t, 12), np.nan)
        self.u = np.zeros((n_t, 4))
        self.tension = np.zeros((n_t, 3))
        self.cable_force = np.zeros((n_t, 3))
        self.fail_t = None
        self.fail_msg = ""
        self.stop_hits = np.zeros(4, dtype=int)
        self.stop_first_s = None
        self.progress = options.progress
        self._last_pct = -1
        self.sd = asm.mbs.systemData
        self.raw_bound = MAX_DISPLACEMENT_M + 2.0 * case.turbine.deck.tip_radius_m
        # loads: nodal forces per blade node (n_t, 3, n_nodes), out of plane and in plane
        self.FN = self.FT = None
        if case.loads is not None:
            dist = case.loads.distributed
            if dist is None:
                raise ModelInputError("the multibody model needs distributed loads (pN, pT per station); "
                                      "these loads carry only generalized forces")
            t_l = case.loads.time_s
            t = case.time_s
            if t[-1] > t_l[-1] + 1e-9:
                raise ModelInputError(f"loads cover 0..{t_l[-1]:g} s, the run needs 0..{t[-1]:g} s")
            W = asm.load_weights
            pN = np.asarray(dist["pN"])
            pT = np.asarray(dist["pT"])
            if pN.shape[0] == t_l.size and np.allclose(t_l[:t.size], t) if t_l.size >= t.size else False:
                pN, pT = pN[:t.size], pT[:t.size]
            else:
                idx = np.clip(np.searchsorted(t_l, t), 1, t_l.size - 1)
                a = ((t - t_l[idx - 1]) / (t_l[idx] - t_l[idx - 1]))[:, None, None]
                pN = (1 - a) * pN[idx - 1] + a * pN[idx]
                pT = (1 - a) * pT[idx - 1] + a * pT[idx]
            self.FN = np.einsum("tbs,ks->tbk", pN, W)
            self.FT = np.einsum("tbs,ks->tbk", pT, W)
        self.force = np.zeros(asm.n_load)
        self.aero = None
        if case.aero == "two-way":
            self.wind = case.loads.wind_on_grid(case.time_s)
            self.aero = NodalAeroDamping(case.loads.derivatives, sec.x_nodes_m, case.turbine.hub_radius_m + sec.x_nodes_m,
                                         asm.load_weights, asm.load_coord, asm.n_load)
        # controller: the collocated terms (own stroke and stroke rate) act through the damper's
        # spring and dashpot (implicit); the rest is applied each step (zero-order hold)
        self.G = None
        self.est = None
        if case.controller is not None:
            G = np.asarray(case.controller.gain, dtype=float)
            self.G = G
            self.u_off = np.asarray(case.controller.offset, dtype=float)
            self.controller = case.controller       # a periodic reference: the offset follows the orbit
            col = np.array([1, 3, 5, 7])
            self.g_col_x = G[np.arange(4), col].copy()
            self.g_col_v = G[np.arange(4), 12 + col].copy()
            self.G_exp = G.copy()
            self.G_exp[np.arange(4), col] = 0.0
            self.G_exp[np.arange(4), 12 + col] = 0.0
            self.u_lim = np.array([*(b.force_limit_n for b in case.devices.blade), case.devices.nacelle.force_limit_n])
            self.est = None
            if case.controller.estimator is not None:
                self._init_estimator(case, sec.x_nodes_m)
            if np.any(np.isfinite(self.u_lim)):
                # saturation needs the whole force known at the start of the step
                if self.est is not None:
                    raise ModelInputError("the multibody LQG loop applies its collocated gain implicitly: "
                                          "it has no actuator force limit (--force-limit inf)")
                self.g_col_x[:] = 0.0
                self.g_col_v[:] = 0.0
                self.G_exp = G.copy()
        if self.has_d:
            self.k_pass = asm.damper_k.copy()
            self.c_pass = asm.damper_c.copy()
            self.lim = np.array([*(b.stroke_limit_m for b in case.devices.blade), case.devices.nacelle.stroke_limit_m])
            k_col = self.k_pass + (self.g_col_x if self.G is not None else 0.0)
            if np.any(k_col <= 0):
                raise ModelInputError("the feedback gain on a damper's own stroke makes its effective spring "
                                      "negative; the multibody model cannot apply it implicitly")
            self.k_state = np.full(4, np.nan)
            self.c_state = np.full(4, np.nan)
            self.off_state = np.full(4, np.nan)
            self.in_stop = np.zeros(4, dtype=int)
        self.t_cab = np.array([b.cable_tension_n for b in case.devices.blade]) if self.has_d else np.zeros(3)
        self.cable_len_ref = None
        if asm.cables and options.cable == "steel":
            self.cable_len_ref = np.array([asm.mbs.GetObjectParameter(c, "referenceLength") for c in asm.cables])
            self.cable_len_ref0 = self.cable_len_ref.copy()
            # the cable pulls against the outer blade's axial compliance C = sum le / EA (x0 to tip):
            # shortening it by dl raises the tension by k_eff dl, k_eff = k_c / (1 + k_c C)
            sec = asm.sections
            k0 = asm.damper_node_index
            compliance = float(np.sum(np.diff(sec.x_nodes_m)[k0:] / sec.ea[k0:]))
            self.cable_k_eff = asm.cable_stiffness_n_m / (1.0 + asm.cable_stiffness_n_m * compliance)
        self.u_explicit = np.zeros(4)
        self.t_init_tension = None
        self.pulse = None
        self._pulse_on = False
        self.frame_every = self.m * max(1, int(round(0.1 / self.dt / self.m)))       # about 10 frames per second
        n_f = self.n // self.frame_every + 1
        self.frames_t = np.full(n_f, np.nan)
        self.frames_blades = np.zeros((n_f, 3, asm.blade_coord.shape[1], 3))
        self.frames_dampers = np.zeros((n_f, 3, 3))
        self._pre_f = 1.0

    def _init_estimator(self, case: Case, x_nodes_m):
        """The LQG loop: the beams' own signals (sensors.py) into the steady Kalman filter sampled
        at the solver's step; the collocated gain stays implicit, the rest acts on the estimate."""
        est = case.controller.estimator
        self.est = est.discrete(self.h)
        self.signals = BladeSignals(case, self.obs, x_nodes_m)
        self.xhat = np.zeros(24)
        self.u_est = np.zeros(4)
        self.noise_std = np.zeros(est.n_sensors) if est.noise_std is None else np.asarray(est.noise_std)
        self.rng = np.random.default_rng(est.noise_seed)
        self.y = None
        self.Sx, self.Sv = sensor_matrices(case)
        self.u_mean = np.zeros((azimuth_bins(case, self.h) + 1, 4))

    def _estimate(self, x_ref):
        """One sample of the filter on the last signals, less the reference's (x_ref now and a
        sample before, turbine.sensors.signals_of); returns the held force -G_est x^
        less its learned periodic mean (turbine/sensors.py)."""
        x_prev = self.controller.reference_at(self.t_now - self.h)[0]
        y = self.y - signals_of(self.Sx, self.Sv, x_ref, x_prev, self.h) \
            + self.rng.standard_normal(self.noise_std.size) * self.noise_std
        de = self.est
        self.xhat = de.Ao @ self.xhat + de.Bo @ self.u_est + de.M @ y
        position = float(azimuth_position(self.case, self.t_now, self.u_mean.shape[0] - 1))
        deviation_from_periodic_mean(self.u_mean, position, -self.G_exp @ self.xhat,
                                     periodic_mean_forgetting(self.case, self.t_now), self.u_est)
        return self.u_est

    # ---- forces ---------------------------------------------------------------------------
    def set_loads(self, k_step: int, psi: float, omega: float = 0.0):
        """Nodal forces for the coming step (step index k_step, azimuth psi and rotor speed omega
        [rad/s] at its end)."""
        pulse = self.pulse is not None and 0 < k_step * self.dt <= float(self.pulse.get("duration_s", 0.2)) + 1e-12
        if self.FN is None and not pulse and not self._pulse_on and self.aero is None:
            return
        k = min(max(k_step, 0), self.n)
        f = self.force
        f[:] = 0.0
        lc = self.asm.load_coord
        for i in range(3):
            ps = psi + 2 * math.pi * i / 3
            c, s = math.cos(ps), math.sin(ps)
            if self.FN is not None:
                fn, ft = self.FN[k, i], self.FT[k, i]
                f[lc[i, :, 0]] = fn
                f[lc[i, :, 1]] = ft * c
                f[lc[i, :, 2]] = -ft * s
            if pulse:
                a = float(self.pulse.get("pattern", (1.0, 1.0, 1.0))[i])
                f_in, f_out = a * float(self.pulse.get("blade_in", 0.0)), a * float(self.pulse.get("blade_out", 0.0))
                f[lc[i, -1, 0]] += f_out
                f[lc[i, -1, 1]] += f_in * c
                f[lc[i, -1, 2]] -= f_in * s
        self._pulse_on = pulse
        if self.aero is not None:
            D = self.aero.update(self.wind[k], psi, omega, f)
            self.asm.mbs.SetObjectParameter(self.asm.load_object, "dampingMatrix", D)
        self.asm.mbs.SetObjectParameter(self.asm.load_object, "forceVector",
                                        self.asm.carrier_force(f, psi - self.asm.psi_start))

    def _set_dampers(self, x: np.ndarray):
        """Spring, dashpot and offset of each damper for the next step: passive + collocated
        feedback + end stop; the explicit feedback and the stop preload enter as the offset."""
        mbs = self.asm.mbs
        d = x[[1, 3, 5, 7]]
        k = self.k_pass.copy()
        c = self.c_pass.copy()
        f = np.zeros(4)
        if self.G is not None and self.est is not None:
            x_ref = self.controller.reference_at(self.t_now)[0]
            u = (self.G - self.G_exp) @ x_ref + self._estimate(x_ref)
            self.u_explicit = u
            k += self.g_col_x
            c += self.g_col_v
            f += u
        elif self.G is not None:
            u = (self.controller.offsets(self.t_now)[0] if self.controller.orbit is not None else self.u_off) \
                - self.G_exp @ x
            if self.controller.gain_table is not None:     # the periodic part, from the step's start state
                x_ref = self.controller.reference_at(self.t_now)[0]
                u = u - (self.controller.gain_at(self.t_now) - self.G) @ (x - x_ref)
            if np.any(np.isfinite(self.u_lim)):
                u = np.clip(u, -self.u_lim, self.u_lim)
            self.u_explicit = u
            k += self.g_col_x
            c += self.g_col_v
            f += u
        over = np.abs(d) > self.lim
        if np.any(over & (self.in_stop == 0)):
            self.stop_hits += over & (self.in_stop == 0)
            if self.stop_first_s is None:
                self.stop_first_s = self.t_now
        self.in_stop = over.astype(int)
        ks, cs = self.opt.stop_stiffness_n_m, self.opt.stop_damping_n_s_m
        k = k + ks * over
        c = c + cs * over
        f = f + ks * self.lim * np.sign(d) * over
        off = f / k
        for j in range(4):
            if k[j] != self.k_state[j] or c[j] != self.c_state[j] or off[j] != self.off_state[j]:
                if j < 3:
                    obj = self.asm.damper_springs[j]
                    K = np.zeros((6, 6))
                    C = np.zeros((6, 6))
                    K[0, 0], C[0, 0] = k[j], c[j]
                    if k[j] != self.k_state[j]:
                        mbs.SetObjectParameter(obj, "stiffness", K)
                    if c[j] != self.c_state[j]:
                        mbs.SetObjectParameter(obj, "damping", C)
                    mbs.SetObjectParameter(obj, "offset", [off[j], 0, 0, 0, 0, 0])
                else:
                    obj = self.asm.nacelle_damper_spring
                    if k[j] != self.k_state[j]:
                        mbs.SetObjectParameter(obj, "stiffness", float(k[j]))
                    if c[j] != self.c_state[j]:
                        mbs.SetObjectParameter(obj, "damping", float(c[j]))
                    mbs.SetObjectParameter(obj, "offset", float(off[j]))
        self.k_state, self.c_state, self.off_state = k, c, off

    def _calibrate_cables(self, tension: np.ndarray, gain: float):
        """Move each cable's reference length so its tension approaches T_cab."""
        if self.cable_len_ref is None:
            return
        dl = gain * (tension - self.t_cab) / self.cable_k_eff
        self.cable_len_ref = self.cable_len_ref + dl
        for j, c in enumerate(self.asm.cables):
            self.asm.mbs.SetObjectParameter(c, "referenceLength", float(self.cable_len_ref[j]))

    def _preroll_damping(self, t1: float):
        """The pre-roll dashpots: full until 0.6 settle_s before t = 0, released linearly by
        0.2 settle_s before it (slowly, so the release itself excites nothing), then off."""
        a, b_ = -0.6 * self.opt.settle_s, -0.2 * self.opt.settle_s
        f = 1.0 if t1 <= a else (0.0 if t1 >= b_ else (b_ - t1) / (b_ - a))
        if f == self._pre_f:
            return
        self._pre_f = f
        c = f * self.asm.preroll_damping
        mbs = self.asm.mbs
        if self.asm.floating:
            self.asm.set_tip_damping(c)
        for obj in self.asm.preroll_dashpots:
            if f == 0.0:
                mbs.SetObjectParameter(obj, "activeConnector", False)
            else:
                mbs.SetObjectParameter(obj, "damping", np.diag([c, c, c, 0, 0, 0]))
        for obj, c0 in zip(self.asm.preroll_hub_dashpots, self.asm.preroll_hub_damping):
            if f == 0.0:
                mbs.SetObjectParameter(obj, "activeConnector", False)
            else:
                mbs.SetObjectParameter(obj, "damping", f * c0)

    def _ramp(self, t: float):
        """(time since the pre-roll's start, spin-up length) at case time t [s]."""
        return t + self.t_pre, (self.opt.spin_up_s if self.omega > 0 else 0.0)

    def turned(self, t: float) -> float:
        """Rotor angle [rad] turned since the start of the pre-roll, at case time t."""
        tau, tr = self._ramp(t)
        if tau <= 0.0:
            return 0.0
        if tau < tr:
            s = tau / tr
            # integral of the smoothstep speed ramp 3 s^2 - 2 s^3
            return self.omega * tr * (s**3 - 0.5 * s**4)
        return self.omega * (0.5 * tr + tau - tr)

    def speed(self, t: float) -> float:
        """Rotor speed [rad/s] at case time t (the derivative of turned)."""
        tau, tr = self._ramp(t)
        if tau <= 0.0:
            return 0.0
        return self.omega * (3 * (tau / tr) ** 2 - 2 * (tau / tr) ** 3) if tau < tr else self.omega

    # ---- the step hook ------------------------------------------------------------------------
    def pre_step(self, mbs, t_solver: float) -> bool:
        t = t_solver - self.t_pre           # case time at the start of the coming step
        self.t_now = t
        if interrupt_signal() is not None:
            self.fail_t, self.fail_msg = t, f"interrupted by signal {interrupt_signal()} at t = {t:.3f} s"
            return False
        qv = self.sd.GetODE2Coordinates(copy=False)
        vv = self.sd.GetODE2Coordinates_t(copy=False)
        if not (np.all(np.isfinite(qv)) and np.all(np.isfinite(vv))):
            self.fail_t, self.fail_msg = t, f"NaN or Inf in the state at t = {t:.3f} s"
            return False
        x, psi, psi_dot = self.obs.state(qv, vv)
        # the raw translations include the rotor's rigid rotation (up to the rotor diameter)
        raw = np.max(np.abs(self.obs.pv[0] - self.asm.blade_ref))
        if raw > self.raw_bound or np.max(np.abs(x[:12])) > MAX_DISPLACEMENT_M:
            worst = DOF_NAMES[int(np.argmax(np.abs(x[:12])))]
            self.fail_t, self.fail_msg = t, (f"|displacement| above {MAX_DISPLACEMENT_M:g} m (divergence) "
                                             f"at t = {t:.3f} s, DOF {worst}")
            return False
        ffrf_cables = bool(self.asm.floating) and self.cable_len_ref is not None
        tension, fc = self.obs.cables(qv, self.cable_len_ref, self.t_cab, self.opt.cable,
                                      length_offset=self.asm.cable_length_offset(qv) if ffrf_cables else None)
        k_step = int(round(t / self.dt))
        if t > -0.5 * self.dt and k_step <= self.n:
            # record the state at the start of the step = the end of the previous one
            if k_step == 0 and self.cable_len_ref is not None:
                self.t_init_tension = tension.copy()       # measured, after the calibration has settled
            self._record(k_step, x, tension, fc)
            if k_step % self.frame_every == 0:
                self._frame(k_step, qv)
        else:
            if self.cable_len_ref is not None and -self.opt.settle_s < t < -CALIBRATION_FREE_S:
                # relaxed toward T_cab (gain per step, on the compliance-corrected stiffness); it
                # stops CALIBRATION_FREE_S before t = 0 so the tension at t = 0 is a settled state
                self._calibrate_cables(tension, 0.05)
            self._preroll_damping(t + self.h)
        # the rotor angle at the end of the coming step (spin-up before t = 0)
        t1 = t + self.h
        turned = self.turned(t1)
        mbs.SetObjectParameter(self.asm.hub_drive, "offset", -turned)
        if self.asm.floating:
            if ffrf_cables:
                # the linear blade's missing foreshortening at the step's start; its change over the
                # step is in set_floating_terms (linearized, implicit)
                off = self.asm.cable_length_offset(qv)
                for j, c in enumerate(self.asm.cables):
                    mbs.SetObjectParameter(c, "referenceLength", float(self.cable_len_ref[j] - off[j]))
            self.asm.set_floating_terms(qv, self.speed(t1), self.asm.psi_start + turned,
                                        tension if self.has_d and self.asm.cables else None, -turned)
        self.set_loads(int(round(t1 / self.dt)) if t1 > 0 else 0, self.asm.psi_start + turned, self.speed(t1))
        if self.has_d:
            if self.G is not None and self.est is not None:
                self.y = self.signals.read(qv, vv, x, psi, psi_dot, self.h)
            self._set_dampers(self.obs.modal_state(qv, vv, (x, psi, psi_dot))[0] if self.G is not None else x)
        if self.progress and self.n > 0:
            pct = int(100 * max(t, 0.0) / (self.n * self.dt))
            if pct != self._last_pct and pct % 5 == 0:
                self._last_pct = pct
                bar = "#" * (pct // 4)
                print(f"\r  multibody [{bar:<25}] {pct:3d} %  t = {max(t, 0):7.1f} s", end="", file=sys.stderr)
        return True

    def _frame(self, k: int, qv):
        """Positions for the 3D view [m]: blade nodes and damper masses."""
        j = k // self.frame_every
        if j < self.frames_t.size:
            self.frames_t[j] = k * self.dt
            self.frames_blades[j] = self.obs.pv[0]
            if self.asm.damper_coord is not None:
                self.frames_dampers[j] = self.asm.damper_ref + qv[self.asm.damper_coord]

    def _record(self, k: int, x: np.ndarray, tension, fc):
        self.q[k] = x[:12]
        self.qd[k] = x[12:]
        if self.has_d and self.G is not None:
            col = np.array([1, 3, 5, 7])
            self.u[k] = self.u_explicit - self.g_col_x * x[col] - self.g_col_v * x[12 + col]
        self.tension[k] = tension
        self.cable_force[k] = fc

    def fill_between_steps(self):
        """With step_multiple m > 1 the states exist every m samples: cubic Hermite interpolation
        of q from q, q' at the step ends (q' by the Hermite derivative), linear for forces and
        tensions, onto the case's sample times."""
        m = self.m
        if m == 1:
            return
        k_end = self.n
        while k_end > 0 and not np.all(np.isfinite(self.q[k_end])):
            k_end -= m
        h = self.h
        for k0 in range(0, k_end, m):
            k1 = k0 + m
            q0, q1, v0, v1 = self.q[k0], self.q[k1], self.qd[k0], self.qd[k1]
            for j in range(1, m):
                s = j / m
                h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
                d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
                self.q[k0 + j] = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1
                self.qd[k0 + j] = (d00 * q0 + d01 * q1) / h + d10 * v0 + d11 * v1
                for arr in (self.u, self.tension, self.cable_force):
                    arr[k0 + j] = (1 - s) * arr[k0] + s * arr[k1]

    def finish(self):
        """Record the final state (after the last step)."""
        qv = self.sd.GetODE2Coordinates(copy=False)
        vv = self.sd.GetODE2Coordinates_t(copy=False)
        if np.all(np.isfinite(qv)):
            x, _, _ = self.obs.state(qv, vv)      # sets obs.pv for the cables and the frame
            off = self.asm.cable_length_offset(qv) if self.asm.floating and self.cable_len_ref is not None else None
            tension, fc = self.obs.cables(qv, self.cable_len_ref, self.t_cab, self.opt.cable, length_offset=off)
            self._record(self.n, x, tension, fc)
            if self.n % self.frame_every == 0:
                self._frame(self.n, qv)
