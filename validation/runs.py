"""Build a run from options: turbine -> loads -> devices -> controller -> Case, then a model.

The controller is designed on the reduced model and handed, unchanged, to whichever model runs.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from turbine.aero_coupling import AERO_MODES
from turbine.case import Case
from turbine.constants import (PAPER_DAMPER_LOCATION_FRACTION, PAPER_MASS_RATIO, PAPER_STROKE_AVAILABLE_M,
                               RPM_TO_RAD_S)
from turbine.devices import DEVICE_KINDS, make_devices
from turbine.errors import ModelInputError, check_range
from turbine.loads import DEFAULT_SHEAR_EXPONENT, make_loads

__all__ = ["RunOptions", "build_case", "run_model", "MODELS", "WEIGHTS", "TUNING_CHOICES"]

MODELS = ("reduced", "multibody")
OBSERVERS = ("none", "kalman")
"""'none': full-state feedback (the paper's assumption); 'kalman': a steady Kalman filter from the
blade's signals (turbine/sensors.py, reduced_model/observer_design.py)."""
WEIGHTS = ("vibration", "stroke-aware", "paper")
TUNING_CHOICES = ("paper", "own", "den_hartog", "h2")


DESIGN_SEED_OFFSET = 1000
"""The stroke-aware weights are designed on the loads of seed + 1000 (another realization of the
same wind, TI and duration), so the run's own seed checks the strokes rather than fixing them."""


@dataclass(frozen=True)
class RunOptions:
    device: str = "ccatmd"
    tension_n: float = 100e3
    wind_m_s: float = 12.0
    ti: float = 0.10
    seed: int = 1
    duration_s: float = 600.0
    dt_s: float = 0.01
    rpm: float = 12.1
    pitch_deg: float | None = None
    cable: str = "paper"
    design: str = "frozen"
    weights: str = "vibration"
    tuning: str = "paper"
    rotation_corrected: bool = False
    tmd_frequency_rad_s: float | None = None
    mass_ratio: float = PAPER_MASS_RATIO
    location_fraction: float = PAPER_DAMPER_LOCATION_FRACTION
    stroke_limit_m: float | None = None   # default: the paper's 1.5 m, scaled by the chord at x0 on another blade
    force_limit_n: float = float("inf")
    allow_beyond_cut_out: bool = False
    bts: str | None = None
    allow_unstable: bool = False
    design_seed: int | None = None        # seed of the loads the stroke-aware weights are tuned on (default seed + 1000)
    aero: str = "one-way"                 # 'two-way': the blades' own velocities in the inflow (turbine/aero_coupling.py)
    shear_exponent: float = DEFAULT_SHEAR_EXPONENT   # power-law shear of the mean wind (0: uniform)
    lqr_reference: str = "periodic"       # what the LQR regulates about: the passive orbit, or 'mean_static' (docs/vibration.md)
    observer: str = "none"                # 'kalman': the LQG loop from the blade's sensors (docs/vibration.md)
    sensor_noise: float = 1.0             # the sensors' noise over turbine/sensors.py's levels

    @property
    def design_seed_used(self) -> int:
        return self.seed + DESIGN_SEED_OFFSET if self.design_seed is None else self.design_seed

    def validate(self):
        if self.device not in DEVICE_KINDS:
            raise ModelInputError(f"--device = {self.device!r} is not one of {', '.join(DEVICE_KINDS)}")
        if self.weights not in WEIGHTS:
            raise ModelInputError(f"--weights = {self.weights!r} is not one of {', '.join(WEIGHTS)}")
        if self.tuning not in TUNING_CHOICES:
            raise ModelInputError(f"--tuning = {self.tuning!r} is not one of {', '.join(TUNING_CHOICES)}")
        check_range("--tension", self.tension_n, 0.0, 1e7, "N")
        check_range("--shear", self.shear_exponent, 0.0, 1.0)
        if self.observer not in OBSERVERS:
            raise ModelInputError(f"--observer = {self.observer!r} is not one of {', '.join(OBSERVERS)}")
        check_range("--sensor-noise", self.sensor_noise, 0.0, 1e6, lo_open=True)
        if self.lqr_reference not in ("mean_static", "periodic"):
            raise ModelInputError(f"--lqr-reference = {self.lqr_reference!r} is not one of mean-static, periodic")
        if self.lqr_reference == "periodic" and not self.rpm > 0:
            raise ModelInputError(f"--lqr-reference periodic needs a turning rotor: --rpm must be > 0 (got {self.rpm:g})")
        if self.aero not in AERO_MODES:
            raise ModelInputError(f"--aero = {self.aero!r} is not one of {', '.join(AERO_MODES)}")
        if self.design_seed is not None:
            check_range("design_seed", self.design_seed, 0, 2**32 - 1)
        check_range("--rpm", self.rpm, 0.0, 20.0, "rpm")
        check_range("--mass-ratio", self.mass_ratio, 0.0, 0.2, lo_open=True)
        if self.stroke_limit_m is not None:
            check_range("--stroke-limit", self.stroke_limit_m, 0.0, None, "m", lo_open=True)
        if not self.force_limit_n > 0:
            raise ModelInputError(f"--force-limit = {self.force_limit_n:g} N must be > 0 (inf: no limit)")
        return self


def for_turbine(tb, o: RunOptions) -> RunOptions:
    """The paper's device design on this turbine (Section 6.1): on the NREL 5 MW as the paper (6.67
    rad/s, +-1.5 m); on another blade the same rules at its own scale: tuned (Luft, rotation-
    corrected) to its own rotating in-plane frequency, the stroke limit the paper's 1.5 m scaled by
    the chord at the damper over the NREL 5 MW's chord there."""
    nrel = tb.operating is not None and tb.operating.name == "NREL 5 MW"
    kw = {}
    if o.stroke_limit_m is None:
        kw["stroke_limit_m"] = PAPER_STROKE_AVAILABLE_M / 2 if nrel else (
            PAPER_STROKE_AVAILABLE_M / 2 * _chord_at(tb, o.location_fraction) / _chord_at(_nrel(), o.location_fraction))
    if not nrel and o.tuning == "paper" and o.tmd_frequency_rad_s is None:
        kw["tuning"] = "own"
    return replace(o, **kw) if kw else o


def _nrel():
    from turbine import load_turbine
    return load_turbine()


def _chord_at(tb, fraction: float) -> float:
    from turbine.loads import aero_for
    aero = aero_for(tb)
    return float(np.interp(fraction * tb.blade_length_m, aero.span_m, aero.chord_m))


def own_in_plane_rad_s(tb, rpm: float) -> float:
    """The reduced model's own blade in-plane frequency [rad/s] at rpm (uncontrolled, Floquet)."""
    from reduced_model import natural_frequencies, system_for
    f = natural_frequencies(system_for(Case(tb, make_devices("none", tb), rpm=rpm)))["blade_in_plane_hz"]
    return 2 * math.pi * f


def devices_for(tb, o: RunOptions):
    o = for_turbine(tb, o)
    kw = dict(mass_ratio=o.mass_ratio, location_fraction=o.location_fraction,
              rotation_corrected=o.rotation_corrected, rpm=o.rpm, cable_tension_n=o.tension_n or 1.0,
              stroke_limit_m=o.stroke_limit_m, force_limit_n=o.force_limit_n)
    if o.tmd_frequency_rad_s is not None:
        kw["tuning_rad_s"] = o.tmd_frequency_rad_s
    if o.device == "none":
        return make_devices("none", tb)
    tuning = o.tuning
    if tuning == "own":
        # the paper's Luft tuning at this model's own rotating in-plane frequency (the paper tuned to
        # its model's frequency; ours sits 4-6 % above the paper's), with the rotation correction
        if o.tmd_frequency_rad_s is None:
            kw["tuning_rad_s"] = own_in_plane_rad_s(tb, o.rpm)
        kw["rotation_corrected"] = True
        tuning = "paper"
    if tuning == "h2":
        from reduced_model.design import h2_tuned_devices
        return h2_tuned_devices(tb, o.device, **{k: v for k, v in kw.items() if k != "rpm"}, rpm=o.rpm)[0]
    if o.device == "ccatmd":
        check_range("--tension", o.tension_n, 0.0, 1e7, "N", lo_open=True)
    return make_devices(o.device, tb, tuning=tuning, **kw)


def build_case(tb, o: RunOptions, loads=None, design_loads=None) -> tuple[Case, object, dict]:
    """(case with controller, LoadSet, info): info holds loads_wall_s and the design record.
    design_loads: the LoadSet the stroke-aware weights are tuned on (default: made for
    o.design_seed_used)."""
    o = for_turbine(tb, o.validate())
    info = {"run_options": o}
    if loads is None:
        t0 = time.perf_counter()
        fld = None
        if o.bts:
            from turbine.turbulence import read_bts
            fld = read_bts(o.bts)
        loads = make_loads(tb, o.wind_m_s, o.ti, o.seed, o.duration_s, o.dt_s, o.rpm, o.pitch_deg,
                           field_=fld, shear_exponent=o.shear_exponent, allow_beyond_cut_out=o.allow_beyond_cut_out)
        info["loads_wall_s"] = time.perf_counter() - t0
    dev = devices_for(tb, o)
    _check_fits_the_blade(tb, o)
    case = Case(tb, dev, rpm=o.rpm, duration_s=o.duration_s, dt_s=o.dt_s, loads=loads.as_case_loads(),
                cable_model=o.cable, aero=o.aero, meta=dict(wind_m_s=o.wind_m_s, ti=o.ti, seed=o.seed,
                                               pitch_deg=loads.pitch_deg, tension_n=o.tension_n,
                                               shear_exponent=o.shear_exponent))
    _check_time_step(case)
    if o.device == "tmd":
        from reduced_model.stability import floquet_stability
        r = floquet_stability(case, include_cable=True)
        if not r["stable"] and o.allow_unstable:
            import sys
            print(f"ccatmd: warning: device = tmd: the periodic system is unstable (max |Floquet multiplier| = "
                  f"{r['max_floquet_multiplier']:.3f}); running it because of --allow-unstable", file=sys.stderr)
        if not r["stable"] and not o.allow_unstable:
            raise ModelInputError(
                f"device = tmd tuned at {np.sqrt(dev.blade[0].stiffness_n_m / dev.blade[0].mass_kg) / (2 * np.pi):.3f} Hz makes the "
                f"periodic system unstable (max |Floquet multiplier| = {r['max_floquet_multiplier']:.3f} > 1; a TMD "
                f"at 1P is parametrically excited by gravity); pass --allow-unstable to run it anyway")
    if o.device in ("atmd", "ccatmd"):
        from reduced_model.design import design_lqr, stroke_aware_lqr, vibration_lqr
        t0 = time.perf_counter()
        if o.weights == "paper":
            fb, _ = design_lqr(case, o.design, reference=o.lqr_reference)
        elif o.weights == "vibration":
            fb, _ = vibration_lqr(case, o.design, reference=o.lqr_reference)
        else:
            if design_loads is None:
                # a measured field (--bts) has one realization: the weights are tuned on it
                design_loads = loads if o.bts else make_loads(
                    tb, o.wind_m_s, o.ti, o.design_seed_used, o.duration_s, o.dt_s, o.rpm, o.pitch_deg,
                    shear_exponent=o.shear_exponent, allow_beyond_cut_out=o.allow_beyond_cut_out)
            # designed one-way: a two-way run gets the controller of the one-way run, so the two
            # differ by the aerodynamic coupling alone
            fb, rec = stroke_aware_lqr(replace(case, loads=design_loads.as_case_loads(), aero="one-way"),
                                       design=o.design, reference=o.lqr_reference)
            rec["design_seed"] = None if o.bts else o.design_seed_used
            info["stroke_aware"] = rec
        if fb.orbit is not None and case.aero != "one-way" and o.weights == "stroke-aware":
            # the orbit of the run's own aerodynamics (the design ran one-way): two-way damping
            # moves the flap's periodic response a long way
            from reduced_model.design import periodic_orbit
            fb = replace(fb, orbit=periodic_orbit(case))
        if o.observer == "kalman":
            from reduced_model.observer_design import lqg_feedback
            fb = lqg_feedback(case, fb, noise_scale=o.sensor_noise, seed=o.seed)
        case = replace(case, controller=fb)
        info["design"] = fb.design
        info["design_wall_s"] = time.perf_counter() - t0
    return case, loads, info


def _check_fits_the_blade(tb, o: RunOptions):
    """The damper's stroke (one side) must fit in the chord at the damper (AeroDyn chord)."""
    if o.device == "none":
        return
    x0 = o.location_fraction * tb.blade_length_m
    chord = _chord_at(tb, o.location_fraction)
    check_range("--stroke-limit", o.stroke_limit_m, 0.0, chord, "m", lo_open=True,
                hint=f"the chord at the damper (x0 = {x0:.1f} m) is {chord:.2f} m")


MIN_STEPS_PER_PERIOD = 10
"""Both integrators are implicit and unconditionally stable, but the multibody controller is a
sampled (zero-order-hold) one and accuracy needs the fastest structural mode resolved: dt must
give at least this many steps per period of the highest open-loop mode."""


def _check_time_step(case: Case):
    from reduced_model.model import system_for
    s = system_for(case)
    w = np.sqrt(np.abs(np.linalg.eigvals(s.state_matrix(0.0) @ s.state_matrix(0.0))))
    w_max = float(np.max(w)) if w.size else 0.0
    if w_max > 0:
        t_min = 2 * np.pi / w_max
        check_range("--dt", case.dt_s, 0.0, t_min / MIN_STEPS_PER_PERIOD, "s", lo_open=True,
                    hint=f"the fastest mode has a period of {t_min:.3f} s and needs {MIN_STEPS_PER_PERIOD} steps")


def run_model(model: str, case: Case, multibody_options=None, reduced: str = "paper"):
    """One run of `model` ('reduced': the variant `reduced`, reduced_model/variants.py)."""
    if model == "reduced":
        from reduced_model.variants import reduced_variant
        return reduced_variant(reduced).simulate(case)
    if model == "multibody":
        from multibody_model import simulate
        return simulate(case, multibody_options)
    raise ModelInputError(f"--model = {model!r} is not one of {', '.join(MODELS)}")


def omega_rad_s(rpm: float) -> float:
    return rpm * RPM_TO_RAD_S
