"""Checks of `ccatmd validate` that fail for a known physical reason, with the finding that
explains each (the pytest validation suite marks them xfail, strict: a check that starts to pass
has to be looked at, and so does a new failure). Keyed by plan; the full plan's list is the
verdict of 2026-12-16 (README, 600 s, seed 1), after the fix of the flap-edge coupling's sign and
with the two-way aerodynamics (the blades' velocities in the inflow)."""

_RITZ = ("the paper's assumed in-plane shape (Eq. 49) makes the reduced model's in-plane mode 1.1 % stiffer than "
         "the beam: a Rayleigh-Ritz stiffening of that shape (the sections' own first mode halves the gap), and the "
         "multibody's 24 elements sit about 0.2 % below the converged beam (finding frequency_gap_vs_bandwidth)")
_DRIFT = ("the 12 mHz in-plane frequency gap exceeds the 10.5 mHz half-power bandwidth at 0.48 % structural damping "
          "with one-way aerodynamics, so the resonant parts drift out of phase (finding frequency_gap_vs_bandwidth)")
_BANDS = ("the in-plane tip response is 1P gravity (70-87 % of its variance) and the flap mode seen through the "
          "flap-edge coupling (9-23 %); the edgewise resonance the dampers act on is 0-4 %, so the total std/p2p "
          "reductions are small differences of large numbers that the models do not share (finding in_plane_bands)")
_BANDS_TWO_WAY = ("with two-way aerodynamics the edgewise band the dampers act on is under 1 % of the in-plane "
                  "variance (the aerodynamic damping removed most of it); every device raises the in-plane std by 8-13 % "
                  "in both models (the 1P part grows), and the models differ in by how much, a few points of a small "
                  "difference (finding aero_neglect.reductions)")
_TENSION = ("the steel cable's tension follows the blade's flap and in-plane motion; the reduced model's constant "
            "tension does not matter for the response (finding cable.ccatmd200.elasticity)")

_EDGE_DAMPING = ("two-way, about its steady loaded state the beam's collective edgewise mode gets 15 % less damping "
                 "(1.22 %) than the linearization predicts (1.43 %); about the undeformed blade, with the same aerodynamic "
                 "damping, it gets 1.51 % (+6 %, passes): the steady flap deflection couples the edgewise mode to flap "
                 "through the deflected geometry, which the reduced model, linearized about the undeformed blade, does not "
                 "have (finding damping.two_way)")

_EDGE_DAMPING_IEA = ("IEA 15 MW, as on the NREL 5 MW: two-way, about its steady loaded state the beam's collective "
                     "edgewise mode gets 12 % less damping (1.68 %) than the linearization predicts (1.90 %); about the "
                     "undeformed blade 1.97 % (+3.5 %, passes): the steady flap deflection couples the edgewise mode to "
                     "flap through the deflected geometry (finding damping.two_way)")

_FFRF_FLAP = ("the floating-frame blade's parked flap frequency is 0.12 % below the geometrically exact beam's at 24 "
              "elements: the beam's own discretisation (24 against 48 elements moves it 0.3 %); at 48 elements the two "
              "are 0.6766 / 0.6768 Hz (docs/ffrf.md)")
_FFRF_RESPONSE = ("the floating-frame blade's linear modes cannot follow the beam's large-deflection coupling: free "
                  "decays agree to 0.999 (tests/test_ffrf.py), the uncontrolled 60 s run without gravity 0.998 / 0.994 / "
                  "0.901 at 5 / 25 / 100 % of the loads (scripts/ffrf_amplitude.py), "
                  "but under the full loads the tip sits 3.8 m downwind and swings +-2 m (finding "
                  "formulation.ffrf_vs_ge, docs/ffrf.md)")

_EDGE_PEAK_OPENFAST = ("under the turbulent loads the reduced model's in-plane vibration peaks at 1.140 Hz, "
                       "OpenFAST's (ElastoDyn, its own edge shape) at 1.114 Hz: +2.3 %, beyond 2 %; the paper's "
                       "assumed in-plane shape (Eq. 49) also puts the rotating in-plane modes 1 % above the beam "
                       "(finding frequency_gap_vs_bandwidth); std, correlation (0.95) and the 1P part agree")

_EDGE_PEAK_OPENFAST_MB = ("under the turbulent loads the multibody's in-plane vibration peaks at 1.086 Hz, OpenFAST's "
                          "(ElastoDyn) at 1.114 Hz: -2.5 %; the reduced model's is +2.3 %: the two models straddle "
                          "ElastoDyn's mode, whose own polynomial edge shape is neither the paper's nor the beam's")
_FLAP_PHASE_BEAMDYN = ("steady, BeamDyn blades: the out-of-plane 1P response lags the azimuth by 11.5 deg in OpenFAST "
                       "with BeamDyn, 24.3 deg with ElastoDyn, 24.9 / 23.5 deg in the reduced / multibody model on the "
                       "same BeamDyn sections: both our models agree with OpenFAST's ElastoDyn, not with its BeamDyn; "
                       "unresolved (docs/openfast.md)")

KNOWN_FAILURES = {
    "full": {
        "openfast.turbulent_none.reduced.in_plane_edge_peak": _EDGE_PEAK_OPENFAST,
        "openfast.turbulent_none.multibody.in_plane_edge_peak": _EDGE_PEAK_OPENFAST_MB,
        "openfast.beamdyn_steady_none.reduced.out_of_plane_1p_phase": _FLAP_PHASE_BEAMDYN,
        "openfast.beamdyn_steady_none.multibody.out_of_plane_1p_phase": _FLAP_PHASE_BEAMDYN,
        "openfast.beamdyn_turbulent_none.reduced.out_of_plane_1p_phase": _FLAP_PHASE_BEAMDYN + " (turbulent: 25.4 "
                                                                         "against 12.5 deg)",
        "openfast.beamdyn_turbulent_none.multibody.out_of_plane_1p_phase": _FLAP_PHASE_BEAMDYN + " (turbulent: 24.1 "
                                                                           "against 12.5 deg)",
        "openfast.beamdyn_turbulent_none.reduced.in_plane_edge_peak":
            "against OpenFAST with BeamDyn blades the reduced model's in-plane vibration peaks at 1.140 Hz, BeamDyn's at "
            "1.070 Hz (+6.5 %); the multibody's geometrically exact beam on the same sections at 1.086 Hz passes: the "
            "assumed shape's stiffening (finding frequency_gap_vs_bandwidth), seen by an outside beam",
        "frequency.models_agree.rotating.blade_in_plane.collective": _RITZ + " (collective: 1.04 %)",
        "frequency.models_agree.rotating.blade_in_plane.forward_whirl": _RITZ + " (forward whirl: 1.02 %)",
        "response.none.in_plane_correlation": _DRIFT,
        "response.none.in_plane_mean":
            "the reduced model's one shape per direction truncates the coupled static deflection: 15 % small against "
            "a beam FE (finding mean_in_plane.split, docs/frames.md)",
        "response.none.in_plane_mode_peak": _RITZ + "; the multibody's turbulent peak sits at its cyclic mode",
        "response.tmd.in_plane_mode_peak": "with the TMD the 0.8-1.4 Hz band's largest peak is the coupled flap tail, "
                                           "which differs between the models (finding in_plane_bands)",
        "cable.ccatmd100.tension_constancy": _TENSION,
        "cable.ccatmd200.tension_constancy": _TENSION,
        "stroke.ccatmd200.multibody": "the weights are tuned on another realization (seed 1001) in the reduced model; "
                                      "the multibody's higher blade modes push the stroke 1.5 % past the limit (an "
                                      "end-stop hit, reported)",
        "control.tmd.in_plane_p2p_reduction": _BANDS,
        "control.tmd.in_plane_std_reduction": _BANDS,
        "control.atmd.in_plane_p2p_reduction": _BANDS,
        "control.atmd.in_plane_std_reduction": _BANDS,
        "control.ccatmd100.in_plane_p2p_reduction": _BANDS,
        "control.ccatmd100.in_plane_std_reduction": _BANDS,
        "control.ccatmd200.in_plane_p2p_reduction": _BANDS,
        "control.ccatmd200.in_plane_std_reduction": _BANDS,
        "damping.two_way.multibody.edge": _EDGE_DAMPING,
        "control.two_way.tmd.in_plane_p2p_reduction": _BANDS_TWO_WAY,
        "control.two_way.atmd.in_plane_p2p_reduction": _BANDS_TWO_WAY,
        "control.two_way.atmd.in_plane_std_reduction": _BANDS_TWO_WAY,
        "control.two_way.ccatmd100.in_plane_p2p_reduction": _BANDS_TWO_WAY,
        "control.two_way.ccatmd100.in_plane_std_reduction": _BANDS_TWO_WAY,
        "control.two_way.ccatmd200.in_plane_p2p_reduction": _BANDS_TWO_WAY,
        "control.two_way.ccatmd200.in_plane_std_reduction": _BANDS_TWO_WAY,
        "frequency.ffrf_vs_ge.parked.blade_out_of_plane": _FFRF_FLAP,
        "cable.ffrf_vs_ge.ccatmd200.tension_correlation": _FFRF_RESPONSE,
        "cable.ffrf_vs_ge.ccatmd200.tension_std": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.ccatmd200.in_plane_correlation": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.ccatmd200.in_plane_std": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.ccatmd200.out_of_plane_correlation": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.ccatmd200.out_of_plane_std": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.none.in_plane_correlation": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.none.in_plane_std": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.none.out_of_plane_correlation": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.none.out_of_plane_std": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.tmd.in_plane_correlation": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.tmd.in_plane_std": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.tmd.out_of_plane_correlation": _FFRF_RESPONSE,
        "response.ffrf_vs_ge.tmd.out_of_plane_std": _FFRF_RESPONSE,
    },
    "quick": {
        "frequency.models_agree.rotating.blade_in_plane.collective": _RITZ + " (collective: 1.04 %)",
        "frequency.models_agree.rotating.blade_in_plane.forward_whirl": _RITZ + " (forward whirl: 1.02 %)",
        "damping.two_way.multibody.edge": _EDGE_DAMPING,
        "frequency.ffrf_vs_ge.parked.blade_out_of_plane": _FFRF_FLAP,
    },
    # the IEA 15 MW (`--turbine iea15mw`), quick plan, on 20 s records
    # (tests/test_iea15mw_commands.py, slow tier) and on 60 s (2026-12-17): the same single failure
    "iea15mw-quick": {
        "damping.two_way.multibody.edge": _EDGE_DAMPING_IEA,
    },
}

# --- the improved reduced model (`--reduced improved`, docs/improved_model.md), measured 2026-12-24 -----
_LOADED_EDGE = ("one-way, the multibody's loaded beam (tip 3.9 m downwind) softens its edge mode 0.9 % (1.081 Hz loaded "
                "against 1.091 Hz undeformed, docs/openfast.md): its turbulent in-plane peak sits at 1.080 Hz, the "
                "improved model's, linear about the undeformed blade, at 1.100 Hz, and the 0.48 %-damped resonances "
                "part (coherence 0.68 in 1.0-1.2 Hz); BeamDyn's loaded beam with stiff shear keeps ElastoDyn's "
                "frequency within 0.1 %, so the softening is the multibody's, not settled")
_IMPROVED_STROKE = ("the stroke-aware weights are tuned on the paper's model (consistent cable, seed 1001); with the "
                    "complete cable the improved model's strokes peak past the limit (100 kN: 0.06 %, 200 kN: 8 %), "
                    "the multibody's 200 kN one 1.7 %")
_IMPROVED_OPENFAST_PEAK = ("the improved model's in-plane vibration in this OpenFAST case peaks at 1.1397 Hz, the "
                           "paper's model's to 0.1 mHz, although its collective edge mode is 0.6 % lower (1.096 "
                           "against 1.102 Hz): the peak is not set by the edge mode; unresolved")

KNOWN_FAILURES["full-improved"] = {
    "response.none.in_plane_correlation": _LOADED_EDGE,
    "response.none.in_plane_mode_peak": _LOADED_EDGE,
    "response.tmd.in_plane_mode_peak": KNOWN_FAILURES["full"]["response.tmd.in_plane_mode_peak"],
    "stroke.ccatmd100.reduced": _IMPROVED_STROKE,
    "stroke.ccatmd200.reduced": _IMPROVED_STROKE,
    "openfast.turbulent_none.reduced.in_plane_edge_peak": _IMPROVED_OPENFAST_PEAK + " (ElastoDyn: 1.114 Hz)",
    "openfast.beamdyn_turbulent_none.reduced.in_plane_edge_peak": _IMPROVED_OPENFAST_PEAK + " (BeamDyn: 1.070 Hz)",
    **{k: v for k, v in KNOWN_FAILURES["full"].items() if k in (
        "stroke.ccatmd200.multibody", "cable.ccatmd100.tension_constancy", "cable.ccatmd200.tension_constancy",
        "openfast.turbulent_none.multibody.in_plane_edge_peak", "openfast.beamdyn_steady_none.reduced.out_of_plane_1p_phase",
        "openfast.beamdyn_steady_none.multibody.out_of_plane_1p_phase",
        "openfast.beamdyn_turbulent_none.reduced.out_of_plane_1p_phase",
        "openfast.beamdyn_turbulent_none.multibody.out_of_plane_1p_phase", "control.tmd.in_plane_std_reduction",
        "control.two_way.atmd.in_plane_p2p_reduction", "control.atmd.in_plane_std_reduction",
        "control.two_way.ccatmd100.in_plane_p2p_reduction", "control.ccatmd100.in_plane_std_reduction",
        "control.two_way.ccatmd200.in_plane_p2p_reduction", "control.ccatmd200.in_plane_std_reduction",
        "damping.two_way.multibody.edge") or "ffrf_vs_ge" in k},
}

KNOWN_FAILURES["quick-improved"] = {
    "damping.two_way.multibody.edge": _EDGE_DAMPING,
    "frequency.ffrf_vs_ge.parked.blade_out_of_plane": _FFRF_FLAP,
}

KNOWN_FAILURES["iea15mw-quick-improved"] = {
    "damping.two_way.multibody.edge": _EDGE_DAMPING_IEA,
}

KNOWN_CHECK_COUNTS = {"full": 213}
"""How many checks the full plan (600 s, seed 1, NREL 5 MW) evaluates: 113 between our models and
against the paper and closed forms, 100 against OpenFAST; with KNOWN_FAILURES["full"] the
verdict's "166 of 213 checks pass"; the slow full-validation test pins both."""
