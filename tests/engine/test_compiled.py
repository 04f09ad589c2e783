"""engine.maths.compiled: the row flattening the compiled kernels take, and compiling where no cache
can be written."""

from __future__ import annotations

import numba
import numpy as np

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
