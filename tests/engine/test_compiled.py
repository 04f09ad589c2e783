"""engine.maths.compiled: the row flattening the compiled kernels take, compiling where no cache can be
written, and the cache folder that changes with any source edit."""

from __future__ import annotations

import sys

import numba
import numpy as np
import pytest

from engine.maths import compiled


def test_flat_rows_broadcasts_and_keeps_zero_d_shapes() -> None:
    shape, (a, b) = compiled.flat_rows(np.arange(3.0)[:, None], 2.0)
    assert shape == (3, 1)
    assert a.tolist() == [0.0, 1.0, 2.0] and b.tolist() == [2.0, 2.0, 2.0]
    shape, (c,) = compiled.flat_rows(np.float64(1.5))
    assert shape == () and c.tolist() == [1.5]
    assert compiled.as_rows(np.array(2.0)).shape == ()


def test_shared_rows_reads_a_shared_table_by_row_number() -> None:
    table = np.arange(6.0).reshape(2, 1, 3)  # two rows broadcast along a middle axis of 4
    rows, which = compiled.shared_rows(table, 1, (2, 4))
    assert rows.shape == (2, 3)
    assert np.array_equal(rows[which].reshape(2, 4, 3), np.broadcast_to(table, (2, 4, 3)))
    same, which = compiled.shared_rows(np.zeros((5, 3)), 1, (5,))
    assert which.size == 0 and same.shape == (5, 3)


def test_broadcast_rows_flattens_to_the_common_leading_shape() -> None:
    shape, (v, s) = compiled.broadcast_rows([(np.ones((4, 1, 3)), 1), (np.arange(2.0), 0)])
    assert shape == (4, 2)
    assert v.shape == (8, 3) and s.tolist() == [0.0, 1.0] * 4


def test_clip_value_is_np_clip_of_one_value() -> None:
    for x in (-2.0, 0.3, 5.0, np.inf, -np.inf):
        assert compiled.clip_value(x, -1.0, 1.0) == np.clip(x, -1.0, 1.0)
    assert np.isnan(compiled.clip_value(np.nan, -1.0, 1.0))


def test_kernels_compile_in_memory_where_no_cache_can_be_written(monkeypatch) -> None:
    """numba refuses cache=True at decoration when neither the package's __pycache__ nor a user cache
    directory is writable (a read-only install): the kernel must still compile and run."""
    real = numba.njit

    def refusing(*args, **kwargs):
        if kwargs.get("cache"):
            raise RuntimeError("cannot cache function 'twice': no locator available for file 'x.py'")
        return real(*args, **kwargs)

    monkeypatch.setattr(numba, "njit", refusing)

    def twice(x: float) -> float:
        return 2.0 * x

    kernel = compiled.jit(twice)
    assert kernel(1.5) == 3.0
    assert kernel.signatures  # compiled by numba, not the Python function run as it is


@pytest.fixture()
def package(tmp_path, monkeypatch):
    """A throwaway top-level package ``gait_cache_probe``: a kernel module that calls a helper module,
    and a report module no kernel imports."""
    root = tmp_path / "gait_cache_probe"
    root.mkdir()
    (root / "__init__.py").write_text("")
    (root / "kernel.py").write_text("from engine.maths.compiled import jit\nfrom . import helper\n\n\n"
                                    "@jit\ndef add(a, b):\n    return a + b + helper.one()\n")
    (root / "helper.py").write_text("def one():\n    return 1\n")
    (root / "report.py").write_text("from gait_cache_probe.kernel import add\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    yield root
    sys.modules.pop("gait_cache_probe", None)


def test_cache_folder_is_named_by_the_sources(package, tmp_path) -> None:
    """numba does not notice an edit to a helper in another file; the folder name does."""
    first = compiled.cache_dir.__wrapped__("gait_cache_probe")
    assert first.parent == tmp_path / "cache"
    assert first.name.startswith("gait_cache_probe-")
    assert compiled.cache_dir.__wrapped__("gait_cache_probe") == first  # same sources, same folder
    (package / "helper.py").write_text("def one():\n    return 2\n")  # an edit in a file the kernel calls
    second = compiled.cache_dir.__wrapped__("gait_cache_probe")
    assert second != first
    (package / "kernel.py").write_text((package / "kernel.py").read_text() + "\n")
    assert compiled.cache_dir.__wrapped__("gait_cache_probe") not in (first, second)


def test_edits_outside_the_kernels_keep_the_cache(package) -> None:
    """A report or scene module that no kernel imports does not change machine code: editing it must not
    recompile every kernel (minutes on 2 cores)."""
    kernel_files = [package / name for name in ("__init__.py", "helper.py", "kernel.py")]
    assert compiled.kernel_sources(package) == kernel_files
    first = compiled.cache_dir.__wrapped__("gait_cache_probe")
    (package / "report.py").write_text("from gait_cache_probe.kernel import add\n\nprint(add(1, 2))\n")
    (package / "notes.py").write_text("X = 1\n")
    assert compiled.cache_dir.__wrapped__("gait_cache_probe") == first


def test_kernels_of_scripts_are_cached_by_the_engine_sources(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    assert compiled.cache_dir.__wrapped__("__main__").name.startswith("__main__-")


def test_kernels_compile_and_cache_there(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    compiled.cache_dir.cache_clear()
    try:
        def thrice(x):
            return 3.0 * x
        thrice.__module__ = "engine.probe"
        kernel = compiled.jit(thrice)
        assert kernel(np.float64(1.5)) == 4.5
        assert any((tmp_path / "cache").rglob("*.nbi")), "no cache index written"
    finally:
        compiled.cache_dir.cache_clear()


def test_read_only_inputs_share_the_writable_compiled_version() -> None:
    """A read-only view (the pool's fixed arrays while level of detail narrows it) reaches the kernels
    typed writable: no second compiled version, loaded or compiled mid-game when it first comes."""
    from gait_systems.kernels import frames

    owner = np.tile(np.eye(3), (8, 1, 1))
    view = owner[:4]
    view.flags.writeable = False
    alias = compiled.as_rows(view)
    assert alias.flags.writeable and np.shares_memory(alias, owner)
    sealed = np.ones(3)
    sealed.flags.writeable = False
    assert compiled.as_rows(sealed).flags.writeable  # a copy: its memory is read-only at the source
    v = np.ones((4, 3))
    frames.apply(owner[:4], v)
    versions = len(frames._apply_rows.signatures)
    assert np.array_equal(frames.apply(view, v), v)
    assert len(frames._apply_rows.signatures) == versions
