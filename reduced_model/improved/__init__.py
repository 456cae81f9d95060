"""The improved reduced model (docs/improved_model.md): four coupled modes a blade from its sections,
shear where the deck has it, on the paper's model's nacelle, dampers and cables; selected with
--reduced improved (reduced_model/variants.py)."""
from .model import simulate, system_for
from .modal import multiblade_frequencies, natural_frequencies

__all__ = ["simulate", "system_for", "natural_frequencies", "multiblade_frequencies"]
