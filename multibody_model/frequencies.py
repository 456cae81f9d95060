"""Natural frequencies of the multibody model.

Parked: eigenvalues of the linearised undeformed system (Exudyn ComputeODE2Eigenvalues, the
constraints eliminated). Each mode is named by where its kinetic energy sits: blade in-plane
(m2_in x tip in-plane^2), out-of-plane, tower side-to-side / fore-aft (Nm x hub^2).

Rotating: the eigen-solver at a spinning state misses the rotating-frame terms, so the
frequencies are identified from a free decay instead: after the spin-up (no gravity, no wind),
a short tip pulse of a different size on each blade (in- and out-of-plane); the blade responses are split into the
symmetric rotor's collective and two cyclic components and a damped sinusoid is fitted to each
near its mode. As in the reduced model, the reported blade frequency is the mean of the three.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import curve_fit

from turbine.case import Case
from turbine.devices import make_devices

from .assembly import MultibodyOptions, build_assembly
from .model import quiet_settings, simulate

__all__ = ["parked_modes", "natural_frequencies", "fit_damped_frequency"]

_COUNT = {"blade_in_plane": 3, "blade_out_of_plane": 3, "tower_side_side": 1, "tower_fore_aft": 1}


def asm_sections(turbine, options: MultibodyOptions) -> dict:
    """Which source the blade sections come from, and its notes (multibody_model/sections.py)."""
    from .sections import blade_beam_sections
    b = turbine.blade
    s = blade_beam_sections(turbine, options.n_elements, math.sqrt(b.ke_out / b.m2_out) / (2 * math.pi),
                            math.sqrt(b.ke_in / b.m2_in) / (2 * math.pi), source=options.sections)
    return {"source": s.source, "notes": list(s.notes)}


def parked_modes(turbine, options: MultibodyOptions | None = None, n_modes: int = 16) -> list[dict]:
    """[{frequency_hz, group, shares}] of the parked turbine without dampers, lowest first."""
    opt = options or MultibodyOptions()
    asm = build_assembly(turbine, make_devices("none", turbine), psi_start=0.0, options=opt, gravity=False)
    # the pre-roll dashpots are not part of the structure
    for obj in asm.preroll_dashpots + asm.preroll_hub_dashpots:
        asm.mbs.SetObjectParameter(obj, "activeConnector", False)
    if asm.floating:
        asm.set_tip_damping(0.0)
    vals, vecs = asm.mbs.ComputeODE2Eigenvalues(quiet_settings(), useSparseSolver=False,
                                                numberOfEigenvalues=0, convert2Frequencies=True)
    vals = np.asarray(vals)
    vecs = np.asarray(vecs)
    b = turbine.blade
    nm = turbine.nacelle.mass_kg + 3 * b.m0
    ej = np.array([[0.0, math.cos(2 * math.pi * i / 3), -math.sin(2 * math.pi * i / 3)] for i in range(3)])
    out = []
    for k in range(min(n_modes, vals.size)):
        v = vecs[:, k]
        tip = asm.node_displacements(v)[:, -1, :]          # (3, 3)
        e = {"blade_in_plane": b.m2_in * np.sum(np.einsum("ij,ij->i", tip, ej) ** 2),
             "blade_out_of_plane": b.m2_out * np.sum(tip[:, 0] ** 2),
             "tower_side_side": nm * v[asm.hub_coord[1]] ** 2,
             "tower_fore_aft": nm * v[asm.hub_coord[0]] ** 2}
        tot = sum(e.values()) or 1.0
        shares = {g: float(x / tot) for g, x in e.items()}
        out.append(dict(frequency_hz=float(vals[k]), group=max(shares, key=shares.get), shares=shares))
    return out


def fit_damped_frequency(x: np.ndarray, dt: float, f_lo: float, f_hi: float) -> tuple[float, float]:
    """(damped frequency [Hz], damping ratio) of the dominant mode of x in [f_lo, f_hi]: the peak
    of the zero-padded Hann spectrum, refined by a least-squares damped-sinusoid fit."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    n = x.size
    t = np.arange(n) * dt
    nfft = 16 * int(2 ** math.ceil(math.log2(n)))
    f = np.fft.rfftfreq(nfft, dt)
    X = np.abs(np.fft.rfft(x * np.hanning(n), nfft))
    band = (f >= f_lo) & (f <= f_hi)
    if not np.any(band):
        raise ValueError("empty frequency band")
    k = np.flatnonzero(band)[np.argmax(X[band])]
    f0 = f[k]
    # Gaussian band-pass about the peak so neighbouring modes do not bias the fit; a linear
    # filter maps a damped exponential onto itself, so frequency and decay are kept (away from
    # the ends, which the fit skips)
    Xc = np.fft.rfft(x, nfft)
    keep = np.exp(-(((f - f0) / (0.12 * f0)) ** 2))
    xb = np.fft.irfft(Xc * keep, nfft)[:n]
    A0 = np.max(np.abs(xb[: max(2, n // 5)]))

    def model(tt, a, zw, fd, ph):
        return a * np.exp(-zw * tt) * np.cos(2 * np.pi * fd * tt + ph)
    edge = min(n // 4, int(math.ceil(3.0 / (2 * np.pi * 0.12 * f0 * dt))))   # ~3 kernel widths
    sl = slice(edge, n - edge)
    try:
        p, _ = curve_fit(model, t[sl], xb[sl], p0=[A0, 0.01, f0, 0.0], maxfev=20000)
        fd, zw = abs(p[2]), p[1]
        if not (f_lo <= fd <= f_hi):
            fd = f0
    except RuntimeError:
        fd, zw = f0, float("nan")
    wn = math.hypot(2 * math.pi * fd, zw) if np.isfinite(zw) else 2 * math.pi * fd
    return float(fd), float(zw / wn) if np.isfinite(zw) else float("nan")


def whirl_frequency(z: np.ndarray, dt: float, f_lo: float, f_hi: float) -> float:
    """Signed frequency [Hz] of the largest peak of a complex signal z in [f_lo, f_hi] (both of one
    sign: > 0 a whirl in the rotor's direction): Hann window, zero-padded x16, parabola through the
    log amplitudes of the peak and its neighbours."""
    z = np.asarray(z, dtype=complex) - np.mean(z)
    nfft = 16 * int(2 ** math.ceil(math.log2(z.size)))
    Z = np.abs(np.fft.fft(z * np.hanning(z.size), nfft))
    f = np.fft.fftfreq(nfft, dt)
    idx = np.flatnonzero((f >= min(f_lo, f_hi)) & (f <= max(f_lo, f_hi)))
    k = idx[np.argmax(Z[idx])]
    km, kp = (k - 1) % nfft, (k + 1) % nfft
    l0, l1, l2 = np.log(Z[km]), np.log(Z[k]), np.log(Z[kp])
    den = l0 - 2 * l1 + l2
    shift = 0.5 * (l0 - l2) / den if den != 0 else 0.0
    return float(f[k] + np.clip(shift, -0.5, 0.5) / (nfft * dt))


def multiblade_from_decay(res, rpm: float, f_in0: float, f_out0: float, azimuth0_rad: float = 0.0) -> dict:
    """Blade modes of a free decay in multi-blade coordinates, as reduced_model.modal.
    multiblade_frequencies: collective from the blade mean (damped-sinusoid fit), backward and
    forward whirl from z = (2/3) sum q_i exp(i psi_i) (complex spectrum: forward at f_r + 1P,
    backward at -(f_r - 1P)); rotating_hz is the rotating-frame equivalent. azimuth0_rad: blade 1's
    azimuth at t = 0 of the run."""
    dt = float(res.t[1] - res.t[0])
    sl = res.t > 0.2
    t = res.t[sl]
    om = rpm * math.pi / 30
    f1p = om / (2 * math.pi)
    psi = azimuth0_rad + om * t
    out = {}
    for d, f0 in (("in", f_in0), ("out", f_out0)):
        q = np.array([res.dof(f"q{i}_{d}")[sl] for i in (1, 2, 3)])
        col = fit_damped_frequency(q.mean(axis=0), dt, 0.8 * f0, 1.25 * f0)[0]
        z = (2.0 / 3.0) * sum(q[i] * np.exp(1j * (psi + 2 * math.pi * i / 3)) for i in range(3))
        fw = whirl_frequency(z, dt, 0.8 * f0 + f1p, 1.25 * f0 + f1p)
        bw = whirl_frequency(z, dt, -(1.25 * f0 - f1p), -(0.8 * f0 - f1p))
        out[d] = {"collective": {"fixed_hz": col, "rotating_hz": col},
                  "backward_whirl": {"fixed_hz": abs(bw), "rotating_hz": abs(bw) + f1p},
                  "forward_whirl": {"fixed_hz": fw, "rotating_hz": fw - f1p}}
    return out


def natural_frequencies(turbine, rpm: float, options: MultibodyOptions | None = None,
                        decay_s: float = 40.0) -> dict:
    """Same keys as reduced_model.natural_frequencies: '<group>_hz' (mean of the group's modes)
    and '<group>_all_hz'."""
    opt = options or MultibodyOptions()
    if rpm == 0:
        modes = parked_modes(turbine, opt)
        out = {"method": "Exudyn eigenvalues of the parked, undeformed system (undamped)",
               "n_elements": opt.n_elements, "blade": opt.blade, "sections": asm_sections(turbine, opt)}
        for g, n in _COUNT.items():
            f = sorted(m["frequency_hz"] for m in modes if m["group"] == g)[:n]
            out[f"{g}_hz"] = float(np.mean(f)) if f else float("nan")
            out[f"{g}_all_hz"] = f
        return out
    from dataclasses import replace
    # the free decay integrates at the case's dt (0.01 s): generalized-alpha's period error at
    # a 0.02 s step would be about 0.1 % of the in-plane frequency
    opt = replace(opt, spin_up_s=min(opt.spin_up_s, 8.0), settle_s=min(opt.settle_s, 6.0), step_multiple=1)
    case = Case(turbine, make_devices("none", turbine), rpm=rpm, duration_s=decay_s, gravity=False)
    res = simulate(case, opt, q_pulse=dict(blade_in=2e4, blade_out=2e4, duration_s=0.1, pattern=(1.0, 0.4, -0.7)))
    if res.failed:
        raise RuntimeError(f"free decay failed: {res.message}")
    dt = case.dt_s
    sl = res.t > 0.2
    comps = lambda q: (q.mean(axis=0), q[0] - 0.5 * (q[1] + q[2]), q[1] - q[2])
    qin = np.array([res.dof(f"q{i}_in") for i in (1, 2, 3)])[:, sl]
    qout = np.array([res.dof(f"q{i}_out") for i in (1, 2, 3)])[:, sl]
    # the bands are centred on this model's own parked blade modes (a deck's assumed mode shapes
    # can put the reduced model's Rayleigh frequencies far off for another blade)
    parked = parked_modes(turbine, opt)
    f_in0 = float(np.mean(sorted(m["frequency_hz"] for m in parked if m["group"] == "blade_in_plane")[:3]))
    f_out0 = float(np.mean(sorted(m["frequency_hz"] for m in parked if m["group"] == "blade_out_of_plane")[:3]))
    out = {"method": "free decay after a tip pulse (no gravity, no wind), collective and cyclic "
                     "components fitted with a damped sinusoid", "n_elements": opt.n_elements,
           "decay_s": decay_s, "blade": opt.blade, "sections": res.meta["sections"]}
    for g, q, f0 in (("blade_in_plane", qin, f_in0), ("blade_out_of_plane", qout, f_out0)):
        fs = sorted(fit_damped_frequency(c, dt, 0.8 * f0, 1.25 * f0)[0] for c in comps(q))
        out[f"{g}_hz"] = float(np.mean(fs))
        out[f"{g}_all_hz"] = fs
    out["multiblade"] = multiblade_from_decay(res, rpm, f_in0, f_out0, case.azimuth0_rad)
    nac = turbine.nacelle
    for g, name, f0 in (("tower_side_side", "qn_in", nac.target_side_side_hz),
                        ("tower_fore_aft", "qn_out", nac.target_fore_aft_hz)):
        f = fit_damped_frequency(res.dof(name)[sl], dt, 0.8 * f0, 1.2 * f0)[0]
        out[f"{g}_hz"] = f
        out[f"{g}_all_hz"] = [f]
    return out
