""".bts files both readers read alike, and the two ways the blades read a field: frozen (ours) and
as OpenFAST's InflowWind gives it to its mirrored rotor (Taylor advection), against closed forms."""
import struct

import numpy as np
import pytest

from turbine import ModelInputError
from turbine.bts import write_bts
from turbine.loads import aero_for, make_loads
from turbine.turbulence import WindField, read_bts, rotational_sample, synthesize_field

U, TI = 12.0, 0.10
X_APEX = -5.0191              # NREL 5 MW OverHang: the apex of an upwind rotor, upwind of the tower


def _header(path):
    raw = path.read_bytes()
    ident, nz, ny, ntwr, nt = struct.unpack("<h4l", raw[:18])
    dz, dy, dt, uref, zref, z0 = struct.unpack("<6f", raw[18:42])
    scale = np.array(struct.unpack("<6f", raw[42:66]), dtype=np.float32).reshape(3, 2)
    (nchar,) = struct.unpack("<l", raw[66:70])
    return dict(ID=ident, nz=nz, ny=ny, ntwr=ntwr, nt=nt, dt=dt, uref=uref, zref=zref, z0=z0,
                slope=scale[:, 0], offset=scale[:, 1], data=raw[70 + nchar:])


def _openfast_decode(path):
    """u as InflowWind's TurbSim reader forms it: per time step VelRaw(3, ny, nz) in Fortran
    order, (real(VelRaw, 4) - offset) / slope in single precision."""
    h = _header(path)
    raw = np.frombuffer(h["data"], dtype="<i2").reshape(h["nt"], 3 * h["ny"] * h["nz"])
    vel = np.stack([r.reshape(3, h["ny"], h["nz"], order="F") for r in raw], axis=1).astype(np.float32)
    return (vel - h["offset"][:, None, None, None]) / h["slope"][:, None, None, None]


def test_bts_round_trip_within_half_a_step_and_both_readers_agree(tmp_path):
    from openfast_io.turbsim_file import TurbSimFile
    fld = synthesize_field(U, TI, 30.0, seed=9, n_grid=7)
    p = write_bts(fld, tmp_path / "field.bts")
    assert [q.name for q in tmp_path.iterdir()] == ["field.bts"]       # no temporary left
    h = _header(p)
    assert (h["ID"], h["ntwr"], h["nt"], h["ny"], h["nz"]) == (7, 0, fld.u.shape[0], 7, 7)
    assert h["zref"] == pytest.approx(90.0) and h["uref"] == pytest.approx(U)
    # the quantization step is the range over 65535 levels; rounding keeps every value within half
    step = 1.0 / float(h["slope"][0])
    assert step == pytest.approx(np.ptp(fld.u) / 65535, rel=1e-6)
    ours = read_bts(p)
    assert np.max(np.abs(ours.u - fld.u)) <= 0.5 * step * (1 + 1e-6)
    ts = TurbSimFile(str(p))
    np.testing.assert_array_equal(ours.u, ts["u"][0])
    np.testing.assert_array_equal(ts["u"][1:], 0.0)                  # v and w
    assert ts["uTwr"].shape == (3, fld.u.shape[0], 0)
    np.testing.assert_allclose(ours.y_m, fld.y_m, atol=1e-5)        # centred, float32 dy
    np.testing.assert_allclose(ours.z_m, fld.z_m, atol=1e-5)
    np.testing.assert_allclose(ours.t_s, fld.t_s, atol=1e-5)
    assert (ours.hub_height_m, ours.mean_wind_m_s) == (pytest.approx(90.0), pytest.approx(U))
    # and OpenFAST's own arithmetic (float32) reads the same numbers to single precision
    of = _openfast_decode(p)
    np.testing.assert_allclose(of[0], ours.u, rtol=0, atol=4e-7 * np.max(np.abs(fld.u)))
    np.testing.assert_array_equal(of[1:], 0.0)


def test_write_is_whole_or_nothing(tmp_path, monkeypatch):
    import turbine.bts
    fld = synthesize_field(U, TI, 5.0, seed=1, n_grid=5)
    p = tmp_path / "f.bts"
    p.write_bytes(b"old")

    def fail(src, dst):
        raise OSError("disk full")
    monkeypatch.setattr(turbine.bts.os, "replace", fail)
    with pytest.raises(OSError):
        write_bts(fld, p)
    assert p.read_bytes() == b"old"
    assert [q.name for q in tmp_path.iterdir()] == ["f.bts"]


@pytest.mark.parametrize("change, match", [(dict(y_m=np.linspace(-50.0, 70.0, 5)), "centred"),
                                           (dict(z_m=np.array([30.0, 60.0, 90.0, 120.0, 160.0])), "uniform"),
                                           (dict(mean_wind_m_s=0.0), "mean wind")])
def test_write_refuses_what_a_bts_cannot_hold(tmp_path, change, match):
    from dataclasses import replace
    fld = replace(synthesize_field(U, TI, 5.0, seed=1, n_grid=5), **change)
    with pytest.raises(ModelInputError, match=match):
        write_bts(fld, tmp_path / "f.bts")
    assert not any(tmp_path.iterdir())


def _trilinear(fld, T, y, z):
    """Plain linear interpolation in time and bilinear in (y, z), cell by cell."""
    def locate(grid, v):
        i = np.clip(np.searchsorted(grid, v, side="right") - 1, 0, grid.size - 2)
        return i, (v - grid[i]) / (grid[i + 1] - grid[i])
    it, a = locate(fld.t_s, T)
    iy, b = locate(fld.y_m, y)
    iz, c = locate(fld.z_m, z)
    out = 0.0
    for dt, wt in ((0, 1 - a), (1, a)):
        for dy, wy in ((0, 1 - b), (1, b)):
            for dz, wz in ((0, 1 - c), (1, c)):
                out = out + wt * wy * wz * fld.u[it + dt, iy + dy, iz + dz]
    return out


def _azimuths(t, omega, psi0):
    return omega * t[:, None] + psi0 + 2 * np.pi * np.arange(3)[None, :] / 3


def test_both_samplings_match_plain_interpolation():
    fld = synthesize_field(11.0, 0.12, 30.0, seed=3, n_grid=9)
    r = np.linspace(5.0, 61.0, 8)
    t = np.arange(0.0, 20.0, 0.037)
    omega, psi0 = 1.1, 0.3
    psi = _azimuths(t, omega, psi0)[..., None]
    z = fld.hub_height_m + r * np.cos(psi)
    T = np.broadcast_to(t[:, None, None], z.shape)
    frozen = rotational_sample(fld, r, t, omega, psi0)
    np.testing.assert_allclose(frozen, _trilinear(fld, T, r * np.sin(psi), z), rtol=1e-12, atol=0)
    np.testing.assert_array_equal(rotational_sample(fld, r, t, omega, psi0, sampling="frozen"), frozen)
    # openfast: the mirrored rotor, and every station at the apex reads T = t + (W/2 - x) / U
    shift = (0.5 * (fld.y_m[-1] - fld.y_m[0]) - X_APEX) / fld.mean_wind_m_s
    of = rotational_sample(fld, r, t, omega, psi0, sampling="openfast", x_m=X_APEX)
    np.testing.assert_allclose(of, _trilinear(fld, T + shift, -r * np.sin(psi), z), rtol=1e-12, atol=0)
    # a station's own x (a coned rotor's) shifts it by its own time
    x = X_APEX + 0.1 * r
    of_x = rotational_sample(fld, r, t, omega, psi0, sampling="openfast", x_m=x)
    shift_x = (0.5 * (fld.y_m[-1] - fld.y_m[0]) - x) / fld.mean_wind_m_s
    np.testing.assert_allclose(of_x, _trilinear(fld, T + shift_x, -r * np.sin(psi), z), rtol=1e-12, atol=0)


# --- a single gust: uniform U except a frozen Gaussian bump at y = +Y0, z = hub, field time T0 ----
GUST_U, GUST_A, SIG_S, SIG_T, Y0, HUB = 10.0, 3.0, 4.0, 0.3, 40.0, 90.0
OMEGA = 12.1 * np.pi / 30


def _gust_field(t0_field, duration):
    half = 63.0 * 1.02
    y = np.linspace(-half, half, 65)
    z = HUB + y
    t = np.arange(int(round(duration / 0.05)) + 1) * 0.05
    space = np.exp(-((y[:, None] - Y0) ** 2 + (z[None, :] - HUB) ** 2) / (2 * SIG_S**2))
    u = GUST_U + GUST_A * np.exp(-(t - t0_field) ** 2 / (2 * SIG_T**2))[:, None, None] * space[None]
    return WindField(t, y, z, u, HUB, GUST_U, "gust")


def _peak(w, t):
    """(time [s], blade index) of the largest excess over the uniform wind."""
    k, b = np.unravel_index(np.argmax(w[:, :, 0]), w.shape[:2])
    return t[k], b


def test_a_moving_gust_reaches_openfasts_side_at_the_advected_time():
    half = 63.0 * 1.02
    shift = (half - X_APEX) / GUST_U                  # T = t + (W/2 - x) / U: 6.928 s
    # blade 1 (psi0 = 0) at 270 deg after 1.75 revolutions; the gust is due there then
    t_arrive = (1.5 * np.pi + 2 * np.pi) / OMEGA
    T0 = t_arrive + shift
    fld = _gust_field(T0, T0 + 6.0)
    t = np.arange(0.0, T0 + 5.0 - shift, 0.01)
    w = rotational_sample(fld, np.array([Y0]), t, OMEGA, 0.0, sampling="openfast", x_m=X_APEX) - GUST_U
    tp, b = _peak(w, t)
    assert b == 0 and tp == pytest.approx(t_arrive, abs=0.02)
    # OpenFAST's blade 1 at psi is at y = -r sin psi: the gust at +Y0 is seen at psi = 270 deg
    assert np.degrees(OMEGA * tp) % 360 == pytest.approx(270.0, abs=1.5)
    assert w[:, 0, 0].max() == pytest.approx(GUST_A, rel=0.05)
    assert w[:, 1:, 0].max() < 0.01 * GUST_A                  # blades 2, 3 at 30 and 150 deg then
    # nothing arrives before: a second earlier the gust is still 10 m upwind
    assert w[t < t_arrive - 1.0].max() < 0.01 * GUST_A
    # frozen, the same field puts it on the other side (psi = 90 deg) at the unshifted time T0
    psi0 = 0.5 * np.pi - OMEGA * T0
    t_f = np.arange(0.0, T0 + 5.0, 0.01)
    wf = rotational_sample(fld, np.array([Y0]), t_f, OMEGA, psi0) - GUST_U
    tf, bf = _peak(wf, t_f)
    assert bf == 0 and tf == pytest.approx(T0, abs=0.02)
    assert np.degrees(OMEGA * tf + psi0) % 360 == pytest.approx(90.0, abs=1.5)
    assert wf[t_f < T0 - 1.0].max() < 0.01 * GUST_A


def test_a_parked_blade_sees_the_gust_at_the_advected_time_only_on_openfasts_side():
    half = 63.0 * 1.02
    shift = (half - X_APEX) / GUST_U
    T0 = 9.0
    fld = _gust_field(T0, 12.0)
    t = np.arange(0.0, 12.0 - shift, 0.01)
    up = {psi: rotational_sample(fld, np.array([Y0]), t, 0.0, np.radians(psi), sampling="openfast",
                                 x_m=X_APEX)[:, 0, 0] - GUST_U for psi in (90.0, 270.0)}
    assert t[np.argmax(up[270.0])] == pytest.approx(T0 - shift, abs=0.006)
    assert up[90.0].max() < 1e-6
    tf = np.arange(0.0, 12.0, 0.01)
    fr = {psi: rotational_sample(fld, np.array([Y0]), tf, 0.0, np.radians(psi))[:, 0, 0] - GUST_U
          for psi in (90.0, 270.0)}
    assert tf[np.argmax(fr[90.0])] == pytest.approx(T0, abs=0.006)
    assert fr[270.0].max() < 1e-6


def test_openfast_sampling_needs_the_field_to_cover_the_advected_times():
    fld = synthesize_field(U, TI, 20.0, seed=2, n_grid=5)
    t = np.arange(0.0, 15.0, 0.01)
    rotational_sample(fld, np.array([30.0]), t, 1.0)                    # frozen: covered
    with pytest.raises(ModelInputError, match=r"lasts 0\.\.20\.05 s, the run needs 5\.77.*\.\.20\.76.* s"):
        rotational_sample(fld, np.array([30.0]), t, 1.0, sampling="openfast", x_m=X_APEX)
    with pytest.raises(ModelInputError, match="sampling"):
        rotational_sample(fld, np.array([30.0]), t, 1.0, sampling="taylor")


def test_make_loads_threads_the_sampling(nrel):
    aero = aero_for(nrel)
    omega = 12.1 * np.pi / 30
    fld = synthesize_field(U, TI, 16.0, seed=4, n_grid=7, rotor_radius_m=aero.tip_radius_m)
    L = make_loads(nrel, U, TI, 4, duration_s=5.0, field_=fld, sampling="openfast")
    x = nrel.deck.overhang_m
    assert x == pytest.approx(X_APEX)
    np.testing.assert_array_equal(L.wind, rotational_sample(fld, aero.r_m, L.t, omega, sampling="openfast", x_m=x))
    shift = (1.02 * aero.tip_radius_m - x) / U
    assert L.meta["sampling"] == "openfast" and L.meta["time_shift_s"] == pytest.approx(shift)
    np.testing.assert_allclose(L.hub_wind, np.interp(L.t + shift, fld.t_s, fld.hub_series()), rtol=1e-12)
    F = make_loads(nrel, U, TI, 4, duration_s=5.0, field_=fld)
    np.testing.assert_array_equal(F.wind, rotational_sample(fld, aero.r_m, F.t, omega))
    assert "sampling" not in F.meta
    # a field made here for 'openfast' is long enough for the advected times
    S = make_loads(nrel, U, TI, 4, duration_s=5.0, sampling="openfast")
    assert S.meta["time_shift_s"] == pytest.approx(shift)
    with pytest.raises(ModelInputError, match="lasts"):
        make_loads(nrel, U, TI, 4, duration_s=12.0, field_=fld, sampling="openfast")
    with pytest.raises(ModelInputError, match="sampling"):
        make_loads(nrel, U, TI, 4, duration_s=5.0, sampling="mirror")
