"""The multibody model's modelling choices (MultibodyOptions) and their allowed values."""
from __future__ import annotations

from dataclasses import dataclass

from turbine.errors import ModelInputError

from .ffrf import FFRF_EIGEN_MODES
from .sections import SECTION_SOURCES

__all__ = ["MultibodyOptions", "DEFAULT_ELEMENTS", "CABLE_KINDS", "BLADE_FORMULATIONS", "ELEMENT_DAMPING"]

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
    load_jacobian: str = "zero"           # 'zero' (declared) or 'numerical' (Exudyn's default: it
                                          # differentiates the load object over all its coordinates)
    damping_scale: float = 1.0
    element_damping: str = "matrix"       # the beams' structural damping (ELEMENT_DAMPING): 'matrix' or
                                          # 'connector' (a numerically differentiated dashpot per element)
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
