"""The Exudyn system: three geometrically exact blades on a hub that spins at a prescribed
speed, a nacelle mass on springs, damper masses on prismatic joints, cables to the blade tips.

Frames as in the reduced model (MODEL.md §1): X downwind, Y side-to-side, Z up. Blade i points
along e_i = (0, sin psi_i, cos psi_i) and moves in-plane along e_j = (0, cos psi_i, -sin psi_i),
psi_i = psi + 2 pi i / 3. The hub is a rigid body (Tait-Bryan node) whose rotation about X is
-psi: the rotor turns from +Z towards +Y, as in the reduced model. Gravity is -Z.

Built once per case in the reference (parked, undeformed) configuration at azimuth psi_start.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import block_diag
from scipy.sparse import csr_matrix

import exudyn as exu
import exudyn.itemInterface as ei
from exudyn.rigidBodyUtilities import RotationMatrix2RotationVector

from turbine.constants import CABLE_YIELD_STRESS_PA, GRAVITY_M_S2, STEEL_YOUNGS_MODULUS_PA
from turbine.devices import DeviceSet
from turbine.errors import ModelInputError

from .blade_fe import axial_force_per_omega2, blade_fe, outboard_mass
from .ffrf import FFRF_EIGEN_MODES, add_floating_blade, blade_modes, matrix_container, rotation_x
from .sections import SECTION_SOURCES, BladeBeamSections, blade_beam_sections, section_frame

__all__ = ["MultibodyOptions", "Assembly", "build_assembly", "DEFAULT_ELEMENTS", "BLADE_FORMULATIONS"]

DEFAULT_ELEMENTS = 24
"""Beam elements per blade (lumped mass): the parked flap / edge frequencies are within 0.5 % of
their 80-element values (tests/test_multibody.py, benchmarks/README.md); x0 = 0.75 L is a node."""

CABLE_KINDS = ("steel", "constant_tension")
BLADE_FORMULATIONS = ("ge", "ffrf")
"""'ge': geometrically exact beams (the reference); 'ffrf': floating-frame reduced-order blades
(multibody_model/ffrf.py)."""
ELEMENT_DAMPING = ("matrix", "connector")
"""How the geometrically exact blade carries its structural damping: 'matrix', one constant
sparse damping matrix on the nodes' angular velocities (Jacobian declared); 'connector', a
rotational dashpot (ObjectConnectorRigidBodySpringDamper) across each element, which Exudyn
differentiates numerically. Both give M = (beta EI / le) x the elements' relative angular
velocity; 'matrix' takes the nodes' relative orientation at the reference, so where an element
is bent by eps [rad] the rotor's rigid rotation Omega leaves a torque of about (beta EI / le) eps
Omega in it: beta Omega (about 0.3 % on the NREL 5 MW at rated speed) of the element's elastic
moment, which the connector does not have (tests/test_multibody.py bounds it)."""


@dataclass(frozen=True)
class MultibodyOptions:
    """Modelling choices of the multibody model.

    cable: 'steel' (an elastic steel cable, area from the tension at 250 MPa, E = 210 GPa, its
    reference length calibrated so the tension is T_cab at the initial state) or
    'constant_tension' (an ideal tensioner: the tension stays T_cab, only its direction follows
    the geometry; isolates the cable geometry from the cable's elasticity).
    """
    n_elements: int = DEFAULT_ELEMENTS
    cable: str = "steel"
    lumped_mass: bool = True
    stop_stiffness_n_m: float = 5e7       # end stops [N/m] beyond the stroke limit
    stop_damping_n_s_m: float = 2e5
    spin_up_s: float = 10.0               # smooth ramp of the rotor speed before t = 0
    settle_s: float = 10.0                # at speed, loads held at their t = 0 values
    spectral_radius: float = 0.8          # generalized-alpha rho_inf
    newton_rel_tol: float = 3e-4        # with 0.3: tip in-plane std within 0.01 % of 1e-4 / 0.1 (benchmarks/README.md)
    newton_abs_tol: float = 3e-1
    threads: int = 1
    step_multiple: int = 2                # solver step = step_multiple x the case's dt (states Hermite-interpolated
                                          # between); 2: in-plane tip correlation 0.99992, std -0.25 % vs 1 (benchmarks)
    load_jacobian: str = "zero"           # 'zero' (declared) or 'numerical' (Exudyn's default, before issue 13)
    damping_scale: float = 1.0
    element_damping: str = "matrix"       # the beams' structural damping (ELEMENT_DAMPING): 'matrix' or
                                          # 'connector' (a numerically differentiated dashpot per element, before issue 13's fourth round)
    sections: str = "auto"                # blade sections: auto | beamdyn | report | elastodyn (sections.py)
    blade: str = "ge"                     # blade formulation (BLADE_FORMULATIONS)
    ffrf_modes: int = FFRF_EIGEN_MODES    # eigenmodes per floating-frame blade (plus six static modes)
    progress: bool = False

    def __post_init__(self):
        if self.n_elements < 4 or self.n_elements > 400:
            raise ModelInputError(f"n_elements = {self.n_elements} is outside 4..400")
        if self.cable not in CABLE_KINDS:
            raise ModelInputError(f"cable = {self.cable!r} is not one of {', '.join(CABLE_KINDS)}")
        if self.step_multiple not in (1, 2):
            raise ModelInputError(f"step_multiple = {self.step_multiple} is not 1 or 2 (a 0.04 s step does not "
                                  "converge at the start, benchmarks/README.md)")
        if self.load_jacobian not in ("zero", "numerical"):
            raise ModelInputError(f"load_jacobian = {self.load_jacobian!r} is not one of zero, numerical")
        if self.element_damping not in ELEMENT_DAMPING:
            raise ModelInputError(f"element_damping = {self.element_damping!r} is not one of {', '.join(ELEMENT_DAMPING)}")
        if self.blade not in BLADE_FORMULATIONS:
            raise ModelInputError(f"blade = {self.blade!r} is not one of {', '.join(BLADE_FORMULATIONS)}")
        if not 2 <= self.ffrf_modes <= 40:
            raise ModelInputError(f"ffrf_modes = {self.ffrf_modes} is outside 2..40")
        if self.sections not in SECTION_SOURCES:
            raise ModelInputError(f"sections = {self.sections!r} is not one of {', '.join(SECTION_SOURCES)}")
        if not 0.0 <= self.spectral_radius <= 1.0:
            raise ModelInputError(f"spectral_radius = {self.spectral_radius:g} is outside 0..1")


def _unit_vectors(psi: float):
    e_i = np.array([0.0, math.sin(psi), math.cos(psi)])
    e_j = np.array([0.0, math.cos(psi), -math.sin(psi)])
    return e_i, e_j


@dataclass
class Assembly:
    """The built system and the indices needed to drive and read it."""
    mbs: object
    sc: object
    sections: BladeBeamSections
    psi_start: float
    hub_node: int
    hub_coord: np.ndarray                 # ODE2 indices of the hub's 6 coordinates
    blade_nodes: list                     # per blade: node numbers root..tip
    blade_coord: np.ndarray               # (3, n_nodes, 3) ODE2 indices of nodal displacements
    blade_ref: np.ndarray                 # (3, n_nodes, 3) reference positions [m]
    damper_node_index: int                # index along the blade of the node at x0
    damper_nodes: list = field(default_factory=list)
    damper_coord: np.ndarray | None = None    # (3, 3) ODE2 indices of damper displacements
    damper_ref: np.ndarray | None = None      # (3, 3)
    damper_springs: list = field(default_factory=list)   # RigidBodySpringDamper object numbers
    element_damping_object: int = -1         # the blades' structural damping (ELEMENT_DAMPING 'matrix')
    nacelle_damper_coord: int = -1            # ODE2 index of the nacelle damper's Y
    nacelle_damper_spring: int = -1
    cables: list = field(default_factory=list)
    cable_stiffness_n_m: np.ndarray | None = None
    hub_drive: int = -1                       # the constraint prescribing the hub rotation
    preroll_dashpots: list = field(default_factory=list)   # tip dashpots used before t = 0
    preroll_damping: float = 0.0              # their damping [N s/m]
    preroll_hub_dashpots: list = field(default_factory=list)
    preroll_hub_damping: list = field(default_factory=list)
    load_object: int = -1                     # ObjectGenericODE2 carrying the nodal loads
    load_coord: np.ndarray | None = None      # (3, n_nodes, 3) positions in its force vector
    n_load: int = 0
    load_weights: np.ndarray | None = None    # (n_nodes, n_station) [m]
    damper_k: np.ndarray | None = None        # (4,) passive stiffness, blades then nacelle
    damper_c: np.ndarray | None = None
    blade: str = "ge"                         # formulation (BLADE_FORMULATIONS)
    floating: list = field(default_factory=list)   # ffrf: a FloatingBlade per blade
    modal_coord: np.ndarray | None = None     # ffrf: (3, nm) ODE2 indices of the modal coordinates
    carrier_size: int = 0                     # ffrf: size of the load carrier's force vector
    gravity_m_s2: float = 0.0
    _extra_size: int = 0
    _extra_index: np.ndarray | None = None
    _psi_all: np.ndarray | None = None        # ffrf: (3, n_nodes, 3, nm) mode shapes of the axis nodes
    _cable_index: list | None = None          # ffrf: per blade, its cable's coordinates in the extra object
    modal_extra: int = -1                     # ffrf: ObjectGenericODE2 on the modal (+ hub, damper) coordinates
                                              # carrying the geometric stiffness, the cable terms, the pre-roll dashpots

    def blade_positions(self, qv: np.ndarray, vv: np.ndarray):
        """Absolute positions (3, n_nodes, 3) [m] and velocities [m/s] of the blade axis nodes."""
        if self.blade == "ge":
            return self.blade_ref + qv[self.blade_coord], vv[self.blade_coord]
        h = self.hub_coord
        A = rotation_x(qv[h[3]])
        w = vv[h[3]]
        mc = self.modal_coord
        r = np.einsum("bnjm,bm->bnj", self._psi_all, qv[mc])
        r += self.blade_ref
        r = r @ A.T
        u = np.einsum("bnjm,bm->bnj", self._psi_all, vv[mc]) @ A.T
        u[..., 1] -= w * r[..., 2]          # + (w X) x r
        u[..., 2] += w * r[..., 1]
        return r + qv[h[:3]], u + vv[h[:3]]

    def node_displacements(self, v: np.ndarray) -> np.ndarray:
        """(3, n_nodes, 3) blade node displacements of a (small) coordinate vector v about the
        reference configuration, e.g. an eigenvector."""
        if self.blade == "ge":
            return v[self.blade_coord]
        return np.array([fb.node_psi @ v[self.modal_coord[i]] for i, fb in enumerate(self.floating)]) + v[self.hub_coord[:3]]

    def carrier_force(self, f: np.ndarray, turned: float) -> np.ndarray:
        """The load carrier's force vector for nodal forces f (n_load, at load_coord, global
        components) with the hub turned by `turned` [rad] (ffrf: generalized forces)."""
        if self.blade == "ge":
            return f
        A = rotation_x(-turned)
        F = f[self.load_coord]                                   # (3, nn, 3) global
        Q = np.zeros(self.carrier_size)
        Q[:3] = F.sum(axis=(0, 1))     # hub translation; its rotations are all prescribed or locked
        nm = self.modal_coord.shape[1]
        for i, fb in enumerate(self.floating):
            Q[6 + i * nm: 6 + (i + 1) * nm] = np.einsum("kim,ki->m", fb.node_psi, F[i] @ A)
        return Q

    def set_floating_terms(self, qv: np.ndarray, omega: float, psi: float, tension_n=None,
                           hub_angle_end: float | None = None):
        """ffrf, before a step: the geometric stiffness of each blade's axial forces at rotor speed
        omega [rad/s] and blade-1 azimuth psi [rad] (centrifugal, gravity's radial component),
        and what the linear blade misses of each cable (tension_n (3,) [N] now): the outer
        blade's foreshortening c(q) = -q^T g_outer q / 2 in the cable's length. The cable's
        energy k (L + c - L_ref)^2 / 2 (T c for a constant tension) minus the connector's (whose
        reference length carries c at the step's start, cable_length_offset) is applied
        linearized on the coordinates of the blade's modes, the hub and the damper: force
        -T grad c, stiffness T hess c + k (g g^T + l g^T + g l^T), g = grad c, l = grad L
        (implicit within the step). The linearization point is the state at the step's start
        turned rigidly to the hub's angle at its end (hub_angle_end [rad], the drive's): the
        rotor turns 1.5 deg a step, which a linearization in the raw coordinates would read as
        a change of length (the damper's coordinates move on a chord, not an arc)."""
        if self.blade != "ffrf":
            return
        a = -self.gravity_m_s2 * np.cos(psi + 2 * np.pi * np.arange(3) / 3)     # outward radial acceleration
        nm = self.modal_coord.shape[1]
        n = self._extra_size
        K = np.zeros((n, n))
        for i, fb in enumerate(self.floating):
            K[i * nm:(i + 1) * nm, i * nm:(i + 1) * nm] = omega**2 * fb.k_centrifugal + a[i] * fb.k_gravity
        f = np.zeros(n)
        if self.cables and tension_n is not None:
            h = self.hub_coord
            z = qv.copy()
            if hub_angle_end is not None:
                # the rigid rotation of the step: hub angle to its end value, dampers carried along
                Rd = rotation_x(hub_angle_end - qv[h[3]])
                ph = qv[h[:3]]
                for i in range(3):
                    dc = self.damper_coord[i]
                    z[dc] = ph + Rd @ (self.damper_ref[i] + qv[dc] - ph) - self.damper_ref[i]
                z[h[3]] = hub_angle_end
            A = rotation_x(z[h[3]])
            kc = self.cable_stiffness_n_m
            for i, fb in enumerate(self.floating):
                q = z[self.modal_coord[i]]
                r_tip = A @ (fb.node_ref[-1] + fb.node_psi[-1] @ q)          # from the hub centre
                span = z[h[:3]] + r_tip - (self.damper_ref[i] + z[self.damper_coord[i]])
                e = span / np.linalg.norm(span)
                # on this blade's coordinates within the extra object: its modes, the hub's
                # translations and angle, its damper's translations
                idx = self._cable_index[i]
                g = np.zeros(idx.size)
                lg = np.zeros(idx.size)
                g[:nm] = -fb.g_outer @ q
                lg[:nm] = fb.node_psi[-1].T @ (A.T @ e)
                lg[nm:nm + 3] = e                                # the hub carries the tip
                lg[nm + 3] = e[2] * r_tip[1] - e[1] * r_tip[2]   # and turns it: e . (X x r_tip)
                lg[nm + 4:] = -e
                T = float(tension_n[i])
                Kb = np.zeros((idx.size, idx.size))
                Kb[:nm, :nm] = -T * fb.g_outer
                if kc[i] > 0:
                    gl = np.outer(g, lg + 0.5 * g)
                    Kb += kc[i] * (gl + gl.T)
                K[np.ix_(idx, idx)] += Kb
                f[idx] += -T * g + Kb @ z[self._extra_index[idx]]
        self.mbs.SetObjectParameter(self.modal_extra, "stiffnessMatrix", matrix_container(K))
        self.mbs.SetObjectParameter(self.modal_extra, "forceVector", f)

    def cable_length_offset(self, qv: np.ndarray) -> np.ndarray:
        """(3,) [m] what the linear floating-frame blade misses in each cable's length: the outer
        blade's foreshortening, -q^T g_outer q / 2 (the tip comes toward the damper as the blade
        bends). Zero for the geometrically exact blade."""
        if self.blade != "ffrf":
            return np.zeros(3)
        return np.array([-0.5 * qv[self.modal_coord[i]] @ fb.g_outer @ qv[self.modal_coord[i]]
                         for i, fb in enumerate(self.floating)])

    def set_tip_damping(self, c: float):
        """ffrf: the pre-roll tip dashpots [N s/m] (isotropic, on the modes)."""
        D = np.zeros((self._extra_size, self._extra_size))
        nm = self.modal_coord.shape[1]
        D[:3 * nm, :3 * nm] = block_diag(*(c * fb.d_tip for fb in self.floating))
        self.mbs.SetObjectParameter(self.modal_extra, "dampingMatrix", matrix_container(D))


def load_weights(x_nodes: np.ndarray, x_stations: np.ndarray) -> np.ndarray:
    """W (n_nodes, n_stations): nodal force F_k = sum_s W[k, s] p_s for a distributed load p [N/m]
    linear between the stations (constant beyond them) and hat functions on the nodes,
    W[k, s] = int N_k(x) L_s(x) dx (the consistent nodal load)."""
    xf = np.union1d(np.linspace(x_nodes[0], x_nodes[-1], 50 * x_nodes.size), np.union1d(x_nodes, x_stations))
    xf = xf[(xf >= x_nodes[0]) & (xf <= x_nodes[-1])]
    eye_n = np.eye(x_nodes.size)
    eye_s = np.eye(x_stations.size)
    N = np.array([np.interp(xf, x_nodes, eye_n[k]) for k in range(x_nodes.size)])
    Ls = np.array([np.interp(xf, x_stations, eye_s[s]) for s in range(x_stations.size)])
    w = np.concatenate(([0.0], np.diff(xf))) * 0.5
    w[:-1] += np.diff(xf) * 0.5   # trapezoid weights
    return (N * w) @ Ls.T


def build_assembly(turbine, devices: DeviceSet, *, psi_start: float, options: MultibodyOptions,
                   omega0_rad_s: float = 0.0, gravity: bool = True, damper_gravity: bool = True,
                   station_r_m: np.ndarray | None = None, two_way: bool = False) -> Assembly:
    """The system in its reference configuration at azimuth psi_start, rotor speed omega0."""
    exu.special.beams.geometricallyExactLumpedMass = bool(options.lumped_mass)
    b = turbine.blade
    L = turbine.blade_length_m
    r_hub = turbine.hub_radius_m
    edge_hz = math.sqrt(b.ke_in / b.m2_in) / (2 * math.pi)
    flap_hz = math.sqrt(b.ke_out / b.m2_out) / (2 * math.pi)
    x0s = [d.location_m for d in devices.blade] if devices.has_dampers else []
    if len(set(x0s)) > 1:
        raise ModelInputError("the multibody model needs the three blade dampers at the same location_m")
    sec = blade_beam_sections(turbine, options.n_elements, flap_hz, edge_hz, extra_nodes_m=x0s,
                              source=options.sections)
    nac = turbine.nacelle
    g = GRAVITY_M_S2 if gravity else 0.0

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ei.ObjectGround())
    ngnd = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0, 0, 0]))
    mgnd = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ngnd, coordinate=k)) for k in range(3)]

    # hub: all of Mn (hub + nacelle + tower generalized mass) translates with it (MODEL.md §1)
    w0 = np.array([-omega0_rad_s, 0.0, 0.0])
    nh = mbs.AddNode(ei.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6,
                                          initialVelocities=[0, 0, 0, *w0]))
    j_hub = max(turbine.deck.hub_inertia_kg_m2, 1.0)   # HubIner (the drive is prescribed: it only needs to be > 0)
    hub = mbs.AddObject(ei.ObjectRigidBody(nodeNumber=nh, mass=nac.mass_kg,
                                           inertia=[j_hub, j_hub, j_hub, 0, 0, 0]))
    mh = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=nh, coordinate=k)) for k in range(6)]
    mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(markerNumbers=[mgnd[0], mh[0]],
                  stiffness=nac.k_fore_aft_n_m, damping=nac.c_fore_aft_n_s_m))
    mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(markerNumbers=[mgnd[1], mh[1]],
                  stiffness=nac.k_side_side_n_m, damping=nac.c_side_side_n_s_m))
    # pre-roll dashpots on the nacelle (about critical), released before t = 0
    m_all = nac.mass_kg + 3 * b.m0
    hub_pre = [mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(
        markerNumbers=[mgnd[k], mh[k]], damping=2.0 * math.sqrt(kk * m_all)))
        for k, kk in ((0, nac.k_fore_aft_n_m), (1, nac.k_side_side_n_m))]
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[2], mh[2]]))
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[1], mh[4]]))
    mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[1], mh[5]]))
    # prescribed rotation phi_x = -(angle turned): the offset is set before every step
    drive = mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[0], mh[3]], offset=0.0))

    xn = sec.x_nodes_m
    nn = xn.size
    c_pre = 2.0 * math.sqrt(b.ke_in * b.m2_in)    # about critical for the first in-plane mode
    k_x0 = int(np.argmin(np.abs(xn - x0s[0]))) if x0s else -1
    asm = Assembly(mbs=mbs, sc=sc, sections=sec, psi_start=psi_start, hub_node=nh, hub_coord=np.zeros(6, int),
                   blade_nodes=[], blade_coord=np.zeros((3, nn, 3), int), blade_ref=np.zeros((3, nn, 3)),
                   damper_node_index=k_x0, hub_drive=drive, preroll_damping=c_pre,
                   preroll_hub_dashpots=hub_pre,
                   preroll_hub_damping=[2.0 * math.sqrt(nac.k_fore_aft_n_m * m_all),
                                        2.0 * math.sqrt(nac.k_side_side_n_m * m_all)], blade=options.blade)
    asm.gravity_m_s2 = g
    if options.blade == "ge":
        x0_markers, x0_frames, tip_markers = _geometrically_exact_blades(asm, options, hub, w0, r_hub, g)
    else:
        x0_markers, x0_frames, tip_markers = _floating_frame_blades(asm, options, devices, r_hub, g, damper_gravity)

    if devices.has_dampers:
        asm.damper_coord = np.zeros((3, 3), int)
        asm.damper_ref = np.zeros((3, 3))
        asm.damper_k = np.array([*(d.stiffness_n_m for d in devices.blade), devices.nacelle.stiffness_n_m])
        asm.damper_c = np.array([*(d.damping_n_s_m for d in devices.blade), devices.nacelle.damping_n_s_m])
        ks = []
        for i, dev in enumerate(devices.blade):
            psi = psi_start + 2 * math.pi * i / 3
            e_i, e_j = _unit_vectors(psi)
            A_d = np.column_stack([e_j, e_i, np.cross(e_j, e_i)])   # local x along the slide
            pos = asm.blade_ref[i, k_x0]
            nd = mbs.AddNode(ei.NodeRigidBodyRotVecLG(
                referenceCoordinates=[*pos, *RotationMatrix2RotationVector(A_d)],
                initialVelocities=[*np.cross(w0, pos), *(A_d.T @ w0)]))
            jd = 1e-3 * dev.mass_kg   # a point mass; a small inertia keeps the rigid body regular
            body = mbs.AddObject(ei.ObjectRigidBody(nodeNumber=nd, mass=dev.mass_kg, inertia=[jd, jd, jd, 0, 0, 0]))
            if g and damper_gravity:
                mbs.AddLoad(ei.LoadMassProportional(markerNumber=mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=body)),
                                                    loadVector=[0, 0, -g]))
            m0 = x0_markers[i]
            m1 = mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nd))
            rm0 = (x0_frames[i].T @ A_d).tolist()
            mbs.AddObject(ei.ObjectJointPrismaticX(markerNumbers=[m0, m1], rotationMarker0=rm0,
                                                   rotationMarker1=np.eye(3).tolist()))
            K = np.zeros((6, 6))
            C = np.zeros((6, 6))
            K[0, 0], C[0, 0] = dev.stiffness_n_m, dev.damping_n_s_m
            spring = mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[m0, m1], stiffness=K.tolist(), damping=C.tolist(), rotationMarker0=rm0,
                rotationMarker1=np.eye(3).tolist()))
            asm.damper_nodes.append(nd)
            asm.damper_springs.append(spring)
            asm.damper_ref[i] = pos
            if dev.cable_tension_n > 0:
                l_cab = L - dev.location_m
                if options.cable == "steel":
                    area = dev.cable_tension_n / CABLE_YIELD_STRESS_PA
                    k_cab = STEEL_YOUNGS_MODULUS_PA * area / l_cab
                    cab = mbs.AddObject(ei.ObjectConnectorSpringDamper(
                        markerNumbers=[mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nd)), tip_markers[i]],
                        referenceLength=l_cab - dev.cable_tension_n / k_cab, stiffness=k_cab))
                else:
                    k_cab = 0.0
                    cab = mbs.AddObject(ei.ObjectConnectorSpringDamper(
                        markerNumbers=[mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nd)), tip_markers[i]],
                        referenceLength=l_cab, stiffness=0.0, force=dev.cable_tension_n))
                asm.cables.append(cab)
                ks.append(k_cab)
        asm.cable_stiffness_n_m = np.array(ks)
        # nacelle damper: a point mass sliding side-to-side with the hub
        nd_dev = devices.nacelle
        ndn = mbs.AddNode(ei.NodePoint(referenceCoordinates=[0.0, 0.0, 0.0]))
        mbs.AddObject(ei.MassPoint(mass=nd_dev.mass_kg, nodeNumber=ndn))
        mn = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ndn, coordinate=k)) for k in range(3)]
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mh[0], mn[0]]))
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mgnd[2], mn[2]]))
        asm.nacelle_damper_spring = mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[mh[1], mn[1]], stiffness=nd_dev.stiffness_n_m, damping=nd_dev.damping_n_s_m))
        asm._nacelle_damper_node = ndn

    if asm.floating:
        # the floating blades' geometric stiffness, cable corrections and pre-roll dashpots
        extra_nodes = [fb.modal_node for fb in asm.floating] + ([nh] + asm.damper_nodes if asm.cables else [])
        n_x = sum(fb.node_psi.shape[2] for fb in asm.floating) + (6 + 18 if asm.cables else 0)
        asm._extra_size = n_x
        z = matrix_container(np.zeros((n_x, n_x)))
        asm.modal_extra = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=extra_nodes, stiffnessMatrix=z, dampingMatrix=z,
                                                             forceVector=[0.0] * n_x))

    # nodal loads (aerodynamics; updated every step) through one generic object: over the blade
    # nodes (ge), or over the hub node and the modal coordinates (ffrf, generalized forces)
    asm.n_load = 6 * 3 * nn
    asm.load_coord = (np.arange(3)[:, None, None] * nn * 6 + np.arange(nn)[None, :, None] * 6
                      + np.arange(3)[None, None, :])
    if options.blade == "ge":
        carrier_nodes = [n for nodes in asm.blade_nodes for n in nodes]
        asm.carrier_size = asm.n_load
    else:
        carrier_nodes = [nh] + [fb.modal_node for fb in asm.floating]
        asm.carrier_size = 6 + sum(fb.node_psi.shape[2] for fb in asm.floating)
    jac = {}
    if options.load_jacobian == "zero":
        # the loads do not depend on the state within a step: declare a zero Jacobian, or
        # Exudyn differentiates this object numerically over all its coordinates
        zero = exu.MatrixContainer()
        zero.Initialize(asm.carrier_size, asm.carrier_size, False)
        asm._zero_jacobian = zero
        jac = {"jacobianUserFunction": lambda mbs_, t, i, q, q_t, f2, f2t: zero}
    if two_way:
        if options.blade != "ge":
            raise ModelInputError("blade = 'ffrf' takes one-way aerodynamics only (two-way: blade = 'ge')")
        # the two-way aerodynamic damping (multibody_model/aero_coupling.py), set every step
        d0 = exu.MatrixContainer()
        d0.Initialize(asm.n_load, asm.n_load, False)
        jac["dampingMatrix"] = d0
    asm.load_object = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=carrier_nodes, forceVector=[0.0] * asm.carrier_size,
                                                         **jac))
    if station_r_m is not None:
        asm.load_weights = load_weights(xn, np.asarray(station_r_m, dtype=float))
    mbs.Assemble()

    for i in range(3):
        for k, n in enumerate(asm.blade_nodes[i] if asm.blade_nodes else ()):
            asm.blade_coord[i, k] = mbs.GetNodeODE2Index(n) + np.arange(3)
    asm.hub_coord = mbs.GetNodeODE2Index(nh) + np.arange(6)
    for i, n in enumerate(asm.damper_nodes):
        asm.damper_coord[i] = mbs.GetNodeODE2Index(n) + np.arange(3)
    if devices.has_dampers:
        asm.nacelle_damper_coord = mbs.GetNodeODE2Index(asm._nacelle_damper_node) + 1
    if asm.floating:
        asm.modal_coord = np.array([mbs.GetNodeODE2Index(fb.modal_node) + np.arange(fb.node_psi.shape[2])
                                    for fb in asm.floating])
        extra = [asm.modal_coord.ravel()]
        if asm.cables:
            extra += [asm.hub_coord] + [mbs.GetNodeODE2Index(nd) + np.arange(6) for nd in asm.damper_nodes]
        asm._extra_index = np.concatenate(extra)
        asm._psi_all = np.array([fb.node_psi for fb in asm.floating])
        if asm.cables:
            nm = asm.modal_coord.shape[1]
            asm._cable_index = [np.concatenate([np.arange(i * nm, (i + 1) * nm), 3 * nm + np.arange(4),
                                                3 * nm + 6 + 6 * i + np.arange(3)]) for i in range(3)]
        asm.set_floating_terms(mbs.systemData.GetODE2Coordinates(), omega0_rad_s, psi_start, None)
        asm.set_tip_damping(asm.preroll_damping)
    return asm


def _geometrically_exact_blades(asm: Assembly, options: MultibodyOptions, hub: int, w0, r_hub: float, g: float):
    """Three blades of geometrically exact beams clamped to the hub; (rigid markers at the
    damper's node, their frames, position markers at the tips)."""
    mbs, sec = asm.mbs, asm.sections
    xn = sec.x_nodes_m
    nn = xn.size
    k_x0 = asm.damper_node_index
    c_pre = asm.preroll_damping
    x0_markers, x0_frames, tip_markers = [], [], []
    elements = []     # (index of the element's first node among all blade nodes, its 6 x 6 damping matrix)
    for i in range(3):
        psi = asm.psi_start + 2 * math.pi * i / 3
        e_i, e_j = _unit_vectors(psi)
        nodes, rots = [], []
        for k in range(nn):
            R = section_frame(e_i, e_j, sec.twist_nodes_rad[k])
            pos = (r_hub + xn[k]) * e_i
            vel = np.cross(w0, pos)
            w_loc = R.T @ w0
            nodes.append(mbs.AddNode(ei.NodeRigidBodyRotVecLG(
                referenceCoordinates=[*pos, *RotationMatrix2RotationVector(R)],
                initialVelocities=[*vel, *w_loc])))
            rots.append(R)
            asm.blade_ref[i, k] = pos
        for k in range(nn - 1):
            bs = exu.BeamSection()
            bs.stiffnessMatrix = sec.stiffness[k].tolist()
            bs.massPerLength = float(sec.mass[k])
            bs.inertia = sec.inertia[k].tolist()
            beam = mbs.AddObject(ei.ObjectBeamGeometricallyExact(
                nodeNumbers=[nodes[k], nodes[k + 1]], length=float(xn[k + 1] - xn[k]), sectionData=bs))
            if g:
                mbs.AddLoad(ei.LoadMassProportional(markerNumber=mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=beam)),
                                                    loadVector=[0, 0, -g]))
            # structural damping: Exudyn 1.13's geometrically exact beam ignores BeamSection.dampingMatrix
            # (measured: free-decay damping ~0), so a rotational dashpot across each element carries
            # the stiffness-proportional bending/torsion damping, M = beta EI kappa' ~ (beta EI / le) dw
            le = float(xn[k + 1] - xn[k])
            d_rot = options.damping_scale * np.array([sec.damping_torsion_s * sec.gj[k], sec.damping_flap_s * sec.ei_flap[k],
                                                      sec.damping_edge_s * sec.ei_edge[k]]) / le
            if options.element_damping == "matrix":
                elements.append((i * nn + k, element_rotational_damping(d_rot, rots[k], rots[k + 1])))
            else:
                D = np.zeros((6, 6))
                D[3:, 3:] = np.diag(d_rot)
                mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
                    markerNumbers=[mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[k])),
                                   mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[k + 1]))],
                    damping=D.tolist(), rotationMarker1=(rots[k + 1].T @ rots[k]).tolist()))
        # clamp at the hub radius
        mroot = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=hub, localPosition=list(r_hub * e_i)))
        mbs.AddObject(ei.ObjectJointGeneric(markerNumbers=[mroot, mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[0]))],
                                            constrainedAxes=[1] * 6, rotationMarker0=rots[0].tolist(),
                                            rotationMarker1=np.eye(3).tolist()))
        asm.blade_nodes.append(nodes)
        # pre-roll dashpot: tip relative to the hub (rotating with it), released before t = 0
        mtip_h = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=hub, localPosition=list(asm.blade_ref[i, -1])))
        asm.preroll_dashpots.append(mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[mtip_h, mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[-1]))],
            damping=np.diag([c_pre, c_pre, c_pre, 0, 0, 0]).tolist(), rotationMarker1=rots[-1].T.tolist())))
        if k_x0 >= 0:
            x0_markers.append(mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=nodes[k_x0])))
            x0_frames.append(rots[k_x0])
        tip_markers.append(mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nodes[-1])))
    if elements:
        all_nodes = [n for nodes in asm.blade_nodes for n in nodes]
        n_c = 6 * len(all_nodes)
        D = exu.MatrixContainer()
        D.SetWithSparseMatrix(blade_damping_matrix(elements, len(all_nodes)), n_c, n_c, useDenseMatrix=False)
        zero = exu.MatrixContainer()
        zero.Initialize(n_c, n_c, False)
        asm._damping_zero_jacobian = zero
        # the Jacobian is then factor_t x D, added by Exudyn; without the user function it would
        # differentiate the object numerically
        asm.element_damping_object = mbs.AddObject(ei.ObjectGenericODE2(
            nodeNumbers=all_nodes, dampingMatrix=D,
            jacobianUserFunction=lambda mbs_, t, i, q, q_t, f2, f2t: zero))
    return x0_markers, x0_frames, tip_markers


def element_rotational_damping(d_rot: np.ndarray, R0: np.ndarray, R1: np.ndarray) -> np.ndarray:
    """6 x 6 damping matrix [N m s] of one element on its nodes' local angular velocities
    (w0, w1) [rad/s]: the dashpot M = diag(d_rot) dw in node 0's frame, dw = T w1 - w0 the
    relative angular velocity with T = R0^T R1 the nodes' reference relative rotation. From the
    dissipation function F = dw^T D dw / 2, so C = B^T D B with B = [-I, T]: symmetric, positive
    semi-definite, zero for any rigid rotation of the reference configuration."""
    B = np.hstack([-np.eye(3), R0.T @ R1])
    return B.T @ np.diag(d_rot) @ B


def blade_damping_matrix(elements, n_nodes: int):
    """(6 n_nodes)^2 sparse (scipy CSR) damping matrix over consecutive rigid-body nodes (6
    coordinates each, the angular velocity last) from the elements' matrices of
    element_rotational_damping."""
    rows, cols, vals = [], [], []
    for j, c in elements:
        idx = np.concatenate([6 * j + 3 + np.arange(3), 6 * (j + 1) + 3 + np.arange(3)])
        rows.append(np.repeat(idx, 6))
        cols.append(np.tile(idx, 6))
        vals.append(np.asarray(c, dtype=float).ravel())
    n = 6 * n_nodes
    if not rows:
        return csr_matrix((n, n))
    return csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))


def _floating_frame_blades(asm: Assembly, options: MultibodyOptions, devices: DeviceSet, r_hub: float,
                           g: float, damper_gravity: bool):
    """Three floating-frame blades on the hub node (multibody_model/ffrf.py); the same returns
    as _geometrically_exact_blades (the rigid markers' frame is the hub's at the start)."""
    mbs, sec = asm.mbs, asm.sections
    k_x0 = asm.damper_node_index
    fe = blade_fe(sec)
    static = (k_x0, fe.n_nodes) if k_x0 > 0 else (fe.n_nodes,)
    modes = blade_modes(fe, options.ffrf_modes, static)
    x0 = float(sec.x_nodes_m[k_x0]) if k_x0 >= 0 else None
    beta = {"flap": options.damping_scale * sec.damping_flap_s, "edge": options.damping_scale * sec.damping_edge_s,
            "torsion": options.damping_scale * sec.damping_torsion_s}
    x0_markers, x0_frames, tip_markers = [], [], []
    for i in range(3):
        psi = asm.psi_start + 2 * math.pi * i / 3
        # this blade's damper rides on it at x0: its centrifugal force (and weight, if it has one) loads the inner blade
        own = [(x0, devices.blade[i].mass_kg)] if x0 is not None else []
        n_w2 = axial_force_per_omega2(sec.x_nodes_m, fe.node_mass_kg, r_hub, own)
        n_acc = outboard_mass(sec.x_nodes_m, fe.node_mass_kg, own if damper_gravity else [])
        fb = add_floating_blade(mbs, asm.hub_node, fe, modes, rotation_x(-psi), r_hub, n_w2, n_acc, beta,
                                k_x0 if k_x0 >= 0 else None, np.array([0.0, 0.0, -g]) if g else None)
        asm.floating.append(fb)
        asm.blade_ref[i] = fb.node_ref
        if fb.x0_rigid_nodes:
            x0_markers.append(mbs.AddMarker(ei.MarkerSuperElementRigid(
                bodyNumber=fb.obj, meshNodeNumbers=list(fb.x0_rigid_nodes), weightingFactors=[0.25] * 4,
                offset=[0.0, 0.0, 0.0])))
            x0_frames.append(np.eye(3))
        tip_markers.append(mbs.AddMarker(ei.MarkerSuperElementPosition(
            bodyNumber=fb.obj, meshNodeNumbers=[fb.tip_mesh_node], weightingFactors=[1.0])))
    return x0_markers, x0_frames, tip_markers
