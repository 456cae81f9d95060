"""The cable: the multibody steel cable's tension against the reduced model's constant T_cab, its
calibration at t = 0, and which of the reduced model's cable forces the multibody follows."""
from __future__ import annotations

import numpy as np

from .metrics import correlation, response_metrics
from .tolerances import Check, at_most

__all__ = ["cable_family"]


def cable_family(label: str, tension_n: float, runs: dict, metrics: dict, plan) -> tuple[list[Check], list[dict], list[dict]]:
    """(checks, findings, calibrations) of one cable case with T_cab = tension_n. runs: {'reduced',
    'reduced_paper_cable', 'multibody'[, 'multibody_constant_tension']: result}; metrics: their
    response_metrics, to which the multibody's tension range is added."""
    red, rp, mb = runs["reduced"], runs["reduced_paper_cable"], runs["multibody"]
    T, ten = tension_n, mb.cable_tension
    Mm = metrics["multibody"]
    calibrations = [{"name": f"cable.{label}.initial_tension", "value": float(np.mean(ten[:, 0])), "unit": "N",
                     "target": T, "how": "multibody: each cable's reference length is relaxed toward T_cab "
                     "during the pre-roll and left alone for the last second (mean over blades)",
                     "reference_length_change_m": mb.meta.get("cable_shortening_m"),
                     "uncalibrated_preload_N": mb.meta.get("preload_only_tension_N")}]
    checks = [at_most(f"cable.{label}.tension_constancy", float(np.max(np.abs(ten / T - 1))), "tension_constancy",
                      "-", f"multibody steel cable: tension {ten.min() / 1e3:.0f}..{ten.max() / 1e3:.0f} kN "
                           f"for T_cab = {T / 1e3:.0f} kN (the reduced model keeps it constant)")]
    Mm["tension_min_N"] = float(ten.min())
    Mm["tension_max_N"] = float(ten.max())
    findings = []
    if "preload_only_tension_N" in mb.meta:
        t_naive = float(np.mean(mb.meta["preload_only_tension_N"]))
        dl = float(np.mean(mb.meta["cable_shortening_m"]))
        findings.append({"name": f"cable.{label}.reference_length_calibration", "value": t_naive, "unit": "N",
                         "text": f"a cable cut to l - T/k on the undeformed, parked blade would carry "
                                 f"{t_naive / 1e3:.0f} kN instead of {T / 1e3:.0f} kN at t = 0 "
                                 f"({'slack' if t_naive <= 0 else 'under-tensioned'}; its reference length "
                                 f"had to be shortened by {1e3 * dl:.1f} mm): the cable "
                                 f"compresses the outer blade and the flapwise bending under the thrust "
                                 f"brings the tip towards the damper. The multibody cable is calibrated to "
                                 f"T_cab at t = 0"})
    # which reduced cable model does the multibody follow?
    err = {}
    own = red.params.get("cable", "consistent")      # the reduced model's own cable (reduced_model/variants.py)
    for name, r in (("paper", rp), (own, red)):
        m = response_metrics(r, plan.rpm, bands=plan.bands)["in_plane"]
        err[name] = {"std_error": abs(m["std"] / Mm["in_plane"]["std"] - 1),
                     "correlation": correlation(r.dof("q1_in"), mb.dof("q1_in")), "p2p": m["p2p"]}
    closer = min(err, key=lambda k: (err[k]["std_error"] - err[k]["correlation"]))
    findings.append({"name": f"cable.{label}.which_reduced_cable_model", "value": closer,
                     "detail": err, "text": f"the multibody CCATMD ({T / 1e3:.0f} kN) in-plane response is "
                     f"closer to the reduced model with the {closer} cable forces (std error paper "
                     f"{100 * err['paper']['std_error']:.1f} %, {own} {100 * err[own]['std_error']:.1f} %; "
                     f"correlation paper {err['paper']['correlation']:.3f}, {own} "
                     f"{err[own]['correlation']:.3f})"})
    if "multibody_constant_tension" in runs and not runs["multibody_constant_tension"].failed:
        mc = metrics["multibody_constant_tension"]
        findings.append({"name": f"cable.{label}.elasticity", "value": mc["in_plane"]["std"] / Mm["in_plane"]["std"] - 1,
                         "unit": "-", "text": f"constant-tension cable vs steel cable (multibody): in-plane std "
                         f"{mc['in_plane']['std']:.3f} vs {Mm['in_plane']['std']:.3f} m; the steel cable's tension "
                         f"varies {ten.min() / 1e3:.0f}..{ten.max() / 1e3:.0f} kN"})
    return checks, findings, calibrations
