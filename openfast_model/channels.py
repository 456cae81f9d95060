"""The OpenFAST output channels ccatmd reads, and what each becomes in the common result."""
from __future__ import annotations

__all__ = ["ELASTODYN_CHANNELS", "SERVODYN_CHANNELS", "BLADE_STC_CHANNELS", "NACELLE_STC_CHANNELS"]

ELASTODYN_CHANNELS = ("Azimuth", "RotSpeed", "BldPitch1",
                      "OoPDefl1", "OoPDefl2", "OoPDefl3", "IPDefl1", "IPDefl2", "IPDefl3",
                      "TTDspFA", "TTDspSS", "RootMxb1", "RootMyb1")
"""Rotor azimuth of blade 1 [deg] and speed [rpm]; tip deflections out of plane (+ downwind) and
in plane (+ toward the trailing edge) relative to the undeflected pitch axis [m]; tower-top
fore-aft (+ downwind) and side-to-side [m]; blade-1 root moments [kN m]."""

BLADE_STC_CHANNELS = tuple(f"BStC1_B{k}_{q}" for k in (1, 2, 3) for q in ("YQ", "YQD"))
"""Each blade StC's in-plane stroke [m] and rate [m/s] (Y: toward the trailing edge)."""

NACELLE_STC_CHANNELS = ("NStC1_YQ", "NStC1_YQD")
"""The nacelle StC's side-to-side stroke [m] and rate [m/s]."""

SERVODYN_CHANNELS = BLADE_STC_CHANNELS + NACELLE_STC_CHANNELS
