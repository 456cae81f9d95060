"""OpenFAST's own linearization of a case about its periodic steady state, in multi-blade
coordinates: frequencies and damping ratios of the rotor's modes beside ours.

OpenFAST (v5.0.0, ElastoDyn blades) runs the case's deck to LIN_SETTLE_S, then writes the state
matrix A(psi) at N_AZIMUTH azimuths over one revolution (.lin files, read with openfast_io). Each
is taken to multi-blade coordinates (Bir 2008: per blade trio q_i = z0 + zc cos psi_i + zs sin
psi_i, psi_i = psi + 2 pi (i - 1)/3, blade 1 at psi, the next a third of a turn on) with the
rotating states' derivatives carrying the transform's time derivative, x = P z:
A_mbc = P^-1 (A P - dP/dt); the azimuth average of A_mbc gives the modes (an isotropic rotor
without gravity has A_mbc constant; with gravity the average is MBC3's approximation). Modes
are named by the multi-blade coordinate that dominates their displacement part. AeroDyn is
linearized with its induction frozen at the operating point (our two-way loads' assumption), or
with the quasi-steady BEM responding, or left out (the structure, gravity and rotation alone)."""
from __future__ import annotations

import math
import re
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from turbine.errors import ModelInputError, SolverError
from turbine.multiblade import mbc_state_matrix as _mbc
from turbine.multiblade import state_transform
from turbine.constants import RPM_TO_RAD_S

__all__ = ["LIN_SETTLE_S", "N_AZIMUTH", "linearization_times", "run_linearization", "read_linearizations",
           "mbc_state_matrix", "state_transform_of", "rotor_modes", "linearized_modes", "named_modes"]

LIN_SETTLE_S = 60.0
"""[s] simulated before the first linearization: the edge mode (2 % damped at 1.1 Hz) decays by
e^-8 and the flap mode far more; the tower's swing (0.3 Hz, about 1 %) is left at e^-1, which
moves the operating point only (the state matrix depends on the deflections to second order)."""

N_AZIMUTH = 36
"""Linearizations a revolution (every 10 deg, as OpenFAST's own examples and MBC3 use)."""

_BLADE = re.compile(r"\bblade (\d)\b", re.IGNORECASE)
_DERIVATIVE = "First time derivative of "


def linearization_times(rpm: float, settle_s: float = LIN_SETTLE_S, n: int = N_AZIMUTH) -> tuple:
    """[s] n times a revolution apart by 1/n, from settle_s on."""
    if not rpm > 0:
        raise ModelInputError(f"--rpm {rpm:g}: OpenFAST's linearization over a revolution needs a turning rotor")
    period = 60.0 / rpm
    return tuple(settle_s + k * period / n for k in range(n))


def run_linearization(case, deck_options, executable, lin_aero: str = "frozen", folder=None,
                      settle_s: float = LIN_SETTLE_S, n: int = N_AZIMUTH) -> list[dict]:
    """Write the case's decks with linearization at linearization_times, run OpenFAST, and read
    the .lin files back (read_linearizations). folder: kept there; None: a temporary one."""
    from .decks import write_decks
    from .runner import run_openfast
    if deck_options.blade != "elastodyn":
        raise ModelInputError("the OpenFAST linearization runs with ElastoDyn blades (--blade elastodyn)")
    opt = replace(deck_options, preroll_s=0.0, lin_times_s=linearization_times(case.rpm, settle_s, n),
                  lin_aero=lin_aero)
    with tempfile.TemporaryDirectory(prefix="ccatmd-oflin-") as tmp:
        where = Path(folder) if folder else Path(tmp)
        fst = write_decks(case, where, opt)
        run_openfast(fst, executable, progress=False)
        return read_linearizations(where, fst.stem)


def read_linearizations(folder, root: str) -> list[dict]:
    """The .lin files <root>.<k>.lin in folder, in k order: each {A, azimuth_rad, rotor_speed_rad_s,
    descriptions, rotating, derivative_order} (openfast_io's reader)."""
    from openfast_io.FAST_linearization_reader import FASTLinearizationFile
    paths = sorted(Path(folder).glob(f"{root}.*.lin"), key=lambda p: int(p.suffixes[-2][1:]))
    if not paths:
        raise SolverError(f"OpenFAST wrote no linearization files {root}.*.lin in {folder}")
    out = []
    for p in paths:
        f = FASTLinearizationFile(str(p))
        info = f["x_info"]
        out.append(dict(A=np.asarray(f["A"], dtype=float), azimuth_rad=float(f["Azimuth"]),
                        rotor_speed_rad_s=float(f["RotSpeed"]), descriptions=list(info["Description"]),
                        rotating=[r == "T" for r in info["RotatingFrame"]],
                        derivative_order=list(info["DerivativeOrder"])))
    return out


def _base(description: str) -> str:
    """A state's description without its module tag, the derivative words, the DOF index and the
    unit ('ED First time derivative of 1st flapwise ... of blade 1 (internal ...), m/s' ->
    '1st flapwise ... of blade 1')."""
    d = description.replace(_DERIVATIVE, "")
    d = re.sub(r"^[A-Za-z]{2,5}\s+", "", d.strip()) if not d.startswith(("1st", "2nd")) else d
    return d.split(" (internal")[0].split(",")[0].replace(" DOF", "").strip()


def _trios(descriptions, rotating) -> tuple[list, dict]:
    """(displacement trios, {velocity trio: its displacement trio}): the rotating states of
    blades 1, 2, 3 that differ only in the blade number, as state indices."""
    groups = {}
    for k, (d, rot) in enumerate(zip(descriptions, rotating)):
        m = _BLADE.search(_base(d))
        if rot and m:
            key = (_DERIVATIVE in d, _BLADE.sub("blade #", _base(d)))
            groups.setdefault(key, {})[int(m.group(1))] = k
    trios = {key: [g[i] for i in (1, 2, 3)] for key, g in groups.items() if set(g) == {1, 2, 3}}
    displacement = [t for (deriv, _), t in trios.items() if not deriv]
    velocity = {}
    for (deriv, base), t in trios.items():
        if deriv:
            if (False, base) not in trios:
                raise SolverError(f"no displacement state for the rotating velocity states of {base!r}")
            velocity[tuple(t)] = trios[(False, base)]
    return displacement, velocity


def state_transform_of(descriptions, rotating, psi: float, omega: float):
    """(P, dP/dt) of OpenFAST's states in multi-blade coordinates (turbine/multiblade.py)."""
    displacement, velocity = _trios(descriptions, rotating)
    return state_transform(len(descriptions), displacement, velocity, psi, omega)


def mbc_state_matrix(A: np.ndarray, psi: float, omega: float, descriptions, rotating) -> np.ndarray:
    """A in multi-blade coordinates at blade 1's azimuth psi [rad] and rotor speed omega [rad/s]."""
    return _mbc(A, *state_transform_of(descriptions, rotating, psi, omega))


def _coordinate_names(descriptions, rotating) -> list[str]:
    """A short name for each displacement state in multi-blade coordinates (blade trios become
    '<dof> collective|cos|sin'), in state order."""
    displacement, _ = _trios(descriptions, rotating)
    names = {}
    for trio in displacement:
        base = _BLADE.sub("", _base(descriptions[trio[0]])).replace(" of ", " ").strip()
        for r, suffix in zip(trio, ("collective", "cos", "sin")):
            names[r] = f"{base} {suffix}"
    return [names.get(k, _base(d)) for k, d in enumerate(descriptions) if _DERIVATIVE not in d]


def rotor_modes(A_mbc: np.ndarray, descriptions, rotating) -> list[dict]:
    """Every oscillating mode of A_mbc, slowest first: natural frequency [Hz], damped frequency,
    damping ratio, the multi-blade coordinate that dominates its displacement part and that
    coordinate's share of it (by magnitude, across coordinates of different scale: the tower
    fore-aft mode, 0.34 Hz, shows under the collective flap coordinate it drives; named_modes
    leaves the tower out)."""
    keep = [k for k, d in enumerate(descriptions) if _DERIVATIVE not in d]
    names = _coordinate_names(descriptions, rotating)
    lam, vec = np.linalg.eig(A_mbc)
    out = []
    for j in np.argsort(np.abs(lam)):
        if lam[j].imag <= 0:
            continue
        v = np.abs(vec[keep, j])
        k = int(np.argmax(v))
        out.append(dict(frequency_hz=float(abs(lam[j]) / (2 * math.pi)),
                        damped_frequency_hz=float(lam[j].imag / (2 * math.pi)),
                        damping_ratio=float(-lam[j].real / abs(lam[j])), coordinate=names[k],
                        share=float(v[k] / np.sum(v))))
    return out


def linearized_modes(lins: list[dict]) -> dict:
    """{'modes': rotor_modes of the azimuth-averaged A_mbc, 'azimuths_deg', 'rotor_speed_rpm',
    'spread': the largest change of A_mbc over the azimuths relative to its average}."""
    d, rot = lins[0]["descriptions"], lins[0]["rotating"]
    mats = [mbc_state_matrix(x["A"], x["azimuth_rad"], x["rotor_speed_rad_s"], d, rot) for x in lins]
    avg = np.mean(mats, axis=0)
    spread = max(float(np.max(np.abs(m - avg))) for m in mats) / float(np.max(np.abs(avg)))
    return dict(modes=rotor_modes(avg, d, rot), azimuths_deg=[math.degrees(x["azimuth_rad"]) for x in lins],
                rotor_speed_rpm=lins[0]["rotor_speed_rad_s"] / RPM_TO_RAD_S, spread=spread)


def named_modes(modes: list[dict]) -> dict:
    """The rotor's first edge and flap modes by name: 'edge'/'flap' the collective one (the mode
    its collective coordinate dominates most), 'edge_backward'/'edge_forward' (and flap's) the
    two whirling ones (cos/sin coordinates), slower one backward: in the fixed frame a whirl
    splits into the rotating frequency -/+ the rotor's."""
    out = {}
    for dof, word in (("edge", "edgewise"), ("flap", "flapwise")):
        first = f"1st {word}"       # the first mode shape's coordinates only (a 2nd flap DOF is another mode)
        coll = [m for m in modes if m["coordinate"].startswith(first) and m["coordinate"].endswith("collective")]
        whirl = sorted((m for m in modes if m["coordinate"].startswith(first) and m["coordinate"].endswith(("cos", "sin"))),
                       key=lambda m: m["frequency_hz"])
        if coll:
            out[dof] = max(coll, key=lambda m: m["share"])
        if len(whirl) >= 2:
            out[f"{dof}_backward"], out[f"{dof}_forward"] = whirl[0], whirl[-1]
    return out
