"""The packages' layering (issue 21): ``game_demo -> assets -> gait_systems -> engine``, no import cycles.

A module imports from its own package or the packages below it, at module level and inside functions;
imports under ``if TYPE_CHECKING:`` are annotations only and are left out of both checks. ``assets``
sits above ``gait_systems``: its character generator takes the canonical joint names from it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("engine", "gait_systems", "assets", "game_demo")
"""Packages from the bottom up."""
GAIT_ORDER = ("gait_systems.pool", "gait_systems.state", "gait_systems.lod", "gait_systems.processors",
              "gait_systems.world")
"""The walk's modules from the bottom up (issue 21 item 4): the pool, the state, level of detail, the
stages, the API."""
LONGEST_FILE = 520
"""Lines a source file of the packages may have (issue 21: about 500, each file one idea)."""


def module_name(path: Path) -> str:
    """Dotted module name of a source file under ROOT."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(source: str, name: str, is_package: bool) -> tuple[set[str], set[str]]:
    """Modules ``(at module level, inside functions)`` a module's source imports (absolute names,
    relative imports resolved; ``from a import b`` yields ``a`` and ``a.b``), leaving out imports under
    ``if TYPE_CHECKING:``."""
    top: set[str] = set()
    lazy: set[str] = set()

    def visit(node: ast.AST, into: set[str]) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                continue
            here = lazy if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)) else into
            if isinstance(child, ast.Import):
                here.update(alias.name for alias in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    package = name.split(".") if is_package else name.split(".")[:-1]
                    package = package[:len(package) - child.level + 1]
                    base = ".".join(package + ([base] if base else []))
                here.add(base)
                here.update(f"{base}.{alias.name}" for alias in child.names)
            visit(child, here)

    visit(ast.parse(source), top)
    return top, lazy


def _graph() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    files = {module_name(p): p for layer in LAYERS for p in (ROOT / layer).rglob("*.py")}
    top, lazy = {}, {}
    for name, path in files.items():
        t, f = imports(path.read_text(encoding="utf-8"), name, path.name == "__init__.py")
        top[name] = {m for m in t if m in files and m != name}
        lazy[name] = {m for m in f if m in files and m != name}
    return top, lazy


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


TOP, LAZY = _graph()


def _layer(module: str) -> int:
    return LAYERS.index(module.split(".")[0])


def test_the_graph_is_read() -> None:
    assert "gait_systems.kernels.legs" in TOP["gait_systems.processors"]
    assert "engine.assets" in LAZY["game_demo.loading"] | TOP["game_demo.loading"]  # inside a function


@pytest.mark.parametrize("layer", LAYERS)
def test_no_import_reaches_a_higher_package(layer: str) -> None:
    bad = sorted((m, d) for m in TOP if m.split(".")[0] == layer for d in TOP[m] | LAZY[m]
                 if _layer(d) > _layer(m))
    assert not bad, f"{layer} imports upward: {bad}"


def test_no_import_cycles() -> None:
    assert not cycles({m: TOP[m] | LAZY[m] for m in TOP})


def test_the_walks_modules_import_only_those_below_them() -> None:
    bad = sorted((m, d) for i, m in enumerate(GAIT_ORDER) for d in TOP[m] | LAZY[m]
                 if d in GAIT_ORDER[i + 1:])
    assert not bad, f"imports against {' -> '.join(GAIT_ORDER)}: {bad}"
    assert "gait_systems.pool" in TOP["gait_systems.state"]  # the graph holds the walk's own imports
    assert "gait_systems.state" in TOP["gait_systems.lod"]


def test_no_source_file_is_over_about_500_lines() -> None:
    long = sorted((str(p.relative_to(ROOT)), n) for layer in LAYERS for p in (ROOT / layer).rglob("*.py")
                  if (n := len(p.read_text(encoding="utf-8").splitlines())) > LONGEST_FILE)
    assert not long, f"source files over {LONGEST_FILE} lines: {long}"


def test_the_checks_catch_what_they_look_for() -> None:
    top, lazy = imports("from . import b\nif TYPE_CHECKING:\n    import c\ndef f():\n    import game_demo\n",
                        "engine.a", False)
    assert top == {"engine", "engine.b"} and lazy == {"game_demo"}
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []
