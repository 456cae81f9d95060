"""Damper devices as data: blade dampers (TMD / ATMD / CCATMD) and the nacelle damper.

Paper Section 3-4 and 6.1: one damper per blade at x0 = 0.75 L with 3 % of the blade mass,
moving in-plane relative to the blade; one in the nacelle, side-to-side. ATMD adds an actuator
force between damper and structure; CCATMD adds a cable pre-tensioned to T_cab from the damper
to the blade tip (Eq. 29-34).

The paper gives no nacelle damper mass. We use the same 3 % of the nacelle/tower modal mass
(Nm = Mn + 3 m0), tuned to the tower side-to-side frequency.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .constants import (CABLE_YIELD_STRESS_PA, PAPER_BLADE_IN_PLANE_RAD_S, PAPER_DAMPER_LOCATION_FRACTION,
                        PAPER_MASS_RATIO, PAPER_STROKE_AVAILABLE_M)
from .errors import ModelInputError, check_range

__all__ = ["DEVICE_KINDS", "TUNINGS", "BladeDamper", "NacelleDamper", "DeviceSet", "luft_damping_ratio",
           "den_hartog", "cable_diameter_m", "make_devices", "with_tension", "h2_optimal_tmd"]

DEVICE_KINDS = ("none", "tmd", "atmd", "ccatmd")


def luft_damping_ratio(mass_ratio: float) -> float:
    """Paper Eq. 51 (Luft): zeta = sqrt(mu / 2). The extraction could also read sqrt(mu)/2."""
    return math.sqrt(mass_ratio / 2.0)


def den_hartog(mass_ratio: float) -> tuple[float, float]:
    """Den Hartog's optimum for a harmonically forced undamped primary: (frequency ratio, zeta)."""
    mu = mass_ratio
    return 1.0 / (1.0 + mu), math.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3))


def cable_diameter_m(tension_n: float, yield_stress_pa: float = CABLE_YIELD_STRESS_PA) -> float:
    """Smallest solid steel cable diameter that carries the tension below yield (paper Section 6.2)."""
    return math.sqrt(4.0 * tension_n / (math.pi * yield_stress_pa))


@dataclass(frozen=True)
class BladeDamper:
    """A damper mass inside one blade, sliding in-plane at x0 from the root."""
    location_m: float          # x0 [m] from the blade root
    mass_kg: float
    stiffness_n_m: float
    damping_n_s_m: float
    stroke_limit_m: float = PAPER_STROKE_AVAILABLE_M / 2   # +- [m]
    force_limit_n: float = math.inf                        # actuator saturation [N]
    cable_tension_n: float = 0.0                           # T_cab [N]; 0 = no cable
    active: bool = False                                   # has an actuator

    def validate(self, blade_length_m: float, name: str = "blade damper") -> "BladeDamper":
        check_range(f"{name} location_m", self.location_m, 0.0, blade_length_m, "m",
                    lo_open=True, hi_open=True)
        check_range(f"{name} mass_kg", self.mass_kg, 0.0, None, "kg", lo_open=True)
        check_range(f"{name} stiffness_n_m", self.stiffness_n_m, 0.0, None, "N/m")
        check_range(f"{name} damping_n_s_m", self.damping_n_s_m, 0.0, None, "N s/m")
        check_range(f"{name} stroke_limit_m", self.stroke_limit_m, 0.0, None, "m", lo_open=True)
        check_range(f"{name} cable_tension_n", self.cable_tension_n, 0.0, 1e7, "N")
        if self.force_limit_n <= 0:
            raise ModelInputError(f"{name} force_limit_n = {self.force_limit_n:g} N must be > 0")
        return self


@dataclass(frozen=True)
class NacelleDamper:
    """A damper mass in the nacelle, side-to-side."""
    mass_kg: float
    stiffness_n_m: float
    damping_n_s_m: float
    stroke_limit_m: float = 1.5
    force_limit_n: float = math.inf
    active: bool = False


@dataclass(frozen=True)
class DeviceSet:
    """What is fitted: kind 'none' (8 DOF) or three blade dampers and a nacelle damper (12 DOF)."""
    kind: str
    blade: tuple[BladeDamper, ...] = field(default_factory=tuple)
    nacelle: NacelleDamper | None = None

    @property
    def has_dampers(self) -> bool:
        return self.kind != "none"

    @property
    def has_cables(self) -> bool:
        return any(b.cable_tension_n > 0 for b in self.blade)


TUNINGS = ("paper", "den_hartog")


def make_devices(kind: str, turbine, *, mass_ratio: float = PAPER_MASS_RATIO,
                 location_fraction: float = PAPER_DAMPER_LOCATION_FRACTION,
                 tuning_rad_s: float = PAPER_BLADE_IN_PLANE_RAD_S, tuning_ratio: float = 1.0,
                 tuning: str = "paper", damping_ratio: float | None = None,
                 rotation_corrected: bool = False, rpm: float = 12.1,
                 cable_tension_n: float = 100e3, stroke_limit_m: float = PAPER_STROKE_AVAILABLE_M / 2,
                 force_limit_n: float = math.inf) -> DeviceSet:
    """The paper's devices (Section 6.1): 3 % mass at 0.75 L tuned to 6.67 rad/s, Luft damping.

    tuning: 'paper' (frequency ratio tuning_ratio, Luft's zeta = sqrt(mu/2), Eq. 51) or
    'den_hartog' (ratio 1/(1+mu), zeta = sqrt(3 mu / (8 (1+mu)^3))). mu is the damper mass over
    the blade mass as in the paper (not over the modal mass). damping_ratio overrides zeta.
    rotation_corrected: a blade damper's effective stiffness in rotation is k - m Omega^2
    (docs/model.md §5); True adds m Omega^2 so the rotating damper is at the tuning frequency.
    """
    if tuning not in TUNINGS:
        raise ModelInputError(f"tuning = {tuning!r} is not one of {', '.join(TUNINGS)}")
    if kind not in DEVICE_KINDS:
        raise ModelInputError(f"device = {kind!r} is not one of {', '.join(DEVICE_KINDS)}")
    if kind == "none":
        return DeviceSet("none")
    check_range("mass_ratio", mass_ratio, 0.0, 0.2, lo_open=True)
    check_range("location_fraction", location_fraction, 0.0, 1.0, lo_open=True, hi_open=True)
    check_range("tuning_rad_s", tuning_rad_s, 0.0, None, "rad/s", lo_open=True)
    check_range("tuning_ratio", tuning_ratio, 0.0, None, lo_open=True)
    b = turbine.blade
    m = mass_ratio * b.m0
    if tuning == "paper":
        ratio, zeta = tuning_ratio, luft_damping_ratio(mass_ratio)
    else:
        ratio, zeta = den_hartog(mass_ratio)
    if damping_ratio is not None:
        zeta = check_range("damping_ratio", damping_ratio, 0.0, 1.0)
    w = ratio * tuning_rad_s
    omega = rpm * 2 * math.pi / 60
    k = m * (w**2 + (omega**2 if rotation_corrected else 0.0))
    c = 2.0 * zeta * m * w
    active = kind in ("atmd", "ccatmd")
    tension = cable_tension_n if kind == "ccatmd" else 0.0
    if kind == "ccatmd":
        check_range("cable_tension_n", cable_tension_n, 0.0, 1e7, "N", lo_open=True)
    x0 = location_fraction * b.length_m
    blade = BladeDamper(x0, m, k, c, stroke_limit_m, force_limit_n, tension, active)
    blade.validate(b.length_m)
    nac_m = mass_ratio * (turbine.nacelle.mass_kg + 3 * b.m0)
    wn = 2 * math.pi * turbine.nacelle.target_side_side_hz
    nac = NacelleDamper(nac_m, nac_m * (ratio * wn) ** 2, 2 * zeta * nac_m * ratio * wn,
                        stroke_limit_m, force_limit_n, active)
    return DeviceSet(kind, (blade, blade, blade), nac)


def with_tension(devices: DeviceSet, tension_n: float) -> DeviceSet:
    """The same devices with every blade cable at tension_n."""
    return replace(devices, blade=tuple(replace(b, cable_tension_n=tension_n) for b in devices.blade))


def h2_optimal_tmd(m1: float, k1: float, mass_ratio: float, c1: float = 0.0) -> tuple[float, float]:
    """(frequency ratio, zeta) minimising the H2 norm of a 2-DOF primary + TMD under white-noise
    force on the primary (output: primary displacement), found numerically (Lyapunov + Nelder-Mead).

    For an undamped primary the known optimum is ratio sqrt(1 + mu/2)/(1 + mu),
    zeta = sqrt(mu (1 + 3 mu/4) / (4 (1 + mu)(1 + mu/2))) (Warburton 1982).
    """
    from scipy.linalg import solve_continuous_lyapunov
    from scipy.optimize import minimize
    m2 = mass_ratio * m1
    w1 = math.sqrt(k1 / m1)

    def h2(x):
        f, z = math.exp(x[0]), math.exp(x[1])
        w2 = f * w1
        k2, c2 = m2 * w2**2, 2 * z * m2 * w2
        M = [[m1, 0.0], [0.0, m2]]
        K = [[k1 + k2, -k2], [-k2, k2]]
        C = [[c1 + c2, -c2], [-c2, c2]]
        import numpy as np
        Mi = np.linalg.inv(M)
        A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]])
        B = np.concatenate([np.zeros((2, 1)), Mi @ np.array([[1.0], [0.0]])])
        P = solve_continuous_lyapunov(A, -B @ B.T)
        return float(P[0, 0])

    r = minimize(h2, [0.0, math.log(0.1)], method="Nelder-Mead",
                 options=dict(xatol=1e-10, fatol=1e-16, maxiter=4000))
    return math.exp(r.x[0]), math.exp(r.x[1])
