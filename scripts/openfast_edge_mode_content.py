"""The collective edge mode's out-of-plane content in OpenFAST, beside the reduced model's.

OpenFAST (ElastoDyn blades) linearizes the shipped linearization case (openfast_model/reference.py
LINEARIZATION_CASE) with its tip-deflection outputs (LinOutputs 1: IPDefl1-3, OoPDefl1-3); the
state matrices and the output matrices are taken to multi-blade coordinates and averaged over
the turn, and the collective edge mode's collective tip out-of-plane over in-plane deflection is
printed (in-plane + toward the leading edge, as ours: -IPDefl), with the reduced model's
(validation/damping.py predicted_damping). docs/openfast.md quotes the result.
Run:  python scripts/openfast_edge_mode_content.py --openfast PATH [--aero frozen|quasi-steady|none]"""
from __future__ import annotations

import argparse
import math
import re
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np


def _output_transform(descriptions, psi: float) -> np.ndarray:
    """T_y with y = T_y w: the IPDefl and OoPDefl trios in multi-blade coordinates."""
    from turbine.multiblade import trio_transform
    trios = []
    for base in ("IPDefl", "OoPDefl"):
        rows = {int(m.group(1)): k for k, d in enumerate(descriptions) if (m := re.search(base + r"(\d)\b", d))}
        trios.append([rows[i] for i in (1, 2, 3)])
    return trio_transform(len(descriptions), trios, psi)


def edge_mode_content(folder: Path, root: str = "ccatmd") -> tuple[float, float, complex]:
    """(damped frequency [Hz], damping ratio, collective tip out-of-plane / in-plane) of the mode
    nearest 1.11 Hz, from the .lin files in folder."""
    from openfast_io.FAST_linearization_reader import FASTLinearizationFile

    from openfast_model.linearization import mbc_state_matrix, state_transform_of
    paths = sorted(folder.glob(f"{root}.*.lin"), key=lambda p: int(p.suffixes[-2][1:]))
    As, Cs = [], []
    for p in paths:
        f = FASTLinearizationFile(str(p))
        d, rot = list(f["x_info"]["Description"]), [r == "T" for r in f["x_info"]["RotatingFrame"]]
        yd = list(f["y_info"]["Description"])
        psi, om = float(f["Azimuth"]), float(f["RotSpeed"])
        As.append(mbc_state_matrix(np.asarray(f["A"], float), psi, om, d, rot))
        Cs.append(np.linalg.solve(_output_transform(yd, psi), np.asarray(f["C"], float) @ state_transform_of(d, rot, psi, om)[0]))
    lam, vec = np.linalg.eig(np.mean(As, axis=0))
    j = min((j for j in range(lam.size) if lam[j].imag > 0), key=lambda j: abs(lam[j].imag / (2 * math.pi) - 1.11))
    w = np.mean(Cs, axis=0) @ vec[:, j]
    ip = next(k for k, y in enumerate(yd) if "IPDefl1" in y)
    oop = next(k for k, y in enumerate(yd) if "OoPDefl1" in y)
    return float(lam[j].imag / (2 * math.pi)), float(-lam[j].real / abs(lam[j])), complex(w[oop] / -w[ip])


def main(argv=None):
    from openfast_model.decks import write_decks
    from openfast_model.linearization import linearization_times
    from openfast_model.model import deck_options_for
    from openfast_model.reference import LINEARIZATION_CASE
    from openfast_model.runner import find_openfast, run_openfast
    from turbine import load_turbine
    from validation.damping import predicted_damping, steady_case
    from validation.runs import RunOptions, build_case
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--openfast", default=None)
    a.add_argument("--aero", default="frozen", choices=("frozen", "quasi-steady", "none"))
    args = a.parse_args(argv)
    exe = find_openfast(args.openfast)
    tb = load_turbine()
    o = RunOptions(**LINEARIZATION_CASE)
    case, _, _ = build_case(tb, o)
    opt = replace(deck_options_for(case, o.wind_m_s, o.shear_exponent), preroll_s=0.0,
                  lin_times_s=linearization_times(case.rpm), lin_aero=args.aero)
    with tempfile.TemporaryDirectory(prefix="ccatmd-edge-content-") as tmp:
        fst = write_decks(case, Path(tmp), opt)
        fst.write_text(re.sub(r"^(\s*)\S+(\s+LinOutputs\b)", r"\g<1>1\2", fst.read_text(), flags=re.M))
        run_openfast(fst, exe, progress=True)
        f, z, r = edge_mode_content(Path(tmp))
    print(f"OpenFAST ({args.aero}): edge {f:.4f} Hz, {100 * z:.3f} %, tip out-of-plane / in-plane {abs(r):.3f} "
          f"at {math.degrees(math.atan2(r.imag, r.real)):.1f} deg")
    ours = predicted_damping(steady_case(tb, o.wind_m_s, o.rpm, "one-way" if args.aero == "none" else "two-way",
                                         pitch_deg=o.pitch_deg))["edge"]
    print(f"reduced model: edge {ours['frequency_hz']:.4f} Hz, {100 * ours['damping_ratio']:.3f} %, "
          f"out-of-plane / in-plane {abs(ours['flap_content']):.3f} at {ours['flap_phase_deg']:.1f} deg")


if __name__ == "__main__":
    main()
