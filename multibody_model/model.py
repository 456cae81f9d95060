"""The multibody model's entry point: a Case in, a SimulationResult out (same fields as the
reduced model, its DOFs measured on the multibody state, see :mod:`multibody_model.observe`).

A run has a pre-roll before t = 0 (MultibodyOptions.spin_up_s + settle_s): a static solve
parked (gravity, the loads at t = 0, cable preload), a smooth spin-up to the case's speed and a
settling time at speed, the loads held at their t = 0 values, the controller on. During the
settling the cables' reference lengths are moved so each tension approaches T_cab (the cable is
tensioned in operation; a preload on the undeformed blade would drop because the cable
compresses the outer blade), and then left alone for CALIBRATION_FREE_S: the tension at t = 0
is the settled state's, reported beside T_cab (a calibration, not a check). The azimuth at
t = 0 is the case's azimuth0.
"""
from __future__ import annotations

import sys
import time
from dataclasses import replace

import numpy as np

import exudyn as exu

from turbine.case import Case
from turbine.constants import RPM_TO_RAD_S
from turbine.errors import Interrupted, SolverError, interrupt_signal
from turbine.result import ACTUATOR_NAMES, DOF_NAMES, UNCONTROLLED_DOF_NAMES, SimulationResult, package_version

from ._exudyn import FAST_BUILD
from .assembly import MultibodyOptions, build_assembly
from .driver import CALIBRATION_FREE_S, MAX_DISPLACEMENT_M, StepDriver

__all__ = ["simulate", "MAX_DISPLACEMENT_M", "CALIBRATION_FREE_S", "simulation_settings", "quiet_settings",
           "spin_angle"]

UNCONTROLLED = UNCONTROLLED_DOF_NAMES
ACTUATORS = ACTUATOR_NAMES


def spin_angle(omega: float, t_pre: float, t_ramp: float) -> float:
    """Rotor angle [rad] turned during the pre-roll (smoothstep ramp of length t_ramp, then at
    speed): the ramp's mean speed is omega / 2."""
    return omega * (0.5 * t_ramp + (t_pre - t_ramp))


def quiet_settings() -> exu.SimulationSettings:
    """Exudyn settings with every file output off (solution, sensors, restart, solver
    information): a run leaves nothing in the working folder."""
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.solution.file.writeInitialValues = False
    ss.solution.sensors.active = False
    ss.solution.sensors.writePeriod = 1e9
    ss.solution.restart.write = False
    ss.solution.solverInformationFileName = ""
    ss.timeIntegration.verboseMode = 0
    ss.staticSolver.verboseMode = 0
    return ss


def simulation_settings(dt: float, t_end: float, rho: float, rel_tol: float = 1e-6,
                        abs_tol: float = 1e-3, threads: int = 1) -> exu.SimulationSettings:
    ss = quiet_settings()
    ti = ss.timeIntegration
    ti.numberOfSteps = max(1, int(round(t_end / dt)))
    ti.endTime = t_end
    ti.adaptiveStep = False
    ti.generalizedAlpha.spectralRadius = rho
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.relativeTolerance = rel_tol
    ti.newton.absoluteTolerance = abs_tol
    ss.parallel.numberOfThreads = threads
    ti.newton.useModifiedNewton = True
    ti.newton.modifiedNewtonContractivity = 0.8   # fewer Jacobians (numerical, the main cost)
    ti.newton.maxIterations = 25
    ti.verboseMode = 0
    ss.show.computationTime = True    # fills the solver's timers (nothing is printed at verboseMode 0)
    ss.show.statistics = False
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return ss


def simulate(case: Case, options: MultibodyOptions | None = None, raise_on_failure: bool = False,
             q_pulse: dict | None = None) -> SimulationResult:
    """Run the case on the multibody model.

    q_pulse (for free-decay identification): {'blade_in': N, 'blade_out': N, 'duration_s': s,
    'pattern': (a1, a2, a3)} a tip force a_i (blade_in e_j + blade_out X) on blade i over the
    first duration_s after t = 0.
    """
    opt = options or MultibodyOptions()
    omega = case.rpm * RPM_TO_RAD_S
    t_pre = opt.spin_up_s + opt.settle_s
    m_req = opt.step_multiple
    if case.n_steps % m_req or abs(t_pre / (case.dt_s * m_req) - round(t_pre / (case.dt_s * m_req))) > 1e-9:
        opt = replace(opt, step_multiple=1)     # the run or the pre-roll is not a whole number of long steps
    psi_start = case.azimuth0_rad - spin_angle(omega, t_pre, opt.spin_up_s)
    r_st = case.loads.distributed["r_m"] if case.loads is not None and case.loads.distributed else None
    asm = build_assembly(case.turbine, case.devices, psi_start=psi_start, options=opt,
                         gravity=case.gravity, damper_gravity=case.damper_gravity, station_r_m=r_st,
                         two_way=case.aero == "two-way")
    drv = StepDriver(case, asm, opt, t_pre)
    mbs = asm.mbs
    wall0 = time.perf_counter()
    drv.t_now = -t_pre
    drv.set_loads(0, psi_start)
    mbs.SetPreStepUserFunction(drv.pre_step)
    ss = simulation_settings(case.dt_s * opt.step_multiple, t_pre + case.duration_s, opt.spectral_radius, opt.newton_rel_tol,
                             opt.newton_abs_tol, opt.threads)
    drv.pulse = q_pulse
    failed = False
    solver = exu.MainSolverImplicitSecondOrder()
    try:
        done = solver.SolveSystem(mbs, ss)
    except BaseException as e:    # incl. the SystemExit a signal handler raises inside the step hook
        done = False
        if interrupt_signal() is not None:
            drv.fail_t = mbs.systemData.GetTime() - t_pre
            drv.fail_msg = f"interrupted by signal {interrupt_signal()} at t = {drv.fail_t:.3f} s"
        elif not isinstance(e, Exception):
            raise
        if drv.fail_t is None:
            drv.fail_t = mbs.systemData.GetTime() - t_pre
            drv.fail_msg = f"solver failure at t = {drv.fail_t:.3f} s: {str(e).splitlines()[0] if str(e) else type(e).__name__}"
    if drv.fail_t is None and not done:
        drv.fail_t = mbs.systemData.GetTime() - t_pre
        drv.fail_msg = f"solver stopped at t = {drv.fail_t:.3f} s (Newton did not converge)"
    if drv.fail_t is None:
        drv.finish()
    else:
        failed = True
    drv.fill_between_steps()
    if opt.progress:
        print("", file=sys.stderr)
    wall = time.perf_counter() - wall0
    interrupted = interrupt_signal() is not None and drv.fail_msg.startswith("interrupted")
    if failed and not interrupted and opt.step_multiple > 1 and "Newton" in drv.fail_msg:
        # the long step can fail where an end stop is hit hard (its 50 Hz contact in one step):
        # the case is run again at the case's own dt
        res = simulate(case, replace(opt, step_multiple=1), raise_on_failure=raise_on_failure, q_pulse=q_pulse)
        res.meta["step_fallback"] = f"at {case.dt_s * opt.step_multiple:g} s: {drv.fail_msg}; run again at {case.dt_s:g} s"
        res.meta["wall_s"] += wall
        return res
    if failed and raise_on_failure and not interrupted:
        raise SolverError(drv.fail_msg, float(drv.fail_t))
    t = case.time_s
    n_ok = t.size if not failed else int(np.sum(np.all(np.isfinite(drv.q), axis=1)))
    names = DOF_NAMES if case.devices.has_dampers else UNCONTROLLED
    cols = [DOF_NAMES.index(n) for n in names]
    meta = dict(case.meta, wall_s=wall, inputs_hash=case.inputs_hash(), n_elements=opt.n_elements, blade=opt.blade,
                solver_step_s=case.dt_s * opt.step_multiple,
                version=package_version(), exudyn_build="fast" if FAST_BUILD else "checked",
                cable_model_multibody=opt.cable if case.devices.has_cables else None, pre_roll_s=t_pre,
                sections=dict(source=asm.sections.source, notes=list(asm.sections.notes)))
    if case.devices.has_dampers:
        meta["stroke_exceeded"] = bool(drv.stop_hits.any())
        meta["stroke_exceeded_first_s"] = drv.stop_first_s
        meta["stop_hits"] = drv.stop_hits.tolist()
    tm = solver.timer
    meta["solver"] = dict(steps=int(solver.it.currentStepIndex), newton_iterations=int(solver.it.newtonStepsCount),
                          jacobians=int(solver.it.newtonJacobiCount),
                          time_s={k: float(getattr(tm, k)) for k in ("jacobianODE2", "ODE2RHS", "factorization",
                                                                     "massMatrix", "newtonIncrement", "python",
                                                                     "reactionForces", "total")})
    if drv.t_init_tension is not None:
        meta["initial_tension_N"] = drv.t_init_tension.tolist()
    if drv.cable_len_ref is not None:
        # what a preload on the undeformed blade (reference length l - T/k) would have given at t = 0
        k_c = asm.cable_stiffness_n_m
        t0_ten = drv.t_init_tension if drv.t_init_tension is not None else drv.t_cab
        meta["preload_only_tension_N"] = (t0_ten - drv.cable_k_eff * (drv.cable_len_ref0 - drv.cable_len_ref)).tolist()
        meta["cable_stiffness_N_m"] = k_c.tolist()
        meta["cable_shortening_m"] = (drv.cable_len_ref0 - drv.cable_len_ref).tolist()
    ok_f = np.isfinite(drv.frames_t)
    meta["frames"] = dict(t=drv.frames_t[ok_f], blades=drv.frames_blades[ok_f],
                          dampers=drv.frames_dampers[ok_f] if case.devices.has_dampers else None,
                          has_cables=bool(asm.cables))
    result = SimulationResult(
        model="multibody", t=t[:n_ok], q=drv.q[:n_ok, cols].T.copy(), qd=drv.qd[:n_ok, cols].T.copy(),
        dof_names=names, u=drv.u[:n_ok].T.copy() if case.devices.has_dampers else np.zeros((0, n_ok)),
        actuator_names=ACTUATORS if case.devices.has_dampers else (),
        cable_force=drv.cable_force[:n_ok].T.copy(), cable_tension=drv.tension[:n_ok].T.copy(),
        params=dict(device=case.devices.kind, rpm=case.rpm, cable=case.cable_model, dt_s=case.dt_s,
                    duration_s=case.duration_s, n_elements=opt.n_elements, multibody_cable=opt.cable),
        meta=meta, failed=failed, message=drv.fail_msg)
    if interrupted:
        result.meta["interrupted"] = True
        raise Interrupted(drv.fail_msg, interrupt_signal(), result)
    return result
