"""The mean in-plane tip deflection under the mean loads, split by where it comes from.

Quasi-static: K(t) q = F_mean at 36 azimuths over one revolution, averaged (gravity's 1P load
and stiffness average out of the mean; its forcing is left out). Split, for blade 1:
- tangential: the in-plane generalized loads alone (pT, Eq. 37);
- coupling: the out-of-plane loads alone, reaching the in-plane DOF through kc (Eq. 13) —
  positive (toward the leading edge) for twist toward feather (turbine/frames.py);
- total: all loads; equal to the sum of the two without cables (the model is linear then).
"""
from __future__ import annotations

import numpy as np

from turbine.case import Case

from .dofs import ALL_DOFS, Q_IN, Q_OUT, QN_IN, QN_OUT
from .model import parameters_for, static_equilibrium
from .statespace import ReducedSystem

__all__ = ["static_in_plane_split"]

_N_AZIMUTH = 36


def static_in_plane_split(case: Case) -> dict:
    """{tangential_m, coupling_m, total_m} for blade 1's in-plane tip [m] (see module doc)."""
    if case.loads is None:
        raise ValueError("the split needs the case's loads")
    p = parameters_for(case)
    active = ReducedSystem(p, case.devices.has_dampers).active
    mean = np.zeros(12)
    for name, v in case.loads.values.items():
        mean[ALL_DOFS.index(name)] = float(np.mean(v))
    in_part = np.zeros(12)
    in_part[[*Q_IN, QN_IN]] = mean[[*Q_IN, QN_IN]]
    out_part = np.zeros(12)
    out_part[[*Q_OUT, QN_OUT]] = mean[[*Q_OUT, QN_OUT]]
    period = 2 * np.pi / max(case.rpm * np.pi / 30, 1e-12) if case.rpm > 0 else 0.0
    times = np.arange(_N_AZIMUTH) * period / _N_AZIMUTH if period else np.zeros(1)
    out = {}
    for key, F in (("tangential_m", in_part), ("coupling_m", out_part), ("total_m", mean)):
        out[key] = float(np.mean([static_equilibrium(p, active, t, F, with_forcing=False)[0] for t in times]))
    out["method"] = (f"reduced model, K(t) q = mean loads at {times.size} azimuth(s) averaged, gravity forcing "
                     "left out; positive toward the leading edge")
    return out
