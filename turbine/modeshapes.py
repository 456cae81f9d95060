"""Blade mode shapes phi(x), normalised to 1 at the tip: the paper's (Eq. 49), ElastoDyn's, or
computed from the sections (turbine/blade_modes.py)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .blade_modes import computed_mode_shapes
from .constants import PAPER_PHI_IN, PAPER_PHI_OUT
from .errors import ModelInputError

__all__ = ["ModeShape", "mode_shapes", "MODE_SHAPE_SOURCES"]

MODE_SHAPE_SOURCES = ("paper", "elastodyn", "computed")


@dataclass(frozen=True)
class ModeShape:
    """phi(x) = sum_k c_k (x/L)^k; x [m] from the blade root, L [m] the blade length."""
    coefficients: tuple  # c_0..c_n
    length_m: float
    name: str = ""

    def __call__(self, x):
        return np.polynomial.polynomial.polyval(np.asarray(x) / self.length_m, self.coefficients)

    def slope(self, x):
        """dphi/dx [1/m]."""
        c = np.polynomial.polynomial.polyder(self.coefficients, 1)
        return np.polynomial.polynomial.polyval(np.asarray(x) / self.length_m, c) / self.length_m

    def curvature(self, x):
        """d2phi/dx2 [1/m^2]."""
        c = np.polynomial.polynomial.polyder(self.coefficients, 2)
        return np.polynomial.polynomial.polyval(np.asarray(x) / self.length_m, c) / self.length_m**2


def mode_shapes(source: str, length_m: float, blade=None, sections=None) -> tuple[ModeShape, ModeShape]:
    """(in-plane, out-of-plane) shapes: 'paper' (Eq. 49), 'elastodyn' (BldEdgSh, BldFl1Sh) or
    'computed' (the first modes of the BladeSections, turbine/blade_modes.py)."""
    if source == "paper":
        return (ModeShape(PAPER_PHI_IN, length_m, "paper Eq. 49 in-plane"),
                ModeShape(PAPER_PHI_OUT, length_m, "paper Eq. 49 out-of-plane"))
    if source == "elastodyn":
        if blade is None:
            raise ModelInputError("mode_shapes = 'elastodyn' needs an ElastoDyn blade deck")
        return (ModeShape((0.0, 0.0, *blade.edge1_shape), length_m, "ElastoDyn BldEdgSh"),
                ModeShape((0.0, 0.0, *blade.flap1_shape), length_m, "ElastoDyn BldFl1Sh"))
    if source == "computed":
        if sections is None:
            raise ModelInputError("mode_shapes = 'computed' needs the blade's sections")
        return computed_mode_shapes(sections)
    raise ModelInputError(f"mode_shapes = {source!r} is not one of {', '.join(MODE_SHAPE_SOURCES)}")
