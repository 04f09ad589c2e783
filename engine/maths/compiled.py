"""How the batched kernels are compiled (numba), and the array forms the compiled loops take.

At a thousand rows numpy spends its time on temporaries and per-call overhead;
a compiled loop over the rows does the same arithmetic in one pass. Kernels
keep their numpy-array signatures and flatten their inputs with these helpers.
"""

from __future__ import annotations

from collections.abc import Callable

import numba
import numpy as np

Array = np.ndarray


def jit(func: Callable) -> Callable:
    """How every kernel is compiled: no fast-math (results equal the numpy expressions they replace to
    rounding), cached on disk (the package's ``__pycache__``, else numba's user cache directory or
    ``NUMBA_CACHE_DIR``); where none of those is writable numba refuses ``cache=True`` at import, so the
    kernel is then compiled in memory on first use, every run."""
    try:
        return numba.njit(cache=True, nogil=True)(func)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(nogil=True)(func)


def as_rows(a: Array) -> Array:
    """``a`` as the compiled kernels read it: a C-contiguous float64 array (``a`` itself when it is
    one), typed writable even where ``a`` is a read-only view (the pool's fixed arrays while the level
    of detail narrows it, broadcast views). The kernels only read these; a read-only input would
    otherwise need a second compiled version of the kernel (numba types read-only arrays apart),
    loaded or compiled mid-game the first time it comes."""
    a = np.asarray(a, dtype=np.float64, order="C")
    if a.flags.writeable:
        return a
    alias = a.view()
    try:
        alias.flags.writeable = True
    except ValueError:  # memory read-only at its source
        return a.copy()
    return alias


def flat_rows(*arrays: Array) -> tuple[tuple[int, ...], list[Array]]:
    """The broadcast shape of float ``arrays`` and each of them broadcast to it as one flat,
    contiguous float64 row axis (a view where an array already has the shape)."""
    arrays = [as_rows(a) for a in arrays]
    shape = arrays[0].shape
    if any(a.shape != shape for a in arrays):
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
        arrays = [a if a.shape == shape else np.broadcast_to(a, shape).copy() for a in arrays]
    return shape, [a.reshape(-1) for a in arrays]


def shared_rows(table: Array, trailing: int, shape: tuple[int, ...]) -> tuple[Array, Array]:
    """``table`` ``(..., *trailing axes)``, whose leading axes broadcast to ``shape``, as rows ``(P, ...)``
    and the row each flat entry of ``shape`` reads (empty where entry ``k`` reads row ``k``): a table
    shared by many entries is not copied for each."""
    table = as_rows(table)
    lead = table.shape[:table.ndim - trailing]
    rows = table.reshape(-1, *table.shape[table.ndim - trailing:])
    if lead == shape:
        return rows, SAME_ROW
    return rows, np.broadcast_to(np.arange(rows.shape[0]).reshape(lead), shape).flatten()


SAME_ROW = np.empty(0, dtype=np.intp)
"""The row index array meaning "entry ``k`` reads row ``k``" (see :func:`shared_rows`)."""


def broadcast_rows(arrays: list[tuple[Array, int]]) -> tuple[tuple[int, ...], list[Array]]:
    """The broadcast shape of the leading axes of ``(array, trailing axes)`` pairs, and each array
    broadcast to it as flat rows ``(S, *trailing axes)`` (a view where it already has the shape)."""
    arrays = [(as_rows(a), k) for a, k in arrays]
    leads = [a.shape[:a.ndim - k] for a, k in arrays]
    shape = leads[0] if all(s == leads[0] for s in leads) else np.broadcast_shapes(*leads)
    return shape, [(a if s == shape else np.broadcast_to(a, (*shape, *a.shape[a.ndim - k:])).copy())
                   .reshape(-1, *a.shape[a.ndim - k:]) for (a, k), s in zip(arrays, leads, strict=True)]


@jit
def clip_value(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one value, for compiled loops (NaN stays NaN)."""
    return lo if x < lo else (hi if x > hi else x)
