"""OpenFAST's output file (text .out or binary .outb) read back into the common result type.

Sign mapping (turbine/frames.py; docs/openfast.md):
- tip in-plane q_i,in = -IPDefl_i: OpenFAST's in-plane deflection is positive toward the
  trailing edge, ours toward the leading edge (the direction of rotation);
- tip out-of-plane q_i,out = OoPDefl_i (downwind in both);
- nacelle fore-aft qn_out = TTDspFA (downwind in both);
- side-to-side: OpenFAST's rotor turns clockwise seen from upwind, ours is its mirror image
  (turning the other way, y mirrored), so qn_in = -TTDspSS and the nacelle stroke dn_in =
  -NStC1_YQ; a blade StC's Y points to the trailing edge, so d_i = -BStC1_Bi_YQ.
OpenFAST's time is shifted by the pre-roll: its t = TStart is the case's t = 0.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from turbine.constants import RPM_TO_RAD_S
from turbine.errors import DeckError
from turbine.result import ACTUATOR_NAMES, DOF_NAMES, UNCONTROLLED_DOF_NAMES, SimulationResult

from .channels import ELASTODYN_CHANNELS, SERVODYN_CHANNELS

__all__ = ["read_channels", "result_from_outputs"]

# our DOF <- (OpenFAST channel, sign)
_DOF_CHANNELS = {
    "q1_in": ("IPDefl1", -1.0), "q2_in": ("IPDefl2", -1.0), "q3_in": ("IPDefl3", -1.0),
    "q1_out": ("OoPDefl1", 1.0), "q2_out": ("OoPDefl2", 1.0), "q3_out": ("OoPDefl3", 1.0),
    "qn_in": ("TTDspSS", -1.0), "qn_out": ("TTDspFA", 1.0),
    "d1": ("BStC1_B1_YQ", -1.0), "d2": ("BStC1_B2_YQ", -1.0), "d3": ("BStC1_B3_YQ", -1.0),
    "dn_in": ("NStC1_YQ", -1.0),
}


def read_channels(path) -> dict[str, np.ndarray]:
    """Every channel of an OpenFAST output file by name (openfast_io's reader), float64."""
    from openfast_io.FAST_output_reader import FASTOutputFile
    path = Path(path)
    if not path.is_file():
        raise DeckError(path, "<file>", "does not exist")
    if path.suffix not in (".out", ".outb"):
        raise DeckError(path, "<file>", "is not an OpenFAST output file (.out or .outb)")
    try:
        f = FASTOutputFile(os.fspath(path))
    except Exception as e:      # the reader raises whatever its parsing meets
        raise DeckError(path, "<file>", f"cannot be read as an OpenFAST output ({type(e).__name__}: {e})") from None
    names = list(f.info["attribute_names"])
    data = np.asarray(f.data, dtype=float)
    if data.ndim != 2 or data.shape[1] != len(names) or data.shape[0] < 2:
        raise DeckError(path, "<file>", f"holds {data.shape} values for {len(names)} channels")
    if not np.all(np.isfinite(data)):
        raise DeckError(path, "<file>", "holds NaN or Inf")
    return {n: data[:, k] for k, n in enumerate(names)}


def _with_beamdyn_tips(channels: dict) -> dict:
    """BeamDyn blades: the tip deflection in the blade root frame (X_r toward the suction side,
    downwind; Y_r toward the trailing edge; at pitch 0 the in- and out-of-plane directions)
    under ElastoDyn's names, so one mapping reads both."""
    if "B1TipTDxr" not in channels:
        return channels
    out = dict(channels)
    for i in (1, 2, 3):
        out[f"OoPDefl{i}"] = channels[f"B{i}TipTDxr"]
        out[f"IPDefl{i}"] = channels[f"B{i}TipTDyr"]
    out["_blade"] = "beamdyn"
    return out


def result_from_outputs(channels: dict, has_dampers: bool, preroll_s: float, params: dict | None = None,
                        meta: dict | None = None, source: str = "") -> SimulationResult:
    """The common result of an OpenFAST run from its channels (read_channels)."""
    channels = _with_beamdyn_tips(channels)
    need = ("Time",) + ELASTODYN_CHANNELS[:3] + tuple(_DOF_CHANNELS[n][0] for n in UNCONTROLLED_DOF_NAMES) + (
        SERVODYN_CHANNELS if has_dampers else ())
    missing = [c for c in need if c not in channels]
    if missing:
        raise DeckError(source or "<outputs>", missing[0],
                        f"channel missing (needs {', '.join(missing[:6])}{' ...' if len(missing) > 6 else ''})")
    t = channels["Time"] - preroll_s
    keep = t >= -1e-9
    t = t[keep]
    names = DOF_NAMES if has_dampers else UNCONTROLLED_DOF_NAMES
    q = np.array([_DOF_CHANNELS[n][1] * channels[_DOF_CHANNELS[n][0]][keep] for n in names])
    qd = np.gradient(q, t, axis=1) if t.size > 2 else np.zeros_like(q)
    for n in ("d1", "d2", "d3", "dn_in"):
        if has_dampers:
            ch, sign = _DOF_CHANNELS[n]
            qd[names.index(n)] = sign * channels[ch + "D"][keep]
    n_u = len(ACTUATOR_NAMES) if has_dampers else 0
    m = dict(meta or {})
    m["azimuth_rad"] = np.radians(channels["Azimuth"][keep])
    m["rotor_speed_rpm"] = float(np.mean(channels["RotSpeed"][keep]))
    m["source"] = source
    m["blade"] = channels.get("_blade", "elastodyn")
    return SimulationResult(model="openfast", t=t, q=q, qd=qd, dof_names=names,
                            u=np.zeros((n_u, t.size)), actuator_names=ACTUATOR_NAMES if has_dampers else (),
                            cable_force=np.zeros((3, t.size)), cable_tension=np.zeros((3, t.size)),
                            params=dict(params or {}), meta=m)


def azimuth_matches(result: SimulationResult, rpm: float, azimuth0_rad: float, tol_rad: float = math.radians(1.0)) -> bool:
    """Whether the run's blade-1 azimuth is the case's (Omega t + psi0) to within tol."""
    psi = np.asarray(result.meta["azimuth_rad"])
    want = rpm * RPM_TO_RAD_S * result.t + azimuth0_rad
    err = (psi - want + math.pi) % (2 * math.pi) - math.pi
    return bool(np.max(np.abs(err)) <= tol_rad)
