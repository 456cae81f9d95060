"""The improved model's mean in-plane tip deflection under the mean loads, split by where it comes
from (as reduced_model/static_split.py: K(t) q = F_mean at 36 azimuths, averaged, gravity's forcing
left out): tangential (pT alone), coupling (pN alone, reaching the in-plane tip through the coupled
modes' flap-edge content), total."""
from __future__ import annotations

import numpy as np

from turbine.case import Case

from .model import static_equilibrium, system_for

__all__ = ["static_in_plane_split"]

_N_AZIMUTH = 36


def _mean_forces(case: Case, s, keep: str) -> np.ndarray:
    """The mean loads on the coordinates, with only pT ('in') or pN ('out') or both ('all')."""
    L = case.loads
    w_in, w_out = s.basis.station_weights(np.asarray(L.distributed["r_m"], dtype=float))
    pT = np.asarray(L.distributed["pT"], dtype=float).mean(axis=0) * (keep in ("in", "all"))
    pN = np.asarray(L.distributed["pN"], dtype=float).mean(axis=0) * (keep in ("out", "all"))
    nb = s.basis.n_modes
    F = np.zeros(s.n)
    for i in range(3):
        F[i * nb:(i + 1) * nb] = pT[i] @ w_in + pN[i] @ w_out
    for name in ("qn_in", "qn_out"):
        if name in L.values and (keep == "all" or (name == "qn_in") == (keep == "in")):
            F[s.names.index(name)] += float(np.mean(L.values[name]))
    return F


def static_in_plane_split(case: Case) -> dict:
    """{tangential_m, coupling_m, total_m} for blade 1's in-plane tip [m]."""
    if case.loads is None:
        raise ValueError("the split needs the case's loads")
    s = system_for(case)
    period = 2 * np.pi / (case.rpm * np.pi / 30) if case.rpm > 0 else 0.0
    times = np.arange(_N_AZIMUTH) * period / _N_AZIMUTH if period else np.zeros(1)
    tip = s.observe[0]
    out = {}
    for key, keep in (("tangential_m", "in"), ("coupling_m", "out"), ("total_m", "all")):
        F = _mean_forces(case, s, keep)
        out[key] = float(np.mean([tip @ static_equilibrium(s, t, F, with_forcing=False) for t in times]))
    out["method"] = (f"improved reduced model, K(t) q = mean loads at {times.size} azimuth(s) averaged, gravity "
                     "forcing left out; positive toward the leading edge")
    return out
