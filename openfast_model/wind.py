"""The turbulent field of a case as OpenFAST reads it, and the same field as our loads read it.

Our loads sample a WindField with sampling='openfast' (docs/wind_sampling.md): blade i at our
time t reads the slice T = t + (W/2 - x)/U at y = -r sin psi_i, z = hub + r cos psi_i. OpenFAST
runs a pre-roll first (its t = t_ours + pre-roll) and has its rotor apex at its own height
(TowerHt + Twr2Shft with no tilt, 89.56 m for the NREL 5 MW, against the 90 m hub of our
loads). The file written for it is therefore the field delayed by the pre-roll (the first slice
held during it) and lowered by the height difference; reading that file back and undoing the
two shifts gives our models the very numbers OpenFAST decodes."""
from __future__ import annotations

import struct
from dataclasses import replace
from pathlib import Path

import numpy as np

from turbine.bts import write_bts
from turbine.errors import ModelInputError
from turbine.turbulence import WindField, read_bts

__all__ = ["write_openfast_field", "field_as_our_loads_read_it"]


def _preroll_steps(field: WindField, preroll_s: float) -> int:
    n = int(round(preroll_s / field.dt_s))
    if abs(n * field.dt_s - preroll_s) > 1e-6:
        raise ModelInputError(f"--preroll {preroll_s:g}: must be a whole number of the wind field's step "
                              f"{field.dt_s:g} s")
    return n


def write_openfast_field(field: WindField, path, preroll_s: float, apex_height_m: float) -> Path:
    """Write `field` (t = 0 at our t = 0) as the .bts OpenFAST reads during pre-roll + run."""
    n = _preroll_steps(field, preroll_s)
    u = np.concatenate([np.repeat(field.u[:1], n, axis=0), field.u], axis=0)
    t = np.arange(u.shape[0]) * field.dt_s
    dz = field.hub_height_m - apex_height_m
    shifted = replace(field, t_s=t, u=u, z_m=field.z_m - dz, hub_height_m=apex_height_m)
    return write_bts(shifted, path)


def field_as_our_loads_read_it(path, preroll_s: float, hub_height_m: float) -> WindField:
    """The .bts written by write_openfast_field, read back, on our time and height axes."""
    f = read_bts(path)
    # the time step as InflowWind takes it: the header's single-precision value (the reader's
    # times are rounded to 1e-8 s, which would drift by 1e-4 s over 600 s)
    with open(path, "rb") as fh:
        fh.seek(18)
        dt = float(struct.unpack("<3f", fh.read(12))[2])
    n = _preroll_steps(replace(f, t_s=np.arange(f.t_s.size) * dt), preroll_s)
    dz = hub_height_m - f.hub_height_m
    return replace(f, t_s=np.arange(f.t_s.size - n) * dt, u=f.u[n:], z_m=f.z_m + dz, hub_height_m=hub_height_m)
