"""The layer map of CONTRIBUTING.md, checked on the source: every eosma import (function-local
ones too) runs down the layers, no module cycle exists, and nothing below the CLI prints."""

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
    "objectives": {"kinematics"},
    "optim": {"objectives"},
    "ik": {"kinematics", "objectives", "optim"},
    "trajectory": {"kinematics"},
    "bench": {"kinematics", "objectives", "optim", "ik", "root"},  # root: __version__
    "warmup": {"kinematics", "objectives", "optim", "ik"},
    "precompile": {"kinematics", "objectives", "optim", "ik", "root"},  # root: CACHE_FOLDER
    "cli": {"kinematics", "objectives", "optim", "ik", "trajectory", "bench", "warmup",
            "precompile", "goals", "root"},
    "goals": {"objectives"},  # eosma.goals: the goal kinds, for users
    "root": {"kinematics", "objectives", "optim", "ik", "goals"},
}


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        parts = path.relative_to(SRC.parent).with_suffix("").parts
        out[".".join(parts).removesuffix(".__init__")] = path
    return out


MODULES = _modules()


def part(module: str) -> str:
    """The layer a module belongs to."""
    names = module.split(".")
    if len(names) == 1:
        return "root"
    top = names[1]
    if top in CORE:
        return "core"
    if top == "cli" or module == "eosma.bench.cli":
        return "cli"
    return top


def imports(module: str) -> set[str]:
    """The eosma modules ``module`` imports anywhere in its text."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            subs = [f"{node.module}.{a.name}" for a in node.names
                    if f"{node.module}.{a.name}" in MODULES]
            found.update(subs)
            if len(subs) < len(node.names):
                found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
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


def test_no_module_cycle():
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in GRAPH[v]:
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
                cycles.append(sorted(component))

    for v in GRAPH:
        if v not in index:
            visit(v)
    assert cycles == []


def test_nothing_below_the_cli_prints():
    printing = [m for m in MODULES if part(m) != "cli" and any(
        isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id == "print"
        for n in ast.walk(ast.parse(MODULES[m].read_text(encoding="utf-8"))))]
    assert printing == []


def test_the_checker_sees_a_wrong_arrow():
    """The rules would catch optim importing ik, or a cycle (so the tests above can fail)."""
    assert part("eosma.ik.solve") not in {"optim", "core"} | ALLOWED["optim"]
    assert part("eosma.bench.cli") == "cli" and part("eosma.checks") == "core"
    assert "eosma.optim.registry" in GRAPH["eosma.optim.minimize"]
