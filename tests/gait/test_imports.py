"""gait_systems and engine (but engine.render / engine.app) never import pyglet's GL or window modules."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FORBIDDEN = ("pyglet.gl", "pyglet.graphics", "pyglet.window")
EXEMPT = (ROOT / "engine" / "render", ROOT / "engine" / "app", ROOT / "engine" / "app.py")


def _sources() -> list[Path]:
    files = sorted((ROOT / "gait_systems").rglob("*.py")) + sorted((ROOT / "engine").rglob("*.py"))
    return [f for f in files if not any(f == e or e in f.parents for e in EXEMPT)]


def _imported_modules(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.extend(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
            names.extend(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def _forbidden(name: str) -> bool:
    return any(name == f or name.startswith(f + ".") for f in FORBIDDEN)


def test_sources_are_found() -> None:
    files = _sources()
    assert any(f.name == "world.py" for f in files)
    assert not any("render" in f.relative_to(ROOT).parts for f in files)  # (a checkout may be named render)


@pytest.mark.parametrize("path", _sources(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_gl_or_window_imports(path: Path) -> None:
    bad = [n for n in _imported_modules(path) if _forbidden(n)]
    assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


def test_checker_catches_a_forbidden_import(tmp_path: Path) -> None:
    sample = tmp_path / "bad.py"
    sample.write_text("from pyglet import gl\nimport pyglet.window.key\n")
    assert [n for n in _imported_modules(sample) if _forbidden(n)] == ["pyglet.gl", "pyglet.window.key"]
