"""Beam section data for the Exudyn blades, from the ElastoDyn deck and the report's Table 2-1.

Per element (means over the element of the deck's piecewise-linear distributions):
- bending: FlpStff about the principal flap axis, EdgStff about the edge axis; the node frames
  are twisted by the structural twist, so the section matrix is diagonal in them;
- EA and GJ: report Table 2-1 (not in the ElastoDyn deck), harmonic element means (exact for
  a constant-strain element in series; the arithmetic mean made the outer blade 1.9x too stiff
  axially, found by the cable-preload test against int dx / EA);
- shear: not in either source; GA = SHEAR_FACTOR x EA (a stiff shear, the Euler-Bernoulli limit
  the reduced model and the paper assume);
- rotary inertia per length: FlpIner about the chord (flap rotation), EdgIner about the flap
  axis (edge rotation), their sum polar; x AdjBlMs like the mass;
- damping: stiffness proportional, per direction, 2 zeta / omega with omega the lone blade's
  first flap / edge frequency, so the first modes get zeta = 0.477465 % (deck BldFlDmp/BldEdDmp);
  applied by element dashpots (assembly.py), since the Exudyn beam ignores its damping matrix.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from turbine.errors import ModelInputError
from turbine.report_table import read_report_blade_table

__all__ = ["BladeBeamSections", "blade_beam_sections", "SHEAR_FACTOR"]

SHEAR_FACTOR = 10.0
"""GA = 10 EA: shear deformation negligible (the reduced model is Euler-Bernoulli)."""


@dataclass(frozen=True)
class BladeBeamSections:
    x_nodes_m: np.ndarray       # (n+1,) node positions from the root
    twist_nodes_rad: np.ndarray
    mass: np.ndarray            # (n,) per element [kg/m]
    ea: np.ndarray
    ga: np.ndarray
    gj: np.ndarray
    ei_flap: np.ndarray
    ei_edge: np.ndarray
    i_flap: np.ndarray          # rotary inertia per length [kg m]
    i_edge: np.ndarray
    damping_flap_s: float       # 2 zeta / omega_flap [s]
    damping_edge_s: float

    @property
    def n_elements(self) -> int:
        return self.mass.size


def blade_beam_sections(turbine, n_elements: int, flap_hz: float, edge_hz: float,
                        extra_nodes_m=()) -> BladeBeamSections:
    """Uniform elements, plus nodes at extra_nodes_m (e.g. the damper at x0) if not on the grid."""
    deck = turbine.deck.blades[0]
    L = turbine.blade_length_m
    if n_elements < 2:
        raise ModelInputError(f"blade elements = {n_elements} must be >= 2")
    rep = read_report_blade_table()
    if rep.span_fraction.size != deck.span_fraction.size or np.max(np.abs(rep.span_fraction - deck.span_fraction)) > 1e-4:
        raise ModelInputError("the multibody blade needs EA and GJ per station; they come from the NREL "
                              "report's Table 2-1, which does not match this deck's stations")
    x = np.linspace(0.0, L, n_elements + 1)
    for xe in extra_nodes_m:
        if np.min(np.abs(x - xe)) > 1e-9 * L:
            x = np.sort(np.append(x, xe))
    xs = deck.span_fraction * L
    # element means of the piecewise-linear distributions (the element mass is exact)
    fine = np.union1d(np.linspace(0.0, L, 40 * n_elements + 1), np.union1d(xs, x))

    def element_mean(values, grid):
        """Mean over each element of a function sampled on grid (trapezoid integral / length)."""
        c = np.concatenate(([0.0], np.cumsum(0.5 * (values[1:] + values[:-1]) * np.diff(grid))))
        return np.diff(np.interp(x, grid, c)) / np.diff(x)

    def interp(v):
        return element_mean(np.interp(fine, xs, v), fine)

    fine_h = np.union1d(np.linspace(0.0, L, 400 * n_elements + 1), np.union1d(xs, x))

    def harmonic(v):
        # a constant-strain element in series: le / int dx / EA(x) is its exact axial (torsional)
        # stiffness for the piecewise-linear EA; the arithmetic mean overstates it where EA drops
        # fast (the last 1.5 m: 10x)
        return 1.0 / element_mean(1.0 / np.interp(fine_h, xs, np.asarray(v, dtype=float)), fine_h)
    adj = deck.adj_mass
    ea = harmonic(rep.ea)
    zeta_f, zeta_e = deck.flap_damping_ratio, deck.edge_damping_ratio
    return BladeBeamSections(
        x_nodes_m=x, twist_nodes_rad=np.interp(x, xs, deck.structural_twist_rad),
        mass=interp(deck.mass_per_length), ea=ea, ga=SHEAR_FACTOR * ea, gj=harmonic(rep.gj),
        ei_flap=interp(deck.flap_stiffness), ei_edge=interp(deck.edge_stiffness),
        i_flap=adj * interp(rep.flap_inertia), i_edge=adj * interp(rep.edge_inertia),
        damping_flap_s=2 * zeta_f / (2 * np.pi * flap_hz), damping_edge_s=2 * zeta_e / (2 * np.pi * edge_hz))
