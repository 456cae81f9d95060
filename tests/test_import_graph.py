"""The package's shape: no import circles (neither at module level nor hidden in an import inside a
function), no module over 500 lines, no function over 150 lines except numba kernels.

The import graph is read from the source (AST), every ``import`` and ``from ... import`` wherever it
stands, so a circle that only closes when some function runs is found too. An edge goes to the
module that the statement executes: ``from pkg.mod import name`` -> pkg.mod (and pkg.mod.name when
that is a module itself); ``from pkg import name`` -> pkg (its __init__) unless name is a module of
pkg. Importing a submodule also runs its package's __init__ first; that edge is not counted, since
every package whose __init__ re-exports its modules would otherwise be a "circle".
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("turbine", "reduced_model", "multibody_model", "validation")
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 150


def _module_files() -> dict[str, Path]:
    mods = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            mods[".".join(parts)] = path
    return mods


MODULES = _module_files()


def _package_of(module: str, path: Path) -> str:
    return module if path.name == "__init__.py" else module.rpartition(".")[0]


def _imports(module: str, path: Path, source_text: str | None = None, known=None) -> set[str]:
    """The modules of the packages that `module` imports, anywhere in its source."""
    known = MODULES if known is None else known
    tree = ast.parse(path.read_text() if source_text is None else source_text, str(path))
    targets = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = _package_of(module, path).split(".")
                base = base[:len(base) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            names = [f"{source}.{alias.name}" for alias in node.names]
            submodules = [n for n in names if n in known]
            targets.update(submodules)
            if len(submodules) < len(names):
                targets.add(source)
    return {t for t in targets if t in known and t != module}


def import_graph() -> dict[str, set[str]]:
    return {m: _imports(m, p) for m, p in MODULES.items()}


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index, low, on_stack, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _is_numba_kernel(fn: ast.FunctionDef) -> bool:
    for dec in fn.decorator_list:
        target = dec.func if isinstance(dec, ast.Call) else dec
        name = target.attr if isinstance(target, ast.Attribute) else getattr(target, "id", "")
        if name in ("njit", "jit", "vectorize", "guvectorize", "cfunc", "stencil"):
            return True
    return False


def long_functions() -> list[str]:
    out = []
    for module, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _is_numba_kernel(node):
                first = min([node.lineno] + [d.lineno for d in node.decorator_list])
                n = node.end_lineno - first + 1
                if n > MAX_FUNCTION_LINES:
                    out.append(f"{module}.{node.name}: {n} lines")
    return out


def test_the_graph_reader_sees_imports_inside_functions():
    """Self-check on made-up modules: an import inside a function is an edge, and a circle that
    only closes through it is found."""
    known = {"p", "p.a", "p.b", "p.c"}
    src_a = "import numpy\nfrom . import c\n\ndef f():\n    from .b import g\n    return g\n"
    assert _imports("p.a", Path("p/a.py"), src_a, known) == {"p.b", "p.c"}
    assert _imports("p.b", Path("p/b.py"), "from p import thing\nimport p.a\n", known) == {"p", "p.a"}
    assert import_cycles({"p.a": {"p.b"}, "p.b": {"p.a"}, "p.c": {"p.a"}}) == [["p.a", "p.b"]]
    assert import_cycles({"p.a": {"p.b"}, "p.b": set()}) == []


def test_the_graph_covers_every_package():
    assert set(PACKAGES) <= set(MODULES)
    graph = import_graph()
    # a known edge of each kind: relative at module level, absolute across packages
    assert "turbine.deck" in graph["turbine.sections"]
    assert "turbine.case" in graph["reduced_model.stability"]


@pytest.mark.parametrize("package", PACKAGES)
def test_no_import_circles(package):
    cycles = [c for c in import_cycles(import_graph()) if any(m.split(".")[0] == package for m in c)]
    assert cycles == [], f"import circles: {cycles}"


@pytest.mark.parametrize("package", PACKAGES)
def test_modules_are_under_500_lines(package):
    long = {m: n for m, p in MODULES.items() if m.split(".")[0] == package
            and (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES}
    assert long == {}


@pytest.mark.parametrize("package", PACKAGES)
def test_functions_are_under_150_lines_except_numba_kernels(package):
    long = [f for f in long_functions() if f.split(".")[0] == package]
    assert long == []
