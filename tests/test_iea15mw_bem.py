"""The IEA 15 MW's steady aerodynamics: our BEM against the IEA's ROSCO Cp/Ct table, set up as the
table's was, and the BEM's azimuth, shear and sector invariants."""
import math
from pathlib import Path

import numpy as np
import pytest

from turbine import load_turbine
from turbine.errors import ModelInputError

ROOT = Path(__file__).resolve().parents[1]


def _cp_table():
    """The IEA 15 MW's Cp and Ct over (TSR, pitch) from its ROSCO table (Cp_Ct_Cq.IEA15MW.txt)."""
    lines = (ROOT / "turbine/data/iea15mw/IEA-15-240-RWT/Cp_Ct_Cq.IEA15MW.txt").read_text().splitlines()
    after = lambda key: next(i for i, s in enumerate(lines) if key in s)
    pitch = np.array(lines[after("Pitch angle vector") + 1].split(), float)
    tsr = np.array(lines[after("TSR vector") + 1].split(), float)

    def matrix(key):
        rows, j = [], after(key) + 1
        while len(rows) < tsr.size:
            if lines[j].strip():
                rows.append(np.array(lines[j].split(), float))
            j += 1
        return np.array(rows)
    return tsr, pitch, matrix("Power coefficient"), matrix("Thrust coefficient")

# How the ROSCO toolbox wrote Cp_Ct_Cq.IEA15MW.txt (its header: "Written on Jan-13-22 using the
# ROSCO toolbox"): rosco/toolbox/turbine.py, load_blade_info, runs CCBlade on the AeroDyn blade with
# the deck's precone and tilt, a power-law shear of exponent 0.2 ("NOTE: HARD CODED") about the hub
# height TowerHt + Twr2Shft, loads averaged over 8 azimuth sectors, CCBlade's Buhl high-thrust
# correction, and a straight blade (no precurve passed); CCBlade's Cp and Ct refer to pi (Rtip
# cos precone)^2. Its hub loss moves these points by less than 0.1 % (measured), ours has none.
IEA_TABLE_SHEAR, IEA_TABLE_SECTORS = 0.2, 8

@pytest.mark.parametrize("tsr", [7.0, 8.0, 9.0, 10.0, 11.0])
@pytest.mark.parametrize("pitch", [0.0, 2.0, 5.0])
def test_iea15mw_bem_against_its_cp_ct_table(tsr, pitch):
    """Our BEM, set up as the table's was, against the IEA's ROSCO Cp/Ct table: within 5 %
    over TSR 7-11 and pitch 0-5 deg, the design point TSR 9, pitch 0 included."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    t, p, cp, ct = _cp_table()
    i, j = int(np.argmin(abs(t - tsr))), int(np.argmin(abs(p - pitch)))
    assert t[i] == tsr and p[j] == pitch
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    wind = tb.operating.rated_wind_m_s
    rpm = tsr * wind / aero.tip_radius_m * 30 / math.pi
    r = steady_rotor(aero, wind, rpm, pitch, precone_deg=-tb.deck.precone_deg, tilt_deg=-tb.deck.shaft_tilt_deg,
                     shear_exponent=IEA_TABLE_SHEAR, hub_height_m=tb.deck.tower_height_m + tb.deck.twr2shft_m,
                     n_sector=IEA_TABLE_SECTORS, correction="buhl")
    assert r["cp"] == pytest.approx(cp[i, j], rel=0.05)
    assert r["ct"] == pytest.approx(ct[i, j], rel=0.05)

def test_iea15mw_design_point_needs_buhls_correction_not_prebend():
    """From TSR 9 to 11 at pitch 0 the table's Cp falls (0.469 -> 0.419); with Buhl's correction ours
    falls too and stays within 5 %, with Spera's a_c = 0.2 it keeps rising - the table's
    straight-blade model has no pre-bend, so pre-bend is not what separated the two."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    t, p, cp, _ = _cp_table()
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    j = int(np.argmin(abs(p)))
    geo = dict(precone_deg=-tb.deck.precone_deg, tilt_deg=-tb.deck.shaft_tilt_deg, shear_exponent=IEA_TABLE_SHEAR,
               hub_height_m=tb.deck.tower_height_m + tb.deck.twr2shft_m, n_sector=IEA_TABLE_SECTORS)
    tsr = (9.0, 10.0, 11.0)
    table = np.array([cp[int(np.argmin(abs(t - x))), j] for x in tsr])
    ours = {corr: np.array([steady_rotor(aero, 10.0, x * 10.0 / aero.tip_radius_m * 30 / math.pi, 0.0,
                                         correction=corr, **geo)["cp"] for x in tsr]) for corr in ("spera", "buhl")}
    assert np.all(np.diff(table) < 0)
    assert np.all(np.diff(ours["buhl"]) < 0) and np.all(np.abs(ours["buhl"] / table - 1) < 0.05)
    assert np.all(np.diff(ours["spera"]) > 0)

def test_bem_tilt_and_cone_lift_the_rotor_into_faster_wind():
    """The sign of the azimuth terms: with upwind cone and the upwind side lifted (tilt > 0), every
    element sits r sin(cone) sin(tilt) higher and the top of the rotor sees more of the shaft-normal
    wind, so in sheared wind the rotor makes more power than with the tilt the other way; without
    shear the two are mirror images and equal."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    h = tb.deck.tower_height_m + tb.deck.twr2shft_m
    p = {tilt: steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=tilt, shear_exponent=0.2, hub_height_m=h,
                            n_sector=8)["power_W"] for tilt in (6.0, -6.0)}
    assert p[6.0] > 1.005 * p[-6.0]
    q = {tilt: steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=tilt, n_sector=8)["power_W"]
         for tilt in (6.0, -6.0)}
    assert q[6.0] == pytest.approx(q[-6.0], rel=1e-9)

def test_bem_sectors_and_shear_invariants():
    """Without shear or tilt every azimuth sees the same wind: 8 sectors give 1 sector's rotor
    exactly; with tilt the first-order azimuth terms cancel over the sectors (8 and 16 agree); bad
    settings name the field."""
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for
    tb = load_turbine("iea15mw")
    aero = aero_for(tb)
    one = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0)
    eight = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, n_sector=8)
    assert eight["power_W"] == pytest.approx(one["power_W"], rel=1e-12)
    assert eight["thrust_N"] == pytest.approx(one["thrust_N"], rel=1e-12)
    t8 = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=6.0, n_sector=8)
    t16 = steady_rotor(aero, 10.0, 7.0, 2.0, precone_deg=4.0, tilt_deg=6.0, n_sector=16)
    assert t16["power_W"] == pytest.approx(t8["power_W"], rel=1e-3)
    with pytest.raises(ModelInputError, match="n_sector"):
        steady_rotor(aero, 10.0, 7.0, 2.0, n_sector=0)
    with pytest.raises(ModelInputError, match="hub_height_m"):
        steady_rotor(aero, 10.0, 7.0, 2.0, shear_exponent=0.2)
    with pytest.raises(ModelInputError, match="hub_height_m"):
        steady_rotor(aero, 10.0, 7.0, 2.0, shear_exponent=0.2, hub_height_m=50.0, n_sector=8)
