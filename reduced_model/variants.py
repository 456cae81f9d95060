"""The two reduced models behind one interface: 'paper' (the 12-DOF model of Fitzgerald & Basu
2014, the default, for reproduction) and 'improved' (four coupled modes a blade from its
sections, reduced_model/improved/). Both take a Case and report in the paper's twelve DOFs, so
whoever runs "the reduced model" (validation, the CLI) names the variant and nothing else.
"""
from __future__ import annotations

from dataclasses import dataclass

from turbine.case import Case
from turbine.errors import ModelInputError

__all__ = ["REDUCED_MODELS", "VALIDATION_CABLES", "ReducedVariant", "reduced_variant"]

REDUCED_MODELS = ("paper", "improved")


VALIDATION_CABLES = {"paper": "consistent", "improved": "consistent_compressed_tilt"}
"""The cable model each variant is validated with: the paper's model with the consistent cable
(a geometric spring between damper and tip, docs/model.md §5), the improved one with the complete
second-order cable (also the outer blade's compression and the damper's guide turning with the
blade: without them its CCATMD flap std is 11 % under the multibody's, with them within 0.2 %)."""


@dataclass(frozen=True)
class ReducedVariant:
    name: str = "paper"

    @property
    def validation_cable(self) -> str:
        return VALIDATION_CABLES[self.name]

    def simulate(self, case: Case, q0=None, v0=None):
        if self.name == "improved":
            from .improved.model import simulate
        else:
            from .model import simulate
        return simulate(case, q0=q0, v0=v0)

    def natural_frequencies(self, case: Case) -> dict:
        """First blade and tower frequencies [Hz] (undamped) at the case's speed."""
        if self.name == "improved":
            from .improved.modal import natural_frequencies
            from .improved.model import system_for
        else:
            from .modal import natural_frequencies
            from .model import system_for
        return natural_frequencies(system_for(case))

    def multiblade_frequencies(self, case: Case) -> dict:
        if self.name == "improved":
            from .improved.modal import multiblade_frequencies
            from .improved.model import system_for
        else:
            from .modal import multiblade_frequencies
            from .model import system_for
        return multiblade_frequencies(system_for(case))

    def damped_modes(self, case: Case, two_way: bool) -> dict:
        """The first blade modes of each multi-blade kind with their damping ratios: structural, plus
        the two-way aerodynamic damping at the loads' mean winds when two_way."""
        if self.name == "improved":
            from .improved.aero import mean_wind_damping
            from .improved.modal import damped_multiblade_modes
            from .improved.model import system_for
            s = system_for(case)
            return damped_multiblade_modes(s, mean_wind_damping(s, case) if two_way else None)
        from .modal import damped_multiblade_modes
        from .model import system_for
        from .stability import two_way_damping
        s = system_for(case)
        return damped_multiblade_modes(s, two_way_damping(case, s) if two_way else None)

    def floquet_stability(self, case: Case) -> dict:
        """Floquet stability over one rotor period, the cables linearized about rest."""
        if self.name == "improved":
            from .improved.stability import floquet_stability
        else:
            from .stability import floquet_stability
        return floquet_stability(case, include_cable=True)

    def matrices(self, case: Case, t: float) -> dict:
        """{'dofs', 'M', 'C', 'K', 'forcing_N'[, 'K_cable']} at time t on the model's own coordinates."""
        if self.name == "improved":
            from .improved.model import _cable_tangent, system_for
            s = system_for(case)
            M, C, K = s.mck(t)
            out = dict(dofs=list(s.names), M=M, C=C, K=K, forcing_N=s.forcing(t))
            if case.devices.has_cables:
                out["K_cable"] = -_cable_tangent(s)
            return out
        from .model import system_for
        s = system_for(case)
        M, C, K = s.mck(t)
        out = dict(dofs=list(s.dof_names), M=M, C=C, K=K, forcing_N=s.forcing(t))
        if case.devices.has_cables:
            out["K_cable"] = s.cable_stiffness()
        return out

    def static_in_plane_split(self, case: Case) -> dict:
        if self.name == "improved":
            from .improved.static_split import static_in_plane_split
        else:
            from .static_split import static_in_plane_split
        return static_in_plane_split(case)


def reduced_variant(name: str) -> ReducedVariant:
    if name not in REDUCED_MODELS:
        raise ModelInputError(f"--reduced = {name!r} is not one of {', '.join(REDUCED_MODELS)}")
    return ReducedVariant(name)
