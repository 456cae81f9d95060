"""Turbulence: IEC statistics of the synthesized field, rotational sampling, .bts files."""
import numpy as np
import pytest

from turbine import DeckError, ModelInputError
from turbine.turbulence import (iec_coherence, kaimal_psd, read_bts, rotational_sample,
                                synthesize_field)

U, TI, T = 12.0, 0.10, 600.0


def test_ti_at_hub_and_over_the_grid():
    # the field is scaled to the target at the hub (TurbSim's ScaleIEC = 1)
    f = synthesize_field(U, TI, T, seed=11)
    assert f.hub_series().std() / U == pytest.approx(TI, rel=1e-9)
    # the other points keep their own sampling scatter; on average over seeds the grid's TI is
    # the target (8 seeds: the scatter of the mean is about 2 %)
    means = []
    for s in range(8):
        g = synthesize_field(U, TI, T, seed=200 + s)
        means.append((g.u - g.u.mean(axis=0)).std(axis=0).mean() / U)
    assert np.mean(means) == pytest.approx(TI, rel=0.05)


def test_unscaled_variance_is_the_discretised_kaimal_integral():
    # the first grid point's Fourier amplitudes are deterministic (Cholesky row 1), so its
    # variance is exactly sum_k S(f_k) df over f_k = k / T, k >= 1: the record lacks the
    # variance below 1/T (about 9 % of sigma^2 here)
    fld = synthesize_field(U, TI, T, seed=4, n_grid=5, scale_to_ti=False)
    n = fld.u.shape[0]
    df = 1.0 / (n * fld.dt_s)
    f = np.arange(1, n // 2) * df
    expected = np.sum(kaimal_psd(f, U, TI * U)) * df
    assert fld.u[:, 0, 0].var() == pytest.approx(expected, rel=1e-10)
    assert 0.85 < expected / (TI * U) ** 2 < 0.95


def test_point_spectrum_matches_kaimal_in_octave_bands():
    # unscaled fields (the spectrum itself), averaged over 24 seeds at the hub point
    n = int(np.ceil(T / 0.05)) + 1
    n += n % 2
    psd = 0
    for s in range(24):
        fld = synthesize_field(U, TI, T, seed=100 + s, n_grid=5, scale_to_ti=False)
        x = fld.hub_series()
        X = np.fft.rfft(x - x.mean())
        psd = psd + 2 * np.abs(X) ** 2 * fld.dt_s / x.size / 24
    f = np.fft.rfftfreq(x.size, fld.dt_s)
    S = kaimal_psd(f, U, TI * U)
    lo = 0.01
    while lo < 1.0:
        band = (f >= lo) & (f < 2 * lo)
        ratio = psd[band].mean() / S[band].mean()
        assert ratio == pytest.approx(1.0, abs=0.15), (lo, ratio)
        lo *= 2


@pytest.mark.parametrize("cells", [1, 2, 3])
def test_coherence_between_grid_points_matches_iec(cells):
    # co-coherence estimated over seeds in frequency bands, points cells x 12.85 m apart
    n_seeds = 12
    fields = [synthesize_field(U, TI, T, seed=300 + s, n_grid=11, scale_to_ti=False) for s in range(n_seeds)]
    f0 = fields[0]
    dy = f0.y_m[1] - f0.y_m[0]
    r = cells * dy
    assert 10 <= r <= 40
    freq = np.fft.rfftfreq(f0.u.shape[0], f0.dt_s)
    j = 5
    for lo, hi in ((0.01, 0.03), (0.03, 0.06), (0.06, 0.12)):
        band = (freq >= lo) & (freq < hi)
        sxy = sxx = syy = 0.0
        for fld in fields:
            a = np.fft.rfft(fld.u[:, j, 5])[band]
            b = np.fft.rfft(fld.u[:, j + cells, 5])[band]
            sxy += np.sum(a * np.conj(b)).real
            sxx += np.sum(np.abs(a) ** 2)
            syy += np.sum(np.abs(b) ** 2)
        est = sxy / np.sqrt(sxx * syy)
        model = np.mean(iec_coherence(r, freq[band], U))
        assert est == pytest.approx(model, abs=0.05), (lo, est, model)


def test_same_seed_same_field_and_different_seed_different():
    a = synthesize_field(U, TI, 60.0, seed=5, n_grid=7)
    b = synthesize_field(U, TI, 60.0, seed=5, n_grid=7)
    c = synthesize_field(U, TI, 60.0, seed=6, n_grid=7)
    np.testing.assert_array_equal(a.u, b.u)
    assert not np.array_equal(a.u, c.u)


def test_rotational_sampling_shows_1p_2p_3p():
    # no shear: the peaks come from the turbulence's spatial structure seen by the turning blade
    omega = 12.1 * np.pi / 30
    fld = synthesize_field(U, TI, T, seed=21, shear_exponent=0.0)
    t = np.arange(60001) * 0.01
    w = rotational_sample(fld, np.array([55.0]), t, omega)[:, 0, 0]
    X = np.abs(np.fft.rfft(w - w.mean())) ** 2
    f = np.fft.rfftfreq(w.size, 0.01)
    fp = omega / (2 * np.pi)
    for n in (1, 2, 3):
        peak = X[np.abs(f - n * fp) < 0.012].mean()
        ring = X[(np.abs(f - n * fp) > 0.03) & (np.abs(f - n * fp) < 0.08)].mean()
        assert peak > 3 * ring, (n, peak / ring)
    # and a fixed point does not: the hub's spectrum is smooth at 1P
    h = fld.hub_series()
    fh = np.fft.rfftfreq(h.size, fld.dt_s)
    Xh = np.abs(np.fft.rfft(h - h.mean())) ** 2
    assert Xh[np.abs(fh - fp) < 0.012].mean() < 3 * Xh[(np.abs(fh - fp) > 0.03) & (np.abs(fh - fp) < 0.08)].mean()


def test_sampling_matches_the_field_at_grid_points():
    fld = synthesize_field(U, TI, 20.0, seed=3, n_grid=7)
    # blade 1 at azimuth 0 (pointing up) at t = 0: the station at the top grid row sits on it
    r = fld.z_m[-1] - fld.hub_height_m
    w = rotational_sample(fld, np.array([r]), np.array([0.0]), 1.0)
    assert w[0, 0, 0] == pytest.approx(fld.u[0, 3, -1], rel=1e-12)


def _write_bts(path, fld):
    from openfast_io.turbsim_file import TurbSimFile
    ts = TurbSimFile()
    nt, ny, nz = fld.u.shape
    u = np.zeros((3, nt, ny, nz))
    u[0] = fld.u
    ts["u"] = u
    ts["t"] = fld.t_s
    ts["y"] = fld.y_m
    ts["z"] = fld.z_m
    ts["zRef"] = fld.hub_height_m
    ts["uRef"] = fld.mean_wind_m_s
    ts["ID"] = 7
    ts["info"] = "ccatmd test field"
    ts["uTwr"] = np.zeros((3, nt, 0))
    ts.write(str(path))


def test_bts_round_trip_and_wrong_size(tmp_path):
    fld = synthesize_field(U, TI, 30.0, seed=9, n_grid=7)
    p = tmp_path / "field.bts"
    _write_bts(p, fld)
    back = read_bts(p)
    assert back.u.shape == fld.u.shape
    np.testing.assert_allclose(back.u, fld.u, atol=2e-3 * np.ptp(fld.u))   # int16 quantisation
    assert back.hub_height_m == pytest.approx(90.0)
    bad = tmp_path / "short.bts"
    bad.write_bytes(p.read_bytes()[:-100])
    with pytest.raises(DeckError, match="size"):
        read_bts(bad)


@pytest.mark.parametrize("kw", [dict(mean_wind_m_s=0.0), dict(turbulence_intensity=-0.1),
                                dict(turbulence_intensity=1.5), dict(duration_s=0.0)])
def test_bad_turbulence_input(kw):
    args = dict(mean_wind_m_s=U, turbulence_intensity=TI, duration_s=10.0, seed=1)
    args.update(kw)
    with pytest.raises(ModelInputError):
        synthesize_field(**args)
