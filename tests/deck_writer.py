"""Write a minimal OpenFAST ElastoDyn deck (main, blade, tower files) of a uniform blade, for tests
of the ElastoDyn-only path against closed forms."""
from __future__ import annotations

from pathlib import Path

import numpy as np

# x^2..x^6 coefficients of the uniform cantilever's first mode (a least-squares fit of the exact
# cosh/cos shape with phi(1) = 1; largest error 3e-6), as BModes would write them; the reduced
# model uses them with mode_shape_source='elastodyn'
_SHAPE = (1.75727905, -0.79941437, -0.02633243, 0.04514346, 0.02332429)


def write_uniform_deck(folder, *, length_m=60.0, hub_radius_m=1.5, mass_kg_m=300.0, ei_flap=2e9, ei_edge=6e9,
                       twist_deg=0.0, nacelle_mass_kg=1e9, damping_pct=0.5, n_stations=11,
                       tower_ei=5.0e11) -> Path:
    """The ElastoDyn main file's path. A very heavy nacelle on its springs holds the rotor nearly
    clamped (the blade modes of a cantilever). tower_ei [N m^2]: the tower's fore-aft and
    side-to-side bending stiffness (uniform)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    frac = np.linspace(0.0, 1.0, n_stations)
    rows = "\n".join(f"{f:.6f}  0.25  {twist_deg:.4f}  {mass_kg_m:.6e}  {ei_flap:.6e}  {ei_edge:.6e}" for f in frac)
    shape = lambda p: "\n".join(f"{c:10.4f}   {p}({k})   - coefficient of x^{k}" for k, c in zip(range(2, 7), _SHAPE))
    (folder / "blade.dat").write_text(f"""------- ELASTODYN V1.00.* INDIVIDUAL BLADE INPUT FILE --------------------------
uniform test blade
---------------------- BLADE PARAMETERS ----------------------------------------
{n_stations}   NBlInpSt    - Number of blade input stations (-)
{damping_pct}   BldFlDmp(1) - Blade flap mode #1 structural damping in percent of critical (%)
{damping_pct}   BldFlDmp(2) - Blade flap mode #2 structural damping in percent of critical (%)
{damping_pct}   BldEdDmp(1) - Blade edge mode #1 structural damping in percent of critical (%)
---------------------- BLADE ADJUSTMENT FACTORS --------------------------------
1.0   FlStTunr(1) - (-)
1.0   FlStTunr(2) - (-)
1.0   AdjBlMs     - Factor to adjust blade mass density (-)
1.0   AdjFlSt     - Factor to adjust blade flap stiffness (-)
1.0   AdjEdSt     - Factor to adjust blade edge stiffness (-)
---------------------- DISTRIBUTED BLADE PROPERTIES ----------------------------
BlFract  PitchAxis  StrcTwst  BMassDen  FlpStff  EdgStff
(-)      (-)        (deg)     (kg/m)    (Nm^2)   (Nm^2)
{rows}
---------------------- BLADE MODE SHAPES ---------------------------------------
{shape("BldFl1Sh")}
{shape("BldFl2Sh")}
{shape("BldEdgSh")}
""")
    trow = "\n".join(f"{f:.4f}  5000.0  {tower_ei:.6e}  {tower_ei:.6e}" for f in (0.0, 0.5, 1.0))
    (folder / "tower.dat").write_text(f"""------- ELASTODYN V1.00.* TOWER INPUT FILE -------------------------------------
test tower
---------------------- TOWER PARAMETERS ----------------------------------------
3   NTwInpSt    - Number of input stations to specify tower geometry
1   TwrFADmp(1) - (%)
1   TwrFADmp(2) - (%)
1   TwrSSDmp(1) - (%)
1   TwrSSDmp(2) - (%)
---------------------- TOWER ADJUSTMUNT FACTORS --------------------------------
1   FAStTunr(1) - (-)
1   FAStTunr(2) - (-)
1   SSStTunr(1) - (-)
1   SSStTunr(2) - (-)
1   AdjTwMa     - (-)
1   AdjFASt     - (-)
1   AdjSSSt     - (-)
---------------------- DISTRIBUTED TOWER PROPERTIES ----------------------------
HtFract  TMassDen  TwFAStif  TwSSStif
(-)      (kg/m)    (Nm^2)    (Nm^2)
{trow}
---------------------- TOWER FORE-AFT MODE SHAPES ------------------------------
{shape("TwFAM1Sh")}
{shape("TwFAM2Sh")}
---------------------- TOWER SIDE-TO-SIDE MODE SHAPES --------------------------
{shape("TwSSM1Sh")}
{shape("TwSSM2Sh")}
""")
    main = folder / "uniform_ElastoDyn.dat"
    main.write_text(f"""------- ELASTODYN v1.03.* INPUT FILE -------------------------------------------
uniform test turbine
---------------------- ENVIRONMENTAL CONDITION ---------------------------------
---------------------- INITIAL CONDITIONS --------------------------------------
12.1   RotSpeed    - Initial or fixed rotor speed (rpm)
---------------------- TURBINE CONFIGURATION -----------------------------------
3      NumBl       - Number of blades (-)
{hub_radius_m + length_m}   TipRad      - The distance from the rotor apex to the blade tip (meters)
{hub_radius_m}    HubRad      - The distance from the rotor apex to the blade root (meters)
0      PreCone(1)  - Blade 1 cone angle (degrees)
0      PreCone(2)  - (degrees)
0      PreCone(3)  - (degrees)
-5.0   OverHang    - (meters)
0      ShftTilt    - Rotor shaft tilt angle (degrees)
2.0    Twr2Shft    - (meters)
90.0   TowerHt     - (meters)
---------------------- MASS AND INERTIA ----------------------------------------
50000  HubMass     - Hub mass (kg)
100000 HubIner     - Hub inertia about rotor axis (kg m^2)
{nacelle_mass_kg}  NacMass     - Nacelle mass (kg)
---------------------- BLADE ---------------------------------------------------
"blade.dat"    BldFile(1)  - Name of file containing properties for blade 1 (quoted string)
"blade.dat"    BldFile(2)  - (quoted string)
"blade.dat"    BldFile(3)  - (quoted string)
---------------------- TOWER ---------------------------------------------------
"tower.dat"    TwrFile     - Name of file containing tower properties (quoted string)
""")
    return main
