"""The 12-DOF time-periodic Euler-Lagrange model of Fitzgerald & Basu (2014)."""
from .dofs import ACTUATORS, ALL_DOFS, UNCONTROLLED_DOFS
from .model import simulate, system_for, parameters_for
from .modal import natural_frequencies, floquet_multipliers, frozen_modes
from .parameters import ModelOptions, build_parameters
from .statespace import ReducedSystem

__all__ = ["ACTUATORS", "ALL_DOFS", "UNCONTROLLED_DOFS", "simulate", "system_for", "parameters_for",
           "natural_frequencies", "floquet_multipliers", "frozen_modes", "ModelOptions",
           "build_parameters", "ReducedSystem"]
