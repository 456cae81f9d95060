"""What `ccatmd validate` runs: the plan (cases, speeds, record length) and the independent
multibody jobs it makes."""
from __future__ import annotations

from dataclasses import dataclass, replace

from turbine.loads import DEFAULT_SHEAR_EXPONENT

__all__ = ["ValidationPlan", "FULL_RECORD_S", "STATISTICAL_PREFIXES", "FORMULATION_CASES", "case_options",
           "plan_for_turbine", "multibody_jobs", "formulation_cases", "mark_indicative"]

FULL_RECORD_S = 600.0

STATISTICAL_PREFIXES = ("response.", "control.", "stroke.", "cable.")
"""Checks on statistics of a turbulent record: on a record shorter than FULL_RECORD_S (--quick)
they are reported as indicative and not counted in the verdict. With 0.5 % damping the in-plane
mode's correlation time is 1/(zeta omega) = 30 s, so a 60 s record holds about one independent
sample of its resonant response: its std scatters by tens of percent between realizations."""

FORMULATION_CASES = ("none", "tmd", "ccatmd200")
"""The cases run with both multibody blade formulations (one-way: the floating-frame blade has no
two-way aerodynamics)."""


@dataclass
class ValidationPlan:
    duration_s: float = 600.0
    cases: tuple = ("none", "tmd", "atmd", "ccatmd100", "ccatmd200")
    constant_tension_case: str | None = "ccatmd200"
    campbell_rpm: tuple = (0.0, 5.0, 10.0, 12.1, 15.0)
    multibody_campbell_rpm: tuple = (0.0, 6.0, 12.1, 15.0)
    seed: int = 1
    wind_m_s: float = 12.0
    ti: float = 0.10
    rpm: float = 12.1
    two_way: bool = True            # every case also with two-way aerodynamics, and the damping decays
    formulations: bool = True       # the floating-frame blade against the geometrically exact one
    shear_exponent: float = DEFAULT_SHEAR_EXPONENT   # power-law shear of the mean wind (0: uniform)
    bands: dict | None = None       # frequency bands (bands_for); set by run_validation
    openfast_cases: tuple = ("steady_none", "steady_tmd", "turbulent_none", "turbulent_tmd", "beamdyn_steady_none",
                             "beamdyn_turbulent_none")   # compared with OpenFAST (openfast_model/reference.py)
    openfast_executable: str | None = None                 # rerun them with this OpenFAST; None: the shipped results
    reduced: str = "paper"          # the reduced model checked: 'paper' or 'improved' (reduced_model/variants.py)

    @classmethod
    def quick(cls):
        return cls(duration_s=60.0, cases=("none", "tmd", "ccatmd200"), constant_tension_case=None,
                   campbell_rpm=(0.0, 6.0, 12.1, 15.0), multibody_campbell_rpm=(0.0, 12.1),
                   openfast_cases=("steady_none", "steady_tmd"))


def case_options(label: str, plan: ValidationPlan, cable: str):
    """RunOptions of a case label: 'none', 'tmd', 'atmd' or 'ccatmd<tension in kN>'."""
    from validation.runs import RunOptions
    dev, tension = ("ccatmd", float(label[6:]) * 1e3) if label.startswith("ccatmd") else (label, 0.0)
    # the cross-model checks run the paper's control (Q = I, stroke-aware, about the static point)
    return RunOptions(device=dev, tension_n=tension or 100e3, wind_m_s=plan.wind_m_s, ti=plan.ti, seed=plan.seed,
                      duration_s=plan.duration_s, rpm=plan.rpm, cable=cable, shear_exponent=plan.shear_exponent,
                      weights="stroke-aware", lqr_reference="mean_static")


def plan_for_turbine(turbine, plan: ValidationPlan) -> ValidationPlan:
    """Another turbine than the NREL 5 MW gets the Campbell speeds at the same fractions of its
    rated speed as 0..15 rpm of 12.1; every turbine its frequency bands (bands_for)."""
    from .metrics import bands_for
    if getattr(turbine.operating, "name", "") != "NREL 5 MW":
        scale = plan.rpm / 12.1
        plan = replace(plan, campbell_rpm=tuple(round(r * scale, 3) for r in plan.campbell_rpm),
                       multibody_campbell_rpm=tuple(round(r * scale, 3) for r in plan.multibody_campbell_rpm))
        # the OpenFAST cases are the NREL 5 MW's (12 m/s, 12.1 rpm, its BeamDyn deck)
        plan = replace(plan, openfast_cases=())
    return replace(plan, bands=bands_for(turbine, plan.rpm))


def multibody_jobs(turbine, plan: ValidationPlan, built: dict, mbo, decay_cases, progress: bool) -> dict:
    """The independent multibody jobs, {key: (function, args, kwargs)}, longest first: one run per
    case (and with the constant-tension cable, two-way aerodynamics, the floating-frame blade),
    the damping decays (decay_cases: (case, unloaded case, prediction) or None), the eigenvalues
    and free decays of each Campbell speed."""
    from multibody_model import simulate as mb_sim
    from multibody_model.frequencies import natural_frequencies as mb_freq
    from validation.damping import decay_damping
    mbo_run = replace(mbo, progress=progress)
    jobs = {}
    for label in plan.cases:
        jobs[("run", label)] = (mb_sim, (built[label][0], mbo_run), {})
        if label == plan.constant_tension_case:
            jobs[("run_constant_tension", label)] = (mb_sim, (built[label][0], replace(mbo_run, cable="constant_tension")), {})
    if plan.two_way:
        # the same case, loads and controller with the blades' velocities in the inflow
        for label in plan.cases:
            jobs[("run_two_way", label)] = (mb_sim, (replace(built[label][0], aero="two-way"), mbo_run), {})
        damp_case, damp_case_unloaded, damp_pred = decay_cases
        jobs[("decay", "multibody")] = (decay_damping, ("multibody", damp_case, damp_pred, mbo), {})
        jobs[("decay_unloaded", "multibody")] = (decay_damping, ("multibody", damp_case_unloaded, damp_pred, mbo), {})
    for rpm in dict.fromkeys((plan.rpm, *plan.multibody_campbell_rpm, 0.0)):
        jobs[("frequencies", rpm)] = (mb_freq, (turbine, rpm, mbo), {})
    if plan.formulations:
        # the same one-way cases and frequencies with the floating-frame blade
        for label in formulation_cases(plan):
            jobs[("run_ffrf", label)] = (mb_sim, (built[label][0], replace(mbo_run, blade="ffrf")), {})
        for rpm in (plan.rpm, 0.0):
            jobs[("frequencies_ffrf", rpm)] = (mb_freq, (turbine, rpm, replace(mbo, blade="ffrf")), {})
    return jobs


def formulation_cases(plan: ValidationPlan) -> list:
    """The plan's cases run with both blade formulations."""
    return [c for c in FORMULATION_CASES if c in plan.cases] if plan.formulations else []


def mark_indicative(checks: list, plan: ValidationPlan) -> None:
    """On a record shorter than FULL_RECORD_S the statistical checks are indicative, not counted."""
    if plan.duration_s >= FULL_RECORD_S:
        return
    for c in checks:
        if c.name.startswith(STATISTICAL_PREFIXES):
            c.indicative = True
            c.note = (c.note + "; " if c.note else "") + (f"indicative: a {plan.duration_s:g} s record is too short for "
                                                          "this statistic (the full plan judges it)")
