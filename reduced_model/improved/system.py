"""The improved reduced model's equations: M(t) q'' + C(t) q' + K(t) q = f0(t) + F + f_cable + B u.

The same energies as the paper's model (docs/improved_model.md, checked against the symbolic
derivation in reduced_model/improved/derivation.py), with each blade's displacement a sum over
its coupled modes (basis.py), and one term the paper's model lacks: the blade dampers' centrifugal
pull tensions the blade inboard of them (without it the reduced models' flap response under a TMD
rises 36 % in the 0.6-0.78 Hz band where the multibody's does not). Coordinates, n modes a blade:

    [eta_1 (n), eta_2 (n), eta_3 (n), d1, d2, d3, qn_in, dn_in, qn_out]

Every matrix is a sum of azimuth harmonics, X(t) = X0 + sum_i (cos Psi_i Xc_i + sin Psi_i Xs_i):
the blades couple to the nacelle's side-to-side motion through cos/sin Psi_i, gravity's
stiffness goes with cos Psi_i and its load with sin Psi_i. Results are reported in the paper's
twelve DOFs (turbine/result.py): a blade's tips are sum_k a_k(L) eta_k and sum_k b_k(L) eta_k.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from turbine.constants import GRAVITY_M_S2, MAX_ROTOR_SPEED_RPM, RPM_TO_RAD_S
from turbine.errors import ModelInputError, check_range
from turbine.result import DOF_NAMES, UNCONTROLLED_DOF_NAMES

from .basis import DEFAULT_N_MODES, CoupledBasis, coupled_basis

__all__ = ["ImprovedSystem", "improved_system", "CABLE_CODES", "basis_of"]

CABLE_CODES = {"none": 0, "paper": 1, "consistent": 2, "consistent_compressed": 3, "consistent_compressed_tilt": 4}

_BASES: dict = {}


def basis_of(turbine, n_modes: int = DEFAULT_N_MODES) -> CoupledBasis:
    """The turbine's coupled basis (computed once per turbine and size)."""
    key = (id(turbine.sections), n_modes, turbine.blade.damping_ratio_in, turbine.blade.damping_ratio_out)
    if key not in _BASES:
        b = turbine.blade
        _BASES[key] = (turbine.sections, coupled_basis(turbine.sections, b.damping_ratio_in, b.damping_ratio_out,
                                                       n_modes))
    return _BASES[key][1]


@dataclass
class ImprovedSystem:
    """Harmonic coefficient matrices of one configuration on its active coordinates."""
    basis: CoupledBasis
    omega: float
    psi0: float
    active: np.ndarray          # indices into the full coordinates
    names: tuple                # the active coordinates' names
    X0: dict                    # 'M', 'C', 'K' -> (n, n)
    Xc: dict                    # -> (3, n, n), times cos Psi_i
    Xs: dict                    # -> (3, n, n), times sin Psi_i
    fs: np.ndarray              # (3, n) load times sin Psi_i
    B: np.ndarray               # (n, 4) actuators
    observe: np.ndarray         # (12, n) the paper's DOFs from the coordinates
    observed_names: tuple       # the paper's DOF names this configuration reports
    cable: dict                 # cable geometry (cable_forces)
    with_dampers: bool

    @property
    def n(self) -> int:
        return self.active.size

    @property
    def period_s(self) -> float:
        return np.inf if self.omega == 0 else 2 * np.pi / self.omega

    def azimuths(self, t: float) -> np.ndarray:
        return self.omega * t + self.psi0 + 2 * np.pi * np.arange(3) / 3

    def mck(self, t: float):
        psi = self.azimuths(t)
        c, s = np.cos(psi), np.sin(psi)
        return tuple(self.X0[k] + np.tensordot(c, self.Xc[k], 1) + np.tensordot(s, self.Xs[k], 1) for k in "MCK")

    def forcing(self, t: float) -> np.ndarray:
        return np.sin(self.azimuths(t)) @ self.fs

    def state_matrix(self, t: float, damped: bool = True) -> np.ndarray:
        M, C, K = self.mck(t)
        if not damped:
            C = self.gyroscopic(t)
        n = self.n
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -np.linalg.solve(M, K)
        A[n:, n:] = -np.linalg.solve(M, C)
        return A

    def gyroscopic(self, t: float) -> np.ndarray:
        """C(t) without the structural and damper dashpots (the rotation's terms only)."""
        psi = self.azimuths(t)
        return np.tensordot(np.sin(psi), self.Xs["C"], 1)

    def observed_rows(self) -> np.ndarray:
        """The rows of `observe` this configuration reports (its observed_names)."""
        return np.array([DOF_NAMES.index(n) for n in self.observed_names])


def _layout(n: int):
    names = [f"eta{i + 1}_{k + 1}" for i in range(3) for k in range(n)]
    names += ["d1", "d2", "d3", "qn_in", "dn_in", "qn_out"]
    blade = [np.arange(i * n, (i + 1) * n) for i in range(3)]
    return names, blade, 3 * n, 3 * n + 3, 3 * n + 4, 3 * n + 5


def improved_system(turbine, devices, rpm: float, gravity: bool = True, damper_gravity: bool = True,
                    azimuth0_rad: float = 0.0, cable_model: str = "paper",
                    n_modes: int = DEFAULT_N_MODES) -> ImprovedSystem:
    """The matrices of the improved model for this turbine, devices and rotor speed."""
    check_range("rpm", rpm, 0.0, MAX_ROTOR_SPEED_RPM, "rpm")
    bs = basis_of(turbine, n_modes)
    n = bs.n_modes
    names, blade, d0, qn, dn, qno = _layout(n)
    N = len(names)
    om, g = rpm * RPM_TO_RAD_S, (GRAVITY_M_S2 if gravity else 0.0)
    X0 = {k: np.zeros((N, N)) for k in "MCK"}
    Xc = {k: np.zeros((3, N, N)) for k in "MCK"}
    Xs = {k: np.zeros((3, N, N)) for k in "MCK"}
    fs = np.zeros((3, N))
    nac = turbine.nacelle
    m_nac = 3 * bs.m0 + nac.mass_kg
    a_tip, b_tip = bs.values(bs.length_m)
    cable = dict(model=0, tension=np.zeros(3), length=np.ones(3), dy=np.zeros((3, n)), dz=np.zeros((3, n)),
                 outer=np.zeros((3, n, n)), slope0=np.zeros((3, n)))
    if devices.has_dampers:
        if len(devices.blade) != 3 or devices.nacelle is None:
            raise ModelInputError("devices: need three blade dampers and a nacelle damper")
        m_nac += devices.nacelle.mass_kg + sum(bd.mass_kg for bd in devices.blade)
    for i in range(3):
        I = blade[i]
        ix = np.ix_(I, I)
        X0["M"][ix] += bs.mass
        X0["K"][ix] += bs.bending + om**2 * (bs.centrifugal - bs.in_plane_mass)   # Eq. 4 and the softening
        X0["C"][ix] += bs.damping
        Xc["K"][i][ix] += -g * bs.gravity                                         # Eq. 5
        first_in, first_out = bs.first_in.copy(), bs.first_out.copy()
        fs[i, I] += g * bs.first_in                                               # Eq. 47
        if devices.has_dampers:
            bd = devices.blade[i]
            bd.validate(bs.length_m, f"blade {i + 1} damper")
            a0, b0 = bs.values(bd.location_m)
            m, d = bd.mass_kg, d0 + i
            # the damper: a point mass at x0 moving with the blade plus d in plane (Eq. 20)
            X0["M"][ix] += m * (np.outer(a0, a0) + np.outer(b0, b0))
            X0["M"][I, d] += m * a0
            X0["M"][d, I] += m * a0
            X0["M"][d, d] += m
            X0["K"][ix] += -om**2 * m * np.outer(a0, a0)
            # its centrifugal pull (and weight) reaches the hub through the blade inboard of x0: an axial
            # force m (Omega^2 r0 - g cos Psi) there, the same stiffening as the blade's own (Eq. 4-5);
            # the paper's model leaves it out
            inner = bs.inner_slope_matrix(bd.location_m)
            X0["K"][ix] += om**2 * m * (bs.hub_radius_m + bd.location_m) * inner
            Xc["K"][i][ix] += -(1.0 if damper_gravity else 0.0) * g * m * inner
            X0["K"][I, d] += -om**2 * m * a0
            X0["K"][d, I] += -om**2 * m * a0
            X0["K"][d, d] += bd.stiffness_n_m - om**2 * m
            X0["C"][d, d] += bd.damping_n_s_m
            Xc["M"][i][d, qn] += m
            Xc["M"][i][qn, d] += m
            Xs["C"][i][qn, d] += -2 * om * m
            Xc["K"][i][qn, d] += -om**2 * m
            dg = 1.0 if damper_gravity else 0.0
            fs[i, I] += dg * g * m * a0
            fs[i, d] += dg * g * m
            fs[i, qn] += om**2 * m * (bs.hub_radius_m + bd.location_m)
            first_in, first_out = first_in + m * a0, first_out + m * b0
            if bd.cable_tension_n > 0:
                cable["tension"][i] = bd.cable_tension_n
                cable["length"][i] = bs.length_m - bd.location_m
                cable["dy"][i], cable["dz"][i] = a_tip - a0, b_tip - b0
                cable["outer"][i] = bs.outer_slope_matrix(bd.location_m)
                cable["slope0"][i] = bs.in_plane_slopes(bd.location_m)
        # blade-nacelle coupling (Eq. 52-57's a_i, b_i): the nacelle's row carries the rotation's terms
        Xc["M"][i][I, qn] += first_in
        Xc["M"][i][qn, I] += first_in
        Xs["C"][i][qn, I] += -2 * om * first_in
        Xc["K"][i][qn, I] += -om**2 * first_in
        X0["M"][I, qno] += first_out
        X0["M"][qno, I] += first_out
        fs[i, qn] += om**2 * bs.first_moment_axis                                 # sums to zero
    X0["M"][qn, qn] = X0["M"][qno, qno] = m_nac
    X0["K"][qn, qn], X0["K"][qno, qno] = nac.k_side_side_n_m, nac.k_fore_aft_n_m
    X0["C"][qn, qn], X0["C"][qno, qno] = nac.c_side_side_n_s_m, nac.c_fore_aft_n_s_m
    if devices.has_dampers:
        nd = devices.nacelle
        X0["M"][qn, dn] = X0["M"][dn, qn] = X0["M"][dn, dn] = nd.mass_kg
        X0["K"][dn, dn], X0["C"][dn, dn] = nd.stiffness_n_m, nd.damping_n_s_m
        if devices.has_cables:
            if cable_model not in CABLE_CODES or cable_model == "none":
                raise ModelInputError(f"cable = {cable_model!r} is not one of {', '.join(list(CABLE_CODES)[1:])}")
            cable["model"] = CABLE_CODES[cable_model]
    active = np.arange(N) if devices.has_dampers else np.array([*range(3 * n), qn, qno])
    B = np.zeros((N, 4))
    B[[d0, d0 + 1, d0 + 2, dn], [0, 1, 2, 3]] = 1.0
    P = np.zeros((12, N))
    for i in range(3):
        P[DOF_NAMES.index(f"q{i + 1}_in"), blade[i]] = a_tip
        P[DOF_NAMES.index(f"q{i + 1}_out"), blade[i]] = b_tip
        P[DOF_NAMES.index(f"d{i + 1}"), d0 + i] = 1.0
    P[DOF_NAMES.index("qn_in"), qn] = P[DOF_NAMES.index("dn_in"), dn] = P[DOF_NAMES.index("qn_out"), qno] = 1.0
    ax = np.ix_(active, active)
    return ImprovedSystem(
        basis=bs, omega=om, psi0=azimuth0_rad, active=active, names=tuple(names[k] for k in active),
        X0={k: v[ax] for k, v in X0.items()}, Xc={k: v[:, active][:, :, active] for k, v in Xc.items()},
        Xs={k: v[:, active][:, :, active] for k, v in Xs.items()}, fs=fs[:, active], B=B[active],
        observe=P[:, active], observed_names=DOF_NAMES if devices.has_dampers else UNCONTROLLED_DOF_NAMES,
        cable=cable, with_dampers=devices.has_dampers)
