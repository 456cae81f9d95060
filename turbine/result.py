"""The one result type both models return, and the summary statistics the CLI prints."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["SimulationResult", "signal_stats", "package_version"]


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
    """Time histories of one run, by DOF name (reduced model's names and order, MODEL.md §2).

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
        """The summary fields of `ccatmd simulate --json` (CLI.md)."""
        out = {"tip_in_plane_m": signal_stats(self.dof("q1_in")),
               "tip_out_of_plane_m": signal_stats(self.dof("q1_out"))}
        strokes = [self.dof(n) for n in ("d1", "d2", "d3") if n in self.dof_names]
        out["stroke_max_m"] = float(max(np.max(np.abs(s)) for s in strokes)) if strokes else 0.0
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

    def to_pandas(self):
        import pandas as pd
        df = pd.DataFrame(self.q.T, columns=list(self.dof_names), index=pd.Index(self.t, name="t_s"))
        for k, n in enumerate(self.actuator_names):
            df[n] = self.u[k]
        return df
