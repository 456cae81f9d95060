"""Numbers taken from the paper or the NREL report, each in one place with its source.

Paper: B. Fitzgerald, B. Basu, "Cable connected active tuned mass dampers for control of
in-plane vibrations of wind turbine blades", J. Sound Vib. 333 (2014) 5980-6004.
NREL: J. Jonkman et al., NREL/TP-500-38060 (2009); see turbine/data/nrel5mw/REFERENCE_VALUES.md.
"""
from __future__ import annotations

import math

__all__ = [name for name in dir() if name.isupper()]

GRAVITY_M_S2 = 9.80665
"""Standard gravity; the NREL 5-MW OpenFAST .fst decks use 9.80665 (ElastoDyn has no field)."""

# --- the paper -----------------------------------------------------------------------------
PAPER_PHI_IN = (0.0, 0.0, 0.3461, 2.5737, -3.6043, 2.3738, -0.6893)
"""Paper Eq. 49, in-plane mode shape: coefficients of xb^0..xb^6, xb = x/L."""
PAPER_PHI_OUT = (0.0, 0.0, 0.0525, 1.7085, -3.4820, 5.1976, -2.4766)
"""Paper Eq. 49, out-of-plane mode shape."""
PAPER_BLADE_IN_PLANE_HZ = 1.0606
"""Paper Table 1: 1st in-plane blade frequency."""
PAPER_BLADE_OUT_OF_PLANE_HZ = 0.6767
"""Paper Table 1: 1st out-of-plane blade frequency."""
PAPER_BLADE_IN_PLANE_RAD_S = 6.67
"""Paper Section 6.1: the TMDs are tuned to the blade's fundamental in-plane frequency 6.67 rad/s."""
PAPER_ROTOR_SPEED_RPM = 12.1
"""Paper Section 6.1: Omega = 12.1 rev/min in all simulations (NREL rated, report Table 1-1)."""
PAPER_DAMPER_LOCATION_FRACTION = 0.75
"""Paper Section 6.1: blade dampers at x0 = 0.75 L."""
PAPER_MASS_RATIO = 0.03
"""Paper Section 6.1: damper mass ratio 3 % of the blade mass."""
PAPER_LQR_ALPHA = 1.0
PAPER_LQR_BETA = 1e-10
"""Paper Eq. 50: Q = alpha I(24), R = beta I(4)."""
CABLE_YIELD_STRESS_PA = 250e6
"""Paper Section 6.2: mild steel cable, yield 250 MPa (100 kN -> 22 mm, 200 kN -> 32 mm)."""
STEEL_YOUNGS_MODULUS_PA = 210e9
"""Young's modulus of structural steel (EN 1993-1-1, 3.2.6): the cable's axial stiffness E A / l."""
PAPER_STROKE_AVAILABLE_M = 3.0
"""Paper Section 6.1: about 3 m of damper stroke fits inside the blade at 0.75 L."""

# --- the NREL report ----------------------------------------------------------------------------
NREL_TOWER_FA_HZ = 0.3240
"""NREL report Table 9-1 (FAST): 1st tower fore-aft, full system, parked."""
NREL_TOWER_SS_HZ = 0.3120
"""NREL report Table 9-1 (FAST): 1st tower side-to-side, full system, parked."""
NREL_BLADE_DAMPING_RATIO = 0.00477465
"""NREL report Table 2-2: blade structural damping, 0.477465 % critical (also in the blade deck)."""
NREL_RATED_ROTOR_SPEED_RPM = 12.1
NREL_CUT_OUT_WIND_M_S = 25.0
NREL_CUT_IN_WIND_M_S = 3.0
"""NREL report Table 1-1."""

NREL_REGION3_PITCH_DEG = (
    (11.4, 0.00), (12.0, 3.83), (13.0, 6.60), (14.0, 8.70), (15.0, 10.45), (16.0, 12.06),
    (17.0, 13.54), (18.0, 14.92), (19.0, 16.23), (20.0, 17.47), (21.0, 18.70), (22.0, 19.94),
    (23.0, 21.18), (24.0, 22.35), (25.0, 23.47))
"""NREL report Table 7-1: steady-state blade pitch (deg) vs wind speed (m/s) in region 3 at
12.1 rpm; 0 below rated (11.4 m/s)."""
NREL_RATED_WIND_M_S = 11.4
NREL_HUB_HEIGHT_M = 90.0
"""NREL report Table 1-1."""

RPM_TO_RAD_S = 2.0 * math.pi / 60.0
MAX_ROTOR_SPEED_RPM = 20.0
"""Upper bound accepted for --rpm (NREL rated is 12.1 rpm; above 20 rpm the tip exceeds 130 m/s)."""

__all__ = [name for name in dir() if name.isupper()]
