"""Natural frequencies of the periodic reduced model: frozen-azimuth modes and Floquet analysis.

How we define the frequencies of a time-periodic system (Fitzgerald & Basu 2014, Section 2):
- parked (Omega = 0) the system is time invariant: eigenvalues of the undamped state matrix;
- rotating, the Floquet exponents lambda = ln(mu)/T of the monodromy matrix over one rotor
  period T are exact but their imaginary parts are defined only modulo Omega. We take, for
  every mode, the branch nearest to the azimuth-averaged frozen-time frequency of that mode
  (eigenvalues of A(t) at fixed t, including the rotating-frame terms). Blade DOFs are in the
  rotating frame and the tower in the fixed frame, so the blade frequencies reported are
  rotating-frame frequencies, the tower ones fixed-frame.
Modes are named by where their kinetic energy sits (blade in-plane / out-of-plane, tower
side-to-side / fore-aft, dampers); the reported blade frequency is the mode with the largest
share (for the in-plane, the collective mode, which the nacelle does not move).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .mbc import mbc_state_matrix
from .statespace import ReducedSystem

__all__ = ["MODE_GROUPS", "Mode", "frozen_modes", "monodromy", "floquet_multipliers", "floquet_branch",
           "natural_frequencies", "multiblade_frequencies", "damped_multiblade_modes", "MBC_MODES"]

MODE_GROUPS = {
    "blade_in_plane": ("q1_in", "q2_in", "q3_in"),
    "blade_out_of_plane": ("q1_out", "q2_out", "q3_out"),
    "tower_side_side": ("qn_in",),
    "tower_fore_aft": ("qn_out",),
    "dampers": ("d1", "d2", "d3", "dn_in"),
}


@dataclass(frozen=True)
class Mode:
    frequency_hz: float
    damping_ratio: float
    shares: dict   # kinetic-energy share per group

    @property
    def group(self) -> str:
        return max(self.shares, key=self.shares.get)


def _modes_of(A: np.ndarray, M: np.ndarray, names: tuple) -> list[Mode]:
    n = M.shape[0]
    lam, vec = np.linalg.eig(A)
    out = []
    for k in np.argsort(np.abs(lam)):
        if lam[k].imag <= 0:
            continue
        v = vec[n:, k]  # velocity part
        e = np.real(np.conj(v) * (M @ v))
        e = np.abs(e)
        tot = e.sum()
        shares = {g: float(sum(e[names.index(d)] for d in ds if d in names) / tot)
                  for g, ds in MODE_GROUPS.items()}
        w = abs(lam[k])
        out.append(Mode(float(lam[k].imag / (2 * np.pi)), float(-lam[k].real / w), shares))
    return out


def frozen_modes(system: ReducedSystem, t: float, damped: bool = False) -> list[Mode]:
    """Modes of A(t) at fixed time t (gyroscopic terms kept; damping only if damped)."""
    s = system if damped else system.gyroscopic_only()
    M, _, _ = s.mck(t)
    return _modes_of(s.state_matrix(t), M, s.dof_names)


def monodromy(A_of_t, period_s: float, n_state: int, steps: int = 200) -> np.ndarray:
    """Phi(T) of x' = A(t) x by the 4th-order commutator-free Magnus integrator.

    Each step is exp(h(a2 A1 + a1 A2)) exp(h(a1 A1 + a2 A2)) with A at the two Gauss points,
    a1,2 = 1/4 +- sqrt(3)/6 (Blanes & Moan 2006). The exponentials make it exact for a
    time-invariant A and keep stiff (fast, well-damped closed-loop) modes harmless.
    """
    h = period_s / steps
    c1, c2 = 0.5 - np.sqrt(3) / 6, 0.5 + np.sqrt(3) / 6
    a1, a2 = 0.25 + np.sqrt(3) / 6, 0.25 - np.sqrt(3) / 6
    Phi = np.eye(n_state)
    for k in range(steps):
        A1, A2 = A_of_t((k + c1) * h), A_of_t((k + c2) * h)
        Phi = expm(h * (a2 * A1 + a1 * A2)) @ (expm(h * (a1 * A1 + a2 * A2)) @ Phi)
    return Phi


def floquet_branch(base: np.ndarray, target: float, period_s: float) -> float:
    """The Floquet frequency nearest `target` [Hz]: the exponents' frequencies `base` are defined
    modulo 1/period_s, so each is moved by whole multiples of it first."""
    cands = base + np.round((target - base) * period_s) / period_s
    return float(cands[np.argmin(np.abs(cands - target))])


def floquet_multipliers(system: ReducedSystem, damped: bool = True, steps: int = 200,
                        extra_stiffness: np.ndarray | None = None) -> np.ndarray:
    s = system if damped else system.gyroscopic_only()

    def A(t):
        Am = s.state_matrix(t)
        if extra_stiffness is not None:
            M, _, _ = s.mck(t)
            Am[s.n:, :s.n] -= np.linalg.solve(M, extra_stiffness)
        return Am

    return np.linalg.eigvals(monodromy(A, s.period_s, 2 * s.n, steps))


_COUNT = {"blade_in_plane": 3, "blade_out_of_plane": 3, "tower_side_side": 1, "tower_fore_aft": 1}


def _group_freqs(modes: list[Mode]) -> dict:
    """Per group the frequencies of its modes (lowest first): 3 per blade group, 1 per tower."""
    out = {}
    for g, n in _COUNT.items():
        mine = sorted((m for m in modes if m.group == g), key=lambda m: m.frequency_hz)
        if len(mine) < n:   # fall back to the modes with the largest share in the group
            mine = sorted(sorted(modes, key=lambda m: -m.shares[g])[:n], key=lambda m: m.frequency_hz)
        out[g] = [m.frequency_hz for m in mine[:n]]
    return out


def natural_frequencies(system: ReducedSystem, n_azimuth: int = 24) -> dict:
    """First blade in-plane / out-of-plane and tower frequencies [Hz] (see the module notes).

    A blade frequency is the mean of the three blades' first modes in that direction; they are
    split by gravity and by the nacelle coupling, and the split is reported in '<group>_all_hz'.
    """
    if system.omega == 0:
        fr = _group_freqs(frozen_modes(system, 0.0))
        out = {"method": "eigenvalues of the time-invariant parked system (undamped)"}
        for g, f in fr.items():
            out[f"{g}_hz"] = float(np.mean(f))
            out[f"{g}_all_hz"] = f
        return out
    T = system.period_s
    per_t = [_group_freqs(frozen_modes(system, k * T / n_azimuth)) for k in range(n_azimuth)]
    mu = floquet_multipliers(system, damped=False)
    base = np.angle(mu) / (2 * np.pi * T)  # frequencies modulo 1/T
    out = {"method": "Floquet exponents (undamped), branch nearest the azimuth-averaged "
                     "frozen-time frequency of each mode",
           "frozen_hz": {}}
    for g in _COUNT:
        frozen = np.mean([f[g] for f in per_t], axis=0)
        out["frozen_hz"][g] = [float(x) for x in frozen]
        floq = [floquet_branch(base, target, T) for target in frozen]
        out[f"{g}_hz"] = float(np.mean(floq))
        out[f"{g}_all_hz"] = floq
    out["max_floquet_multiplier"] = float(np.max(np.abs(mu)))
    return out


MBC_MODES = ("collective", "backward_whirl", "forward_whirl")


def _mbc_candidates(s: ReducedSystem, A: np.ndarray) -> dict:
    """Blade modes of an MBC state matrix A by kind: {'in'|'out': {mode: [(fixed_hz, rotating_hz,
    damping_ratio, share, vector), ...]}} (see multiblade_frequencies); share: the mode's displacement
    share in that kind's coordinates; vector: its displacement part in multi-blade coordinates."""
    lam, vec = np.linalg.eig(A)
    n = s.n
    names = s.dof_names
    trios = {"in": [names.index(x) for x in ("q1_in", "q2_in", "q3_in")],
             "out": [names.index(x) for x in ("q1_out", "q2_out", "q3_out")]}
    f1p = s.omega / (2 * np.pi)
    cands = {d: {m: [] for m in MBC_MODES} for d in trios}
    for k in np.flatnonzero(lam.imag > 1e-6):
        v = vec[:n, k]
        e = np.abs(v) ** 2
        tot = e.sum()
        f = lam[k].imag / (2 * np.pi)
        z = float(-lam[k].real / abs(lam[k]))
        for d, (i0, ic, is_) in trios.items():
            col, cyc = e[i0] / tot, (e[ic] + e[is_]) / tot
            if col > 0.5:
                cands[d]["collective"].append((f, f, z, col, v))
            elif cyc > 0.5:
                if np.imag(np.conj(v[ic]) * v[is_]) < 0:      # (zc, zs) turns with the rotor
                    cands[d]["forward_whirl"].append((f, f - f1p, z, cyc, v))
                else:
                    cands[d]["backward_whirl"].append((f, f + f1p, z, cyc, v))
    if s.omega == 0:       # parked: the cyclic pair is degenerate, no whirl direction
        for d in cands:
            cyc = cands[d]["backward_whirl"] + cands[d]["forward_whirl"]
            cands[d]["backward_whirl"] = cands[d]["forward_whirl"] = [(f, f, z, e, v) for f, _, z, e, v in cyc]
    return cands


def damped_multiblade_modes(system: ReducedSystem, damping_of_t=None, n_azimuth: int = 24) -> dict:
    """Blade modes with their damping ratios: {'in'|'out': {mode: {'rotating_hz', 'damping_ratio'}}}
    from the MBC state matrix of the damped system (structural damping, Eq. 18-19) plus
    damping_of_t(t) (an extra damping matrix on the active DOFs, e.g. stability.two_way_damping),
    averaged over n_azimuth azimuths (exact for an isotropic rotor without gravity). Of each kind
    the mode most in the blades' coordinates (the tower fore-aft mode also moves the collective
    flap coordinate); collective_out_over_in: the mode's collective flap over edge amplitude."""
    s = system
    T = s.period_s if s.omega > 0 else 1.0
    mats = []
    for k in range(n_azimuth if s.omega > 0 else 1):
        t = k * T / n_azimuth
        A = s.state_matrix(t)
        if damping_of_t is not None:
            M, _, _ = s.mck(t)
            A[s.n:, s.n:] -= np.linalg.solve(M, damping_of_t(t))
        mats.append(mbc_state_matrix(s, t, A))
    cands = _mbc_candidates(s, np.mean(mats, axis=0))
    out = {}
    names = s.dof_names
    for d, by in cands.items():
        out[d] = {}
        for m, lst in by.items():
            if lst:
                f, fr, z, share, v = max(lst, key=lambda x: x[3])
                out[d][m] = {"fixed_hz": f, "rotating_hz": fr, "damping_ratio": z, "share": share,
                             "collective_out_over_in": complex(v[names.index("q1_out")] / v[names.index("q1_in")])}
    return out


def multiblade_frequencies(system: ReducedSystem, n_azimuth: int = 24) -> dict:
    """Blade modes in multi-blade coordinates (Coleman transform, reduced_model/stability.py):
    {'in'|'out': {'collective'|'backward_whirl'|'forward_whirl': {'fixed_hz', 'rotating_hz',
    'mbc_average_rotating_hz'}}}.

    The MBC state matrix (undamped, gyroscopic terms kept) is averaged over n_azimuth azimuths;
    its eigenvectors name the modes. A cyclic mode whirls forward when its (zc, zs) vector turns
    with the rotor: its fixed-frame frequency is the rotating one + 1P, backward - 1P. The
    frequency itself is taken from the Floquet exponents (exact for the periodic system), on the
    branch nearest the MBC estimate; the two agree to round-off here (tests/test_frequencies.py).
    """
    s = system.gyroscopic_only()
    rotating = s.omega > 0
    T = s.period_s if rotating else 1.0
    A = np.mean([mbc_state_matrix(s, k * T / n_azimuth) for k in range(n_azimuth if rotating else 1)], axis=0)
    cands = _mbc_candidates(s, A)
    f1p = s.omega / (2 * np.pi)
    base = np.angle(floquet_multipliers(s, damped=False)) / (2 * np.pi * T) if rotating else None
    out = {}
    for d, by in cands.items():
        out[d] = {}
        for m, lst in by.items():
            if not lst:
                continue
            f_fixed, f_rot = min(lst, key=lambda x: x[1])[:2]      # the first blade mode of that kind
            f_exact = f_rot
            if base is not None:
                f_exact = floquet_branch(base, f_rot, T)
            shift = {"collective": 0.0, "backward_whirl": -f1p, "forward_whirl": f1p}[m]
            out[d][m] = {"fixed_hz": float(abs(f_exact + shift)), "rotating_hz": float(f_exact),
                         "mbc_average_rotating_hz": float(f_rot)}
    return out
