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

from .sections import BladeSections
from .deck import _Deck, _resolve, find_decks
from .errors import DeckError
from .frames import twisted_stiffness

__all__ = ["BeamDynBlade", "read_beamdyn", "find_beamdyn_main", "BEAMDYN_TO_SECTION_FRAME",
           "beamdyn_to_section_frame", "diagonal_section", "principal_sections", "beamdyn_blade_sections"]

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


# --- the deck's section frame in this rotor's, and the nearest diagonal section -------------
BEAMDYN_TO_SECTION_FRAME = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [-1.0, 0.0, 0.0]])
"""x = z_l, y = -y_l, z = -x_l: this rotor turns the other way from OpenFAST's, so its blade is the
deck's mirror image (multibody_model/sections.py)."""
_T = np.block([[BEAMDYN_TO_SECTION_FRAME, np.zeros((3, 3))],      # strains turn with R,
               [np.zeros((3, 3)), -BEAMDYN_TO_SECTION_FRAME]])     # curvatures with det(R) R


def beamdyn_to_section_frame(K_bd: np.ndarray) -> np.ndarray:
    """A BeamDyn 6 x 6 sectional matrix (or a stack (..., 6, 6)) in the section frame of
    turbine/frames.py, order [axial, shear along the chord, shear normal to it, torsion, bending
    about the chord axis (flapwise), about the normal (edgewise)]."""
    return _T @ np.asarray(K_bd) @ _T.T


def diagonal_section(Ke: np.ndarray) -> tuple[np.ndarray, float, dict]:
    """Exudyn 1.13's geometrically exact beam takes a diagonal section stiffness only (measured:
    any off-diagonal entry is refused). A coupled section (this model's frame, order of Exudyn)
    is brought to the nearest diagonal one that keeps what the bending modes see (the multibody's
    beam and the reduced model's sections both use it):
    1. the axial strain condensed out of the bending and torsion terms (no net axial force in
       bending: the stiffness about the tension centre, K - k k^T / EA);
    2. the bending block turned to its principal axes (the angle is added to the node's twist);
    3. what remains off the diagonal (shear with torsion or bending: the shear-centre offsets)
       dropped.
    Returns (diagonal (6,), principal angle [rad] about local x, {what: largest relative size})."""
    K = np.array(Ke, dtype=float)
    K = 0.5 * (K + K.T)
    size = lambda i, j: abs(K[i, j]) / np.sqrt(K[i, i] * K[j, j])
    info = {"axial-bending/torsion": max(size(0, j) for j in (3, 4, 5)),
            "bending-bending": size(4, 5),
            "shear couplings": max(size(i, j) for i in (1, 2) for j in range(6) if j != i)}
    ea = K[0, 0]
    S = K[3:, 3:] - np.outer(K[3:, 0], K[0, 3:]) / ea       # torsion, bending y, bending z
    # principal axes of the bending block [[EIy, Kyz], [Kyz, EIz]] (rotation about x by theta)
    # the rotation nearest zero (|theta| <= 45 deg), so flap stays flap where EIy ~ EIz
    theta = 0.5 * np.arctan(2 * S[1, 2] / (S[1, 1] - S[2, 2])) if S[1, 1] != S[2, 2] else 0.0
    c, s_ = np.cos(theta), np.sin(theta)
    Rb = np.array([[c, s_], [-s_, c]])
    B = Rb @ S[1:, 1:] @ Rb.T
    d = np.array([ea, K[1, 1], K[2, 2], S[0, 0], B[0, 0], B[1, 1]])
    return d, float(theta), info


def principal_sections(bd: BeamDynBlade) -> tuple[np.ndarray, np.ndarray, dict]:
    """diagonal_section at every station: (diagonal (n, 6), principal angle (n,) [rad], the
    largest relative size of each coupling dropped or condensed)."""
    Ke = beamdyn_to_section_frame(bd.stiffness)
    diag, theta, worst = np.zeros((bd.eta.size, 6)), np.zeros(bd.eta.size), {}
    for k in range(bd.eta.size):
        diag[k], theta[k], info = diagonal_section(Ke[k])
        for what, v in info.items():
            worst[what] = max(worst.get(what, 0.0), v)
    return diag, theta, worst


def beamdyn_blade_sections(bd: BeamDynBlade, length_m: float, hub_radius_m: float,
                           n_grid: int = 20001) -> BladeSections:
    """The reduced model's sections from the BeamDyn blade, so both models carry the same blade:
    mass m per length, the principal flap and edge stiffnesses of diagonal_section (about the
    tension centre), the twist plus the principal-axis angle; stations at eta x length_m, as the
    multibody's; linear between stations."""
    xs = bd.eta * length_m
    diag, theta, _ = principal_sections(bd)
    x = np.linspace(0.0, length_m, n_grid)
    mu = np.interp(x, xs, bd.mass[:, 0, 0])
    ef, ee = np.interp(x, xs, diag[:, 4]), np.interp(x, xs, diag[:, 5])
    beta = bd.twist_at(x / length_m) + np.interp(x, xs, theta)
    ei_in, ei_out, ei_io = twisted_stiffness(ee, ef, beta)
    # the shear stiffnesses along the chord and normal to it (diagonal_section's order)
    ga_e, ga_f = np.interp(x, xs, diag[:, 1]), np.interp(x, xs, diag[:, 2])
    return BladeSections(x, mu, ei_in, ei_out, ei_io, beta, hub_radius_m, source="beamdyn", ga_edge=ga_e, ga_flap=ga_f)
