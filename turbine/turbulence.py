"""Longitudinal turbulence: IEC 61400-1 (Ed. 3) Kaimal spectrum and exponential coherence,
synthesised on a grid over the rotor by the Veers (Sandia) method, and sampled by the rotating
blade stations (rotational sampling, paper Section 5.2), either at frozen time on our rotor or as
OpenFAST's InflowWind advects the field past its own rotor (docs/wind_sampling.md). A TurbSim .bts
full field can be used instead (read with openfast_io; turbine/bts.py writes one).

Veers' method: at each frequency f_k = k / T the cross-spectral matrix S(f) Coh(r_jl, f) is
factored by Cholesky, and the Fourier amplitudes are X_k = sqrt(2 S(f_k) df) L_k exp(i theta)
with independent uniform phases theta; an inverse real FFT gives the time series. The point
variance is then exactly the discretised integral of S, and the cost is n_f n_p^3 / 3 for the
factorisations (n_f = T / (2 dt_field) frequencies, n_p = n_y n_z grid points) plus
n_p n_f log n_f for the FFTs: linear in the duration, cubic in the grid size.
"""
from __future__ import annotations

import os
import struct
from dataclasses import dataclass

import numba as nb
import numpy as np

from .errors import DeckError, ModelInputError, check_range

__all__ = ["IEC_LAMBDA1_M", "kaimal_psd", "iec_coherence", "WindField", "synthesize_field",
           "read_bts", "rotational_sample", "station_positions", "SAMPLINGS", "GRID_MARGIN",
           "openfast_time_shift_s", "field_times"]

IEC_LAMBDA1_M = 42.0
"""IEC 61400-1 Ed. 3, 6.3: longitudinal turbulence scale parameter, 0.7 z_hub capped at 42 m
for z_hub >= 60 m (NREL 5 MW: 90 m). Integral scale L_u = 8.1 Lambda_1, coherence scale
L_c = 8.1 Lambda_1 (Annex B)."""
IEC_SHEAR_EXPONENT = 0.2
"""IEC 61400-1 normal wind profile exponent."""
SAMPLINGS = ("frozen", "openfast")
"""How rotational_sample reads the field: 'frozen' (this project's own convention) or 'openfast'
(what InflowWind gives ElastoDyn's blades from a non-periodic TurbSim field; docs/wind_sampling.md)."""
GRID_MARGIN = 1.02
"""synthesize_field's grid half-width over the rotor radius."""


def kaimal_psd(f, mean_wind_m_s: float, sigma_m_s: float, lambda1_m: float = IEC_LAMBDA1_M):
    """One-sided Kaimal spectrum of u [m^2/s^2/Hz] (IEC 61400-1 Ed. 3, Annex B, Eq. B.14)."""
    L = 8.1 * lambda1_m
    f = np.asarray(f, dtype=float)
    return 4.0 * sigma_m_s**2 * L / mean_wind_m_s / (1.0 + 6.0 * f * L / mean_wind_m_s) ** (5.0 / 3.0)


def iec_coherence(r_m, f, mean_wind_m_s: float, lambda1_m: float = IEC_LAMBDA1_M):
    """IEC exponential coherence of u at separation r [m] (Annex B, Eq. B.16)."""
    Lc = 8.1 * lambda1_m
    return np.exp(-12.0 * np.sqrt((f * r_m / mean_wind_m_s) ** 2 + (0.12 * r_m / Lc) ** 2))


@dataclass(frozen=True)
class WindField:
    """Longitudinal wind u(t, y, z) [m/s] on a regular grid (y side-to-side, z up from ground)."""
    t_s: np.ndarray       # (n_t,)
    y_m: np.ndarray       # (n_y,) rising
    z_m: np.ndarray       # (n_z,) rising
    u: np.ndarray         # (n_t, n_y, n_z)
    hub_height_m: float
    mean_wind_m_s: float
    source: str = "veers"

    @property
    def dt_s(self) -> float:
        return float(self.t_s[1] - self.t_s[0])

    def hub_series(self) -> np.ndarray:
        """u at the hub (bilinear)."""
        return _bilinear(self, np.zeros(1), np.full(1, self.hub_height_m), self.t_s)[:, 0]


def synthesize_field(mean_wind_m_s: float, turbulence_intensity: float, duration_s: float,
                     seed: int, hub_height_m: float = 90.0, rotor_radius_m: float = 63.0,
                     n_grid: int = 11, dt_s: float = 0.05, shear_exponent: float = IEC_SHEAR_EXPONENT,
                     lambda1_m: float = IEC_LAMBDA1_M, scale_to_ti: bool = True) -> WindField:
    """A Veers field on an n_grid x n_grid square just covering the rotor disc.

    scale_to_ti: scale the fluctuations so the hub-height series has exactly the target
    standard deviation (TurbSim's ScaleIEC = 1). Unscaled, a record of length T lacks the
    Kaimal variance below 1/T: for 600 s at 12 m/s it holds sum_k S(k/T)/T = 91 % of sigma^2,
    so its expected TI is about 95 % of the target.
    """
    check_range("wind", mean_wind_m_s, 0.0, None, "m/s", lo_open=True)
    check_range("ti", turbulence_intensity, 0.0, 1.0)
    check_range("duration", duration_s, 0.0, None, "s", lo_open=True)
    check_range("turbulence grid", n_grid, 2, 41)
    check_range("turbulence dt", dt_s, 0.0, 1.0, "s", lo_open=True)
    n_t = int(np.ceil(duration_s / dt_s)) + 1
    n_t += n_t % 2                       # even length for the real FFT
    half = rotor_radius_m * GRID_MARGIN
    y = np.linspace(-half, half, n_grid)
    z = hub_height_m + np.linspace(-half, half, n_grid)
    if z[0] <= 0:
        raise ModelInputError(f"rotor radius {rotor_radius_m:g} m reaches the ground at hub height {hub_height_m:g} m")
    Y, Z = np.meshgrid(y, z, indexing="ij")
    pts = np.column_stack([Y.ravel(), Z.ravel()])
    n_p = pts.shape[0]
    r = np.sqrt(((pts[:, None, :] - pts[None, :, :]) ** 2).sum(-1))
    T = n_t * dt_s
    df = 1.0 / T
    n_f = n_t // 2
    f = np.arange(1, n_f) * df           # no mean (k = 0) and no Nyquist term
    sigma = turbulence_intensity * mean_wind_m_s
    S = kaimal_psd(f, mean_wind_m_s, sigma, lambda1_m)
    rng = np.random.default_rng(seed)
    phases = np.exp(2j * np.pi * rng.random((f.size, n_p)))
    spec = np.zeros((n_p, n_f + 1), dtype=complex)
    amp = np.sqrt(2.0 * S * df)
    # above f_id the coherence of the nearest grid points is below 1e-6: points independent
    dr = float(np.min(r[r > 0]))
    c_min = -np.log(1e-6) / 12.0
    f_id = mean_wind_m_s * c_min / dr
    n_coh = int(np.searchsorted(f, f_id))
    spec[:, 1 + n_coh:n_f] = (amp[n_coh:, None] * phases[n_coh:]).T
    chunk = max(1, int(2e7 // (n_p * n_p)))   # bound the memory of the stacked factors
    for k0 in range(0, n_coh, chunk):
        k1 = min(n_coh, k0 + chunk)
        coh = iec_coherence(r[None], f[k0:k1, None, None], mean_wind_m_s, lambda1_m)
        L = np.linalg.cholesky(coh)
        X = amp[k0:k1, None] * np.einsum("kij,kj->ki", L, phases[k0:k1])
        spec[:, 1 + k0:1 + k1] = X.T
    u = np.fft.irfft(spec * (n_t / 2.0), n=n_t, axis=1)      # (n_p, n_t)
    u = u.T.reshape(n_t, n_grid, n_grid)
    if scale_to_ti and sigma > 0:
        hub = WindField(np.arange(n_t) * dt_s, y, z, u, hub_height_m, 0.0).hub_series()
        u = u * (sigma / np.std(hub))
    if shear_exponent:
        u = u + mean_wind_m_s * (Z / hub_height_m) ** shear_exponent
    else:
        u = u + mean_wind_m_s
    return WindField(np.arange(n_t) * dt_s, y, z, u, hub_height_m, mean_wind_m_s, "veers")


def read_bts(path) -> WindField:
    """A TurbSim binary full field (.bts): its u component, checked against its header's size."""
    from openfast_io.turbsim_file import TurbSimFile
    path = os.fspath(path)
    try:
        size = os.path.getsize(path)
        with open(path, "rb") as fh:
            head = fh.read(2 + 16 + 24 + 24 + 4)
            if len(head) < 70:
                raise DeckError(path, "header", f"file has {size} bytes, too short for a TurbSim header")
            _, nz, ny, ntwr, nt = struct.unpack("<h4l", head[:18])
            (nchar,) = struct.unpack("<l", head[66:70])
    except OSError as e:
        raise DeckError(path, "<file>", f"cannot be read ({e.strerror})") from None
    if min(nz, ny, nt) <= 0 or ntwr < 0 or nchar < 0:
        raise DeckError(path, "header", f"grid nz={nz}, ny={ny}, nt={nt}, nTwr={ntwr} is not valid")
    expected = 70 + nchar + nt * 2 * 3 * (ny * nz + ntwr)
    if size != expected:
        raise DeckError(path, "size", f"file has {size} bytes, its header (nz={nz}, ny={ny}, "
                                      f"nTwr={ntwr}, nt={nt}) needs {expected}")
    ts = TurbSimFile(path)
    u = np.asarray(ts["u"][0], dtype=float)       # (nt, ny, nz)
    if not np.all(np.isfinite(u)):
        raise DeckError(path, "u", "field holds NaN or Inf")
    return WindField(np.asarray(ts["t"], float), np.asarray(ts["y"], float), np.asarray(ts["z"], float),
                     u, float(ts["zRef"]), float(ts["uRef"]), "bts:" + os.path.basename(path))


def station_positions(r_m: np.ndarray, azimuth_rad: np.ndarray, hub_height_m: float, sampling: str = "frozen"):
    """(y, z) of stations at distance r from the axis for azimuths psi (0 = up), shapes (n_t, n_b, n_s):
    y = +r sin psi on our rotor (sampling 'frozen'), -r sin psi on OpenFAST's ('openfast')."""
    s, c = np.sin(azimuth_rad)[..., None], np.cos(azimuth_rad)[..., None]
    if sampling == "openfast":
        s = -s
    elif sampling != "frozen":
        raise ModelInputError(f"sampling = {sampling!r} is not one of {', '.join(SAMPLINGS)}")
    return r_m * s, hub_height_m + r_m * c


def _bilinear(field: WindField, y, z, t):
    """u at points (y, z) (shape (n_t, ...)) at times t (n_t,): linear in t, bilinear in y, z."""
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    if y.ndim == 1:
        y = np.broadcast_to(y, (t.size, y.size))
        z = np.broadcast_to(z, (t.size, z.size))
    if (np.min(y) < field.y_m[0] - 1e-9 or np.max(y) > field.y_m[-1] + 1e-9
            or np.min(z) < field.z_m[0] - 1e-9 or np.max(z) > field.z_m[-1] + 1e-9):
        raise ModelInputError("wind field grid does not cover the rotor "
                              f"(y {field.y_m[0]:g}..{field.y_m[-1]:g} m, z {field.z_m[0]:g}..{field.z_m[-1]:g} m)")
    if t[-1] > field.t_s[-1] + 1e-9:
        raise ModelInputError(f"wind field lasts {field.t_s[-1]:g} s, the run needs {t[-1]:g} s")
    fy = np.interp(y, field.y_m, np.arange(field.y_m.size))
    fz = np.interp(z, field.z_m, np.arange(field.z_m.size))
    ft = np.interp(t, field.t_s, np.arange(field.t_s.size))
    iy = np.minimum(fy.astype(int), field.y_m.size - 2)
    iz = np.minimum(fz.astype(int), field.z_m.size - 2)
    it = np.minimum(ft.astype(int), field.t_s.size - 2)
    wy, wz = fy - iy, fz - iz
    wt = (ft - it).reshape((-1,) + (1,) * (y.ndim - 1))
    itb = it.reshape((-1,) + (1,) * (y.ndim - 1))
    out = 0.0
    for dt_, wt_ in ((0, 1 - wt), (1, wt)):
        acc = ((1 - wy) * (1 - wz) * _take(field.u, itb + dt_, iy, iz)
               + wy * (1 - wz) * _take(field.u, itb + dt_, iy + 1, iz)
               + (1 - wy) * wz * _take(field.u, itb + dt_, iy, iz + 1)
               + wy * wz * _take(field.u, itb + dt_, iy + 1, iz + 1))
        out = out + wt_ * acc
    return out


def _take(u, it, iy, iz):
    return u[it, iy, iz]


def openfast_time_shift_s(half_width_m: float, x_m, mean_wind_m_s: float):
    """InflowWind's Taylor shift [s] for a non-periodic TurbSim field: a point at downwind
    position x [m] reads the field's slice at T = t + (W/2 - x) / U, with W/2 [m] half the grid's
    y-width (at t = 0 the slice T = 0 is half a width downwind of the tower) and U [m/s] the
    file's mean wind (its header's uRef)."""
    return (half_width_m - np.asarray(x_m, dtype=float)) / mean_wind_m_s


@nb.njit(cache=True)
def _sample_rotating(u, y0, dy, z0, dz, t0, dtf, r, t, omega, psi0, n_blades, hub, t_shift, y_sign, out):
    n_t, n_b, n_s = out.shape
    nt_f, ny, nz = u.shape
    for k in range(n_t):
        for b in range(n_b):
            psi = omega * t[k] + psi0 + 2.0 * np.pi * b / n_blades
            sp, cp = y_sign * np.sin(psi), np.cos(psi)
            for s_ in range(n_s):
                # t_shift = 0, y_sign = 1 (frozen) leave every operation exact: the numbers of the
                # frozen sampling are those of the kernel without them
                ft = (t[k] + t_shift[s_] - t0) / dtf
                it = min(int(ft), nt_f - 2)
                wt = ft - it
                fy = (r[s_] * sp - y0) / dy
                fz = (hub + r[s_] * cp - z0) / dz
                iy = min(int(fy), ny - 2)
                iz = min(int(fz), nz - 2)
                wy = fy - iy
                wz = fz - iz
                acc = 0.0
                for d, w in ((0, 1.0 - wt), (1, wt)):
                    acc += w * ((1 - wy) * (1 - wz) * u[it + d, iy, iz] + wy * (1 - wz) * u[it + d, iy + 1, iz]
                                + (1 - wy) * wz * u[it + d, iy, iz + 1] + wy * wz * u[it + d, iy + 1, iz + 1])
                out[k, b, s_] = acc


def _check_sampling(field: WindField, sampling: str) -> None:
    if sampling not in SAMPLINGS:
        raise ModelInputError(f"sampling = {sampling!r} is not one of {', '.join(SAMPLINGS)}")
    if sampling == "openfast":
        width = field.y_m[-1] - field.y_m[0]
        if abs(field.y_m[0] + field.y_m[-1]) > 1e-6 * width:
            raise ModelInputError(f"sampling = 'openfast' needs a wind field centred in y (OpenFAST's is); "
                                  f"this one spans {field.y_m[0]:g}..{field.y_m[-1]:g} m")
        if not field.mean_wind_m_s > 0:
            raise ModelInputError(f"sampling = 'openfast' needs the field's mean wind > 0 (the Taylor "
                                  f"advection speed), not {field.mean_wind_m_s:g} m/s")


def field_times(field: WindField, t: np.ndarray, sampling: str = "frozen", x_m=0.0) -> np.ndarray:
    """The field times [s] a station at downwind position x [m] reads at times t [s]: t itself
    (frozen), t + (W/2 - x) / U (openfast); shape (n_t,) + shape of x for openfast."""
    _check_sampling(field, sampling)
    t = np.asarray(t, dtype=float)
    if sampling == "frozen":
        return t
    shift = openfast_time_shift_s(0.5 * (field.y_m[-1] - field.y_m[0]), x_m, field.mean_wind_m_s)
    return t.reshape(t.shape + (1,) * np.ndim(shift)) + shift


def rotational_sample(field: WindField, r_m: np.ndarray, t: np.ndarray, omega_rad_s: float,
                      azimuth0_rad: float = 0.0, n_blades: int = 3, sampling: str = "frozen",
                      x_m=0.0) -> np.ndarray:
    """Wind seen by each blade station as the rotor turns: (n_t, n_blades, n_station) [m/s].

    Blade i at azimuth psi_i = Omega t + psi0 + 2 pi i / n_blades (0 = up); linear in time,
    bilinear in space.
    - sampling='frozen': blade i at y = +r sin psi_i (our rotor, turning from +Z toward +Y),
      the field read at T = t (frozen time, no advection); x_m unused.
    - sampling='openfast': what OpenFAST's blade i sees, carried by our blade i. OpenFAST's rotor
      turns the other way (from +Z toward -Y), so its blade i at the same azimuth psi_i sits at
      y = -r sin psi_i; and InflowWind advects a non-periodic TurbSim field past the rotor, so a
      station at downwind position x_m [m] (scalar or per station) reads T = t + (W/2 - x) / U.
      Same index, same azimuth: our rotor is OpenFAST's mirrored in y, so a blade's azimuth (and
      with it gravity's g sin psi_i on it, and the order in which the blades pass a point) is the
      same in both models, and our blade i carries what OpenFAST's blade i carries; only lateral
      quantities (Y, side-to-side) change sign between the two models.
    """
    r_m = np.asarray(r_m, dtype=float)
    t = np.asarray(t, dtype=float)
    _check_sampling(field, sampling)
    rmax = float(np.max(r_m))
    if (rmax > -field.y_m[0] + 1e-6 or rmax > field.y_m[-1] + 1e-6 or field.hub_height_m - rmax < field.z_m[0] - 1e-6
            or field.hub_height_m + rmax > field.z_m[-1] + 1e-6):
        raise ModelInputError("wind field grid does not cover the rotor "
                              f"(y {field.y_m[0]:g}..{field.y_m[-1]:g} m, z {field.z_m[0]:g}..{field.z_m[-1]:g} m, "
                              f"rotor radius {rmax:g} m at hub height {field.hub_height_m:g} m)")
    if sampling == "frozen":
        if t[-1] > field.t_s[-1] + 1e-9:
            raise ModelInputError(f"wind field lasts {field.t_s[-1]:g} s, the run needs {t[-1]:g} s")
        t_shift = np.zeros(r_m.size)
    else:
        t_shift = np.ascontiguousarray(np.broadcast_to(field_times(field, np.zeros(1), sampling, x_m).ravel(),
                                                       r_m.shape), dtype=float)
        _check_shifted_times(field, t, t_shift, x_m)
    if not (np.allclose(np.diff(field.y_m), field.y_m[1] - field.y_m[0])
            and np.allclose(np.diff(field.z_m), field.z_m[1] - field.z_m[0])):
        raise ModelInputError("wind field grid must be uniform")
    out = np.empty((t.size, n_blades, r_m.size))
    _sample_rotating(np.ascontiguousarray(field.u, dtype=np.float64), field.y_m[0], field.y_m[1] - field.y_m[0],
                     field.z_m[0], field.z_m[1] - field.z_m[0], field.t_s[0], field.dt_s, r_m,
                     t, omega_rad_s, azimuth0_rad, n_blades, field.hub_height_m, t_shift,
                     -1.0 if sampling == "openfast" else 1.0, out)
    return out


def _check_shifted_times(field: WindField, t: np.ndarray, t_shift: np.ndarray, x_m) -> None:
    lo, hi = float(t[0] + t_shift.min()), float(t[-1] + t_shift.max())
    if lo < field.t_s[0] - 1e-9 or hi > field.t_s[-1] + 1e-9:
        x = np.asarray(x_m, dtype=float)
        raise ModelInputError(
            f"wind field lasts {field.t_s[0]:g}..{field.t_s[-1]:g} s, the run needs {lo:g}..{hi:g} s: "
            f"its {t[0]:g}..{t[-1]:g} s advected as OpenFAST does, T = t + (W/2 - x) / U with "
            f"W/2 = {0.5 * (field.y_m[-1] - field.y_m[0]):g} m, x = {x.min():g} m, U = {field.mean_wind_m_s:g} m/s "
            f"(+{t_shift.max():g} s)")
