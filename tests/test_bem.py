"""Steady BEM against the NREL operating tables and textbook identities."""
import csv

import numpy as np
import pytest

from turbine.bem import A_CRIT, spera_axial_induction, steady_rotor
from turbine.definition import packaged_deck_dir
from turbine.loads import aero_for, steady_pitch_deg

OPER = packaged_deck_dir() / "operating" / "NREL5MW_Oper.csv"


@pytest.fixture(scope="module")
def aero(nrel):
    return aero_for(nrel)


def _rows():
    with open(OPER) as f:
        return {float(r["WS_[m/s]"]): r for r in csv.DictReader(f)}


@pytest.mark.parametrize("correction", ["spera", "buhl"])
@pytest.mark.parametrize("wind", [8.0, 10.0, 12.0, 15.0, 18.0])
def test_power_and_thrust_against_openfast_steady_runs(nrel, aero, wind, correction):
    # NREL5MW_Oper.csv (OpenFAST steady runs, REFERENCE_VALUES.md §10): RtAeroCp, RtAeroFxh
    # at the table's rotor speed and pitch, with the deck's precone and shaft tilt.
    row = _rows()[wind]
    r = steady_rotor(aero, wind, float(row["RotSpeed_[rpm]"]), float(row["BldPitch_[deg]"]),
                     precone_deg=-nrel.deck.precone_deg, tilt_deg=-nrel.deck.shaft_tilt_deg,
                     correction=correction)
    p_ref = float(row["RtAeroCp_[-]"]) * 0.5 * aero.air_density * np.pi * 63.0**2 * wind**3
    assert r["power_W"] == pytest.approx(p_ref, rel=0.05)
    assert r["thrust_N"] == pytest.approx(1e3 * float(row["RtAeroFxh_[kN]"]), rel=0.05)


def _cp_curve(aero, correction):
    tsr = np.arange(5.0, 11.01, 0.25)
    cp = [steady_rotor(aero, 8.0, x * 8.0 / 63.0 * 30 / np.pi, 0.0, correction=correction)["cp"] for x in tsr]
    return tsr, np.array(cp)


def test_cp_max_with_buhl_correction_matches_the_report(aero):
    # NREL report Table 7-2: peak Cp 0.482 at TSR 7.55, pitch 0
    tsr, cp = _cp_curve(aero, "buhl")
    assert cp.max() == pytest.approx(0.482, abs=0.015)
    assert tsr[np.argmax(cp)] == pytest.approx(7.55, abs=0.5)


def test_spera_with_ac_02_raises_cp_at_high_tip_speed_ratio(aero):
    # Glauert/Spera with a_c = 0.2 departs from momentum theory from a = 0.2 on (Buhl from 0.4):
    # near TSR 7.5 the two agree within 6 %, but Spera keeps Cp rising to higher TSR.
    tsr, cp_s = _cp_curve(aero, "spera")
    _, cp_b = _cp_curve(aero, "buhl")
    i75 = int(np.argmin(np.abs(tsr - 7.5)))
    assert cp_s[i75] == pytest.approx(0.482, rel=0.06)
    assert tsr[np.argmax(cp_s)] > tsr[np.argmax(cp_b)]


def test_spera_formula_satisfies_its_thrust_relation():
    # Spera's empirical thrust, CT = 4F(a_c^2 + (1 - 2 a_c) a), equals the element's
    # CT = 4F (1-a)^2 / K: (1-a)^2 = K (a_c^2 + (1 - 2 a_c) a); continuous at a = a_c (K = 4)
    K = np.linspace(0.05, 3.99, 200)
    a = spera_axial_induction(K)
    np.testing.assert_allclose((1 - a) ** 2, K * (A_CRIT**2 + (1 - 2 * A_CRIT) * a), rtol=1e-12)
    assert spera_axial_induction(1 / A_CRIT - 1) == pytest.approx(A_CRIT, rel=1e-12)


def test_pitch_schedule_against_the_openfast_steady_runs():
    # between Table 7-1's nodes the interpolated schedule against the BldPitch of OpenFAST's own
    # steady runs (NREL5MW_Oper.csv, another source): Table 7-1 lies 0.2-0.4 deg above it
    # (REFERENCE_VALUES.md §10), so 0.5 deg; below rated both are 0
    import csv
    with open(OPER) as f:
        rows = [r for r in csv.DictReader(f)]
    u = np.array([float(r["WS_[m/s]"]) for r in rows])
    p = np.array([float(r["BldPitch_[deg]"]) for r in rows])
    for w in (8.5, 10.5):
        assert steady_pitch_deg(w) == 0.0 and np.interp(w, u, p) == 0.0
    for w in (12.5, 13.5, 15.5, 17.5, 19.5, 22.5):
        assert steady_pitch_deg(w) == pytest.approx(np.interp(w, u, p), abs=0.5), w


def test_rated_power_at_12_m_s_with_the_schedule(aero):
    # with Table 7-1's pitch the rotor should make the rated 5.2966 MW mechanical power (Table 7-2)
    r = steady_rotor(aero, 12.0, 12.1, steady_pitch_deg(12.0))
    assert r["power_W"] == pytest.approx(5.29661e6, rel=0.03)
