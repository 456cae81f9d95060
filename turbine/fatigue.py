"""Fatigue: damage-equivalent loads of the blade-root edgewise moment (rainflow counting).

The root moment is taken from the assumed modes (the reduced model's coordinates, which the
multibody model also reports): M_edge(t) = EI_in(0) phi_in''(0) q_in(t) + EI_inout(0) phi_out''(0) q_out(t)
[N m], the elastic bending moment at the root in the rotor plane. DEL = (sum n_i S_i^m / N_eq)^(1/m)
with the Woehler exponent m = 10 (glass-fibre composites, e.g. DNV-ST-0376 / IEC practice) and
N_eq = 1 Hz x duration (the usual 1 Hz equivalent).
"""
from __future__ import annotations

import numpy as np
import rainflow

__all__ = ["WOHLER_EXPONENT_COMPOSITE", "root_edgewise_moment", "damage_equivalent_load"]

WOHLER_EXPONENT_COMPOSITE = 10.0


def root_edgewise_moment(turbine, q_in: np.ndarray, q_out: np.ndarray) -> np.ndarray:
    s = turbine.sections
    b = turbine.blade
    return (s.ei_in[0] * b.phi_in.curvature(0.0) * np.asarray(q_in)
            + s.ei_inout[0] * b.phi_out.curvature(0.0) * np.asarray(q_out))


def damage_equivalent_load(x: np.ndarray, duration_s: float, m: float = WOHLER_EXPONENT_COMPOSITE,
                           f_eq_hz: float = 1.0) -> float:
    """DEL of the series x over duration_s [same unit as x]: rainflow ranges (ASTM E1049, the
    `rainflow` package, half cycles counted 0.5)."""
    cyc = rainflow.count_cycles(np.asarray(x, dtype=float))
    if not cyc:
        return 0.0
    S = np.array([c[0] for c in cyc])
    n = np.array([c[1] for c in cyc])
    return float((np.sum(n * S**m) / (f_eq_hz * duration_s)) ** (1.0 / m))
