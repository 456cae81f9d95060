"""`ccatmd openfast write`: the input set read back by openfast_io's v5 reader (an independent
parser of the same files) holds what the case says; devices OpenFAST cannot run are refused."""
import json
import math

import numpy as np
import pytest

from validation.cli import main


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("of") / "tmd"
    code = main(["openfast", "write", "--device", "tmd", "--ti", "0", "--pitch", "0", "--duration", "60",
                 "--out", str(out), "--json"])
    assert code == 0
    from openfast_io.FAST_reader import InputReader_OpenFAST
    r = InputReader_OpenFAST()
    r.FAST_InputFile = "ccatmd.fst"
    r.FAST_directory = str(out)
    r.execute()
    return out, r.fst_vt


def test_elastodyn_has_the_reduced_models_dofs_and_the_plane_rotor(written, nrel):
    out, v = written
    ed = v["ElastoDyn"]
    on = {k for k in ("FlapDOF1", "FlapDOF2", "EdgeDOF", "PitchDOF", "TeetDOF", "DrTrDOF", "GenDOF", "YawDOF",
                      "TwFADOF1", "TwFADOF2", "TwSSDOF1", "TwSSDOF2", "PtfmSgDOF", "PtfmSwDOF", "PtfmHvDOF",
                      "PtfmRDOF", "PtfmPDOF", "PtfmYDOF") if ed[k]}
    assert on == {"FlapDOF1", "EdgeDOF", "TwFADOF1", "TwSSDOF1"}
    assert ed["RotSpeed"] == pytest.approx(12.1) and ed["ShftTilt"] == 0.0
    assert all(ed[f"PreCone({i})"] == 0.0 for i in (1, 2, 3)) and all(ed[f"BlPitch{i}"] == 0.0 for i in (1, 2, 3))
    # blade 1 reaches the case's azimuth (0: up) after the pre-roll of TStart
    rec = json.loads((out / "ccatmd_case.json").read_text())
    assert v["Fst"]["TStart"] == rec["preroll_s"] == 30.0
    assert v["Fst"]["TMax"] == pytest.approx(rec["preroll_s"] + 60.0)
    psi_end = math.radians(ed["Azimuth"]) + 12.1 * 2 * math.pi / 60 * rec["preroll_s"]
    assert math.cos(psi_end) == pytest.approx(1.0, abs=1e-9)
    # the deck's masses and geometry, not ours
    assert ed["HubMass"] == pytest.approx(nrel.deck.hub_mass_kg) and ed["NacMass"] == pytest.approx(nrel.deck.nacelle_mass_kg)
    assert ed["OverHang"] == pytest.approx(nrel.deck.overhang_m) and ed["TipRad"] == pytest.approx(nrel.deck.tip_radius_m)
    assert v["Fst"]["Gravity"] == pytest.approx(9.80665)


def test_aerodyn_is_the_quasi_steady_bem_of_our_loads(written):
    _, v = written
    ad = v["AeroDyn"]
    assert (ad["Wake_Mod"], ad["DBEMT_Mod"], ad["UA_Mod"], ad["TwrPotent"], ad["TwrShadow"], ad["Skew_Mod"]) == (1, 0, 0, 0, 0, 0)
    assert ad["TipLoss"] and not ad["HubLoss"] and ad["TanInd"] and ad["AIDrag"] and ad["TIDrag"]
    assert not ad["TwrAero"] and not ad["UseBlCm"]
    blade = v["AeroDynBlade"] if isinstance(v["AeroDynBlade"], dict) else v["AeroDynBlade"][0]
    assert not np.any(blade["BlCrvAC"]) and not np.any(blade["BlSwpAC"])     # a straight aerodynamic axis
    from turbine.loads import aero_for
    from turbine import load_turbine
    aero = aero_for(load_turbine())
    np.testing.assert_allclose(blade["BlSpn"], aero.span_m)
    np.testing.assert_allclose(np.radians(blade["BlTwist"]), aero.twist_rad, atol=1e-12)
    np.testing.assert_allclose(blade["BlChord"], aero.chord_m)
    # each airfoil is looked up linearly, as ours
    assert all(str(af[0]["InterpOrd"]) == "1" for af in ad["af_data"])


def test_inflow_is_the_steady_power_law_of_our_loads(written):
    _, v = written
    iw = v["InflowWind"]
    assert iw["WindType"] == 1 and iw["HWindSpeed"] == 12.0 and iw["PLExp"] == pytest.approx(0.2)
    # referred to the written rotor apex (87.6 m tower + 1.96256 m to the shaft, no tilt)
    assert iw["RefHt"] == pytest.approx(87.6 + 1.96256)


def test_the_stcs_carry_our_tmds(written, nrel):
    _, v = written
    from turbine.devices import make_devices
    dev = make_devices("tmd", nrel)
    b, n = dev.blade[0], dev.nacelle
    (bs,), (ns,) = v["BStC"], v["NStC"]
    assert v["ServoDyn"]["NumBStC"] == 1 and v["ServoDyn"]["NumNStC"] == 1
    for s, d in ((bs, b), (ns, n)):
        assert s["StC_DOF_MODE"] == 1 and s["StC_Y_DOF"] and not s["StC_X_DOF"] and not s["StC_Z_DOF"]
        assert s["StC_X_M"] == 0.0 and s["StC_Z_M"] == 0.0       # no hidden inertia on the switched-off DOFs
        assert s["StC_Y_M"] == pytest.approx(d.mass_kg) and s["StC_Y_K"] == pytest.approx(d.stiffness_n_m)
        assert s["StC_Y_C"] == pytest.approx(d.damping_n_s_m)
        assert s["StC_Y_PSP"] == pytest.approx(d.stroke_limit_m) and s["StC_Y_KS"] == 0.0
    assert bs["StC_P_Z"] == pytest.approx(b.location_m)


@pytest.mark.parametrize("device", ["atmd", "ccatmd"])
def test_an_active_device_is_refused_and_nothing_written(tmp_path, capsys, device):
    out = tmp_path / "a"
    assert main(["openfast", "write", "--device", device, "--ti", "0", "--out", str(out)]) == 2
    assert "external" in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_a_missing_executable_is_exit_2(written, capsys, monkeypatch):
    out, _ = written
    monkeypatch.setenv("PATH", "/nonexistent")
    monkeypatch.delenv("CCATMD_OPENFAST", raising=False)
    assert main(["openfast", "run", str(out)]) == 2
    assert "OpenFAST executable" in capsys.readouterr().err


def test_a_turbulent_case_gives_our_blades_the_wind_openfasts_blades_read(tmp_path, nrel):
    """The .bts in the input set, decoded independently (openfast_io) and sampled where and when
    InflowWind samples it for OpenFAST's blade i (its time t + pre-roll, y = -r sin psi, z =
    apex + r cos psi, slice T = t_OF + (W/2 - x)/U), equals what our loads give our blade i."""
    from openfast_io.turbsim_file import TurbSimFile
    from turbine.loads import aero_for
    from validation.openfast_cases import WIND_FILE, openfast_case
    from validation.runs import RunOptions
    o = RunOptions(device="none", wind_m_s=12.0, ti=0.1, seed=3, pitch_deg=0.0, duration_s=20.0)
    case, loads, _, deck = openfast_case(nrel, o, tmp_path, preroll_s=5.0)
    assert deck.wind_file == WIND_FILE and (tmp_path / WIND_FILE).is_file()
    ts = TurbSimFile(str(tmp_path / WIND_FILE))
    u = np.asarray(ts["u"][0], float)                       # (nt, ny, nz)
    y, z = np.asarray(ts["y"], float), np.asarray(ts["z"], float)
    import struct
    with open(tmp_path / WIND_FILE, "rb") as fh:      # InflowWind's DTime: the header's float32
        fh.seek(18)
        dt_file = float(struct.unpack("<3f", fh.read(12))[2])
    tt = np.arange(u.shape[0]) * dt_file
    apex = nrel.deck.tower_height_m + nrel.deck.twr2shft_m
    assert float(ts["zRef"]) == pytest.approx(apex, abs=1e-4)
    r = aero_for(nrel).r_m
    om = 12.1 * 2 * np.pi / 60
    half_width = 0.5 * (y[-1] - y[0])
    rng = np.random.default_rng(0)
    for k in rng.integers(0, loads.t.size, 25):
        t_of = loads.t[k] + 5.0
        T = t_of + (half_width - nrel.deck.overhang_m) / float(ts["uRef"])
        for b in range(3):
            psi = om * loads.t[k] + 2 * np.pi * b / 3
            for s in (3, 10, r.size - 2):
                yy, zz = -r[s] * np.sin(psi), apex + r[s] * np.cos(psi)
                # bilinear in (y, z), linear in time, on the file's own grid
                it = int((T - tt[0]) // (tt[1] - tt[0]))
                wt = (T - tt[it]) / (tt[1] - tt[0])
                iy = int((yy - y[0]) // (y[1] - y[0]))
                wy = (yy - y[iy]) / (y[1] - y[0])
                iz = int((zz - z[0]) // (z[1] - z[0]))
                wz = (zz - z[iz]) / (z[1] - z[0])
                val = 0.0
                for d, w in ((0, 1 - wt), (1, wt)):
                    val += w * ((1 - wy) * (1 - wz) * u[it + d, iy, iz] + wy * (1 - wz) * u[it + d, iy + 1, iz]
                                + (1 - wy) * wz * u[it + d, iy, iz + 1] + wy * wz * u[it + d, iy + 1, iz + 1])
                # the file's header is single precision: the apex height (1e-6 m) and the
                # pre-roll's slices (n dt = 5 s + 7e-8 s) leave ~1e-6 m/s, 0.5 % of its wind step
                assert loads.wind[k, b, s] == pytest.approx(val, abs=1e-5)
