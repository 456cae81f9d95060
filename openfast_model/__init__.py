"""OpenFAST as an outside model: the case written as an OpenFAST input set, run, and read back
into the common result type (docs/openfast.md)."""
from .decks import OpenFASTDeckOptions, write_decks
from .model import OpenFASTOptions, deck_options_for, simulate
from .outputs import read_channels, result_from_outputs

__all__ = ["OpenFASTDeckOptions", "OpenFASTOptions", "write_decks", "simulate", "deck_options_for",
           "read_channels", "result_from_outputs"]
