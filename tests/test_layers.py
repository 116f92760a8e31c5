"""The package's layers: errors <- model <- engine <- xlsx <- sheets <- grading <- cli.

Every import statement of every module under rocketsheet/ is read (module level and inside
functions alike, with ``ast``), so an import deferred into a function to dodge a cycle is
still an arrow. A module may import its own layer and the layers to its left; no two modules
may import each other, directly or round a loop; and the top of the package holds only the
modules the layers leave there.
"""

from __future__ import annotations

import ast
from functools import lru_cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "rocketsheet"

#: Left to right: a module may import its own layer and those before it.
LAYERS = ("errors", "model", "engine", "xlsx", "sheets", "grading", "cli")

#: The modules at the top of the package, and their layers (the package itself holds only
#: its version, and imports nothing).
TOP = {"rocketsheet": "errors", "rocketsheet.errors": "errors", "rocketsheet.cli": "cli",
       "rocketsheet.__main__": "cli"}

def _name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


@lru_cache(maxsize=1)
def _trees() -> tuple:
    """(module, path, syntax tree) of every module, parsed once for the module's tests (the
    package is ~300 files: each parse of all of them is most of a second). Read only."""
    return tuple((name, path, ast.parse(path.read_text(encoding="utf-8")))
                 for name, path in _modules().items())


@lru_cache(maxsize=1)
def imports() -> dict[str, set[str]]:
    """{module: the rocketsheet modules it imports}, every import statement counted; made once
    for the module's tests, which only read it."""
    modules = _modules()
    graph: dict[str, set[str]] = {}
    for name, path, tree in _trees():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        out = graph[name] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[:len(base) - (node.level - 1)]
                    source = ".".join(base + ([node.module] if node.module else []))
                else:
                    source = node.module or ""
                # `from pkg import mod` imports the module; `from mod import name`, the module
                targets = [f"{source}.{a.name}" if f"{source}.{a.name}" in modules else source
                           for a in node.names]
            else:
                continue
            for t in targets:
                if t == "rocketsheet" or t.startswith("rocketsheet."):
                    assert t in modules, f"{name} imports {t}, which does not exist"
                    if t != name:
                        out.add(t)
    return graph


def layer(module: str) -> str:
    if module in TOP:
        return TOP[module]
    part = module.split(".")[1]
    assert part in LAYERS, f"{module} is in no layer"
    return part


def cycles(graph: dict[str, set[str]]) -> list[frozenset]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[frozenset] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_only_cli_errors_and_init_at_the_top():
    top = {p.name for p in PACKAGE.iterdir() if p.suffix == ".py"}
    assert top <= {"__init__.py", "cli.py", "errors.py", "__main__.py"}, sorted(top)
    packages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    assert packages <= set(LAYERS), sorted(packages)


def test_every_arrow_points_left():
    graph = imports()
    wrong = sorted(f"{a} ({layer(a)}) imports {b} ({layer(b)})"
                   for a, targets in graph.items() for b in targets
                   if LAYERS.index(layer(a)) < LAYERS.index(layer(b)))
    assert not wrong, "\n".join(wrong)


def test_no_cycle_between_modules():
    found = cycles(imports())
    assert not found, [sorted(c) for c in found]


def test_the_walk_sees_deferred_imports():
    """The walk counts an import inside a function (the arrows a deferred import hides)."""
    graph = imports()
    source = (PACKAGE / "cli.py").read_text(encoding="utf-8")
    assert "    from .grading.options import" in source      # inside a command's function
    assert "rocketsheet.grading.options" in graph["rocketsheet.cli"]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset("abc")]


def test_only_the_adapter_imports_formulas():
    """The reference engine (formulas, and schedula under it) is behind one module."""
    importers = set()
    for name, _path, tree in _trees():
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                roots = [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                roots = [(node.module or "").split(".")[0]]
            else:
                continue
            if {"formulas", "schedula"} & set(roots):
                importers.add(name)
    assert importers == {"rocketsheet.engine.formulas_adapter"}, sorted(importers)
