"""OpenFAST v5.0.0's own linearization with BeamDyn blades: the collective edge mode's damping
with AeroDyn's induction frozen (our two-way loads' assumption), quasi-steady, and without
aerodynamics, on the linearization's case (12 m/s steady and uniform, 12.1 rpm, pitch 0) with
gravity off, as the free decays of scripts/openfast_edge_decay.py.

  python scripts/openfast_beamdyn_linearization.py --openfast PATH [--azimuths 12] [--work DIR]
  python scripts/openfast_beamdyn_linearization.py --analyze DIR     (the .lin files of a kept run)

writes openfast_model/reference_data/beamdyn_linearization.json (docs/openfast.md, "BeamDyn
linearized"). OpenFAST v5.0.0's BeamDyn, with its states in the rotating frame (RotStates, the
default), writes state Jacobians that are a snapshot in the inertial frame while flagging them
rotating: taken as they are, the multi-blade transform adds a spurious spin softening (the tower's
side-to-side mode 1.8 % low, the edge mode's damping 2.8 %). Here each BeamDyn node's
(displacement, velocity) triplets are taken to the frame turning with the root before the
transform: with S = [[I, 0], [-w~, I]] (the velocity relative to the turning frame) and the basis's
own rotation, A_r = S A S^-1 - blkdiag(w~, w~), w = (Omega, 0, 0) for this rotor (no precone, no
tilt). Three outside numbers check it: the quasi-steady linearization then equals BeamDyn's free
decays, the no-aerodynamics one ElastoDyn's structural mode, and the tower side-to-side mode
ElastoDyn's.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent.parent / "openfast_model" / "reference_data" / "beamdyn_linearization.json"
AEROS = ("frozen", "quasi-steady", "none")
_DERIVATIVE = "First time derivative of "
_BD = re.compile(r"^BD_(\d)\s+(.*)$")
_NODE = re.compile(r"^BD_(\d)\s+(First time derivative of )?finite element node (\d+) .*(translational|rotational) "
                   r"displacement in ([XYZ])")


def _set_line(text: str, key: str, value) -> str:
    new, n = re.subn(r"^(\s*)\S+(\s+" + re.escape(key) + r"\s)", r"\g<1>" + str(value) + r"\2", text, flags=re.M)
    if n != 1:
        raise RuntimeError(f"{key}: found {n} times in the deck")
    return new


def write_case(folder: Path, aero: str, n_azimuth: int, settle_s: float = 60.0):
    """The linearization deck with BeamDyn blades, gravity off, in folder (openfast_model.decks)."""
    from openfast_model.decks import write_decks
    from openfast_model.linearization import linearization_times
    from openfast_model.model import deck_options_for
    from openfast_model.reference import LINEARIZATION_CASE
    from turbine import load_turbine
    from validation.openfast_cases import reference_turbine
    from validation.runs import RunOptions, build_case
    tb = reference_turbine("beamdyn_steady_none", load_turbine())
    o = RunOptions(**LINEARIZATION_CASE)
    case, _, _ = build_case(tb, o)
    opt = replace(deck_options_for(case, o.wind_m_s, o.shear_exponent), preroll_s=0.0, blade="beamdyn",
                  lin_times_s=linearization_times(case.rpm, settle_s, n_azimuth), lin_aero=aero)
    fst = write_decks(case, folder, opt)
    fst.write_text(_set_line(fst.read_text(), "Gravity", 0.0))
    return fst


def _skew(w) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def to_turning_frame(A: np.ndarray, descriptions, omega_rad_s: float) -> np.ndarray:
    """A with every BeamDyn node's translational and rotational triplets in the frame turning with
    the root at (Omega, 0, 0): S A S^-1 - blkdiag(w~) (the module doc)."""
    n = len(descriptions)
    S, W = np.eye(n), np.zeros((n, n))
    w3 = _skew((omega_rad_s, 0.0, 0.0))
    idx = {}
    for k, d in enumerate(descriptions):
        m = _NODE.match(d.strip())
        if m:
            idx[(int(m.group(1)), bool(m.group(2)), int(m.group(3)), m.group(4), "XYZ".index(m.group(5)))] = k
    for b, node, kind in {(b, nd, kd) for (b, _, nd, kd, _) in idx}:
        q = [idx[(b, False, node, kind, c)] for c in range(3)]
        v = [idx[(b, True, node, kind, c)] for c in range(3)]
        S[np.ix_(v, q)] = -w3
        W[np.ix_(q, q)] = w3
        W[np.ix_(v, v)] = w3
    return S @ A @ np.linalg.inv(S) - W


def _trios(descriptions, rotating):
    """(displacement trios by base name, {velocity trio: displacement trio}) of the BeamDyn states."""
    groups = {}
    for k, (d, rot) in enumerate(zip(descriptions, rotating)):
        m = _BD.match(d.strip())
        if not (m and rot):
            continue
        rest = m.group(2)
        base = re.sub(r",\s*\S+$", "", rest.replace(_DERIVATIVE, "").split(" (internal")[0]).strip()
        groups.setdefault((_DERIVATIVE in rest, base), {})[int(m.group(1))] = k
    trios = {key: [g[i] for i in (1, 2, 3)] for key, g in groups.items() if set(g) == {1, 2, 3}}
    disp = {base: t for (vel, base), t in trios.items() if not vel}
    return disp, {tuple(t): disp[base] for (vel, base), t in trios.items() if vel}


def collective_edge(folder: Path, correct: bool = True, f_lo: float = 0.95, f_hi: float = 1.25) -> dict:
    """The collective edge mode of the azimuth-averaged multi-blade state matrix: the mode whose tip
    node's translational content is most the collective in-plane (Y) motion."""
    from openfast_model.linearization import read_linearizations
    from turbine.multiblade import mbc_state_matrix, state_transform
    lins = read_linearizations(folder, "ccatmd")
    d, rot = lins[0]["descriptions"], lins[0]["rotating"]
    disp, velo = _trios(d, rot)
    n = len(d)
    mats = []
    for x in lins:
        A = to_turning_frame(x["A"], d, x["rotor_speed_rad_s"]) if correct else x["A"]
        P, Pd = state_transform(n, list(disp.values()), velo, x["azimuth_rad"], x["rotor_speed_rad_s"])
        mats.append(mbc_state_matrix(A, P, Pd))
    avg = np.mean(mats, axis=0)
    spread = max(float(np.max(np.abs(m - avg))) for m in mats) / float(np.max(np.abs(avg)))
    tip = max(int(re.search(r"node (\d+)", b).group(1)) for b in disp)
    tip_coords = {(re.search(r"in ([XYZ])$", b).group(1), j): t[j] for b, t in disp.items()
                  if f"node {tip} " in b and "translational" in b for j in range(3)}
    lam, vec = np.linalg.eig(avg)
    best = None
    for k in np.flatnonzero(lam.imag > 0):
        f = abs(lam[k]) / (2 * math.pi)
        if not f_lo < f < f_hi:
            continue
        e = {key: abs(vec[r, k]) for key, r in tip_coords.items()}
        share = e[("Y", 0)] / sum(e.values())
        if best is None or share > best["collective_in_plane_share"]:
            best = dict(frequency_hz=float(f), damped_frequency_hz=float(lam[k].imag / (2 * math.pi)),
                        damping_ratio=float(-lam[k].real / abs(lam[k])), collective_in_plane_share=float(share),
                        collective_out_of_plane_share=float(e[("X", 0)] / sum(e.values())))
    side = [abs(x) / (2 * math.pi) for x in lam if x.imag > 0 and 0.28 < abs(x) / (2 * math.pi) < 0.36]
    return dict(edge=best, azimuths=len(lins), spread=spread, n_states=n, tower_modes_hz=sorted(side),
                frame_corrected=correct)


def main(argv=None):
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--openfast", default=None, metavar="PATH", help="OpenFAST v5.0.0 executable: run the three cases")
    a.add_argument("--analyze", default=None, metavar="DIR", help="analyze kept runs DIR/<aero>/ instead")
    a.add_argument("--work", default=None, metavar="DIR", help="where the runs are kept (default: a temporary folder)")
    a.add_argument("--azimuths", type=int, default=12, help="linearizations over one revolution, 4..36 (default 12)")
    a.add_argument("--out", default=str(OUT))
    args = a.parse_args(argv)
    if not 4 <= args.azimuths <= 36:
        print("--azimuths must be 4..36", file=sys.stderr)
        return 2
    if (args.openfast is None) == (args.analyze is None):
        print("give --openfast PATH (run) or --analyze DIR (kept runs)", file=sys.stderr)
        return 2
    rec = {"made_by": "scripts/openfast_beamdyn_linearization.py", "openfast": "v5.0.0",
           "case": "12 m/s steady uniform, 12.1 rpm, pitch 0, gravity off, BeamDyn blades (the deck's)",
           "date": time.strftime("%Y-%m-%d"), "runs": {}}
    with tempfile.TemporaryDirectory(prefix="ccatmd-bdlin-") as tmp:
        root = Path(args.analyze or args.work or tmp)
        for aero in AEROS:
            folder = root / aero
            if args.openfast:
                from openfast_model.runner import run_openfast
                folder.mkdir(parents=True, exist_ok=True)
                t0 = time.perf_counter()
                run_openfast(write_case(folder, aero, args.azimuths), Path(args.openfast), progress=False)
                print(f"{aero}: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
            rec["runs"][aero] = {"corrected": collective_edge(folder, True),
                                 "as_written": collective_edge(folder, False)}
            e = rec["runs"][aero]["corrected"]["edge"]
            print(f"{aero:13s} {e['frequency_hz']:.4f} Hz {100 * e['damping_ratio']:.3f} % "
                  f"(as written: {100 * rec['runs'][aero]['as_written']['edge']['damping_ratio']:.3f} %)")
    Path(args.out).write_text(json.dumps(rec, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
