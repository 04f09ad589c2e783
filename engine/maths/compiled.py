"""How the batched kernels are compiled (numba), and the array forms the compiled loops take.

At a thousand rows numpy spends its time on temporaries and per-call overhead;
a compiled loop over the rows does the same arithmetic in one pass. Kernels
keep their numpy-array signatures and flatten their inputs with these helpers.
"""

from __future__ import annotations

import numba
import numpy as np

Array = np.ndarray

jit = numba.njit(cache=True, nogil=True)
"""How every kernel is compiled: cached on disk (``__pycache__``, or numba's user cache where the
package is read-only), no fast-math (results equal the numpy expressions they replace to rounding)."""


def as_rows(a: Array) -> Array:
    """``a`` as a C-contiguous float64 array (itself when it already is one): what the compiled
    kernels take."""
    return np.asarray(a, dtype=np.float64, order="C")


def flat_rows(*arrays: Array) -> tuple[tuple[int, ...], list[Array]]:
    """The broadcast shape of float ``arrays`` and each of them broadcast to it as one flat,
    contiguous float64 row axis (a view where an array already has the shape)."""
    arrays = [as_rows(a) for a in arrays]
    shape = arrays[0].shape
    if any(a.shape != shape for a in arrays):
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
        arrays = [a if a.shape == shape else np.broadcast_to(a, shape).copy() for a in arrays]
    return shape, [a.reshape(-1) for a in arrays]
