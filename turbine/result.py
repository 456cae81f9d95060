"""The one result type both models return, and the summary statistics the CLI prints."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .vibration import vibration_stats

__all__ = ["SimulationResult", "signal_stats", "package_version", "DOF_NAMES", "UNCONTROLLED_DOF_NAMES",
           "ACTUATOR_NAMES"]

DOF_NAMES = ("q1_in", "d1", "q2_in", "d2", "q3_in", "d3", "qn_in", "dn_in",
             "q1_out", "q2_out", "q3_out", "qn_out")
"""12 DOFs (docs/model.md §2): blade in-plane tip q_i,in and damper d_i (relative, in-plane), nacelle
side-to-side qn_in and its damper dn_in (relative), blade out-of-plane tips, nacelle fore-aft. [m]
Both models report their results under these names."""

UNCONTROLLED_DOF_NAMES = ("q1_in", "q2_in", "q3_in", "qn_in", "q1_out", "q2_out", "q3_out", "qn_out")
"""8 DOFs of the uncontrolled model: the 12 less the dampers (the appendix's Eq. 52 order)."""

ACTUATOR_NAMES = ("ua1", "ua2", "ua3", "uan")
"""Actuator forces [N] between damper and structure, Eq. 28."""


def package_version() -> str:
    """The installed ccatmd version (results carry it)."""
    try:
        from importlib.metadata import version
        return version("ccatmd")
    except Exception:
        return "source"


def signal_stats(x: np.ndarray) -> dict:
    """peak = max |x|, p2p = max - min, std and mean, of a time series [its unit]."""
    x = np.asarray(x, dtype=float)
    return {"peak": float(np.max(np.abs(x))), "p2p": float(np.ptp(x)),
            "std": float(np.std(x)), "mean": float(np.mean(x))}


@dataclass(frozen=True)
class SimulationResult:
    """Time histories of one run, by DOF name (reduced model's names and order, docs/model.md §2).

    t: (n_t,) [s]; q, qd: (n_dof, n_t) [m], [m/s]; u: (n_u, n_t) actuator forces [N];
    cable_force: (3, n_t) force of each blade's cable on its damper along -d [N] (zeros without
    cables); cable_tension: (3, n_t) [N]. failed is True when the run stopped early; then the
    arrays hold what was computed up to the failure and message says where.
    """
    model: str
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    dof_names: tuple
    u: np.ndarray
    actuator_names: tuple
    cable_force: np.ndarray
    cable_tension: np.ndarray
    params: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    failed: bool = False
    message: str = ""

    def dof(self, name: str) -> np.ndarray:
        try:
            return self.q[self.dof_names.index(name)]
        except ValueError:
            raise KeyError(f"no DOF {name!r} in this result (has {', '.join(self.dof_names)})") from None

    def velocity(self, name: str) -> np.ndarray:
        return self.qd[self.dof_names.index(name)]

    def stats(self) -> dict:
        """The summary fields of `ccatmd simulate --json` (docs/cli.md)."""
        rpm = float(self.params.get("rpm", 0.0) or 0.0)
        out = {"tip_in_plane_m": {**signal_stats(self.dof("q1_in")), **vibration_stats(self.dof("q1_in"), self.t, rpm)},
               "tip_out_of_plane_m": {**signal_stats(self.dof("q1_out")),
                                      **vibration_stats(self.dof("q1_out"), self.t, rpm)}}
        strokes = [self.dof(n) for n in ("d1", "d2", "d3") if n in self.dof_names]
        out["stroke_max_m"] = float(max(np.max(np.abs(s)) for s in strokes)) if strokes else 0.0
        if strokes:      # blade 1's stroke: what its periodic part uses, and the vibration's std (None if short)
            sv = vibration_stats(strokes[0], self.t, rpm)
            out["stroke_periodic_p2p_m"], out["stroke_vibration_std_m"] = sv["periodic_p2p"], sv["vibration_std"]
        out["force_max_N"] = float(np.max(np.abs(self.u))) if self.u.size else 0.0
        out["cable_tension_N"] = {"min": float(np.min(self.cable_tension)) if self.cable_tension.size else 0.0,
                                  "max": float(np.max(self.cable_tension)) if self.cable_tension.size else 0.0}
        out["sim_s"] = float(self.t[-1] - self.t[0]) if self.t.size else 0.0
        out["wall_s"] = float(self.meta.get("wall_s", float("nan")))
        out["failed"] = self.failed
        out["version"] = self.meta.get("version", "")
        out["inputs_hash"] = self.meta.get("inputs_hash", "")
        out["seed"] = self.meta.get("seed")
        if self.failed:
            out["message"] = self.message
        return out
