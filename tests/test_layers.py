"""The layer map of CONTRIBUTING.md, checked on the source: every eosma import (function-local
ones too, and the package ``__init__`` each import runs first) runs down the layers, no module
cycle exists, nothing below the CLI prints, and files and functions keep to their sizes."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import eosma

SRC = Path(eosma.__file__).resolve().parent
# shared helpers and the paper's constants, below everything
CORE = {"checks", "_loops", "_cache", "_jit", "_tiers", "extras", "progress", "paper"}
# part → the parts it may import (besides itself and the core)
ALLOWED = {
    "core": set(),
    "kinematics": set(),
    "collision": {"kinematics"},  # robot shapes, scenes, distances
    "objectives": {"kinematics", "collision"},
    "optim": {"objectives"},
    "ik": {"kinematics", "collision", "objectives", "optim"},
    "trajectory": {"kinematics"},
    "bench": {"kinematics", "objectives", "optim", "ik", "root"},  # root: __version__
    "warmup": {"kinematics", "objectives", "optim", "ik"},
    "precompile": {"kinematics", "objectives", "optim", "ik", "root"},  # root: CACHE_FOLDER
    "view": {"kinematics", "collision", "ik", "goals"},  # the browser viewer (viser)
    "cli": {"kinematics", "collision", "objectives", "optim", "ik", "trajectory", "bench",
            "warmup", "precompile", "goals", "view", "root"},
    "goals": {"objectives"},  # eosma.goals: the goal kinds, for users
    "root": {"kinematics", "collision", "objectives", "optim", "ik", "goals"},
    "__main__": {"cli"},  # python -m eosma: the command line
}
MAX_FILE_LINES = 400  # a source file stays under this (CONTRIBUTING.md, house rules)
MAX_FUNCTION_LINES = 120  # and a function


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        parts = path.relative_to(SRC.parent).with_suffix("").parts
        out[".".join(parts).removesuffix(".__init__")] = path
    return out


MODULES = _modules()


def part(module: str) -> str:
    """The layer a module belongs to: its folder (or file) under eosma."""
    names = module.split(".")
    if len(names) == 1:
        return "root"
    return "core" if names[1] in CORE else names[1]


def _absolute(node: ast.ImportFrom, module: str) -> str | None:
    """The module an ``from … import`` names, a relative one resolved against ``module``."""
    if node.level == 0:
        return node.module
    package = module if MODULES.get(module, Path()).name == "__init__.py" else (
        module.rpartition(".")[0])
    base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
    return f"{base}.{node.module}" if node.module else base


def imports(module: str, text: str | None = None) -> set[str]:
    """The eosma modules ``module`` imports anywhere in its text (``text``: instead of its
    file), and the packages each of them runs first: importing ``eosma.a.b.c`` runs
    ``eosma/a/__init__.py`` and ``eosma/a/b/__init__.py``, so what they import counts for the
    importer too (a package that holds the importer is running already, and is left out)."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8") if text is None else text)
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (name := _absolute(node, module)):
            subs = [f"{name}.{a.name}" for a in node.names if f"{name}.{a.name}" in MODULES]
            found.update(subs)
            if len(subs) < len(node.names):
                found.add(name)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
    parents = {".".join(m.split(".")[:k]) for m in found for k in range(2, m.count(".") + 1)}
    found |= {p for p in parents if not (module == p or module.startswith(p + "."))}
    return {m for m in found if m in MODULES and m != module}


GRAPH = {m: imports(m) for m in MODULES}


def test_every_part_is_known():
    assert {part(m) for m in MODULES} <= set(ALLOWED)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_run_down_the_layers(module):
    mine = part(module)
    wrong = sorted(t for t in GRAPH[module]
                   if part(t) not in {mine, "core"} | ALLOWED[mine])
    assert not wrong, f"{module} ({mine}) imports {wrong}"


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of ``graph`` with more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_no_module_cycle():
    assert cycles(GRAPH) == []


def test_the_layer_map_has_no_cycle():
    """So the parts (eosma's folders) form no circle either, as cli and bench once did."""
    assert cycles(ALLOWED) == []


def test_nothing_below_the_cli_prints():
    printing = [m for m in MODULES if part(m) != "cli" and any(
        isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id == "print"
        for n in ast.walk(ast.parse(MODULES[m].read_text(encoding="utf-8"))))]
    assert printing == []


def test_the_checker_sees_a_wrong_arrow():
    """The rules would catch optim importing ik, or a cycle (so the tests above can fail)."""
    assert part("eosma.ik.solve") not in {"optim", "core"} | ALLOWED["optim"]
    assert part("eosma.cli.bench") == "cli" and part("eosma.checks") == "core"
    assert "eosma.optim.registry" in GRAPH["eosma.optim.minimize"]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_the_checker_counts_the_packages_an_import_runs():
    """``from eosma.cli.io import note`` in bench runs cli's ``__init__`` (which imports the
    parser, and so every command): an import of cli, and a cycle back to bench; a relative
    import counts as its absolute form."""
    found = imports("eosma.bench.worker", "from eosma.cli.io import note\n")
    assert found == {"eosma.cli.io", "eosma.cli"}
    assert "eosma.cli.parser" in GRAPH["eosma.cli"]
    assert "eosma.ik" in imports("eosma.bench.worker", "import eosma.ik.methods\n")
    assert "eosma.ik" not in imports("eosma.ik.solve", "from eosma.ik.methods import DEFAULT\n")
    assert imports("eosma.ik.solve", "from .methods import DEFAULT\n") == {"eosma.ik.methods"}
    assert imports("eosma.ik", "from . import methods\n") == {"eosma.ik.methods"}
    assert imports("eosma.ik.solve", "from ..optim import registry\n") == {
        "eosma.optim.registry", "eosma.optim"}


def _lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def test_source_files_stay_under_400_lines():
    over = sorted(f"{p.relative_to(SRC.parent)} ({n} lines)" for p in MODULES.values()
                  if (n := _lines(p)) >= MAX_FILE_LINES)
    assert not over, f"split these files (under {MAX_FILE_LINES} lines each): {', '.join(over)}"


def test_functions_stay_under_120_lines():
    over = sorted(f"{path.relative_to(SRC.parent)}:{node.lineno} {node.name} ({n} lines)"
                  for path in MODULES.values()
                  for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
                  if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
                  and (n := node.end_lineno - node.lineno + 1) >= MAX_FUNCTION_LINES)
    assert not over, (f"split these functions (under {MAX_FUNCTION_LINES} lines each): "
                      f"{', '.join(over)}")
