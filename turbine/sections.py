"""Blade section properties on a fine grid along the blade (paper Section 2).

x runs from the blade root [m]; r = R_hub + x is the distance from the rotor axis.
Mass and stiffness are interpolated linearly between the deck's stations and integrated on a
fine grid, i.e. the continuous integral of the piecewise-linear distribution.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .deck import ElastoDynBlade
from .frames import twisted_stiffness

__all__ = ["BladeSections", "blade_sections"]

_N_GRID = 20001


@dataclass(frozen=True)
class BladeSections:
    """Section properties on a fine grid along the blade."""
    x_m: np.ndarray           # [m] from the root
    mass_per_length: np.ndarray  # [kg/m]
    ei_in: np.ndarray         # [N m^2] in the rotor plane (Eq. 8, frames of turbine/frames.py)
    ei_out: np.ndarray        # [N m^2] out of the rotor plane
    ei_inout: np.ndarray      # [N m^2] product term (turbine/frames.py: < 0 for twist toward feather)
    twist_rad: np.ndarray     # [rad] structural twist, positive toward feather
    hub_radius_m: float
    source: str = "elastodyn"  # the deck they come from: 'elastodyn' or 'beamdyn'
    ga_edge: np.ndarray | None = None   # [N] shear stiffness along the chord (BeamDyn); None: rigid in shear
    ga_flap: np.ndarray | None = None   # [N] shear stiffness normal to the chord

    @property
    def length_m(self) -> float:
        return float(self.x_m[-1])

    def outboard_integral(self, f) -> np.ndarray:
        """int_x^L f(s) ds at every grid point."""
        seg = 0.5 * (f[1:] + f[:-1]) * np.diff(self.x_m)
        c = np.concatenate(([0.0], np.cumsum(seg)))
        return c[-1] - c


def blade_sections(deck: ElastoDynBlade, length_m: float, hub_radius_m: float,
                   n_grid: int = _N_GRID) -> BladeSections:
    x = np.linspace(0.0, length_m, n_grid)
    xs = deck.span_fraction * length_m
    mu = np.interp(x, xs, deck.mass_per_length)
    ef = np.interp(x, xs, deck.flap_stiffness)
    ee = np.interp(x, xs, deck.edge_stiffness)
    beta = np.interp(x, xs, deck.structural_twist_rad)
    ei_in, ei_out, ei_io = twisted_stiffness(ee, ef, beta)
    return BladeSections(x, mu, ei_in, ei_out, ei_io, beta, hub_radius_m)
