"""Read an OpenFAST BeamDyn blade: the main file's reference axis (key points with twist) and the
blade file's 6 x 6 sectional stiffness and mass matrices per station.

Conventions (OpenFAST docs, user/beamdyn/input_files.rst and theory.rst; BeamDyn_IO.f90): stations
at eta, the fraction of the reference axis' arc length, 0 to 1; the matrices in the section frame
(x_l toward the suction side, nominally downwind; y_l toward the trailing edge; z_l along the
axis), which already includes the key points' initial twist (degrees, the sense of ElastoDyn's
StrcTwst and AeroDyn's BlTwist: toward feather). Strain order [shear x, shear y, axial, bending
about x (edgewise), about y (flapwise), torsion]; mass matrix M11 = M22 = M33 = m, centre of mass
from M16 = -m y_cm, M26 = m x_cm, the inertias in M44 (edgewise), M55 (flapwise), M45, M66.
Damping: stiffness proportional, mu_i per strain (the damping matrix diag(mu) K).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .deck import _Deck, _resolve, find_decks
from .errors import DeckError

__all__ = ["BeamDynBlade", "read_beamdyn", "find_beamdyn_main"]

_NUM = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?$")


@dataclass(frozen=True)
class BeamDynBlade:
    path: Path                 # the BeamDyn main file
    blade_path: Path
    eta: np.ndarray            # (n,) station arc-length fractions 0..1
    stiffness: np.ndarray      # (n, 6, 6) [N, N m, N m^2] in the section frame (BeamDyn order)
    mass: np.ndarray           # (n, 6, 6) [kg/m, kg, kg m]
    mu: np.ndarray             # (6,) stiffness-proportional damping [s]
    key_points: np.ndarray     # (k, 3) kp_xr, kp_yr, kp_zr [m] in the blade frame
    key_twist_rad: np.ndarray  # (k,) initial twist, toward feather

    @property
    def length_m(self) -> float:
        """Arc length of the reference axis (piecewise linear through the key points) [m]."""
        return float(np.sum(np.linalg.norm(np.diff(self.key_points, axis=0), axis=1)))

    @property
    def straight(self) -> bool:
        """The reference axis has no pre-bend or sweep (kp_xr = kp_yr = 0 within 1 mm)."""
        return bool(np.max(np.abs(self.key_points[:, :2])) < 1e-3)

    def twist_at(self, eta) -> np.ndarray:
        s = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(self.key_points, axis=0), axis=1))))
        return np.interp(np.asarray(eta) * s[-1], s, self.key_twist_rad)


def _numbers(lines) -> list[float]:
    out = []
    for line in lines:
        for tok in line.replace("\t", " ").split():
            if _NUM.match(tok):
                out.append(float(tok.replace("d", "e").replace("D", "E")))
            else:
                break   # a label or comment after the numbers
    return out


def _read_blade(path: Path):
    d = _Deck(path)
    n = d.int("station_total", lo=2)
    damp = d.int("damp_type", lo=0)
    mu = np.zeros(6)
    i_mu = next((i for i, s in enumerate(d.lines) if s.split()[:1] == ["mu1"]), None)
    if damp == 1:
        if i_mu is None:
            raise DeckError(path, "mu1..mu6", "missing (damp_type = 1)")
        vals = _numbers(d.lines[i_mu + 2:i_mu + 3])
        if len(vals) < 6:
            raise DeckError(path, "mu1..mu6", f"found {len(vals)} of 6 values on line {i_mu + 3}")
        mu = np.array(vals[:6])
    elif damp != 0:
        raise DeckError(path, "damp_type", f"value {damp} is not supported (0: none, 1: stiffness-proportional)")
    i_dp = next((i for i, s in enumerate(d.lines) if "DISTRIBUTED PROPERTIES" in s.upper()), None)
    if i_dp is None:
        raise DeckError(path, "Distributed Properties", "section header missing")
    vals = _numbers(d.lines[i_dp + 1:])
    per = 1 + 36 + 36
    if len(vals) < n * per:
        raise DeckError(path, "station_total", f"{n} stations need {n * per} numbers, found {len(vals)}")
    a = np.array(vals[:n * per]).reshape(n, per)
    eta = a[:, 0]
    K = a[:, 1:37].reshape(n, 6, 6)
    M = a[:, 37:].reshape(n, 6, 6)
    if abs(eta[0]) > 1e-9 or abs(eta[-1] - 1.0) > 1e-9 or np.any(np.diff(eta) <= 0):
        raise DeckError(path, "eta", "station positions must rise strictly from 0 to 1")
    if not (np.all(np.isfinite(K)) and np.all(np.isfinite(M))):
        raise DeckError(path, "sectional matrices", "hold NaN or Inf")
    for k in range(n):
        if np.any(np.diag(K[k]) <= 0) or np.any(np.diag(M[k])[:3] <= 0):
            raise DeckError(path, "sectional matrices", f"station {k + 1} (eta {eta[k]:g}) has a non-positive diagonal")
        if not np.allclose(M[k, 0, 0], [M[k, 1, 1], M[k, 2, 2]], rtol=1e-6):
            raise DeckError(path, "mass matrix", f"station {k + 1}: M11, M22, M33 must all be the mass per length")
    return eta, K, M, mu


def read_beamdyn(path) -> BeamDynBlade:
    """A BeamDyn main file (it names the blade file, BldFile)."""
    d = _Deck(path)
    n_kp = d.int("kp_total", lo=3)
    if d.int("member_total", lo=1) < 1:
        raise DeckError(d.path, "member_total", "must be >= 1")
    i = next((j for j, s in enumerate(d.lines) if s.split()[:1] == ["kp_xr"]), None)
    if i is None:
        raise DeckError(d.path, "kp_xr", "key-point table header missing")
    kp = np.array(_numbers(d.lines[i + 2:i + 2 + n_kp]))
    if kp.size != 4 * n_kp:
        raise DeckError(d.path, "kp_xr", f"key-point table: {kp.size // 4} of {n_kp} rows found")
    kp = kp.reshape(n_kp, 4)
    blade = _resolve(d, "BldFile")
    eta, K, M, mu = _read_blade(blade)
    return BeamDynBlade(d.path, blade, eta, K, M, mu, kp[:, :3], np.radians(kp[:, 3]))


def find_beamdyn_main(folder: Path) -> Path | None:
    """The BeamDyn main file in a folder (one that names BldFile and has a key-point table), or
    None; more than one is an error."""
    found = find_decks(folder, lambda s: "BEAMDYN" in s[:400].upper() and re.search(r"\bkp_total\b", s)
                       and re.search(r"\bBldFile\b", s), recursive=False)
    if len(found) > 1:
        raise DeckError(folder, "BeamDyn main file", f"found {len(found)}, need at most one")
    return found[0] if found else None
