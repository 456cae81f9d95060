"""The generalized (modal) blade quantities of the paper (Section 2), integrated over the blade's
sections (turbine/sections.py, re-exported here).

x runs from the blade root [m]; r = R_hub + x is the distance from the rotor axis.
Mass and stiffness are interpolated linearly between the deck's stations and integrated on a
fine grid, i.e. the continuous integral of the piecewise-linear distribution. With AdjBlMs =
1.04536 that gives 17,609 kg (turbine/data/nrel5mw/REFERENCE_VALUES.md §2), not the report's 17,740 kg, which
belongs to FAST v7's element layout. We use the continuous 17,609 kg.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .frames import twisted_stiffness
from .modeshapes import ModeShape
from .sections import BladeSections, blade_sections

__all__ = ["BladeSections", "BladeModalProperties", "blade_sections", "blade_modal_properties",
           "twisted_stiffness"]


@dataclass(frozen=True)
class BladeModalProperties:
    """Generalized quantities of one blade for tip-normalised shapes (paper Section 2).

    Stiffness terms: ke (bending), kg = Omega^2 * kg_per_omega2 (centrifugal, Eq. 4, with the
    distance from the rotor axis), kgr(Psi) = -g cos(Psi) * kgr_per_g (gravity, Eq. 5).
    """
    length_m: float
    hub_radius_m: float
    m0: float                  # [kg] blade mass
    first_moment_root: float   # [kg m] int mu x dx (about the root)
    first_moment_axis: float   # [kg m] int mu (R + x) dx (about the rotor axis)
    m1_in: float               # [kg] int mu phi_in
    m2_in: float               # [kg] int mu phi_in^2
    m1_out: float
    m2_out: float
    ke_in: float               # [N/m] int EI_in phi_in''^2
    ke_out: float
    kc: float                  # [N/m] int EI_inout phi_in'' phi_out''  (Eq. 13)
    kg_per_omega2_in: float    # [kg] int N(x)/Omega^2 phi_in'^2
    kg_per_omega2_out: float
    kgr_per_g_in: float        # [kg] int (int_x^L mu) phi_in'^2
    kgr_per_g_out: float
    phi_in: ModeShape
    phi_out: ModeShape
    damping_ratio_in: float
    damping_ratio_out: float

    def damping_scales(self) -> tuple[float, float]:
        """(s_in, s_out) = sqrt(2 zeta / omega) of paper Eq. 18 (C_b = 2 zeta_b / omega_b K_b,
        omega_b the lone blade's non-rotating frequency), so C_b = S K_b S with S = diag(s)."""
        w_in = np.sqrt(self.ke_in / self.m2_in)
        w_out = np.sqrt(self.ke_out / self.m2_out)
        return float(np.sqrt(2 * self.damping_ratio_in / w_in)), float(np.sqrt(2 * self.damping_ratio_out / w_out))

    def nonrotating_frequency_hz(self, direction: str) -> float:
        """sqrt(ke/m2)/2pi of the lone clamped blade (no coupling, rotation or gravity)."""
        ke, m2 = (self.ke_in, self.m2_in) if direction == "in" else (self.ke_out, self.m2_out)
        return float(np.sqrt(ke / m2) / (2 * np.pi))


def blade_modal_properties(sec: BladeSections, phi_in: ModeShape, phi_out: ModeShape,
                           damping_ratio_in: float, damping_ratio_out: float) -> BladeModalProperties:
    x, mu = sec.x_m, sec.mass_per_length
    r = sec.hub_radius_m + x
    integ = lambda f: float(np.trapezoid(f, x))
    p_in, p_out = phi_in(x), phi_out(x)
    s_in, s_out = phi_in.slope(x), phi_out.slope(x)
    c_in, c_out = phi_in.curvature(x), phi_out.curvature(x)
    n_hat = sec.outboard_integral(mu * r)     # N(x) / Omega^2, Eq. 4
    s_hat = sec.outboard_integral(mu)         # G(x) = -g cos(Psi) s_hat, Eq. 5
    return BladeModalProperties(
        length_m=sec.length_m, hub_radius_m=sec.hub_radius_m,
        m0=integ(mu), first_moment_root=integ(mu * x), first_moment_axis=integ(mu * r),
        m1_in=integ(mu * p_in), m2_in=integ(mu * p_in**2),
        m1_out=integ(mu * p_out), m2_out=integ(mu * p_out**2),
        ke_in=integ(sec.ei_in * c_in**2), ke_out=integ(sec.ei_out * c_out**2),
        kc=integ(sec.ei_inout * c_in * c_out),
        kg_per_omega2_in=integ(n_hat * s_in**2), kg_per_omega2_out=integ(n_hat * s_out**2),
        kgr_per_g_in=integ(s_hat * s_in**2), kgr_per_g_out=integ(s_hat * s_out**2),
        phi_in=phi_in, phi_out=phi_out,
        damping_ratio_in=damping_ratio_in, damping_ratio_out=damping_ratio_out,
    )
