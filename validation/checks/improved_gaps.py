"""When `validate --reduced improved` runs, the paper's model beside it on the same quantities: the
gaps the harness finds in the paper's model (rotating frequencies in multi-blade coordinates, the
edgewise stiffening, the mean in-plane tip, the turbulent responses, the loaded edgewise damping)
measured for both reduced models against the multibody, as one table (the verdict on what the
improved model's additions close)."""
from __future__ import annotations

__all__ = ["paper_side", "gap_rows"]


def paper_side(turbine, plan, runs: dict, built: dict, decays) -> dict:
    """The paper's model on the quantities of the gap table (the multibody's and the improved model's
    come from the validation run itself)."""
    from reduced_model.variants import reduced_variant
    from validation.damping import decay_damping

    from .frequencies import reduced_frequencies, reduced_multiblade
    from .metrics import correlation, response_metrics
    paper = reduced_variant("paper")
    out = {"multiblade": reduced_multiblade(turbine, plan.rpm, "paper"),
           "parked": reduced_frequencies(turbine, 0.0, "paper"), "rotating": reduced_frequencies(turbine, plan.rpm, "paper")}
    none = runs.get("none", {})
    mb = none.get("multibody")
    if mb is not None and not mb.failed and "none" in built:
        from dataclasses import replace
        case = built["none"][0]
        r = paper.simulate(replace(case, cable_model="consistent"), q0=mb.q[:, 0], v0=mb.qd[:, 0])
        m = response_metrics(r, plan.rpm, bands=plan.bands)
        out["none"] = {"in_plane_mean": m["in_plane"]["mean"], "in_plane_std": m["in_plane"]["std"],
                       "out_of_plane_std": m["out_of_plane"]["std"],
                       "in_plane_correlation": correlation(r.dof("q1_in"), mb.dof("q1_in")),
                       "out_of_plane_correlation": correlation(r.dof("q1_out"), mb.dof("q1_out"))}
    if decays is not None:
        out["decay"] = decay_damping("reduced", decays[0], modes=("edge",), reduced="paper")
    return out


def _pct(a, b):
    return 100.0 * (a / b - 1.0)


def gap_rows(v: dict) -> list[dict]:
    """[{quantity, paper, improved, multibody, paper_gap_pct, improved_gap_pct, target}] of a
    validation run with the improved model (v['paper_reduced'] from paper_side)."""
    p = v.get("paper_reduced")
    if not p:
        return []
    rpm = v["plan"]["rpm"]
    rows = []
    mbc_i = v["campbell"]["multiblade"]["reduced"].get(str(rpm))
    mbc_m = v["frequencies"]["multibody"]["rotating"].get("multiblade")
    for d, what in (("in", "in-plane"), ("out", "out-of-plane")):
        for mode in ("collective", "backward_whirl", "forward_whirl"):
            try:
                a, b, c = (x[d][mode]["rotating_hz"] for x in (p["multiblade"], mbc_i, mbc_m))
            except (KeyError, TypeError):
                continue
            rows.append(dict(quantity=f"{what} {mode.replace('_', ' ')} at {rpm:g} rpm [Hz]", paper=a, improved=b,
                             multibody=c, paper_gap_pct=_pct(a, c), improved_gap_pct=_pct(b, c), target="0.5 %"))
    from .frequencies import stiffening_percent
    f = v["frequencies"]
    if mbc_i is None or mbc_m is None:      # the run's speed is not one of the Campbell speeds
        return rows
    st = stiffening_percent({"paper": p, "improved": f["reduced"], "multibody": f["multibody"]},
                            {"paper": p["multiblade"], "improved": mbc_i, "multibody": mbc_m}, "blade_in_plane_hz")
    rows.append(dict(quantity=f"in-plane stiffening 0 to {rpm:g} rpm [%]", **st, paper_gap_pct=st["paper"] - st["multibody"],
                     improved_gap_pct=st["improved"] - st["multibody"],
                     target="20 % of the multibody's"))
    none = v["metrics"].get("none")
    if none and "none" in p:
        for key, label, target in (("in_plane_mean", "mean in-plane tip [m]", "3 %"),
                                   ("in_plane_std", "in-plane tip std [m]", "as good as the paper's"),
                                   ("out_of_plane_std", "out-of-plane tip std [m]", "as good as the paper's")):
            metric, stat = key.rsplit("_", 1)
            a, b, c = p["none"][key], none["reduced"][metric][stat], none["multibody"][metric][stat]
            rows.append(dict(quantity=label, paper=a, improved=b, multibody=c, paper_gap_pct=_pct(a, c),
                             improved_gap_pct=_pct(b, c), target=target))
        for key, label in (("in_plane", "in-plane correlation with the multibody"),
                           ("out_of_plane", "out-of-plane correlation with the multibody")):
            rows.append(dict(quantity=label, paper=p["none"][f"{key}_correlation"],
                             improved=none["correlation"][key], multibody=1.0, paper_gap_pct=None,
                             improved_gap_pct=None, target="as good as the paper's"))
    dmp = v.get("damping")
    if dmp and "decay" in p:
        a, b, c = p["decay"]["edge"]["damping_ratio"], dmp["reduced"]["edge"]["damping_ratio"], \
            dmp["multibody"]["edge"]["damping_ratio"]
        rows.append(dict(quantity="two-way collective edge damping, loaded, free decay [%]", paper=100 * a,
                         improved=100 * b, multibody=100 * c, paper_gap_pct=_pct(a, c), improved_gap_pct=_pct(b, c),
                         target="10 % of OpenFAST-BeamDyn's at pitch 0 (docs/improved_model.md); the multibody's "
                                "loaded beam is not"))
    return rows
