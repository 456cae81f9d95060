"""The improved reduced model's entry point: a Case in, a SimulationResult out (in the paper's
twelve DOFs, so validation reads it as it reads every model)."""
from __future__ import annotations

import time

import numpy as np

from turbine.case import Case
from turbine.errors import ModelInputError, SolverError
from turbine.result import ACTUATOR_NAMES, DOF_NAMES, SimulationResult, package_version

from ..integrator import STATUS_DIVERGED, STATUS_NEWTON, STATUS_NONFINITE
from ..model import MAX_DISPLACEMENT_M, _command_offsets
from .aero import aero_tables, no_aero
from .basis import DEFAULT_N_MODES
from .integrator import cable_forces, newmark_improved, step_tables
from .system import ImprovedSystem, improved_system

__all__ = ["system_for", "simulate", "integrate", "static_equilibrium", "generalized_forces"]


def system_for(case: Case, n_modes: int = DEFAULT_N_MODES) -> ImprovedSystem:
    return improved_system(case.turbine, case.devices, case.rpm, case.gravity, case.damper_gravity,
                           case.azimuth0_rad, case.cable_model, n_modes)


def generalized_forces(case: Case, s: ImprovedSystem, t: np.ndarray) -> np.ndarray:
    """(n_t, n) the loads on the coordinates: the blades' distributed pT, pN on each coupled mode
    (a_k in plane, b_k out of plane, as Eq. 37-43 do on the paper's shapes); the nacelle's and the
    dampers' generalized loads as given."""
    F = np.zeros((t.size, s.n))
    if case.loads is None:
        return F
    values = case.loads.on_grid(t)
    blade_named = [k for k in values if k.startswith("q") and k[1].isdigit()]
    if blade_named and (case.loads.distributed is None or "pN" not in case.loads.distributed):
        raise ModelInputError("the improved reduced model needs the loads along the span (turbine.loads.make_loads): "
                              "its blade coordinates are coupled modes, not the paper's shapes")
    if case.loads.distributed is not None and "pN" in case.loads.distributed:
        span = np.asarray(case.loads.distributed["r_m"], dtype=float)
        w_in, w_out = s.basis.station_weights(span)
        pT, pN = case.loads.distributed_on_grid("pT", t), case.loads.distributed_on_grid("pN", t)
        nb = s.basis.n_modes
        ns = span.size
        blades = pT.reshape(-1, ns) @ w_in + pN.reshape(-1, ns) @ w_out        # (n_t * 3, n)
        F[:, :3 * nb] = blades.reshape(t.size, 3 * nb)
    for name, v in values.items():
        if name in ("qn_in", "qn_out", "dn_in", "d1", "d2", "d3"):
            if name in s.names:
                F[:, s.names.index(name)] += v
        elif name not in DOF_NAMES:
            raise KeyError(f"loads name an unknown DOF {name!r}")
    return F


def _gains(case: Case, s: ImprovedSystem):
    """The controller's (4, 24) gain on the paper's DOFs as gains on the coordinates."""
    c = case.controller
    if c is None:
        return np.zeros((4, s.n)), np.zeros((4, s.n))
    if c.gain_table is not None or c.estimator is not None:
        raise ModelInputError("controller (--observer kalman, or a periodic gain table): the improved reduced model "
                              "applies a constant full-state gain only (--observer none); the LQG loop and periodic "
                              "gains run in the paper's model and the multibody (--reduced paper)")
    G = np.asarray(c.gain, dtype=float)
    return np.ascontiguousarray(G[:, :12] @ s.observe), np.ascontiguousarray(G[:, 12:] @ s.observe)


def _cable_arrays(s: ImprovedSystem):
    c = s.cable
    a_tip, _ = s.basis.values(s.basis.length_m)
    return (int(c["model"]), c["tension"], c["length"], a_tip, np.ascontiguousarray(c["dy"]),
            np.ascontiguousarray(c["dz"]), np.ascontiguousarray(c["outer"]), np.ascontiguousarray(c["slope0"]),
            3 * s.basis.n_modes)


def _cable_tangent(s: ImprovedSystem) -> np.ndarray:
    """d(f_cable)/dq at rest (n x n)."""
    fc, J = np.zeros(s.n), np.zeros((s.n, s.n))
    cable_forces(np.zeros(s.n), *_cable_arrays(s), fc, J)
    return J


def static_equilibrium(s: ImprovedSystem, t: float, F: np.ndarray, Gq=None, u0=None,
                       with_forcing: bool = True) -> np.ndarray:
    """q with K(t) q = f0(t) + F + f_cable(q) + B (u0 - Gq q) (Newton on the cables)."""
    _, _, K = s.mck(t)
    if Gq is not None:
        K = K + s.B @ Gq
    f = F + (s.forcing(t) if with_forcing else 0.0) + (s.B @ u0 if u0 is not None else 0.0)
    cab = _cable_arrays(s)
    q = np.zeros(s.n)
    for _ in range(50):
        fc, J = np.zeros(s.n), np.zeros((s.n, s.n))
        cable_forces(q, *cab, fc, J)
        dq = np.linalg.solve(K - J, f + fc - K @ q)
        q += dq
        if np.max(np.abs(dq)) < 1e-12 * (1.0 + np.max(np.abs(q))):
            return q
    raise SolverError("static equilibrium did not converge (cable nonlinearity)", float(t))


def _lift(s: ImprovedSystem, q_obs: np.ndarray, base: np.ndarray) -> np.ndarray:
    """The coordinates nearest `base` in the kinetic metric whose paper DOFs are q_obs."""
    M, _, _ = s.mck(0.0)
    P = s.observe[s.observed_rows()]
    Minv_Pt = np.linalg.solve(M, P.T)
    return base + Minv_Pt @ np.linalg.solve(P @ Minv_Pt, q_obs - P @ base)


def integrate(s: ImprovedSystem, dt_s: float, n_steps: int, F: np.ndarray, q: np.ndarray, v: np.ndarray,
              Gq: np.ndarray, Gv: np.ndarray, u0: np.ndarray, u_lim: np.ndarray, aero=None):
    """The integrator's histories in the coordinates: (q, v, u, cable force, status, failing step,
    corrective solves) (integrator.newmark_improved); aero: aero.aero_tables for two-way loads."""
    aero = aero if aero is not None else no_aero(s.n)
    X0, Xc, Xs = (np.ascontiguousarray(np.stack([X[k] for k in "MCK"])) for X in (s.X0, s.Xc, s.Xs))
    obs = np.ascontiguousarray(s.observe[s.observed_rows()])
    return newmark_improved(
        X0, Xc, Xs, np.ascontiguousarray(s.fs), s.omega, s.psi0, np.ascontiguousarray(s.B), dt_s, n_steps,
        np.ascontiguousarray(F), q, v, Gq, Gv, u0, u_lim, *_cable_arrays(s), obs, MAX_DISPLACEMENT_M,
        *step_tables(s, dt_s, Gq, Gv, _cable_tangent(s), aero[-1]), *aero)


def simulate(case: Case, q0: np.ndarray | None = None, v0: np.ndarray | None = None,
             raise_on_failure: bool = False, n_modes: int = DEFAULT_N_MODES) -> SimulationResult:
    """Integrate the case. q0, v0: a start in the paper's active DOFs (e.g. another model's state),
    lifted onto the coupled modes (the static state, then the least kinetic-energy correction)."""
    s = system_for(case, n_modes)
    t = case.time_s
    aero = aero_tables(s, case.loads.derivatives, case.loads.wind_on_grid(t)) if case.aero == "two-way" else None
    F = generalized_forces(case, s, t)
    Gq, Gv = _gains(case, s)
    u0 = np.ascontiguousarray(_command_offsets(case, t), dtype=float)
    q = np.zeros(s.n)
    initial = case.initial
    if case.initial == "static":
        try:
            q = static_equilibrium(s, 0.0, F[0], Gq, u0[0])
        except (SolverError, np.linalg.LinAlgError):
            initial = "rest (no static equilibrium found)"
    if q0 is not None:
        q = _lift(s, np.asarray(q0, dtype=float), q)
    v = _lift(s, np.asarray(v0, dtype=float), np.zeros(s.n)) if v0 is not None else np.zeros(s.n)
    u_lim = np.full(4, np.inf)
    if case.devices.has_dampers:
        u_lim[:3] = [b.force_limit_n for b in case.devices.blade]
        u_lim[3] = case.devices.nacelle.force_limit_n
    obs = np.ascontiguousarray(s.observe[s.observed_rows()])
    t0 = time.perf_counter()
    qh, vh, uh, fch, status, fail, n_solves = integrate(s, case.dt_s, case.n_steps, F, q, v, Gq, Gv, u0, u_lim,
                                                                  aero)
    wall = time.perf_counter() - t0
    n_ok = t.size if status == 0 else max(fail, 0)
    q_obs, v_obs = obs @ qh[:n_ok].T, obs @ vh[:n_ok].T
    names = s.observed_names
    message = ""
    if status != 0:
        k = min(fail, t.size - 1)
        row = obs @ qh[k]
        worst = names[int(np.nanargmax(np.where(np.isfinite(row), np.abs(row), np.inf)))]
        what = {STATUS_NONFINITE: "NaN or Inf in the state", STATUS_DIVERGED:
                f"|displacement| above {MAX_DISPLACEMENT_M:g} m (divergence)",
                STATUS_NEWTON: "Newton iteration did not converge"}[status]
        message = f"{what} at t = {t[k]:.3f} s, DOF {worst}"
        if raise_on_failure:
            raise SolverError(message, float(t[k]), worst)
    tension = np.zeros((3, n_ok))
    if case.devices.has_cables:
        tension[:] = np.array([b.cable_tension_n for b in case.devices.blade])[:, None]
    meta = dict(case.meta, wall_s=wall, inputs_hash=case.inputs_hash(), status=int(status), initial=initial,
                version=package_version(), reduced="improved", n_modes=s.basis.n_modes,
                corrective_solves_per_step=n_solves / max(case.n_steps, 1))
    if case.devices.has_dampers and n_ok:
        strokes = q_obs[[names.index(f"d{i + 1}") for i in range(3)]]
        lim = np.array([b.stroke_limit_m for b in case.devices.blade])[:, None]
        over = np.abs(strokes) > lim
        meta["stroke_exceeded"] = bool(over.any())
        meta["stroke_exceeded_first_s"] = float(t[np.argmax(over.any(axis=0))]) if over.any() else None
    return SimulationResult(
        model="reduced", t=t[:n_ok], q=q_obs, qd=v_obs, dof_names=names,
        u=uh[:n_ok].T.copy() if case.devices.has_dampers else np.zeros((0, n_ok)),
        actuator_names=ACTUATOR_NAMES if case.devices.has_dampers else (),
        cable_force=fch[:n_ok].T.copy(), cable_tension=tension,
        params=dict(device=case.devices.kind, rpm=case.rpm, cable=case.cable_model, aero=case.aero,
                    dt_s=case.dt_s, duration_s=case.duration_s, reduced="improved"),
        meta=meta, failed=status != 0, message=message)
