"""Responses under identical loads: blade 1's tip in both models (std, correlation, mean, 1P
amplitude, spectral peak), one-way and two-way."""
from __future__ import annotations

from .metrics import correlation
from .tolerances import Check, at_least, relative

__all__ = ["response_checks", "mean_checks", "static_split_finding", "response_family"]


def response_checks(prefix: str, red, mb, Mr: dict, Mm: dict, note: str) -> list[Check]:
    """Blade 1's tip: in-plane std and correlation, out-of-plane std, reduced (red, its metrics Mr)
    vs multibody (mb, Mm)."""
    return [relative(f"{prefix}.in_plane_std", Mr["in_plane"]["std"], Mm["in_plane"]["std"], "std_in_plane", "m",
                     note + "reduced (value) vs multibody (reference), blade 1"),
            at_least(f"{prefix}.in_plane_correlation", correlation(red.dof("q1_in"), mb.dof("q1_in")), "correlation",
                     "-", note + "blade 1 in-plane tip, reduced vs multibody", ref=1.0),
            relative(f"{prefix}.out_of_plane_std", Mr["out_of_plane"]["std"], Mm["out_of_plane"]["std"],
                     "std_out_of_plane", "m", note.rstrip("; "))]


def mean_checks(prefix: str, Mr: dict, Mm: dict) -> list[Check]:
    """The uncontrolled mean in-plane tip deflection: toward the leading edge in both models, and
    the same in both."""
    checks = [at_least(f"{prefix}.in_plane_mean_toward_leading_edge.{model}", M_["in_plane"]["mean"],
                       "mean_in_plane_sign", "m", "blade 1, mean over the run", ref=0.0)
              for model, M_ in (("reduced", Mr), ("multibody", Mm))]
    checks.append(relative(f"{prefix}.in_plane_mean", Mr["in_plane"]["mean"], Mm["in_plane"]["mean"], "mean_in_plane",
                           "m", "reduced (value) vs multibody (reference), blade 1"))
    return checks


def static_split_finding(split: dict, Mr: dict, Mm: dict, reduced: str = "paper") -> dict:
    """Both models' mean in-plane tip deflection beside the reduced model's static split under the
    mean loads (split: reduced_model.static_split.static_in_plane_split)."""
    where = ("The coupled part is where one assumed shape per direction is weakest: against a beam FE its "
             "coupled deflection under a uniform downwind load is 15 % small (docs/frames.md)" if reduced == "paper" else
             "The coupled part is what the paper's one shape per direction truncates (15 % small against a beam FE); "
             "the improved model's four coupled modes hold it within 3 % (docs/improved_model.md)")
    return {"name": "mean_in_plane.split", "value": split["total_m"], "unit": "m", "detail": split,
            "text": f"mean in-plane tip deflection (blade 1, toward the leading edge): reduced "
                    f"{Mr['in_plane']['mean']:+.3f} m, multibody {Mm['in_plane']['mean']:+.3f} m "
                    f"({100 * (Mr['in_plane']['mean'] / Mm['in_plane']['mean'] - 1):+.1f} %); the "
                    f"reduced model's static split under the mean loads: tangential load "
                    f"{split['tangential_m']:+.3f} m, flap-edge coupling under the thrust "
                    f"{split['coupling_m']:+.3f} m. {where}"}


def response_family(label: str, runs: dict, metrics: dict, static_split=None,
                    reduced: str = "paper") -> tuple[list[Check], list[dict]]:
    """The response checks of one case. runs: {'reduced', 'multibody'[, 'reduced_two_way',
    'multibody_two_way']: result}; metrics: their response_metrics by the same names, to which the
    correlations are added; static_split: for the uncontrolled case ('none') a callable giving the
    reduced model's static split (static_split_finding), called only there."""
    red, mb = runs["reduced"], runs["multibody"]
    Mr, Mm = metrics["reduced"], metrics["multibody"]
    pre = f"response.{label}"
    checks = response_checks(pre, red, mb, Mr, Mm, "")
    findings = []
    if label == "none":
        checks.extend(mean_checks(pre, Mr, Mm))
        if static_split is not None:
            split = static_split()
            metrics["_static_in_plane_split_m"] = split
            findings.append(static_split_finding(split, Mr, Mm, reduced))
    checks.append(relative(f"{pre}.in_plane_1p_amplitude", Mr["in_plane"]["amp_1p"], Mm["in_plane"]["amp_1p"],
                           "peak_1p", "m"))
    checks.append(relative(f"{pre}.in_plane_mode_peak", Mr["in_plane"]["mode_peak_hz"], Mm["in_plane"]["mode_peak_hz"],
                           "mode_peak_hz", "Hz"))
    metrics["correlation"] = {"in_plane": correlation(red.dof("q1_in"), mb.dof("q1_in")),
                              "out_of_plane": correlation(red.dof("q1_out"), mb.dof("q1_out"))}
    if "reduced_two_way" in runs and not runs["reduced_two_way"].failed:
        r2, m2 = runs["reduced_two_way"], runs["multibody_two_way"]
        checks.extend(response_checks(f"response.two_way.{label}", r2, m2, metrics["reduced_two_way"],
                                      metrics["multibody_two_way"], "two-way aerodynamics; "))
        metrics["correlation_two_way"] = {"in_plane": correlation(r2.dof("q1_in"), m2.dof("q1_in")),
                                          "out_of_plane": correlation(r2.dof("q1_out"), m2.dof("q1_out"))}
    return checks, findings
