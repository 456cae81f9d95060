"""Pack a turbine, its devices and the run options into the reduced model's parameter vector."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from turbine.constants import GRAVITY_M_S2, MAX_ROTOR_SPEED_RPM, RPM_TO_RAD_S
from turbine.devices import DeviceSet
from turbine.errors import ModelInputError, check_range

from . import matrices as mx

__all__ = ["ModelOptions", "CABLE_MODELS", "build_parameters", "outer_slope_integral"]

CABLE_MODELS = ("paper", "consistent", "consistent_compressed", "consistent_compressed_tilt")
_CABLE_CODES = {"paper": mx.CABLE_PAPER, "consistent": mx.CABLE_CONSISTENT,
                "consistent_compressed": mx.CABLE_CONSISTENT_COMPRESSED,
                "consistent_compressed_tilt": mx.CABLE_CONSISTENT_COMPRESSED_TILT}


@dataclass(frozen=True)
class ModelOptions:
    """Choices where the paper and the physics part ways (docs/model.md §4-5).

    cable: 'paper' (Eq. 32-34, tip term only), 'consistent' (geometric spring, both ends),
    'consistent_compressed' (and the cable's out-of-plane offset and its compression of the outer
    blade in both directions) or 'consistent_compressed_tilt' (and the damper's guide turning with
    the blade's slope at x0).
    damper_gravity: gravity on the damper masses (the paper omits it; the multibody model has it).
    gravity: gravity loads and gravity stiffness at all.
    azimuth0_rad: blade 1 azimuth at t = 0 (0 = pointing up).
    """
    cable: str = "paper"
    damper_gravity: bool = True
    gravity: bool = True
    azimuth0_rad: float = 0.0

    def __post_init__(self):
        if self.cable not in CABLE_MODELS:
            raise ModelInputError(f"cable = {self.cable!r} is not one of {', '.join(CABLE_MODELS)}")


def outer_slope_integral(shape, x0: float, length_m: float) -> float:
    """int_{x0}^{L} phi'(x)^2 dx [1/m]: 8-point Gauss on each piece between the shape's nodes (exact
    for a polynomial phi up to degree 8 and for the piecewise cubic finite-element shapes)."""
    nodes = np.asarray(getattr(shape, "nodes_m", ()), dtype=float)
    edges = np.unique(np.concatenate([[x0, length_m], nodes[(nodes > x0) & (nodes < length_m)]]))
    xg, wg = np.polynomial.legendre.leggauss(8)
    a, b = edges[:-1, None], edges[1:, None]
    x = 0.5 * (a + b) + 0.5 * (b - a) * xg
    return float(np.sum(0.5 * (b - a) * wg * np.asarray(shape.slope(x)) ** 2))


def build_parameters(turbine, devices: DeviceSet, rpm: float,
                     options: ModelOptions = ModelOptions()) -> np.ndarray:
    """The flat parameter vector of :mod:`reduced_model.matrices` (SI units)."""
    check_range("rpm", rpm, 0.0, MAX_ROTOR_SPEED_RPM, "rpm")
    b = turbine.blade
    nac = turbine.nacelle
    p = np.zeros(mx.N_PARAM)
    p[mx.P_OMEGA] = rpm * RPM_TO_RAD_S
    p[mx.P_G] = GRAVITY_M_S2 if options.gravity else 0.0
    p[mx.P_PSI0] = options.azimuth0_rad
    p[mx.P_M0], p[mx.P_S1] = b.m0, b.first_moment_axis
    p[mx.P_M1I], p[mx.P_M2I], p[mx.P_M1O], p[mx.P_M2O] = b.m1_in, b.m2_in, b.m1_out, b.m2_out
    p[mx.P_KEI], p[mx.P_KEO], p[mx.P_KC] = b.ke_in, b.ke_out, b.kc
    p[mx.P_KGI], p[mx.P_KGO] = b.kg_per_omega2_in, b.kg_per_omega2_out
    p[mx.P_KGRI], p[mx.P_KGRO] = b.kgr_per_g_in, b.kgr_per_g_out
    p[mx.P_SBI], p[mx.P_SBO] = b.damping_scales()      # Eq. 18
    p[mx.P_MN] = nac.mass_kg
    p[mx.P_KNS], p[mx.P_KNF] = nac.k_side_side_n_m, nac.k_fore_aft_n_m
    p[mx.P_CNS], p[mx.P_CNF] = nac.c_side_side_n_s_m, nac.c_fore_aft_n_s_m
    p[mx.P_DGRAV] = 1.0 if options.damper_gravity else 0.0
    p[mx.P_CABLE] = mx.CABLE_NONE
    if devices.has_dampers:
        if len(devices.blade) != 3 or devices.nacelle is None:
            raise ModelInputError("devices: need three blade dampers and a nacelle damper")
        nd = devices.nacelle
        p[mx.P_MND], p[mx.P_KND], p[mx.P_CND] = nd.mass_kg, nd.stiffness_n_m, nd.damping_n_s_m
        for i, bd in enumerate(devices.blade):
            bd.validate(b.length_m, f"blade {i + 1} damper")
            o = mx.P_BLADE0 + mx.P_BLADE_STRIDE * i
            p[o + mx.B_MBD], p[o + mx.B_KBD], p[o + mx.B_CBD] = bd.mass_kg, bd.stiffness_n_m, bd.damping_n_s_m
            p[o + mx.B_PHI0] = float(b.phi_in(bd.location_m))
            p[o + mx.B_PHIO0] = float(b.phi_out(bd.location_m))
            p[o + mx.B_R0] = b.hub_radius_m + bd.location_m
            p[o + mx.B_T] = bd.cable_tension_n
            p[o + mx.B_L] = b.length_m - bd.location_m
            p[o + mx.B_II2] = outer_slope_integral(b.phi_in, bd.location_m, b.length_m)
            p[o + mx.B_IO2] = outer_slope_integral(b.phi_out, bd.location_m, b.length_m)
            p[o + mx.B_SLOPE0] = float(b.phi_in.slope(bd.location_m))
        if devices.has_cables:
            p[mx.P_CABLE] = _CABLE_CODES[options.cable]
    return p
