"""A case: everything a model needs for one run. Both models take a Case and return a result."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

from .aero_coupling import check_aero_mode
from .constants import MAX_ROTOR_SPEED_RPM, PAPER_ROTOR_SPEED_RPM
from .devices import DeviceSet
from .errors import ModelInputError, check_range

__all__ = ["GeneralizedLoads", "StateFeedback", "Case", "CABLE_MODEL_NAMES"]

CABLE_MODEL_NAMES = ("paper", "consistent", "consistent_compressed", "consistent_compressed_tilt")
"""How a model without a real cable writes its forces (docs/model.md §5): the paper's Eq. 32-34,
the consistent geometric spring, that with the outer blade's compression, and that with the
moment of the damper's guide turning with the blade."""


@dataclass(frozen=True)
class GeneralizedLoads:
    """External generalized forces [N] on named DOFs at the times time_s [s] (uniform step).

    names use the reduced model's DOF names (q1_in ... qn_out); DOFs not named get none.
    distributed (optional) holds the same loads as forces per unit length for a model that
    applies them along the blade: keys 'pN', 'pT' [N/m] of shape (n_t, 3, n_station),
    'r_m' [m] the station positions from the blade root and 'wind' [m/s] (n_t, 3, n_station)
    the undisturbed wind the stations see. derivatives (a turbine.aero_coupling.
    SectionDerivativeTable) makes two-way coupling possible (Case.aero = 'two-way').
    """
    time_s: np.ndarray
    values: dict
    distributed: dict | None = None
    derivatives: object | None = None

    def wind_on_grid(self, t: np.ndarray) -> np.ndarray:
        """The station winds (n_t, 3, n_station) [m/s] linearly interpolated onto the times t [s]."""
        if self.distributed is None or "wind" not in self.distributed:
            raise ModelInputError("aero = 'two-way' needs loads that carry the station winds (turbine.loads.make_loads)")
        return self.distributed_on_grid("wind", t)

    def distributed_on_grid(self, key: str, t: np.ndarray) -> np.ndarray:
        """distributed[key] (n_t, 3, n_station) linearly interpolated onto the times t [s]."""
        w = np.asarray(self.distributed[key], dtype=float)
        tl = self.time_s
        if w.shape[0] == t.size and tl.size == t.size and np.allclose(tl, t):
            return np.ascontiguousarray(w)
        idx = np.clip(np.searchsorted(tl, t), 1, tl.size - 1)
        a = ((t - tl[idx - 1]) / (tl[idx] - tl[idx - 1]))[:, None, None]
        return np.ascontiguousarray((1 - a) * w[idx - 1] + a * w[idx])

    def __post_init__(self):
        t = np.asarray(self.time_s, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ModelInputError("loads time_s must be a 1-D array of at least 2 times")
        for k, v in self.values.items():
            v = np.asarray(v, dtype=float)
            if v.shape != t.shape:
                raise ModelInputError(f"loads[{k!r}] has shape {v.shape}, expected {t.shape}")
            if not np.all(np.isfinite(v)):
                raise ModelInputError(f"loads[{k!r}] holds NaN or Inf")

    def on_grid(self, t: np.ndarray) -> dict:
        """Linear interpolation of every load onto the times t [s]."""
        if t[-1] > self.time_s[-1] + 1e-9 or t[0] < self.time_s[0] - 1e-9:
            raise ModelInputError(
                f"loads cover {self.time_s[0]:g}..{self.time_s[-1]:g} s, the run needs {t[0]:g}..{t[-1]:g} s")
        return {k: np.interp(t, self.time_s, v) for k, v in self.values.items()}


@dataclass(frozen=True)
class StateFeedback:
    """u = -K(t) ([q; q'] - x_ref(t)) over the 12 reduced DOFs (Eq. 35); forces [N] on ua1,
    ua2, ua3, uan. K is `gain`, or with a gain_table the table's step at t (gain then its mean:
    the models keep the mean implicit and hold the departure over each step from the step's
    start state). x_ref is `reference` (24,), default zero: the static deflection under the mean
    loads, so the actuators do not fight a static deflection an internal force cannot change;
    or the periodic `orbit` (the passive structure's response to gravity and the mean loads).
    With an `estimator` the models feed it their sensors' signals (turbine/sensors.py) and apply
    the gain's collocated terms (each damper's own stroke and rate, themselves measured) to the
    signals and the rest to the estimate of x - x_ref (docs/vibration.md, "Output feedback")."""
    gain: np.ndarray                  # (4, 24)
    design: str = ""                  # how it was designed (for the record)
    reference: np.ndarray | None = None
    orbit: np.ndarray | None = None   # (n, 24) periodic reference over one period from t = 0 (replaces reference)
    orbit_period_s: float = 0.0
    gain_table: np.ndarray | None = None   # (n, 4, 24) a periodic gain over one period from t = 0 (gain: its mean)
    gain_period_s: float = 0.0
    estimator: object | None = None   # a turbine.kalman.Estimator: output feedback (LQG) from the blade's signals

    def __post_init__(self):
        g = np.asarray(self.gain, dtype=float)
        if g.shape != (4, 24):
            raise ModelInputError(f"feedback gain has shape {g.shape}, expected (4, 24)")
        if not np.all(np.isfinite(g)):
            raise ModelInputError("feedback gain holds NaN or Inf")
        if self.reference is not None and np.asarray(self.reference).shape != (24,):
            raise ModelInputError("feedback reference must have shape (24,)")
        if self.orbit is not None:
            o = np.asarray(self.orbit)
            if o.ndim != 2 or o.shape[1] != 24 or o.shape[0] < 2 or not np.all(np.isfinite(o)):
                raise ModelInputError(f"feedback orbit has shape {o.shape}, expected (n >= 2, 24), finite")
            if not self.orbit_period_s > 0:
                raise ModelInputError(f"feedback orbit period = {self.orbit_period_s:g} s must be > 0")
        if self.gain_table is not None:
            gt = np.asarray(self.gain_table)
            if gt.ndim != 3 or gt.shape[1:] != (4, 24) or not np.all(np.isfinite(gt)) or not self.gain_period_s > 0:
                raise ModelInputError(f"periodic gain table has shape {gt.shape} (expected (n, 4, 24), finite) and "
                                      f"period {self.gain_period_s:g} s (> 0)")
        if self.estimator is not None and self.gain_table is not None:
            raise ModelInputError("an estimator (LQG) runs with a constant gain, not a periodic gain table")

    def gain_at(self, t: float) -> np.ndarray:
        """K(t) (4, 24): the table's step at t (periodic), or the constant gain."""
        if self.gain_table is None:
            return np.asarray(self.gain)
        n = len(self.gain_table)
        return np.asarray(self.gain_table)[int(np.floor((t % self.gain_period_s) / self.gain_period_s * n)) % n]

    @property
    def offset(self) -> np.ndarray:
        """u0 = gain @ reference [N] (with an orbit: its value at t = 0)."""
        if self.orbit is not None:
            return self.offsets(np.zeros(1))[0]
        if self.reference is None:
            return np.zeros(4)
        return np.asarray(self.gain) @ np.asarray(self.reference)

    def reference_at(self, t: np.ndarray) -> np.ndarray:
        """x_ref(t) (len(t), 24): the orbit (periodic, linear between its samples), the constant
        reference, or zero."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self.orbit is None:
            ref = np.zeros(24) if self.reference is None else np.asarray(self.reference, dtype=float)
            return np.tile(ref, (t.size, 1))
        o = np.asarray(self.orbit, dtype=float)
        n = o.shape[0]
        tau = np.mod(t, self.orbit_period_s) / self.orbit_period_s * n
        i = np.floor(tau).astype(int) % n
        w = (tau - np.floor(tau))[:, None]
        return (1.0 - w) * o[i] + w * o[(i + 1) % n]

    def offsets(self, t: np.ndarray) -> np.ndarray:
        """u0(t) = gain @ x_ref(t) [N], (len(t), 4), with the (mean) gain."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self.orbit is None:
            return np.tile(self.offset, (t.size, 1))
        return self.reference_at(t) @ np.asarray(self.gain).T


@dataclass(frozen=True)
class Case:
    """One run. SI units; rpm only for the rotor speed."""
    turbine: object
    devices: DeviceSet
    rpm: float = PAPER_ROTOR_SPEED_RPM
    duration_s: float = 600.0
    dt_s: float = 0.01
    loads: GeneralizedLoads | None = None
    controller: StateFeedback | None = None
    cable_model: str = "paper"
    gravity: bool = True
    damper_gravity: bool = True
    azimuth0_rad: float = 0.0
    initial: str = "static"          # 'static': equilibrium under the loads at t = 0; 'rest': zero
    aero: str = "one-way"            # 'two-way': the blade's own velocity enters the inflow (turbine/aero_coupling.py)
    label: str = ""
    meta: dict = field(default_factory=dict)   # wind, seed, ... for the record

    def __post_init__(self):
        check_range("rpm", self.rpm, 0.0, MAX_ROTOR_SPEED_RPM, "rpm")
        check_range("duration", self.duration_s, 0.0, 1e5, "s", lo_open=True)
        check_range("dt", self.dt_s, 0.0, 0.1, "s", lo_open=True)
        n = self.duration_s / self.dt_s
        if abs(n - round(n)) > 1e-6 * max(1.0, n):
            raise ModelInputError(f"duration = {self.duration_s:g} s is not a whole number of dt = {self.dt_s:g} s")
        if self.initial not in ("static", "rest"):
            raise ModelInputError(f"initial = {self.initial!r} is not one of static, rest")
        if self.cable_model not in CABLE_MODEL_NAMES:
            raise ModelInputError(f"cable = {self.cable_model!r} is not one of {', '.join(CABLE_MODEL_NAMES)}")
        check_aero_mode(self.aero)
        if self.aero == "two-way":
            if self.loads is None or self.loads.derivatives is None:
                raise ModelInputError("aero = 'two-way' needs loads with section derivatives (turbine.loads.make_loads)")
            if self.loads.distributed is None or "wind" not in self.loads.distributed:
                raise ModelInputError("aero = 'two-way' needs loads that carry the station winds (turbine.loads.make_loads)")
        if self.controller is not None and not any(getattr(b, "active", False) for b in self.devices.blade):
            raise ModelInputError(f"device = {self.devices.kind!r} has no actuator for the controller")

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.dt_s))

    @property
    def time_s(self) -> np.ndarray:
        return np.arange(self.n_steps + 1) * self.dt_s

    def inputs_hash(self) -> str:
        """A short hash of the inputs that define the run (for the record and for caching)."""
        h = hashlib.sha256()
        h.update(json.dumps(dict(turbine=str(getattr(self.turbine, "deck", None) and self.turbine.deck.path),
                                 shapes=getattr(self.turbine, "mode_shape_source", ""),
                                 devices=repr(self.devices), rpm=self.rpm, T=self.duration_s,
                                 dt=self.dt_s, cable=self.cable_model, g=self.gravity,
                                 dg=self.damper_gravity, psi0=self.azimuth0_rad, init=self.initial,
                                 meta={k: str(v) for k, v in self.meta.items()},
                                 **({"aero": self.aero} if self.aero != "one-way" else {})),
                            sort_keys=True).encode())
        if self.loads is not None:
            for k in sorted(self.loads.values):
                h.update(k.encode())
                h.update(np.ascontiguousarray(self.loads.values[k]).tobytes())
            if self.aero == "two-way":
                # what the two-way coupling adds: the station winds and the section derivatives
                h.update(np.ascontiguousarray(self.loads.distributed["wind"]).tobytes())
                h.update(np.ascontiguousarray(self.loads.derivatives.values).tobytes())
        bd = getattr(self.turbine, "beamdyn", None)
        if bd is not None:
            h.update(str(bd.path).encode())
        if self.controller is not None:
            h.update(np.ascontiguousarray(self.controller.gain).tobytes())
            h.update(np.ascontiguousarray(self.controller.offset).tobytes())
            if self.controller.gain_table is not None:
                h.update(np.ascontiguousarray(self.controller.gain_table).tobytes())
                h.update(repr(self.controller.gain_period_s).encode())
            if self.controller.orbit is not None:
                h.update(np.ascontiguousarray(self.controller.orbit).tobytes())
                h.update(repr(self.controller.orbit_period_s).encode())
        return h.hexdigest()[:16]
