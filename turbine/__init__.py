"""The turbine both models share: decks, blade and tower properties, devices, loads, control."""
from .errors import ModelInputError, DeckError, SolverError, check_range
from .definition import Turbine, load_turbine, packaged_deck_dir

__all__ = ["ModelInputError", "DeckError", "SolverError", "check_range",
           "Turbine", "load_turbine", "packaged_deck_dir"]
