"""Modal damping under two-way aerodynamics: each model's free decay against the linearized
prediction: an independent check of the two-way aerodynamics.

State: uniform steady wind (no turbulence, no shear), no gravity, the blades' collective modes
(a pulse the same on every blade, so the in-plane mode does not move the nacelle side to side).
Prediction: structural damping (Eq. 18-19) plus the BEM loads linearized in the section velocity
(turbine/aero_coupling.py) projected on the blade mode shapes, in multi-blade coordinates of
the reduced model's linearization (reduced_model.modal.damped_multiblade_modes; exact for this
time-invariant state). Identification: the pulsed run minus the same run unpulsed (the free
response), the matrix pencil (validation/identification.py), the pole nearest the predicted one.
The pulse goes through the common loads, so both models are run the same way.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from turbine.case import Case
from turbine.devices import make_devices
from turbine.loads import make_loads, steady_pitch_deg, with_pulse

from .identification import damped_mode_near, matrix_pencil, modal_amplitudes
from .runs import run_model

__all__ = ["MODES", "steady_case", "predicted_damping", "decay_damping", "DECAY_S", "PULSE"]

MODES = {"edge": ("in", "collective"), "flap": ("out", "collective")}
"""Reported mode -> (blade direction, multi-blade mode)."""

DECAY_S = 12.0
"""Free decay length [s]: 13 edgewise periods, the flap mode (zeta ~ 0.5) gone in 1 s."""

PULSE = dict(p_n_m=300.0, duration_s=0.1)
"""Uniform pulse along the span [N/m] over duration_s [s]: tip responses of a few cm."""


def steady_case(turbine, wind_m_s: float, rpm: float, aero: str = "two-way", pitch_deg: float | None = None,
                duration_s: float = DECAY_S, mean_loads: bool = True) -> Case:
    """The steady state of the decays. mean_loads=False keeps the aerodynamic damping of that
    operating point (its section derivatives) but not its mean loads: the blade decays about its
    undeformed shape, the state the reduced model is linearized about (it has no deflected
    geometry), so the two cases separate the linearization from the loaded beam's geometry."""
    pitch = steady_pitch_deg(wind_m_s, turbine) if pitch_deg is None else pitch_deg
    loads = make_loads(turbine, wind_m_s, 0.0, 1, duration_s=duration_s, rpm=rpm, pitch_deg=pitch,
                       shear_exponent=0.0)
    if not mean_loads:
        zero = np.zeros_like(loads.pN)
        loads = replace(loads, pN=zero, pT=zero, generalized={k: np.zeros_like(v) for k, v in loads.generalized.items()},
                        meta=dict(loads.meta, mean_loads=False))
    return Case(turbine, make_devices("none", turbine), rpm=rpm, duration_s=duration_s,
                loads=loads.as_case_loads(), gravity=False, aero=aero,
                meta=dict(wind_m_s=wind_m_s, pitch_deg=pitch, mean_loads=mean_loads, loads_set=loads))


def predicted_damping(case: Case, reduced: str = "paper") -> dict:
    """{'edge'|'flap': {'frequency_hz' (damped, rotating frame), 'damping_ratio', 'structural_damping_ratio'}};
    the edge mode also 'flap_content' (as the free decay's) and 'flap_phase_deg'. reduced: whose
    linearization (reduced_model/variants.py)."""
    from reduced_model.variants import reduced_variant
    v = reduced_variant(reduced)
    with_aero = v.damped_modes(case, case.aero == "two-way")
    structural = v.damped_modes(case, False)
    out = {}
    for name, (d, m) in MODES.items():
        out[name] = {"frequency_hz": float(with_aero[d][m]["rotating_hz"]),
                     "damping_ratio": float(with_aero[d][m]["damping_ratio"]),
                     "structural_damping_ratio": float(structural[d][m]["damping_ratio"])}
    r = with_aero["in"]["collective"]["collective_out_over_in"]
    out["edge"]["flap_content"] = float(abs(r) * np.sign(r.real))
    out["edge"]["flap_phase_deg"] = float(np.degrees(np.angle(r)))
    return out


def decay_damping(model: str, case: Case, predicted: dict | None = None, multibody_options=None,
                  modes: tuple = tuple(MODES), reduced: str = "paper") -> dict:
    """{'edge'|'flap': {'frequency_hz', 'damping_ratio'}} of the model's free decay about the
    case's steady state (of the modes asked for: one pulse and decay each; reduced: which
    reduced model when model is 'reduced')."""
    predicted = predicted or predicted_damping(case, reduced)
    if model == "multibody":
        from multibody_model import MultibodyOptions
        # at the case's own dt, as the multibody's free-decay frequencies (multibody_model/frequencies.py)
        multibody_options = replace(multibody_options or MultibodyOptions(), step_multiple=1)
    loads = case.meta["loads_set"]
    meta = {k: v for k, v in case.meta.items() if k != "loads_set"}
    base = replace(case, meta=meta)
    r0 = run_model(model, base, multibody_options, reduced)
    if r0.failed:
        raise RuntimeError(f"{model}: steady run failed: {r0.message}")
    out = {}
    for name, (d, _) in ((m, MODES[m]) for m in modes):
        pl = with_pulse(case.turbine, loads, d, PULSE["p_n_m"], PULSE["duration_s"], azimuth0_rad=case.azimuth0_rad)
        r1 = run_model(model, replace(base, loads=pl.as_case_loads()), multibody_options, reduced)
        if r1.failed:
            raise RuntimeError(f"{model}: free decay failed: {r1.message}")
        keep = r0.t > 2 * PULSE["duration_s"]
        col = {k: np.mean([r1.dof(f"q{i}_{k}") - r0.dof(f"q{i}_{k}") for i in (1, 2, 3)], axis=0)[keep]
               for k in ("in", "out")}
        f_d, z = predicted[name]["frequency_hz"], predicted[name]["damping_ratio"]
        p = damped_mode_near(col[d], case.dt_s, f_d / np.sqrt(max(1e-12, 1 - z**2)))
        out[name] = {"frequency_hz": p.frequency_hz, "damping_ratio": p.damping_ratio}
        if name == "edge":
            # the edge mode's out-of-plane content: its amplitude in the flap coordinate over that in
            # the edge one, on the poles of both signals (signed by the phase as turbine/aero_damping.py)
            others = [q for k in ("in", "out") for q in matrix_pencil(col[k], case.dt_s)
                      if abs(q.frequency_hz - p.frequency_hz) > 0.05 * p.frequency_hz]
            a = modal_amplitudes(np.array([col["in"], col["out"]]), case.dt_s, [p] + others)[:, 0]
            ratio = a[1] / a[0]
            out[name]["flap_content"] = float(abs(ratio) * np.sign(ratio.real))
            out[name]["flap_phase_deg"] = float(np.degrees(np.angle(ratio)))
    return out
