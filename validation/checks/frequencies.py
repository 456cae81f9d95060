"""Frequencies and Campbell: both models' blade and tower frequencies parked and rotating, against
the paper's Table 1 and against each other (rotating: each multi-blade mode against the same mode),
the centrifugal stiffening, the Campbell table, and what the rotating in-plane gap means."""
from __future__ import annotations

import numpy as np

from turbine.constants import NREL_BLADE_DAMPING_RATIO, PAPER_BLADE_IN_PLANE_HZ, PAPER_BLADE_OUT_OF_PLANE_HZ

from .tolerances import Check, relative, relative_with_floor

__all__ = ["FREQUENCY_KEYS", "reduced_frequencies", "reduced_multiblade", "frequency_table", "frequency_checks",
           "campbell_table", "frequency_gap_finding", "not_the_papers_finding", "deck_mode_shapes_finding",
           "stiffening_percent"]

FREQUENCY_KEYS = ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz")

MODEL_TOLERANCES = (("blade_in_plane_hz", "freq_models_in_plane"), ("blade_out_of_plane_hz", "freq_models_out_of_plane"),
                    ("tower_side_side_hz", "freq_models_tower"), ("tower_fore_aft_hz", "freq_models_tower"))


def reduced_frequencies(turbine, rpm: float, reduced: str = "paper") -> dict:
    """The reduced model's natural frequencies [Hz], uncontrolled, at `rpm`."""
    from reduced_model.variants import reduced_variant
    from turbine.case import Case
    from turbine.devices import make_devices
    return reduced_variant(reduced).natural_frequencies(Case(turbine, make_devices("none", turbine), rpm=rpm))


def reduced_multiblade(turbine, rpm: float, reduced: str = "paper") -> dict:
    """The reduced model's multi-blade frequencies at `rpm`, without gravity."""
    from reduced_model.variants import reduced_variant
    from turbine.case import Case
    from turbine.devices import make_devices
    return reduced_variant(reduced).multiblade_frequencies(Case(turbine, make_devices("none", turbine), rpm=rpm,
                                                                gravity=False))


def frequency_table(turbine, rpm: float, mb_out: dict, reduced: str = "paper") -> dict:
    """{'reduced'|'multibody': {'parked'|'rotating': frequencies}} (the multibody's from its jobs)."""
    return {"reduced": {"parked": reduced_frequencies(turbine, 0.0, reduced),
                        "rotating": reduced_frequencies(turbine, rpm, reduced)},
            "multibody": {"parked": mb_out[("frequencies", 0.0)], "rotating": mb_out[("frequencies", rpm)]}}


def frequency_checks(freqs: dict, mbc: dict, rpm: float, tower_targets_hz: dict,
                     paper_blade: bool) -> tuple[list[Check], list[dict]]:
    """Checks and calibration records of the frequencies. freqs: frequency_table; mbc: each model's
    rotating multi-blade frequencies {'reduced'|'multibody': {'in'|'out': {mode: {'rotating_hz'}}}};
    tower_targets_hz: {'tower_side_side_hz', 'tower_fore_aft_hz'}: the parked targets kn is solved
    for (calibrations, not checks); paper_blade: the blade is the paper's (checked against Table 1)."""
    from reduced_model.modal import MBC_MODES
    checks, calibrations = [], []
    refs = {"blade_in_plane_hz": PAPER_BLADE_IN_PLANE_HZ, "blade_out_of_plane_hz": PAPER_BLADE_OUT_OF_PLANE_HZ,
            **tower_targets_hz}
    for model in ("reduced", "multibody"):
        for state in ("parked", "rotating"):
            for k in FREQUENCY_KEYS:
                if state == "rotating" and k == "blade_out_of_plane_hz":
                    continue   # the paper's 0.6767 Hz is the parked flap frequency; rotation adds ~7 %
                if k.startswith("blade") and not paper_blade:
                    continue   # the paper's Table 1 is the NREL blade's
                if k.startswith("tower"):
                    # kn is solved so the parked reduced model hits the tower targets (turbine/tower.py): a
                    # calibration target, reported as such, not a check
                    calibrations.append({"name": f"frequency.{model}.{state}.{k[:-3]}", "value": freqs[model][state][k],
                                         "unit": "Hz", "target": refs[k], "how": "kn solved in closed form for the "
                                         "parked tower targets (NREL: Table 9-1; another turbine: turbine/operating.py)"})
                    continue
                checks.append(relative(f"frequency.{model}.{state}.{k[:-3]}", freqs[model][state][k], refs[k],
                                       "freq_vs_paper", "Hz", "vs paper Table 1"))
    for state in ("parked", "rotating"):
        for k, tk in MODEL_TOLERANCES:
            if state == "rotating" and k.startswith("blade"):
                # like with like: each multi-blade mode against the same mode of the other model
                d = "in" if k == "blade_in_plane_hz" else "out"
                for mode in MBC_MODES:
                    checks.append(relative(f"frequency.models_agree.rotating.{k[:-3]}.{mode}",
                                           mbc["reduced"][d][mode]["rotating_hz"],
                                           mbc["multibody"][d][mode]["rotating_hz"], tk, "Hz",
                                           "rotating-frame equivalent of the multi-blade mode; reduced (value) vs "
                                           "multibody (reference)"))
                continue
            checks.append(relative(f"frequency.models_agree.{state}.{k[:-3]}", freqs["reduced"][state][k],
                                   freqs["multibody"][state][k], tk, "Hz", "reduced (value) vs multibody (reference)"))
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz"):
        ch = stiffening_percent(freqs, mbc, k)
        checks.append(relative_with_floor(f"frequency.stiffening_0_to_{rpm:g}rpm.{k[:-3]}", ch["reduced"],
                                          ch["multibody"], "stiffening_relative", 0.1, "%",
                                          "reduced (value) vs multibody (reference); rotating: the mean of the "
                                          "collective and the two whirls (rotating frame), parked: of the first "
                                          "three modes"))
    return checks, calibrations


def stiffening_percent(freqs: dict, mbc: dict, key: str) -> dict:
    """{model: 100 (f_rotating / f_parked - 1)} of the blade direction `key`: rotating, the mean of
    the three multi-blade modes' rotating-frame frequencies (like with like: a reduced model's
    Floquet group mean can take the collective's branch twice); parked, the three first modes'."""
    d = "in" if key == "blade_in_plane_hz" else "out"
    out = {}
    for m in freqs:
        rot = float(np.mean([mbc[m][d][mode]["rotating_hz"] for mode in ("collective", "backward_whirl",
                                                                         "forward_whirl")]))
        out[m] = 100 * (rot / freqs[m]["parked"][key] - 1)
    return out


def campbell_table(turbine, plan, mb_out: dict) -> dict:
    """Both models' frequencies over the plan's Campbell speeds, and the same in multi-blade
    coordinates (fixed-frame frequencies; the multibody's from its free decays)."""
    campbell = {"rpm": list(plan.campbell_rpm), "reduced": {k: [] for k in FREQUENCY_KEYS},
                "multibody_rpm": list(plan.multibody_campbell_rpm), "multibody": {k: [] for k in FREQUENCY_KEYS}}
    for rpm in plan.campbell_rpm:
        f = reduced_frequencies(turbine, rpm, plan.reduced)
        for k in FREQUENCY_KEYS:
            campbell["reduced"][k].append(f[k])
    for rpm in plan.multibody_campbell_rpm:
        f = mb_out[("frequencies", rpm)]
        for k in FREQUENCY_KEYS:
            campbell["multibody"][k].append(f[k])
    campbell["multiblade"] = {"reduced": {str(r): reduced_multiblade(turbine, r, plan.reduced)
                                          for r in plan.campbell_rpm if r > 0},
                              "multibody": {str(r): mb_out[("frequencies", r)]["multiblade"]
                                            for r in plan.multibody_campbell_rpm if r > 0}}
    return campbell


def frequency_gap_finding(freqs: dict, rpm: float, zeta: float = NREL_BLADE_DAMPING_RATIO,
                          shape: str = "paper Eq. 49", reduced: str = "paper") -> dict:
    """What the rotating in-plane frequency gap means, written from its sign and size (zeta: the
    blade's structural damping ratio, the deck's; shape: the reduced model's in-plane shape;
    reduced: which reduced model)."""
    fr, fm = freqs["reduced"]["rotating"]["blade_in_plane_hz"], freqs["multibody"]["rotating"]["blade_in_plane_hz"]
    bw = 2 * zeta * fm
    gap = fr - fm
    if reduced == "improved":
        why = ("higher: its blade alone is the beam FE's (four coupled modes, tests/test_improved_model.py); the "
               "multibody's default elements sit about 0.2 % below the converged beam (docs/improved_model.md)")
    else:
        why = (f"higher: its assumed in-plane shape ({shape}) constrains the beam, a Rayleigh-Ritz "
               "stiffening of that shape (the sections' own first mode halves the gap; the multibody's "
               "default elements sit about 0.2 % below the converged beam, docs/improved_model.md)")
    side = why if gap > 0 else "lower than the beam's"
    if abs(gap) > bw:
        effect = (f"larger than the half-power bandwidth {1e3 * bw:.1f} mHz at the structural damping ratio "
                  f"{100 * zeta:.3f} %, so lightly damped resonant responses of the two models drift "
                  f"out of phase over a long record (low correlation without added damping)")
    else:
        effect = (f"within the half-power bandwidth {1e3 * bw:.1f} mHz at the structural damping ratio "
                  f"{100 * zeta:.3f} %, so the resonant responses stay in phase")
    return {"name": "frequency_gap_vs_bandwidth", "value": gap, "unit": "Hz",
            "text": f"in-plane mode at {rpm:g} rpm: reduced {fr:.4f} Hz, multibody {fm:.4f} Hz (the reduced model is "
                    f"{abs(1e3 * gap):.1f} mHz, {abs(100 * (fr / fm - 1)):.2f} % {side}); the gap is {effect}"}


def not_the_papers_finding(turbine) -> dict:
    """What is not checked on a turbine other than the paper's NREL 5 MW, and what is scaled."""
    return {"name": "turbine.not_the_papers", "value": None, "unit": "",
            "text": f"{turbine.operating.name}: the paper's blade frequencies (Table 1), mode shapes (Eq. 49), tuning "
                    f"(6.67 rad/s) and vertical rotor are the NREL 5 MW's. Here: no checks against the "
                    f"paper's Table 1; the reduced model's mode shapes: {turbine.blade.phi_in.name}, "
                    f"{turbine.blade.phi_out.name}; the dampers are "
                    f"tuned to this blade's own in-plane frequency, their stroke limit scaled by its "
                    f"chord; precone {turbine.deck.precone_deg:g} deg and tilt {turbine.deck.shaft_tilt_deg:g} "
                    f"deg are not modelled (vertical rotor, as the paper), nor any pre-bend; bands and "
                    f"peak ranges scaled to its frequencies (bands_for)"}


def deck_mode_shapes_finding(turbine) -> dict:
    """How far the ElastoDyn deck's mode-shape polynomials are from the first modes of the blade's
    sections: the one-direction Rayleigh frequency each polynomial gives on them against the one
    the sections' own first mode shape gives (and the coupled FE mode's, for reference)."""
    from turbine.blade import blade_modal_properties
    from turbine.modeshapes import mode_shapes
    sec = turbine.sections
    deck = blade_modal_properties(sec, *mode_shapes("elastodyn", sec.length_m, turbine.deck.blades[0]), 0.0, 0.0)
    shapes = mode_shapes("computed", sec.length_m, sections=sec)
    own = blade_modal_properties(sec, *shapes, 0.0, 0.0)
    f = {d: (deck.nonrotating_frequency_hz(d), own.nonrotating_frequency_hz(d)) for d in ("in", "out")}
    gap = {d: f[d][0] / f[d][1] - 1.0 for d in f}
    return {"name": "turbine.deck_mode_shapes", "value": gap["in"], "unit": "",
            "text": f"the ElastoDyn deck's mode-shape polynomials on the blade both models carry ({sec.source} "
                    f"sections), one-direction Rayleigh frequencies: in-plane {f['in'][0]:.4f} Hz, "
                    f"{100 * gap['in']:+.1f} % above the {f['in'][1]:.4f} Hz of the sections' own first in-plane shape "
                    f"({shapes[0].name}); out-of-plane {f['out'][0]:.4f} Hz, {100 * gap['out']:+.1f} % above "
                    f"{f['out'][1]:.4f} Hz ({shapes[1].name}); the reduced model uses {turbine.mode_shape_source} "
                    f"shapes (--mode-shapes)"}
