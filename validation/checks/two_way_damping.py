"""Damping under two-way aerodynamics: each model's free decays of the collective edge and flap
modes against the linearized prediction (validation/damping.py)."""
from __future__ import annotations

from .tolerances import Check, relative

__all__ = ["decay_cases", "damping_checks", "damping_finding"]


def decay_cases(turbine, plan) -> tuple:
    """(loaded case, unloaded case, prediction): the steady two-way states the decays start from
    and the structural + linearized aerodynamic damping predicted for them."""
    from validation.damping import predicted_damping, steady_case
    damp_case = steady_case(turbine, plan.wind_m_s, plan.rpm, "two-way")
    damp_pred = predicted_damping(damp_case, plan.reduced)
    damp_case_unloaded = steady_case(turbine, plan.wind_m_s, plan.rpm, "two-way", mean_loads=False)
    return damp_case, damp_case_unloaded, damp_pred


def damping_checks(damping: dict, plan, pitch_deg: float) -> list[Check]:
    """damping: {'predicted', 'reduced', 'multibody', 'multibody_unloaded': {'edge'|'flap':
    {'damping_ratio', ...}}}: each decay's damping ratio (value) against the prediction."""
    pred = damping["predicted"]
    checks = []
    for model in ("reduced", "multibody", "multibody_unloaded"):
        for mode in ("edge", "flap"):
            how = ("about the undeformed blade (the operating point's damping, not its mean loads)"
                   if model.endswith("unloaded") else "about the steady loaded state")
            checks.append(relative(f"damping.two_way.{model}.{mode}", damping[model][mode]["damping_ratio"],
                                   pred[mode]["damping_ratio"], "damping_linearized", "-",
                                   f"collective {mode} mode, {plan.wind_m_s:g} m/s, {plan.rpm:g} rpm, pitch "
                                   f"{pitch_deg:g} deg, no gravity, {how}; free decay (value) vs prediction"))
    return checks


def damping_finding(damping: dict, plan) -> dict:
    """The decays beside the prediction, and what the loaded beam's lower edgewise damping means."""
    p = damping["predicted"]
    txt = []
    for mode in ("edge", "flap"):
        txt.append(f"{mode}: predicted {100 * p[mode]['damping_ratio']:.2f} % (structural "
                   f"{100 * p[mode]['structural_damping_ratio']:.2f} %), reduced decay "
                   f"{100 * damping['reduced'][mode]['damping_ratio']:.2f} %, multibody decay "
                   f"{100 * damping['multibody'][mode]['damping_ratio']:.2f} %")
    fc = {m: (damping[m]["edge"].get("flap_content"), damping[m]["edge"].get("flap_phase_deg"))
          for m in ("reduced", "multibody", "multibody_unloaded")}
    un = damping["multibody_unloaded"]["edge"]["damping_ratio"]
    return {"name": "damping.two_way", "value": damping["multibody"]["edge"]["damping_ratio"], "unit": "-",
            "detail": damping,
            "text": f"collective modes at {plan.wind_m_s:g} m/s, {plan.rpm:g} rpm, two-way: " + "; ".join(txt)
                    + f". About the undeformed blade (the same damping, no mean loads) the multibody's edge mode has "
                      f"{100 * un:.2f} % ({100 * (un / p['edge']['damping_ratio'] - 1):+.1f} % from the prediction): the "
                      f"linearization and its projection hold; under the mean loads the beam's steady flap deflection "
                      f"couples its edgewise mode to flap through the deflected geometry and the edgewise damping falls by "
                      f"{100 * (1 - damping['multibody']['edge']['damping_ratio'] / un):.0f} %, which a model linearized "
                      f"about the undeformed blade cannot show. The edgewise mode's out-of-plane content (collective flap "
                      f"over edge amplitude, phase): reduced {fc['reduced'][0]:+.3f} at {fc['reduced'][1]:.0f} deg, "
                      f"multibody loaded {fc['multibody'][0]:+.3f} at {fc['multibody'][1]:.0f} deg, unloaded "
                      f"{fc['multibody_unloaded'][0]:+.3f} at {fc['multibody_unloaded'][1]:.0f} deg"}
