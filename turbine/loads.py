"""Aerodynamic loads for both models: turbulent wind -> rotational sampling -> quasi-steady BEM
-> distributed loads pN, pT (time x blade x station) -> generalized loads by virtual work.

Generalized loads (paper Eq. 37-43, docs/model.md §7), with the tip-normalised mode shapes:
  P_i,in = int pT phi_in dx,  P_i,out = int pN phi_out dx,
  nacelle fore-aft = sum_i int pN dx,  side-to-side = sum_i int pT cos(Psi_i) dx
(pT acts along j, whose side-to-side component is cos Psi). Gravity is not in these arrays:
each model applies gravity itself (the reduced model Eq. 47-48, the multibody model as a body
force). gravity_generalized() gives the reduced model's gravity loads for reporting.

The loads are one-way (paper): the element's own motion does not change them, so BEM is
solved once per station on a table of wind speeds and interpolated for the whole history.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .aero import RotorAero, load_rotor_aero
from .aero_coupling import SectionDerivativeTable, derivative_table
from .bem import _span_weights, solve_bem
from .case import GeneralizedLoads
from .constants import (GRAVITY_M_S2, NREL_CUT_IN_WIND_M_S, NREL_CUT_OUT_WIND_M_S,
                        NREL_HUB_HEIGHT_M, NREL_RATED_WIND_M_S, NREL_REGION3_PITCH_DEG,
                        RPM_TO_RAD_S)
from .errors import ModelInputError, check_range
from .turbulence import (GRID_MARGIN, SAMPLINGS, WindField, field_times, openfast_time_shift_s, rotational_sample,
                         synthesize_field)

__all__ = ["DEFAULT_SHEAR_EXPONENT", "LoadSet", "steady_pitch_deg", "make_loads", "generalized_loads", "with_pulse", "gravity_generalized", "aero_for"]

DEFAULT_SHEAR_EXPONENT = 0.2
"""Power-law exponent of the mean wind profile about the hub height: IEC 61400-1's normal wind
profile (alpha = 0.2), the paper's loads' shear."""


def steady_pitch_deg(wind_m_s: float, turbine=None) -> float:
    """Steady pitch [deg] at wind_m_s: the turbine's schedule (turbine/operating.py; the NREL 5 MW's
    is report Table 7-1), else, with a rated power, the BEM pitch that holds rated power at rated
    speed above rated wind; 0 below rated. Without a turbine: the NREL 5 MW's."""
    op = getattr(turbine, "operating", None)
    if op is None:
        if wind_m_s <= NREL_RATED_WIND_M_S:
            return 0.0
        u, p = np.array(NREL_REGION3_PITCH_DEG).T
        return float(np.interp(wind_m_s, u, p))
    if wind_m_s <= op.rated_wind_m_s:
        return 0.0
    if op.region3_pitch_deg:
        return op.steady_pitch_deg(wind_m_s)
    if op.rated_power_w is None:
        return 0.0
    return _bem_pitch(f"{turbine.deck.path}|{getattr(turbine, 'aerodyn_main', '')}", float(wind_m_s), turbine)


_PITCH_CACHE: dict = {}


def _bem_pitch(key: str, wind_m_s: float, turbine) -> float:
    """The pitch [deg] at which the loads' BEM (no precone, no tilt) gives rated power at rated
    speed: the bisection of power(pitch) between 0 and 45 deg (power falls as pitch rises)."""
    op = turbine.operating
    k = (key, round(wind_m_s, 6), op.rated_power_w, op.rated_rotor_speed_rpm, op.rated_wind_m_s)
    if k not in _PITCH_CACHE:
        from scipy.optimize import brentq

        from .bem import steady_rotor
        aero = aero_for(turbine)
        f = lambda p: steady_rotor(aero, wind_m_s, op.rated_rotor_speed_rpm, p)["power_W"] - op.rated_power_w
        _PITCH_CACHE[k] = 0.0 if f(0.0) <= 0 else float(brentq(f, 0.0, 45.0, xtol=1e-3))
    return _PITCH_CACHE[k]


def aero_for(turbine) -> RotorAero:
    """The rotor aerodynamics of a turbine's deck (the AeroDyn main file its .fst names, else the
    one in its deck folder)."""
    if getattr(turbine, "aerodyn_main", ""):
        main = Path(turbine.aerodyn_main)
        return load_rotor_aero(main.parent, turbine.deck.hub_radius_m, turbine.deck.tip_radius_m, main=main)
    root = turbine.deck.path.parent
    # the packaged layout keeps elastodyn/, aerodyn/, airfoils/ side by side
    if not any(root.glob("*AeroDyn*")) and (root.parent / "aerodyn").is_dir():
        root = root.parent
    return load_rotor_aero(root, turbine.deck.hub_radius_m, turbine.deck.tip_radius_m)


@dataclass(frozen=True)
class LoadSet:
    """Loads of one run on the time grid t [s]."""
    t: np.ndarray
    span_m: np.ndarray          # stations from the blade root
    wind: np.ndarray            # (n_t, 3, n_s) [m/s] seen by the stations
    pN: np.ndarray              # (n_t, 3, n_s) [N/m] out of plane (downwind)
    pT: np.ndarray              # (n_t, 3, n_s) [N/m] in plane (direction of rotation)
    generalized: dict           # DOF name -> (n_t,) [N]
    hub_wind: np.ndarray        # (n_t,) [m/s]
    rpm: float
    pitch_deg: float
    meta: dict = field(default_factory=dict)
    derivatives: SectionDerivativeTable | None = None   # for two-way coupling (turbine/aero_coupling.py)

    def as_case_loads(self) -> GeneralizedLoads:
        return GeneralizedLoads(self.t, dict(self.generalized),
                                {"pN": self.pN, "pT": self.pT, "r_m": self.span_m, "wind": self.wind},
                                self.derivatives)


def _bem_table(aero, u_lo, u_hi, omega, pitch_rad, du=0.02):
    ug = np.arange(max(0.05, u_lo - 2 * du), u_hi + 2 * du, du)
    res = solve_bem(aero, np.repeat(ug[:, None], aero.span_m.size, axis=1), omega, pitch_rad)
    return ug, res.pN, res.pT


def generalized_loads(turbine, span_m: np.ndarray, pN: np.ndarray, pT: np.ndarray, t: np.ndarray,
                      omega_rad_s: float, azimuth0_rad: float = 0.0) -> dict:
    """The generalized forces [N] of distributed loads pN, pT (n_t, 3, n_s) [N/m] (Eq. 37-43)."""
    b = turbine.blade
    w_in = _span_weights(span_m, b.phi_in)
    w_out = _span_weights(span_m, b.phi_out)
    w_1 = _span_weights(span_m, np.ones_like)
    psi = omega_rad_s * t[:, None] + azimuth0_rad + 2 * np.pi * np.arange(3)[None, :] / 3
    gen = {}
    for i in range(3):
        gen[f"q{i + 1}_in"] = pT[:, i] @ w_in
        gen[f"q{i + 1}_out"] = pN[:, i] @ w_out
    gen["qn_out"] = (pN @ w_1).sum(axis=1)
    gen["qn_in"] = ((pT @ w_1) * np.cos(psi)).sum(axis=1)
    return gen


def with_pulse(turbine, loads: LoadSet, direction: str, p_n_m: float, duration_s: float,
               pattern=(1.0, 1.0, 1.0), azimuth0_rad: float = 0.0) -> LoadSet:
    """The loads plus a uniform pulse p_n_m [N/m] (x pattern[i] on blade i) along the span for
    0 < t <= duration_s, in-plane (direction 'in', on pT) or out-of-plane ('out', on pN): a free
    decay that reaches both models through the same loads."""
    if direction not in ("in", "out"):
        raise ModelInputError(f"pulse direction = {direction!r} is not one of in, out")
    on = ((loads.t > 0) & (loads.t <= duration_s + 1e-12)).astype(float)[:, None, None]
    add = on * p_n_m * np.asarray(pattern, dtype=float)[None, :, None] * np.ones(loads.span_m.size)
    pN = loads.pN + (add if direction == "out" else 0.0)
    pT = loads.pT + (add if direction == "in" else 0.0)
    gen = generalized_loads(turbine, loads.span_m, pN, pT, loads.t, loads.rpm * RPM_TO_RAD_S, azimuth0_rad)
    return replace(loads, pN=pN, pT=pT, generalized=gen, meta=dict(loads.meta, pulse=dict(
        direction=direction, p_n_m=p_n_m, duration_s=duration_s, pattern=list(pattern))))


def make_loads(turbine, wind_m_s: float, ti: float, seed: int, duration_s: float = 600.0,
               dt_s: float = 0.01, rpm: float = 12.1, pitch_deg: float | None = None,
               field_: WindField | None = None, n_grid: int = 11, shear_exponent: float = DEFAULT_SHEAR_EXPONENT,
               allow_beyond_cut_out: bool = False, azimuth0_rad: float = 0.0,
               min_wind_m_s: float | None = None, sampling: str = "frozen") -> LoadSet:
    """Turbulent loads on the time grid 0, dt, ..., duration (or from a given wind field).

    A Gaussian field at high TI can reach wind <= 0 at a station, where BEM has no meaning: that
    is an error unless min_wind_m_s is given, then the sampled wind is clipped to it and the
    clipped fraction of samples is reported in meta['clipped_fraction'].

    sampling: how the blades read the field (turbine.turbulence.rotational_sample). 'frozen' is
    this project's own convention; 'openfast' gives blade i what OpenFAST's blade i sees from the
    same field as a .bts file (mirrored rotor, Taylor advection with the stations at the rotor
    apex x = OverHang, the undeflected rotor without precone or tilt). A field synthesized here
    for 'openfast' is longer by the advection time (W/2 - x) / U, so it differs from the frozen
    run's field of the same seed; hub_wind is then the wind at the apex at the advected time."""
    t_wall = time.perf_counter()
    check_range("wind", wind_m_s, 0.0, None, "m/s", lo_open=True)
    op = getattr(turbine, "operating", None)
    cut_out = op.cut_out_wind_m_s if op is not None else NREL_CUT_OUT_WIND_M_S
    if not allow_beyond_cut_out:
        check_range("wind", wind_m_s, 0.0, cut_out, "m/s", lo_open=True,
                    hint=f"{cut_out:g} m/s is this turbine's cut-out; --allow-beyond-cut-out to go beyond")
    check_range("ti", ti, 0.0, 1.0)
    check_range("duration", duration_s, 0.0, 1e5, "s", lo_open=True)
    check_range("dt", dt_s, 0.0, 0.1, "s", lo_open=True)
    check_range("rpm", rpm, 0.0, 20.0, "rpm")
    if sampling not in SAMPLINGS:
        raise ModelInputError(f"sampling = {sampling!r} is not one of {', '.join(SAMPLINGS)}")
    pitch = steady_pitch_deg(wind_m_s, turbine) if pitch_deg is None else check_range("pitch", pitch_deg, -10, 90, "deg")
    aero = aero_for(turbine)
    n = int(round(duration_s / dt_s))
    t = np.arange(n + 1) * dt_s
    omega = rpm * RPM_TO_RAD_S
    # the undeflected stations' downwind position: the rotor apex (no precone, no tilt)
    x_apex = float(turbine.deck.overhang_m) if sampling == "openfast" else 0.0
    if field_ is None:
        needed = duration_s
        if sampling == "openfast":     # the field must reach the last advected time
            needed += float(openfast_time_shift_s(GRID_MARGIN * aero.tip_radius_m, x_apex, wind_m_s))
        field_ = synthesize_field(wind_m_s, ti, needed, seed,
                                  hub_height_m=op.hub_height_m if op is not None else NREL_HUB_HEIGHT_M,
                                  rotor_radius_m=aero.tip_radius_m, n_grid=n_grid,
                                  shear_exponent=shear_exponent)
    t_field = time.perf_counter() - t_wall
    wind = rotational_sample(field_, aero.r_m, t, omega, azimuth0_rad, sampling=sampling, x_m=x_apex)
    clipped = 0.0
    if min_wind_m_s is not None and np.min(wind) < min_wind_m_s:
        check_range("min_wind", min_wind_m_s, 0.0, None, "m/s", lo_open=True)
        clipped = float(np.mean(wind < min_wind_m_s))
        wind = np.maximum(wind, min_wind_m_s)
    if np.min(wind) <= 0:
        raise ModelInputError(f"turbulent wind reaches {np.min(wind):.2f} m/s <= 0 at a station: "
                              f"ti = {ti:g} is too high for wind = {wind_m_s:g} m/s")
    ug, pn_tab, pt_tab = _bem_table(aero, float(wind.min()), float(wind.max()), omega, np.radians(pitch))
    ns = aero.span_m.size
    pN = np.empty_like(wind)
    pT = np.empty_like(wind)
    for k in range(ns):
        pN[..., k] = np.interp(wind[..., k], ug, pn_tab[:, k])
        pT[..., k] = np.interp(wind[..., k], ug, pt_tab[:, k])
    x = aero.span_m
    gen = generalized_loads(turbine, x, pN, pT, t, omega, azimuth0_rad)
    hub = field_.hub_series()
    hub_t = np.interp(field_times(field_, t, sampling, x_apex), field_.t_s, hub)
    meta = dict(wind_m_s=wind_m_s, ti=ti, seed=seed, field=field_.source, n_grid=n_grid,
                shear_exponent=shear_exponent, field_wall_s=t_field,
                wall_s=time.perf_counter() - t_wall,
                cut_in_m_s=op.cut_in_wind_m_s if op is not None else NREL_CUT_IN_WIND_M_S, clipped_fraction=clipped)
    if sampling != "frozen":           # the frozen runs' records stay as they were
        meta.update(sampling=sampling, station_x_m=x_apex,
                    time_shift_s=float(field_times(field_, np.zeros(1), sampling, x_apex)[0]))
    table = derivative_table(aero, float(wind.min()), float(wind.max()), omega, np.radians(pitch))
    meta["wall_s"] = time.perf_counter() - t_wall
    return LoadSet(t, x, wind, pN, pT, gen, hub_t, rpm, pitch, meta, table)


def gravity_generalized(turbine, t: np.ndarray, rpm: float, azimuth0_rad: float = 0.0) -> dict:
    """Gravity's generalized in-plane blade loads g sin(Psi_i) m1_in (Eq. 47); zero on the nacelle (Eq. 48)."""
    psi = rpm * RPM_TO_RAD_S * t[:, None] + azimuth0_rad + 2 * np.pi * np.arange(3)[None, :] / 3
    g = GRAVITY_M_S2 * np.sin(psi) * turbine.blade.m1_in
    return {f"q{i + 1}_in": g[:, i] for i in range(3)}
