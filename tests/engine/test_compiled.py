"""The compiled kernels' cache (engine.maths.compiled): a source edit anywhere gets a fresh cache."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from engine.maths import compiled


@pytest.fixture()
def package(tmp_path, monkeypatch):
    """A throwaway top-level package ``gait_cache_probe`` with one kernel module."""
    root = tmp_path / "gait_cache_probe"
    root.mkdir()
    (root / "__init__.py").write_text("")
    (root / "kernel.py").write_text("def add(a, b):\n    return a + b\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    yield root
    sys.modules.pop("gait_cache_probe", None)


def test_cache_folder_is_named_by_the_sources(package, tmp_path) -> None:
    first = compiled.cache_dir.__wrapped__("gait_cache_probe")
    assert first.parent == tmp_path / "cache"
    assert first.name.startswith("gait_cache_probe-")
    assert compiled.cache_dir.__wrapped__("gait_cache_probe") == first  # same sources, same folder
    (package / "helper.py").write_text("def one():\n    return 1\n")  # an edit in another file
    second = compiled.cache_dir.__wrapped__("gait_cache_probe")
    assert second != first
    (package / "helper.py").write_text("def one():\n    return 2\n")
    assert compiled.cache_dir.__wrapped__("gait_cache_probe") not in (first, second)


def test_kernels_compile_and_cache_there(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    compiled.cache_dir.cache_clear()
    try:
        def twice(x):
            return 2.0 * x
        twice.__module__ = "engine.probe"
        kernel = compiled.jit(twice)
        assert kernel(np.float64(1.5)) == 3.0
        assert any((tmp_path / "cache").rglob("*.nbi")), "no cache index written"
    finally:
        compiled.cache_dir.cache_clear()
