"""The OpenFAST results shipped with the package (made by OpenFAST v5.0.0 from `ccatmd openfast
write` decks): read back with the signs of turbine/frames.py, and the reduced model against them."""
import math

import numpy as np
import pytest

from openfast_model.outputs import azimuth_matches
from openfast_model.reference import REFERENCE_CASES, SETTLE_S, available_references, load_reference
from turbine.constants import PAPER_ROTOR_SPEED_RPM, RPM_TO_RAD_S
from validation.checks.openfast import harmonic_1p, openfast_checks
from validation.checks.openfast_runs import _window

SHIPPED = available_references()


def test_every_reference_case_is_shipped_and_small():
    assert set(SHIPPED) == set(REFERENCE_CASES)
    from openfast_model.reference import reference_data_dir
    total = sum(p.stat().st_size for p in reference_data_dir().iterdir())
    assert total < 10e6


@pytest.mark.parametrize("name", SHIPPED)
def test_the_signs_the_load_directions_and_gravity_fix(name):
    """Steady 12 m/s: thrust pushes every tip and the tower top downwind and the torque pushes the
    tips toward the leading edge (means > 0, turbine/frames.py); blade 1's weight pulls its tip
    toward the leading edge while it descends (0 < psi < 180 deg), so the in-plane 1P part goes
    with +sin psi: its phase lies in (0, 180) deg. A sign error in the reading flips a mean or
    moves the phase by 180 deg."""
    r = load_reference(name)
    assert azimuth_matches(r, 12.1, 0.0)       # OpenFAST's blade 1 is where the case says
    w = _window(r, SETTLE_S[name])
    for i in (1, 2, 3):
        assert np.mean(w.dof(f"q{i}_out")) > 1.0 and np.mean(w.dof(f"q{i}_in")) > 0.1
    assert np.mean(w.dof("qn_out")) > 0.0
    psi = PAPER_ROTOR_SPEED_RPM * RPM_TO_RAD_S * w.t
    _, amp, phase = harmonic_1p(w.dof("q1_in"), psi)
    assert 0.0 < phase < 180.0 and amp > 0.1
    # the three blades carry the same periodic motion a third of a revolution apart
    for i in (2, 3):
        _, amp_i, phase_i = harmonic_1p(w.dof(f"q{i}_in"), psi + 2 * math.pi * (i - 1) / 3)
        assert amp_i == pytest.approx(amp, rel=0.01) and phase_i == pytest.approx(phase, abs=1.0)


@pytest.mark.parametrize("name", SHIPPED)
def test_the_reduced_model_against_openfast(nrel, name, tmp_path):
    """The reduced model (two-way) on the same case and wind: its against-OpenFAST checks, each
    passing or failing as the full plan's pinned verdict says (validation/known_failures.py)."""
    from reduced_model import simulate
    from validation.known_failures import KNOWN_FAILURES
    from validation.openfast_cases import openfast_case, reference_options, reference_turbine
    o = reference_options(name)
    case, _, _, _ = openfast_case(reference_turbine(name, nrel), o, tmp_path, 30.0)
    runs = {"openfast": _window(load_reference(name), SETTLE_S[name]), "reduced": _window(simulate(case), SETTLE_S[name])}
    checks, _ = openfast_checks(name, runs, case.rpm, turbulent=o.ti > 0)
    assert len(checks) == (6 if o.ti == 0 else 10 if o.device == "none" else 9) + (1 if o.device == "tmd" else 0)
    failing = {c.name for c in checks if not c.passed}
    pinned = {n for n in KNOWN_FAILURES["full"] if n.startswith(f"openfast.{name}.reduced.")}
    assert failing == pinned, [(c.name, c.value, c.reference) for c in checks if c.name in failing ^ pinned]


def test_a_broken_or_foreign_output_is_refused(tmp_path):
    from openfast_model import read_channels
    from openfast_model.reference import reference_data_dir
    from turbine.errors import ModelInputError
    bad = tmp_path / "broken.outb"
    bad.write_bytes((reference_data_dir() / f"{SHIPPED[0]}.outb").read_bytes()[:300])
    with pytest.raises(ModelInputError, match="cannot be read"):
        read_channels(bad)
    with pytest.raises(ModelInputError, match="turbine"):
        load_reference(SHIPPED[0], turbine_name="IEA-15-240-RWT-Monopile_ElastoDyn")


@pytest.mark.parametrize("name", [n for n in SHIPPED if REFERENCE_CASES[n]["ti"] > 0])
def test_the_wind_behind_a_turbulent_reference_regenerates_bit_identically_from_its_seed(name, nrel, tmp_path):
    """The .bts OpenFAST read, made again from the case's seed, is the same file byte for byte."""
    import hashlib
    import json

    from openfast_model.decks import PREROLL_S
    from openfast_model.model import apex_height_m
    from openfast_model.reference import reference_data_dir
    from openfast_model.wind import write_openfast_field
    from validation.openfast_cases import case_field, reference_options
    rec = json.loads((reference_data_dir() / f"{name}.json").read_text())
    path = write_openfast_field(case_field(nrel, reference_options(name)), tmp_path / "wind.bts", PREROLL_S,
                                apex_height_m(nrel))
    assert hashlib.sha256(path.read_bytes()).hexdigest() == rec["wind_sha256"]


def test_openfast_series_go_into_the_recording_beside_ours(tmp_path, make_result):
    """A shipped OpenFAST result (0.02 s) recorded beside a model's run (0.01 s), as validate
    records its against-OpenFAST tab: the recording holds OpenFAST's values at the viewing rate,
    the OpenFAST cases' table of their own holds them on every other row, the main table none."""
    import pandas as pd

    from validation.recording import read_scalars, record_runs, validation_blueprint, view_step
    of = load_reference("steady_tmd")
    t = np.arange(2 * of.t.size - 1) * 0.01
    ours = make_result(t, q1_in=np.interp(t, of.t, of.dof("q1_in")), d1=np.interp(t, of.t, of.dof("d1")))
    main_run = make_result(t, q1_in=np.sin(t))
    runs = {"tmd": {"reduced": main_run}, "openfast_steady_tmd": {"reduced": ours, "openfast": of}}
    rrd = tmp_path / "validate.rrd"
    record_runs(rrd, runs, blueprint=validation_blueprint(list(runs), runs=runs),
                parquet_apart={"_openfast": ["openfast_steady_tmd"]})
    sc = read_scalars(rrd)
    k = view_step(0.02)
    for group, name in (("tip_in_plane_m", "q1_in"), ("tip_out_of_plane_m", "q3_out"), ("damper_stroke_m", "d1"),
                        ("damper_stroke_m", "dn_in"), ("nacelle_m", "qn_in")):
        tl, xl = sc[f"/runs/openfast_steady_tmd/openfast/{group}/{name}"]
        np.testing.assert_allclose(tl, of.t[::k], atol=1e-9)
        np.testing.assert_array_equal(xl, of.dof(name)[::k].astype(np.float32))
    main = pd.read_parquet(rrd.with_suffix(".parquet"))
    apart = pd.read_parquet(tmp_path / "validate_openfast.parquet")
    assert not any("openfast_" in c for c in main.columns) and "runs/tmd/reduced/tip_in_plane_m/q1_in" in main.columns
    col = apart["runs/openfast_steady_tmd/openfast/tip_in_plane_m/q1_in"].to_numpy()
    np.testing.assert_array_equal(col[::2], of.dof("q1_in").astype(np.float32))
    assert np.all(np.isnan(col[1::2]))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["validate.parquet", "validate.rrd", "validate_openfast.parquet"]


def test_the_passive_orbit_the_lqr_follows_is_openfasts_steady_response(nrel, tmp_path):
    """The periodic orbit an LQR can regulate about (reduced_model/design.py, found by shooting
    on the reduced model) against an outside code: OpenFAST's steady TMD case (12 m/s, pitch 0,
    shear 0.2) gives the blade-1 in-plane tip and damper stroke's 1P amplitude and phase that the
    orbit must have, within the against-OpenFAST tolerances (a time or azimuth misalignment of
    the orbit moves the phase)."""
    from reduced_model.design import periodic_orbit
    from reduced_model.dofs import ALL_DOFS
    from validation.checks.tolerances import TOLERANCES
    from validation.openfast_cases import openfast_case, reference_options, reference_turbine
    case, _, _, _ = openfast_case(reference_turbine("steady_tmd", nrel), reference_options("steady_tmd"), tmp_path, 30.0)
    orbit = periodic_orbit(case)
    period = 60.0 / case.rpm
    t_orbit = np.arange(orbit.shape[0]) * period / orbit.shape[0]
    of = _window(load_reference("steady_tmd"), SETTLE_S["steady_tmd"])
    omega = case.rpm * RPM_TO_RAD_S
    for name, tol_amp in (("q1_in", "openfast_1p"), ("d1", "openfast_stroke_1p")):
        _, a_of, ph_of = harmonic_1p(of.dof(name), omega * of.t + case.azimuth0_rad)
        _, a_orb, ph_orb = harmonic_1p(orbit[:, ALL_DOFS.index(name)], omega * t_orbit + case.azimuth0_rad)
        assert a_orb == pytest.approx(a_of, rel=TOLERANCES[tol_amp][0]), name
        assert abs((ph_orb - ph_of + 180.0) % 360.0 - 180.0) < TOLERANCES["openfast_1p_phase_deg"][0], name
