"""`ccatmd validate`'s run: plan the independent multibody jobs, run them, start the reduced model
from each multibody run's state, and gather every family's checks and findings.

Both models are fed the same case (same loads arrays, same devices, the same LQR gain). The
multibody run starts from its settled state after the pre-roll; the reduced model is started
from that same state (its coordinates measured on the multibody, multibody_model/observe.py),
so the comparison is not polluted by two different start-up transients.
"""
from __future__ import annotations

import sys
import time
from dataclasses import asdict, replace
from pathlib import Path

from .cable import cable_family
from .control import detuning_finding, detuning_table, reduction_checks, stroke_checks
from .findings import aero_neglect_findings, higher_modes_finding, in_plane_bands_findings
from .formulations import formulation_checks
from .frequencies import (campbell_table, deck_mode_shapes_finding, frequency_checks, frequency_gap_finding,
                          frequency_table, not_the_papers_finding, reduced_multiblade)
from .metrics import response_metrics
from .openfast_runs import openfast_jobs, openfast_section
from .plan import (ValidationPlan, case_options, formulation_cases, mark_indicative, multibody_jobs,
                   plan_for_turbine)
from .responses import response_family
from .tolerances import run_failed
from .two_way_damping import damping_checks, damping_finding, decay_cases

__all__ = ["run_validation"]


def _log(msg, verbose):
    if verbose:
        print(f"ccatmd validate: {msg}", file=sys.stderr, flush=True)


def _runs_of_case(label: str, case, plan: ValidationPlan, mb_out: dict) -> tuple[dict, list]:
    """The multibody runs of a case and the reduced runs started from their states at t = 0 (for a
    CCATMD with both cable models); the checks of runs that did not complete."""
    from reduced_model.variants import reduced_variant
    variant = reduced_variant(plan.reduced)
    red_sim = variant.simulate
    mb = mb_out[("run", label)]
    runs = {"multibody": mb}
    if mb.failed:
        return runs, [run_failed(f"run.{label}.multibody_completes", mb.message)]
    failed = []
    own = variant.validation_cable
    for cab in ("paper", own) if label.startswith("ccatmd") else (own,):
        runs["reduced" if cab == own else "reduced_paper_cable"] = red_sim(
            replace(case, cable_model=cab), q0=mb.q[:, 0], v0=mb.qd[:, 0])
    if label == plan.constant_tension_case:
        runs["multibody_constant_tension"] = mb_out[("run_constant_tension", label)]
    if plan.two_way:
        mb2 = mb_out[("run_two_way", label)]
        runs["multibody_two_way"] = mb2
        if mb2.failed:
            failed.append(run_failed(f"run.{label}.multibody_two_way_completes", mb2.message))
        else:
            runs["reduced_two_way"] = red_sim(replace(case, aero="two-way", cable_model=own), q0=mb2.q[:, 0],
                                              v0=mb2.qd[:, 0])
    return runs, failed


def _case_families(label: str, case, runs: dict, metrics: dict, plan: ValidationPlan):
    """(checks, findings, calibrations) of one case's responses, strokes and cable."""
    from reduced_model.variants import reduced_variant
    checks, findings = response_family(label, runs, metrics,
                                       lambda: reduced_variant(plan.reduced).static_in_plane_split(case), plan.reduced)
    calibrations = []
    if case.devices.has_dampers:
        checks += stroke_checks(label, runs, metrics, case.devices.blade[0].stroke_limit_m)
    if case.devices.has_cables:
        c, f, calibrations = cable_family(label, case.devices.blade[0].cable_tension_n, runs, metrics, plan)
        checks += c
        findings += f
    findings.append(higher_modes_finding(label, metrics["reduced"], metrics["multibody"]))
    return checks, findings, calibrations


def _reduced_blade(turbine, reduced: str) -> dict:
    """Where the reduced model's blade comes from: its sections and its shapes."""
    if reduced == "paper":
        return turbine.blade_description()
    from reduced_model.improved.system import basis_of
    return {"sections": turbine.sections.source, "mode_shapes": [s.name for s in basis_of(turbine).shapes_in]}


def run_validation(turbine, plan: ValidationPlan, mb_options=None, verbose: bool = True, workers: int = 1,
                   scheduler: str | None = None, run_store: Path | None = None, resume: bool = False) -> dict:
    """Run both models on the plan's cases and evaluate every check. Returns a dict with
    'checks', 'findings', 'frequencies', 'campbell', 'metrics', 'runs' (results), 'loads'.

    The multibody runs (eigenvalues, free decays, one run per case) are independent: with
    workers > 1 they run in parallel on a local Dask cluster, or on the Dask scheduler at
    `scheduler`; with a run_store each finished run is kept there, and resume=True loads the
    kept ones instead of running them (validation/parallel.py). The reduced runs, which start
    from each multibody run's state at t = 0, follow here."""
    from multibody_model import MultibodyOptions
    from turbine.loads import make_loads
    from validation.parallel import run_jobs
    from validation.runs import DESIGN_SEED_OFFSET, build_case

    mbo = mb_options or MultibodyOptions()
    if mbo.blade != "ge":
        from turbine.errors import ModelInputError
        raise ModelInputError(f"blade = {mbo.blade!r}: validate runs the geometrically exact blade ('ge') as the "
                              "multibody reference and checks the floating-frame one against it itself")
    t_start = time.perf_counter()
    nrel = getattr(turbine.operating, "name", "") == "NREL 5 MW"
    plan = plan_for_turbine(turbine, plan)

    # ---- the multibody runs, all independent ----------------------------------------------
    _log(f"loads: {plan.wind_m_s:g} m/s, TI {plan.ti:g}, seed {plan.seed}, {plan.duration_s:g} s", verbose)
    loads = make_loads(turbine, plan.wind_m_s, plan.ti, plan.seed, plan.duration_s, 0.01, plan.rpm,
                       shear_exponent=plan.shear_exponent)
    design_loads = make_loads(turbine, plan.wind_m_s, plan.ti, plan.seed + DESIGN_SEED_OFFSET, plan.duration_s, 0.01,
                              plan.rpm, shear_exponent=plan.shear_exponent)
    built = {label: build_case(turbine, case_options(label, plan, "consistent"), loads=loads, design_loads=design_loads)
             for label in plan.cases}
    decays = decay_cases(turbine, plan) if plan.two_way else None
    jobs = multibody_jobs(turbine, plan, built, mbo, decays, progress=verbose and workers <= 1 and not scheduler)
    of_built = openfast_jobs(turbine, plan, mbo, jobs)
    _log(f"{len(jobs)} multibody runs ({plan.duration_s:g} s cases, free decays, eigenvalues) on "
         f"{'the scheduler at ' + scheduler if scheduler else f'{max(workers, 1)} worker(s)'}", verbose)
    mb_out = run_jobs(jobs, workers, progress=verbose, label="multibody", scheduler=scheduler, run_store=run_store,
                      resume=resume)

    # ---- frequencies and Campbell table ---------------------------------------------------
    _log("frequencies", verbose)
    freqs = frequency_table(turbine, plan.rpm, mb_out, plan.reduced)
    findings = [not_the_papers_finding(turbine), deck_mode_shapes_finding(turbine)] if not nrel else []
    mbc = {"reduced": reduced_multiblade(turbine, plan.rpm, plan.reduced), "multibody": freqs["multibody"]["rotating"]["multiblade"]}
    towers = {"tower_side_side_hz": turbine.nacelle.target_side_side_hz,
              "tower_fore_aft_hz": turbine.nacelle.target_fore_aft_hz}
    checks, calibrations = frequency_checks(freqs, mbc, plan.rpm, towers, nrel)
    campbell = campbell_table(turbine, plan, mb_out)

    # ---- each case: responses under identical loads, strokes, cable -----------------------
    runs, metrics = {}, {}
    for label in plan.cases:
        case, _, info = built[label]
        runs[label], failed = _runs_of_case(label, case, plan, mb_out)
        checks += failed
        if runs[label]["multibody"].failed:
            continue
        metrics[label] = {m: response_metrics(r, plan.rpm, bands=plan.bands) for m, r in runs[label].items() if not r.failed}
        metrics[label]["_controller"] = info.get("design", "")
        c, f, cal = _case_families(label, case, runs[label], metrics[label], plan)
        checks, findings, calibrations = checks + c, findings + f, calibrations + cal

    # ---- against OpenFAST -------------------------------------------------------------------
    of_checks, of_runs, of_metrics = openfast_section(turbine, plan, of_built, mb_out)
    checks += of_checks

    # ---- control effectiveness, two-way damping, detuning, formulations -------------------
    if "none" in metrics:
        checks += reduction_checks(metrics)
        if plan.two_way:
            findings += aero_neglect_findings(metrics)
    damping = None
    if plan.two_way:
        from validation.damping import decay_damping
        damping = {"predicted": decays[2], "reduced": decay_damping("reduced", decays[0], decays[2],
                                                                    reduced=plan.reduced),
                   "multibody": mb_out[("decay", "multibody")],
                   "multibody_unloaded": mb_out[("decay_unloaded", "multibody")]}
        checks += damping_checks(damping, plan, decays[0].meta["pitch_deg"])
        findings.append(damping_finding(damping, plan))
    detuning = detuning_table(turbine, plan, loads)
    findings.append(detuning_finding(detuning))
    if "none" in metrics:
        findings += in_plane_bands_findings(metrics)
    formulation = None
    if plan.formulations:
        f_checks, f_finding, formulation = formulation_checks(plan.rpm, freqs, mb_out, formulation_cases(plan))
        checks += f_checks
        findings.append(f_finding)
    findings.append(frequency_gap_finding(freqs, plan.rpm, turbine.blade.damping_ratio_in, turbine.blade.phi_in.name,
                                          plan.reduced))
    mark_indicative(checks, plan)
    paper_reduced = None
    if plan.reduced != "paper":
        from .improved_gaps import paper_side
        _log("the paper's model beside the improved one", verbose)
        paper_reduced = paper_side(turbine, plan, runs, built, decays)
    return dict(checks=checks, paper_reduced=paper_reduced, findings=findings, calibrations=calibrations, detuning=detuning, frequencies=freqs,
                campbell=campbell, metrics=metrics, damping=damping, formulation=formulation,
                multibody_sections=freqs["multibody"]["parked"].get("sections"),
                reduced_blade=_reduced_blade(turbine, plan.reduced), runs=runs, loads=loads, openfast_runs=of_runs,
                openfast_metrics=of_metrics,
                passed=all(c.passed or c.indicative for c in checks), wall_s=time.perf_counter() - t_start,
                plan=asdict(plan), n_elements=mbo.n_elements, workers=max(workers, 1))
