"""The Exudyn flexible multibody model of the same turbine: geometrically exact blades on a hub
at prescribed speed, a nacelle mass on springs, dampers on prismatic joints with actuators and
end stops, pre-tensioned cables, gravity. Same entry point as the reduced model:
``simulate(case) -> SimulationResult``."""
from . import _exudyn  # noqa: F401  (first: chooses the Exudyn build)
from .assembly import DEFAULT_ELEMENTS, MultibodyOptions, build_assembly
from .model import simulate

__all__ = ["simulate", "MultibodyOptions", "build_assembly", "DEFAULT_ELEMENTS"]
