"""The command line's options, derived from its parser: every one documented, every one read by
its subcommand, one spelling for each idea, one default for the shear and the pitch."""
import argparse
import ast
import inspect
import textwrap
import types

import pytest

from turbine.loads import make_loads
from validation.cli import options
from validation.cli.program import SUBCOMMANDS, arguments, build_parser, main, subcommand_parsers

PARSERS = subcommand_parsers()
LOAD_MAKERS = ("bem", "loads", "simulate", "validate", "paper", "sweep")
"""The subcommands that make aerodynamic loads from a turbulent or sheared wind."""


def _reads(fn, seen) -> set:
    """The options `fn` reads from `args` (args.X, getattr/hasattr(args, "X")), following the
    calls it makes into validation.cli. Reads, not effects: an option a shared reader passes on
    to a library that then has no use for it (the BEM and the blade's structure) is kept out by
    the parser's groups, and the BAD_CLI rows of tests/test_robustness.py hold those out."""
    if fn in seen:
        return set()
    seen.add(fn)
    tree = ast.parse(textwrap.dedent(inspect.getsource(fn)))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "args":
            names.add(node.attr)
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        if (isinstance(f, ast.Name) and f.id in ("getattr", "hasattr") and len(node.args) >= 2
                and isinstance(node.args[0], ast.Name) and node.args[0].id == "args"
                and isinstance(node.args[1], ast.Constant)):
            names.add(node.args[1].value)
        target = None
        if isinstance(f, ast.Name):
            target = fn.__globals__.get(f.id)
        elif isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name):
            owner = fn.__globals__.get(f.value.id)
            if isinstance(owner, types.ModuleType):
                target = getattr(owner, f.attr, None)
        if isinstance(target, types.FunctionType) and target.__module__.startswith("validation.cli"):
            names |= _reads(target, seen)
    return names


def test_every_subcommand_is_there():
    assert set(PARSERS) == {"frequencies", "matrices", "bem", "loads", "simulate", "stability", "validate", "paper",
                            "sweep", "openfast write", "openfast run", "view"}


@pytest.mark.parametrize("name", sorted(PARSERS))
def test_every_option_has_help_text(name):
    for a in arguments(PARSERS[name]):
        assert a.help and a.help.strip() and a.help != argparse.SUPPRESS, f"{name} {a.option_strings or a.dest}"


@pytest.mark.parametrize("name", sorted(PARSERS))
def test_no_subcommand_accepts_an_option_its_handler_ignores(name):
    run = PARSERS[name].get_default("run")
    read = _reads(run, set()) | _reads(main, set())
    ignored = [a.option_strings or a.dest for a in arguments(PARSERS[name]) if a.dest not in read]
    assert not ignored, f"{name} accepts options it never reads: {ignored}"


def test_one_spelling_hyphens_everywhere():
    for name, p in PARSERS.items():
        for a in arguments(p):
            for s in a.option_strings:
                assert s.startswith("--") and s == s.lower() and "_" not in s, f"{name} {s}"
            for c in a.choices or ():
                assert "_" not in str(c), f"{name} {a.option_strings}: choice {c!r}"
    # the same option means the same thing: the same choices wherever it is offered
    by_option = {}
    for name, p in PARSERS.items():
        for a in arguments(p):
            if a.choices and a.dest != "model":          # --model: all only where both models run
                by_option.setdefault(a.dest, set()).add(tuple(a.choices))
    assert all(len(c) == 1 for c in by_option.values()), by_option


def test_the_shear_has_one_default_the_loads_own_wherever_loads_are_made():
    assert options.DEFAULT_SHEAR_EXPONENT == inspect.signature(make_loads).parameters["shear_exponent"].default
    for name in LOAD_MAKERS:
        assert PARSERS[name].get_default("shear") == options.DEFAULT_SHEAR_EXPONENT, name


def test_the_pitch_defaults_to_the_schedule_except_the_papers_zero():
    for name, p in PARSERS.items():
        if any(a.dest == "pitch" for a in arguments(p)):
            expected = "0" if name == "paper" else None
            assert p.get_default("pitch") == expected, name
    assert "paper's case" in next(a.help for a in arguments(PARSERS["paper"]) if a.dest == "pitch")


def test_hyphenated_choices_map_to_the_library_values():
    args = build_parser().parse_args(["simulate", "--rpm", "12.1", "--tuning", "den-hartog",
                                      "--multibody-cable", "constant-tension", "--reduced-cable", "consistent"])
    assert options.multibody_options(args).cable == "constant_tension"
    o = options.run_options(args)
    assert o.tuning == "den_hartog" and o.cable == "consistent"


def test_help_lists_the_exit_codes(capsys):
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    for line in ("0    every check passed", "1    a check failed", "2    bad input", "3    a solver failed",
                 "143  interrupted"):
        assert line in text
    for module in SUBCOMMANDS:
        assert "Exit status:" in module.__doc__, module.__name__
