"""TurbSim binary full-field files (.bts): writing a WindField so that OpenFAST's InflowWind, and
this project through turbine.turbulence.read_bts, read back the same wind.

The layout (TurbSim's, as InflowWind reads it): a 70-byte little-endian header

    int16 ID (7: non-periodic)  int32 nz, ny, nTwr, nt
    float32 dz, dy, dt, uRef (mean wind), zRef (hub height), z of the lowest grid row
    float32 slope, offset of u, of v, of w     int32 length of the description

the ASCII description, then for every time step int16 (component, y, z), component fastest.
A velocity is stored as n = round(slope V + offset) and read as (n - offset) / slope, with
slope = 65535 / (V_max - V_min) and offset = -32768 - slope V_min per component: the whole
int16 range spans the component's range over the field, the step is (V_max - V_min) / 65535
(about 0.3 mm/s for u between 5 and 25 m/s), and rounding keeps every stored value within half a
step. y is not stored: the readers centre the grid on the hub (y = -W/2 .. W/2).
"""
from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np

from .errors import ModelInputError
from .turbulence import WindField, read_bts

__all__ = ["write_bts", "read_bts", "quantize"]

_INT_MIN, _INT_RANGE = -32768, 65535
_NON_PERIODIC = 7


def quantize(v: np.ndarray) -> tuple[np.ndarray, np.float32, np.float32]:
    """(int16 values, slope, offset) of one velocity component, as TurbSim stores it; a constant
    component is stored exactly (slope 1, offset -value, every n = 0)."""
    v = np.asarray(v, dtype=float)
    lo, hi = float(v.min()), float(v.max())
    if hi == lo:
        return np.zeros(v.shape, np.int16), np.float32(1.0), np.float32(-lo)
    slope = np.float32(_INT_RANGE / (hi - lo))
    offset = np.float32(_INT_MIN - float(slope) * lo)
    # round with the float32 slope and offset the readers use: the decoded value is then within
    # half a step (1 / (2 slope)) of v
    n = np.rint(v * float(slope) + float(offset))
    if n.min() < _INT_MIN or n.max() > _INT_MIN + _INT_RANGE:
        raise ModelInputError(f"a velocity range of {hi - lo:g} m/s about {lo:g} m/s is too narrow for "
                              "TurbSim's int16 storage (its float32 offset cannot place it)")
    return n.astype(np.int16), slope, offset


def _grid_step(a: np.ndarray, name: str) -> float:
    d = np.diff(a)
    if a.size < 2 or not np.allclose(d, d[0], rtol=1e-9, atol=0.0) or d[0] <= 0:
        raise ModelInputError(f"a .bts file needs a uniform rising {name} grid")
    return float(d[0])


def write_bts(field: WindField, path) -> Path:
    """Write field as a non-periodic TurbSim .bts file: u from the field, v and w zero, no tower
    points, zRef = the hub height, uRef = the field's mean wind (InflowWind's advection speed).
    The file appears whole or not at all (written under a temporary name, then renamed)."""
    path = Path(path)
    u = np.asarray(field.u, dtype=float)
    nt, ny, nz = u.shape
    if nt < 2 or (ny, nz) != (field.y_m.size, field.z_m.size) or nt != field.t_s.size:
        raise ModelInputError(f"wind field shape {u.shape} does not match its grid "
                              f"({field.t_s.size} times, {field.y_m.size} y, {field.z_m.size} z)")
    if not np.all(np.isfinite(u)):
        raise ModelInputError("wind field holds NaN or Inf")
    dt, dy, dz = _grid_step(field.t_s, "time"), _grid_step(field.y_m, "y"), _grid_step(field.z_m, "z")
    width = field.y_m[-1] - field.y_m[0]
    if abs(field.y_m[0] + field.y_m[-1]) > 1e-6 * width:
        raise ModelInputError(f"a .bts grid is centred in y; this field spans {field.y_m[0]:g}..{field.y_m[-1]:g} m")
    if not field.mean_wind_m_s > 0:
        raise ModelInputError(f"a .bts field needs a mean wind > 0 (InflowWind advects it at that speed), "
                              f"not {field.mean_wind_m_s:g} m/s")
    if abs(field.t_s[0]) > 1e-9:
        raise ModelInputError(f"a .bts field starts at t = 0; this one at {field.t_s[0]:g} s")
    nu, su, ou = quantize(u)
    info = f"ccatmd WindField ({field.source}), u only".encode("ascii", "replace")
    head = (struct.pack("<h4l", _NON_PERIODIC, nz, ny, 0, nt)
            + struct.pack("<6f", dz, dy, dt, field.mean_wind_m_s, field.hub_height_m, field.z_m[0])
            + struct.pack("<6f", su, ou, 1.0, 0.0, 1.0, 0.0)
            + struct.pack("<l", len(info)) + info)
    # per time step (z, y, component) in C order is the file's component-fastest order
    body = np.zeros((nt, nz, ny, 3), dtype="<i2")
    body[..., 0] = nu.transpose(0, 2, 1)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            fh.write(head)
            fh.write(body.tobytes())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path
