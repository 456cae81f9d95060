"""The reduced model's entry point: a Case in, a SimulationResult out."""
from __future__ import annotations

import time

import numpy as np

from turbine.aero_coupling import modal_weights
from turbine.case import Case
from turbine.errors import SolverError
from turbine.result import SimulationResult, package_version

from . import matrices as mx
from .dofs import ACTUATORS, ALL_DOFS, D, DN_IN
from .held_control import no_estimator
from .integrator import STATUS_DIVERGED, STATUS_NEWTON, STATUS_NONFINITE, newmark, one_way_arguments
from .parameters import ModelOptions, build_parameters
from .signals import estimator_arguments
from .statespace import ReducedSystem

__all__ = ["parameters_for", "system_for", "simulate", "static_equilibrium", "MAX_DISPLACEMENT_M"]

MAX_DISPLACEMENT_M = 200.0
"""A displacement above this (three blade lengths) is divergence, not a response."""


def parameters_for(case: Case) -> np.ndarray:
    opts = ModelOptions(cable=case.cable_model, damper_gravity=case.damper_gravity,
                        gravity=case.gravity, azimuth0_rad=case.azimuth0_rad)
    return build_parameters(case.turbine, case.devices, case.rpm, opts)


def system_for(case: Case) -> ReducedSystem:
    return ReducedSystem(parameters_for(case), case.devices.has_dampers)


def _external_forces(case: Case, t: np.ndarray) -> np.ndarray:
    F = np.zeros((t.size, 12))
    if case.loads is None:
        return F
    for name, v in case.loads.on_grid(t).items():
        if name not in ALL_DOFS:
            raise KeyError(f"loads name an unknown DOF {name!r}")
        F[:, ALL_DOFS.index(name)] = v
    return F


def _two_way_inputs(case: Case, t: np.ndarray):
    """The integrator's two-way arguments: station winds on the run's grid, the derivative
    table, the modal weights of this blade's shapes (empty arrays for one-way)."""
    if case.aero != "two-way":
        return one_way_arguments()
    tab = case.loads.derivatives
    b = case.turbine.blade
    wts = modal_weights(tab.span_m, b.phi_in, b.phi_out)
    return case.loads.wind_on_grid(t), tab.values, tab.wind0_m_s, tab.dwind_m_s, wts


def static_equilibrium(p: np.ndarray, active: np.ndarray, t: float, F: np.ndarray,
                       G: np.ndarray | None = None, u0: np.ndarray | None = None,
                       u_dof: np.ndarray | None = None, with_forcing: bool = True) -> np.ndarray:
    """q (12,) with K(t) q = f0(t) + F + f_cable(q) + B u, u = u0 - G_q q (zero velocity).

    Newton's method on the cables' nonlinearity; inactive DOFs stay zero.
    """
    M, C, K = (np.zeros((12, 12)) for _ in range(3))
    mx.assemble(float(t), p, M, C, K)
    f0 = np.zeros(12)
    if with_forcing:
        mx.forcing(float(t), p, f0)
    ix = np.ix_(active, active)
    Kc = K.copy()
    if G is not None:
        for k in range(4):
            if u_dof[k] >= 0:
                Kc[u_dof[k], :] += G[k, :12]
    q = np.zeros(12)
    for _ in range(50):
        fc = np.zeros(12)
        J = np.zeros((12, 12))
        mx.cable_forces(q, p, fc, J, True)
        r = Kc @ q - f0 - F - fc
        if G is not None and u0 is not None:
            for k in range(4):
                if u_dof[k] >= 0:
                    r[u_dof[k]] -= u0[k]
        dq = np.linalg.solve((Kc - J)[ix], -r[active])
        q[active] += dq
        if np.max(np.abs(dq)) < 1e-12 * (1.0 + np.max(np.abs(q))):
            return q
    raise SolverError("static equilibrium did not converge (cable nonlinearity)", float(t))


def _periodic_gain(case: Case, t: np.ndarray):
    """(dG (n, 4, 24), index of each step) of a periodic gain, or empty arrays."""
    c = case.controller
    if c is None or c.gain_table is None:
        return np.zeros((0, 4, 24)), np.zeros(t.size, dtype=np.int64)
    dG = np.ascontiguousarray(np.asarray(c.gain_table, dtype=float) - np.asarray(c.gain)[None])
    n = dG.shape[0]
    idx = (np.floor(np.mod(t, c.gain_period_s) / c.gain_period_s * n).astype(np.int64)) % n
    return dG, idx


def _command_offsets(case: Case, t: np.ndarray) -> np.ndarray:
    """u0 at each step (n_t, 4): u = u0 - G x - dG_held x must be -K(t) (x - x_ref(t)), so u0
    holds G x_ref(t) and, with a periodic gain, the held departure's dG(t_prev) x_ref(t_prev)
    (the integrator applies dG from the step's start state: t = 0 at step 0, the previous step's
    time after)."""
    c = case.controller
    if c is None:
        return np.zeros((t.size, 4))
    u0 = c.offsets(t)
    if c.gain_table is not None:
        dG, idx = _periodic_gain(case, t)
        prev = np.concatenate([[0], np.arange(t.size - 1)])
        x_prev = c.reference_at(t[prev])
        u0 = u0 + np.einsum("kij,kj->ki", dG[idx[prev]], x_prev)
    return u0


def simulate(case: Case, q0: np.ndarray | None = None, v0: np.ndarray | None = None,
             raise_on_failure: bool = False) -> SimulationResult:
    """Integrate the case (Newmark average acceleration, see integrator.py).

    q0, v0: initial displacements/velocities over the active DOFs (default rest).
    A run that diverges or produces NaN is returned with failed=True and a message naming
    the time and the DOF (or raises SolverError if raise_on_failure).
    """
    sys_ = system_for(case)
    p = sys_.p
    t = case.time_s
    F = _external_forces(case, t)
    pinned = np.ones(12, dtype=bool)
    pinned[sys_.active] = False
    q0f = np.zeros(12)
    v0f = np.zeros(12)
    if q0 is not None:
        q0f[sys_.active] = q0
    if v0 is not None:
        v0f[sys_.active] = v0
    G = case.controller.gain if case.controller is not None else np.zeros((4, 24))
    est = no_estimator()
    if case.controller is not None and case.controller.estimator is not None:
        G, est, u0 = estimator_arguments(case, t)       # the LQG loop (reduced_model/signals.py)
    else:
        u0 = _command_offsets(case, t)
    u_dof = np.array([*D, DN_IN], dtype=np.int64) if case.devices.has_dampers else np.full(4, -1, np.int64)
    initial = case.initial
    if q0 is None and case.initial == "static":
        try:
            q0f = static_equilibrium(p, sys_.active, 0.0, F[0], G, u0[0], u_dof)
        except (SolverError, np.linalg.LinAlgError):
            initial = "rest (no static equilibrium found)"
    u_lim = np.full(4, np.inf)
    if case.devices.has_dampers:
        u_lim[:3] = [b.force_limit_n for b in case.devices.blade]
        u_lim[3] = case.devices.nacelle.force_limit_n
    t0 = time.perf_counter()
    wind, tab, w0, dw, wts = _two_way_inputs(case, t)
    qh, vh, uh, fch, status, fail = newmark(p, pinned, case.dt_s, case.n_steps, F, q0f, v0f,
                                            np.ascontiguousarray(G, dtype=float), u_lim, u_dof,
                                            MAX_DISPLACEMENT_M, np.ascontiguousarray(u0, dtype=float),
                                            wind, tab, w0, dw, wts, *_periodic_gain(case, t), est)
    wall = time.perf_counter() - t0
    n_ok = t.size if status == 0 else max(fail, 0)
    message = ""
    if status != 0:
        row = qh[min(fail, t.size - 1)]
        worst = int(np.nanargmax(np.where(np.isfinite(row), np.abs(row), np.inf)))
        what = {STATUS_NONFINITE: "NaN or Inf in the state", STATUS_DIVERGED:
                f"|displacement| above {MAX_DISPLACEMENT_M:g} m (divergence)",
                STATUS_NEWTON: "Newton iteration did not converge"}[status]
        message = f"{what} at t = {t[min(fail, t.size - 1)]:.3f} s, DOF {ALL_DOFS[worst]}"
        if raise_on_failure:
            raise SolverError(message, float(t[min(fail, t.size - 1)]), ALL_DOFS[worst])
    act = sys_.active
    tension = np.zeros((3, n_ok))
    if case.devices.has_cables:
        tension[:] = np.array([b.cable_tension_n for b in case.devices.blade])[:, None]
    meta = dict(case.meta, wall_s=wall, inputs_hash=case.inputs_hash(), status=int(status), initial=initial,
                version=package_version())
    strokes = qh[:n_ok][:, D] if case.devices.has_dampers else np.zeros((n_ok, 0))
    if case.devices.has_dampers and n_ok:
        lim = np.array([b.stroke_limit_m for b in case.devices.blade])
        over = np.abs(strokes) > lim
        meta["stroke_exceeded"] = bool(over.any())
        meta["stroke_exceeded_first_s"] = float(t[np.argmax(over.any(axis=1))]) if over.any() else None
    return SimulationResult(
        model="reduced", t=t[:n_ok], q=qh[:n_ok, act].T.copy(), qd=vh[:n_ok, act].T.copy(),
        dof_names=sys_.dof_names, u=uh[:n_ok].T.copy() if case.devices.has_dampers else np.zeros((0, n_ok)),
        actuator_names=ACTUATORS if case.devices.has_dampers else (),
        cable_force=fch[:n_ok].T.copy(), cable_tension=tension,
        params=dict(device=case.devices.kind, rpm=case.rpm, cable=case.cable_model, aero=case.aero,
                    dt_s=case.dt_s, duration_s=case.duration_s),
        meta=meta, failed=status != 0, message=message)
