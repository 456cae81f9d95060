"""Natural frequencies of the improved model, defined as the paper's model's (reduced_model/modal.py):
parked, the eigenvalues of the time-invariant system; rotating, the Floquet exponents on the branch
nearest the azimuth-averaged frozen-time frequency; in multi-blade coordinates, the eigenvalues of
the Coleman-transformed system (time invariant without gravity for an isotropic rotor).

A mode is named by where its kinetic energy sits, each coordinate weighted by its modal mass: a
blade coordinate counts for the direction its coupled mode is dominated by (basis.py).
"""
from __future__ import annotations

import numpy as np

from turbine.multiblade import mbc_state_matrix, state_transform

from ..modal import MBC_MODES, floquet_branch, monodromy
from .system import ImprovedSystem

__all__ = ["natural_frequencies", "multiblade_frequencies", "damped_multiblade_modes"]

_COUNT = {"blade_in_plane": 3, "blade_out_of_plane": 3, "tower_side_side": 1, "tower_fore_aft": 1}


def _groups(s: ImprovedSystem) -> np.ndarray:
    g = []
    for name in s.names:
        if name.startswith("eta"):
            k = int(name.split("_")[1]) - 1
            g.append("blade_in_plane" if s.basis.dominant[k] == "in" else "blade_out_of_plane")
        else:
            g.append({"qn_in": "tower_side_side", "qn_out": "tower_fore_aft"}.get(name, "dampers"))
    return np.array(g)


def _modes(s: ImprovedSystem, A: np.ndarray, weights: np.ndarray, groups: np.ndarray, velocity: bool = True):
    """[(frequency_hz, damping_ratio, {group: share}, vector)] of A's oscillatory eigenvalues."""
    lam, vec = np.linalg.eig(A)
    n = s.n
    out = []
    for k in np.argsort(np.abs(lam)):
        if lam[k].imag <= 1e-6:
            continue
        v = vec[n:, k] if velocity else vec[:n, k]
        e = weights * np.abs(v) ** 2
        shares = {gname: float(e[groups == gname].sum() / e.sum()) for gname in (*_COUNT, "dampers")}
        out.append((float(lam[k].imag / (2 * np.pi)), float(-lam[k].real / abs(lam[k])), shares, vec[:n, k]))
    return out


def _group_frequencies(modes) -> dict:
    out = {}
    for gname, count in _COUNT.items():
        mine = sorted(f for f, _, sh, _ in modes if max(sh, key=sh.get) == gname)
        out[gname] = mine[:count]
    return out


def natural_frequencies(s: ImprovedSystem, n_azimuth: int = 24) -> dict:
    """First blade in-plane / out-of-plane and tower frequencies [Hz], undamped, as the paper's model's."""
    weights = np.diag(s.X0["M"]).copy()
    groups = _groups(s)
    if s.omega == 0:
        fr = _group_frequencies(_modes(s, s.state_matrix(0.0, damped=False), weights, groups))
        out = {"method": "eigenvalues of the time-invariant parked system (undamped)"}
        for gname, f in fr.items():
            out[f"{gname}_hz"], out[f"{gname}_all_hz"] = float(np.mean(f)), f
        return out
    T = s.period_s
    per_t = [_group_frequencies(_modes(s, s.state_matrix(k * T / n_azimuth, damped=False), weights, groups))
             for k in range(n_azimuth)]
    mu = np.linalg.eigvals(monodromy(lambda t: s.state_matrix(t, damped=False), T, 2 * s.n, 200))
    base = np.angle(mu) / (2 * np.pi * T)
    out = {"method": "Floquet exponents (undamped), branch nearest the azimuth-averaged frozen-time frequency "
                     "of each mode", "frozen_hz": {}}
    for gname in _COUNT:
        frozen = np.mean([f[gname] for f in per_t], axis=0)
        out["frozen_hz"][gname] = [float(x) for x in frozen]
        floq = [floquet_branch(base, f, T) for f in frozen]
        out[f"{gname}_hz"], out[f"{gname}_all_hz"] = float(np.mean(floq)), floq
    out["max_floquet_multiplier"] = float(np.max(np.abs(mu)))
    return out


def _trios(s: ImprovedSystem) -> list:
    n = s.basis.n_modes
    trios = [[s.names.index(f"eta{i + 1}_{k + 1}") for i in range(3)] for k in range(n)]
    if "d1" in s.names:
        trios.append([s.names.index(f"d{i + 1}") for i in range(3)])
    return trios


def _mbc_matrix(s: ImprovedSystem, t: float, A: np.ndarray) -> np.ndarray:
    n = s.n
    trios = _trios(s)
    P, Pd = state_transform(2 * n, trios, {tuple(r + n for r in g): g for g in trios}, s.omega * t + s.psi0, s.omega)
    return mbc_state_matrix(A, P, Pd)


def _candidates(s: ImprovedSystem, A: np.ndarray) -> dict:
    """Blade modes of an MBC state matrix by direction and kind (as reduced_model.modal's): a mode is
    collective or cyclic by where its blade energy sits; a cyclic one whirls forward when its
    dominant coordinate's (zc, zs) turns with the rotor."""
    lam, vec = np.linalg.eig(A)
    n, nb = s.n, s.basis.n_modes
    w = np.diag(s.X0["M"])
    trios = _trios(s)[:nb]
    f1p = s.omega / (2 * np.pi)
    cands = {d: {m: [] for m in MBC_MODES} for d in ("in", "out")}
    for k in np.flatnonzero(lam.imag > 1e-6):
        v = vec[:n, k]
        e = w * np.abs(v) ** 2
        tot = e.sum()
        f = lam[k].imag / (2 * np.pi)
        z = float(-lam[k].real / abs(lam[k]))
        for d in ("in", "out"):
            mine = [tr for j, tr in enumerate(trios) if s.basis.dominant[j] == d]
            col = sum(e[tr[0]] for tr in mine) / tot
            cyc = sum(e[tr[1]] + e[tr[2]] for tr in mine) / tot
            if col > 0.5:
                cands[d]["collective"].append((f, f, z, col, v))
            elif cyc > 0.5:
                lead = max(mine, key=lambda tr: e[tr[1]] + e[tr[2]])
                if np.imag(np.conj(v[lead[1]]) * v[lead[2]]) < 0:
                    cands[d]["forward_whirl"].append((f, f - f1p, z, cyc, v))
                else:
                    cands[d]["backward_whirl"].append((f, f + f1p, z, cyc, v))
    if s.omega == 0:
        for d in cands:
            cyc = cands[d]["backward_whirl"] + cands[d]["forward_whirl"]
            cands[d]["backward_whirl"] = cands[d]["forward_whirl"] = [(f, f, z, e, v) for f, _, z, e, v in cyc]
    return cands


def _averaged_mbc(s: ImprovedSystem, n_azimuth: int, damped: bool, damping_of_t=None) -> np.ndarray:
    T = s.period_s if s.omega > 0 else 1.0
    mats = []
    for k in range(n_azimuth if s.omega > 0 else 1):
        t = k * T / n_azimuth
        A = s.state_matrix(t, damped=damped)
        if damping_of_t is not None:
            M, _, _ = s.mck(t)
            A[s.n:, s.n:] -= np.linalg.solve(M, damping_of_t(t))
        mats.append(_mbc_matrix(s, t, A))
    return np.mean(mats, axis=0)


def multiblade_frequencies(s: ImprovedSystem, n_azimuth: int = 24) -> dict:
    """{'in'|'out': {mode: {'fixed_hz', 'rotating_hz', 'mbc_average_rotating_hz'}}} of the first blade
    mode of each kind (undamped), as reduced_model.modal.multiblade_frequencies."""
    cands = _candidates(s, _averaged_mbc(s, n_azimuth, damped=False))
    f1p = s.omega / (2 * np.pi)
    out = {}
    for d, by in cands.items():
        out[d] = {}
        for m, lst in by.items():
            if lst:
                f_fixed, f_rot = min(lst, key=lambda x: x[1])[:2]
                shift = {"collective": 0.0, "backward_whirl": -f1p, "forward_whirl": f1p}[m]
                out[d][m] = {"fixed_hz": float(abs(f_rot + shift)), "rotating_hz": float(f_rot),
                             "mbc_average_rotating_hz": float(f_rot)}
    return out


def damped_multiblade_modes(s: ImprovedSystem, damping_of_t=None, n_azimuth: int = 24) -> dict:
    """The first blade mode of each kind with its damping ratio, structural damping plus
    damping_of_t(t) (an extra damping matrix on the active coordinates)."""
    cands = _candidates(s, _averaged_mbc(s, n_azimuth, damped=True, damping_of_t=damping_of_t))
    a_tip, b_tip = s.basis.values(s.basis.length_m)
    collective = [tr[0] for tr in _trios(s)[:s.basis.n_modes]]
    out = {}
    for d, by in cands.items():
        out[d] = {}
        for m, lst in by.items():
            if lst:
                f, fr, z, share, v = min(lst, key=lambda x: x[1])
                # the collective tips' ratio, as the paper's model reports it (q1_out / q1_in)
                tip_in, tip_out = a_tip @ v[collective], b_tip @ v[collective]
                out[d][m] = {"fixed_hz": f, "rotating_hz": fr, "damping_ratio": z, "share": share,
                             "collective_out_over_in": complex(tip_out / tip_in) if tip_in != 0 else complex(np.nan)}
    return out
