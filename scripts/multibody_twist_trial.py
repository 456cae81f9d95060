"""A trial, outside the package: the multibody's two-way coupling with the sections' elastic twist
in the angle of attack, and the loaded and undeformed collective edge decays it gives
(validation/damping.py; 12 m/s, 12.1 rpm, pitch 0). docs/openfast.md, "Free decays", quotes it.

Each blade node's elastic twist: its rotation about the root-to-tip axis relative to the root
section, less the same in the reference configuration (the structural twist; positive toward
feather: the deck's twist falls from 13.3 deg at the root to 0 at the tip and this measure gives
-0.23 rad there). Interpolated to the aerodynamic stations, times d(pN, pT)/d(pitch) of the
frozen-induction loads at the steady state (turbine/aero_damping.py), added to the nodal loads
from the step's start state (explicit: a one-step lag). The driver is patched, not changed: the
term belongs in multibody_model/aero_coupling.py, implicit.
Run:  python scripts/multibody_twist_trial.py [SIGN]   (SIGN 1: the deck's sense; -1: reversed; 0: off)"""
import sys
import numpy as np
import exudyn as exu
from multibody_model import driver as D
from multibody_model.aero_coupling import interpolation_matrix
from turbine import load_turbine
from turbine.aero_damping import frozen_induction_loads
from turbine.bem import solve_bem
from turbine.constants import PAPER_ROTOR_SPEED_RPM, RPM_TO_RAD_S
from turbine.loads import aero_for
from validation.damping import steady_case, decay_damping

SIGN = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
ROT, POS = exu.OutputVariableType.RotationMatrix, exu.OutputVariableType.Position
REF = exu.ConfigurationType.Reference
tb = load_turbine()
aero = aero_for(tb)
omega = PAPER_ROTOR_SPEED_RPM * RPM_TO_RAD_S
U = np.full(aero.span_m.size, 12.0)
res = solve_bem(aero, U, omega, 0.0)
dth = 1e-4
(np_, tp), (nm, tm) = (frozen_induction_loads(aero, res.a, res.a_prime, U, omega, s * dth) for s in (1, -1))
DPN, DPT = (np_ - nm) / (2 * dth), (tp - tm) / (2 * dth)      # [N/m per rad of pitch toward feather]
orig = D.StepDriver.set_loads


def twist_of(mbs, nodes, cfg=None):
    kw = {} if cfg is None else {"configuration": cfg}
    Rroot = np.array(mbs.GetNodeOutput(nodes[0], ROT, **kw)).reshape(3, 3)
    p0 = np.array(mbs.GetNodeOutput(nodes[0], POS, **kw))
    out = np.zeros(len(nodes))
    e = np.array(mbs.GetNodeOutput(nodes[-1], POS, **kw)) - p0
    e_loc = Rroot.T @ (e / np.linalg.norm(e))
    for k, n in enumerate(nodes):
        A = Rroot.T @ np.array(mbs.GetNodeOutput(n, ROT, **kw)).reshape(3, 3)
        w = 0.5 * np.array([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])
        out[k] = w @ e_loc
    return out


def set_loads(self, k_step, psi, omega_=0.0):
    asm, mbs = self.asm, self.asm.mbs
    if not hasattr(self, "_tw0"):
        self._tw0 = [twist_of(mbs, nodes, REF) for nodes in asm.blade_nodes]
        xs = np.asarray(self.case.loads.distributed["r_m"], float)
        self._N = interpolation_matrix(np.asarray(self._x_nodes), xs)
    carrier = asm.carrier_force

    def with_twist(f, turned):
        f = f.copy()
        lc = asm.load_coord
        for i, nodes in enumerate(asm.blade_nodes):
            th = SIGN * (twist_of(mbs, nodes) - self._tw0[i])[: lc.shape[1]]
            th_s = self._N @ th
            fn, ft = asm.load_weights @ (DPN * th_s), asm.load_weights @ (DPT * th_s)
            ps = psi + 2 * np.pi * i / 3
            f[lc[i, :, 0]] += fn
            f[lc[i, :, 1]] += ft * np.cos(ps)
            f[lc[i, :, 2]] -= ft * np.sin(ps)
        return carrier(f, turned)
    asm.carrier_force = with_twist
    try:
        orig(self, k_step, psi, omega_)
    finally:
        asm.carrier_force = carrier


orig_init = D.StepDriver.__init__


def init(self, *a, **k):
    orig_init(self, *a, **k)
    self._x_nodes = self.asm.sections.x_nodes_m


if SIGN != 0:
    D.StepDriver.__init__ = init
    D.StepDriver.set_loads = set_loads
print("dpN/dtheta at 75 % span", np.interp(0.75 * tb.blade_length_m, aero.span_m, DPN), "N/m/rad", flush=True)
for loaded in (True, False):
    c = steady_case(tb, 12.0, PAPER_ROTOR_SPEED_RPM, pitch_deg=0.0, mean_loads=loaded)
    r = decay_damping("multibody", c, modes=("edge",))
    print(SIGN, "loaded" if loaded else "undeformed", {k: round(v, 4) for k, v in r["edge"].items()}, flush=True)
