"""The public API is typed (the packages ship ``py.typed``): every public function and method of the
modules a game imports annotates its parameters and its result."""

from __future__ import annotations

import importlib
import inspect
from pathlib import Path

import pytest

PUBLIC_MODULES = ["gait_systems", "gait_systems.scene", "gait_systems.rig_mapping", "engine.assets",
                  "engine.terrain", "engine.app",
                  *(pytest.param(m, marks=pytest.mark.gl)
                    for m in ("engine.render.scene", "engine.render.camera"))]
REPO = Path(__file__).resolve().parents[2]


def _public_callables(module_name: str) -> list[tuple[str, object]]:
    module = importlib.import_module(module_name)
    names = getattr(module, "__all__", None) or [n for n in dir(module) if not n.startswith("_")]
    found = []
    for name in names:
        obj = getattr(module, name)
        if inspect.isfunction(obj):
            found.append((name, obj))
        elif inspect.isclass(obj) and obj.__module__.startswith(("engine", "gait_systems")):
            found += [(f"{name}.{m}", f) for m, f in vars(obj).items()
                      if inspect.isfunction(f) and (not m.startswith("_") or m == "__init__")]
    return [(n, f) for n, f in found if f.__module__.startswith(("engine", "gait_systems"))]


@pytest.mark.parametrize("module_name", PUBLIC_MODULES)
def test_public_functions_are_annotated(module_name: str) -> None:
    untyped = []
    for name, func in _public_callables(module_name):
        signature = inspect.signature(func)
        bare = [p for p, v in signature.parameters.items()
                if p not in ("self", "cls") and v.annotation is inspect.Parameter.empty]
        if bare or (signature.return_annotation is inspect.Signature.empty and func.__name__ != "__init__"):
            untyped.append(f"{name}: parameters {bare}, return annotated: "
                           f"{signature.return_annotation is not inspect.Signature.empty}")
    assert untyped == []
    assert _public_callables(module_name)


def test_every_package_carries_a_py_typed_marker() -> None:
    for package in ("engine", "gait_systems", "game_demo", "assets"):
        assert (REPO / package / "py.typed").is_file()
