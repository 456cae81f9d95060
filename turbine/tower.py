"""Tower/nacelle as one mass on springs: Mn, kn side-to-side and fore-aft.

The paper gives neither Mn nor kn. Our choice (docs/model.md §4):
- Mn = hub mass + nacelle mass + the tower's generalized mass int mu_t phi_t^2 dz with the
  ElastoDyn 1st fore-aft shape (TwFAM1Sh). The blades' own mass 3 m0 is added by the model
  (Nm = 3 m0 + Mn), so it is not in Mn.
- kn is set so that the parked, undamped turbine (nacelle + three blades, no dampers, no
  gravity) has its tower modes at the NREL report Table 9-1 values, 0.324 Hz fore-aft and
  0.312 Hz side-to-side. The tower mode couples to one blade motion only: fore-aft to the
  collective out-of-plane mode (coupling 3 m1_out), side-to-side to the cyclic in-plane mode
  (sum cos^2 Psi_i = 3/2). For that 2-DOF problem det(K - w^2 M) = 0 gives kn in closed form:
      kn = w^2 Nm + c w^4 m1^2 / (ke - w^2 m2),   c = 3 (fore-aft), 3/2 (side-to-side).
  It neglects the flap-edge coupling kc; the reduced model's own eigenvalues check the result.
- Damping: stiffness proportional, c_n = 2 zeta_t kn / w_target, zeta_t = 1 % (tower deck).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .blade import BladeModalProperties
from .deck import ElastoDynTower
from .errors import DeckError

__all__ = ["NacelleTower", "nacelle_tower"]


@dataclass(frozen=True)
class NacelleTower:
    mass_kg: float            # Mn, without the blades
    k_side_side_n_m: float
    k_fore_aft_n_m: float
    c_side_side_n_s_m: float
    c_fore_aft_n_s_m: float
    target_side_side_hz: float
    target_fore_aft_hz: float


def _kn(w, nm, m1, m2, ke, c, tower: ElastoDynTower, direction: str):
    denom = ke - w**2 * m2
    if denom <= 0:
        # the closed form tunes the tower mode as the lower of the two coupled modes; a tower at or
        # above the blade's own frequency is not that one-mass tower (it would be the upper mode)
        field, blade_dir = ("TwSSStif", "edgewise") if direction == "side-to-side" else ("TwFAStif", "flapwise")
        raise DeckError(tower.path, field,
                        f"the tower's {direction} target frequency {w / (2 * np.pi):.4f} Hz is at or above the "
                        f"lone blade's first {blade_dir} frequency {np.sqrt(ke / m2) / (2 * np.pi):.4f} Hz; the "
                        "one-mass tower (tuned below the blade mode it couples to) needs a tower softer than the "
                        "blades, a target below that frequency")
    return w**2 * nm + c * w**4 * m1**2 / denom


def nacelle_tower(tower: ElastoDynTower, tower_height_m: float, hub_mass_kg: float,
                  nacelle_mass_kg: float, blade: BladeModalProperties,
                  target_ss_hz: float, target_fa_hz: float, damping_ratio: float) -> NacelleTower:
    z = np.linspace(0.0, tower_height_m, 4001)
    mu = np.interp(z, tower.height_fraction * tower_height_m, tower.mass_per_length)
    phi = np.polynomial.polynomial.polyval(z / tower_height_m, (0.0, 0.0, *tower.fa1_shape))
    m_gen = float(np.trapezoid(mu * phi**2, z))
    mn = hub_mass_kg + nacelle_mass_kg + m_gen
    nm = mn + 3 * blade.m0
    w_ss, w_fa = 2 * np.pi * target_ss_hz, 2 * np.pi * target_fa_hz
    k_ss = _kn(w_ss, nm, blade.m1_in, blade.m2_in, blade.ke_in, 1.5, tower, "side-to-side")
    k_fa = _kn(w_fa, nm, blade.m1_out, blade.m2_out, blade.ke_out, 3.0, tower, "fore-aft")
    return NacelleTower(mn, k_ss, k_fa, 2 * damping_ratio * k_ss / w_ss,
                        2 * damping_ratio * k_fa / w_fa, target_ss_hz, target_fa_hz)
