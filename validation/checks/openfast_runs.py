"""The against-OpenFAST part of `ccatmd validate`: the shipped OpenFAST cases (or OpenFAST
rerun on them), our two models on the same cases, and their checks (openfast.py)."""
from __future__ import annotations

from dataclasses import replace

from .openfast import openfast_checks, openfast_metrics, tmd_ratio_checks
from .tolerances import run_failed

__all__ = ["openfast_jobs", "openfast_section"]


def openfast_jobs(turbine, plan, mbo, jobs: dict) -> dict:
    """Add to `jobs` the multibody run of each OpenFAST case and, with plan.openfast_executable,
    the OpenFAST run too (both go to the same workers); returns the built cases by name (and
    under '_folder' the temporary folder of their .bts files, removed by openfast_section)."""
    import tempfile
    from pathlib import Path
    from multibody_model import simulate as mb_sim
    from openfast_model.decks import PREROLL_S
    from openfast_model.model import OpenFASTOptions
    from openfast_model.model import simulate as of_sim
    from openfast_model.reference import reference_blade
    from validation.openfast_cases import WIND_FILE, openfast_case, reference_options, reference_turbine
    tmp = tempfile.TemporaryDirectory(prefix="ccatmd-openfast-cases-")
    folder = Path(tmp.name)
    built = {"_folder": tmp}
    for name in plan.openfast_cases:
        sub = folder / name
        case, loads, info, deck = openfast_case(reference_turbine(name, turbine), reference_options(name), sub,
                                                PREROLL_S)
        deck = replace(deck, blade=reference_blade(name))
        if deck.wind_file:
            deck = replace(deck, wind_source=str(sub / WIND_FILE))
        built[name] = (case, deck)
        jobs[("openfast_multibody", name)] = (mb_sim, (case, replace(mbo, progress=False)), {})
        if plan.openfast_executable:
            jobs[("openfast", name)] = (of_sim, (case, OpenFASTOptions(executable=plan.openfast_executable,
                                                                    decks=deck)), {})
    return built


def _window(res, t0: float):
    """The result from t0 on (the statistics skip the start-up)."""
    import numpy as np
    k = int(np.searchsorted(res.t, t0 - 1e-9))
    meta = dict(res.meta)
    if "azimuth_rad" in meta:
        meta["azimuth_rad"] = np.asarray(meta["azimuth_rad"])[k:]
    return replace(res, t=res.t[k:], q=res.q[:, k:], qd=res.qd[:, k:], u=res.u[:, k:],
                   cable_force=res.cable_force[:, k:], cable_tension=res.cable_tension[:, k:], meta=meta)


def openfast_section(turbine, plan, built: dict, mb_out: dict) -> tuple[list, dict, dict]:
    """(checks, runs by label, metrics by label) of every OpenFAST case."""
    from openfast_model.reference import SETTLE_S, load_reference
    from reduced_model.variants import reduced_variant
    from turbine.errors import ModelInputError
    red_sim = reduced_variant(plan.reduced).simulate
    checks, runs, metrics = [], {}, {}
    built = dict(built)
    folder = built.pop("_folder", None)
    for name, (case, _) in built.items():
        label = f"openfast_{name}"
        r = {"reduced": red_sim(case), "multibody": mb_out[("openfast_multibody", name)]}
        if plan.reduced != "paper":      # the paper's model beside the improved one (a column, not checked)
            r["reduced_paper"] = reduced_variant("paper").simulate(case)
        if plan.openfast_executable:
            r["openfast"] = mb_out[("openfast", name)]
        else:
            try:
                r["openfast"] = load_reference(name, turbine_name=turbine.name)
            except ModelInputError as e:
                checks.append(run_failed(f"openfast.{name}.reference_available", str(e)))
                continue
        runs[label] = r
        t0 = SETTLE_S.get(name, 0.0)
        windowed = {m: (_window(x, t0) if not x.failed else x) for m, x in r.items()}
        c, metrics[label] = openfast_checks(name, windowed, case.rpm, case.azimuth0_rad,
                                            turbulent=case.meta.get("ti", 0.0) > 0)
        if "reduced_paper" in windowed and not windowed["reduced_paper"].failed:
            m = openfast_metrics(windowed["reduced_paper"], case.rpm, case.azimuth0_rad)
            m.pop("_vibration_in_plane", None)
            metrics[label]["reduced_paper"] = m
        checks += c
    checks += tmd_ratio_checks(metrics, {f"openfast_{n}": f"openfast_{n.replace('_tmd', '_none')}"
                                         for n in built if n.endswith("_tmd") and "turbulent" in n})
    if folder is not None:
        folder.cleanup()
    return checks, runs, metrics
