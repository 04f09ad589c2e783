"""Bracketed root finding by Regula Falsi, batched over any array shape."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Array = np.ndarray


def regula_falsi(
    f: Callable[[Array], Array],
    a: Array | float,
    b: Array | float,
    tol: float = 1e-9,
    max_iter: int = 8,
) -> tuple[Array, int]:
    """Roots of ``f`` in the brackets ``[a, b]``, element-wise.

    Regula Falsi with the Illinois modification (the retained end's value is
    halved when the same end is kept twice), so convergence stays superlinear
    on convex pieces where plain false position stalls. ``f`` is evaluated on
    whole arrays. Each element stops (its root is kept from then on) once it
    moved less than ``tol`` (the source's stopping rule ``|x_k - x_{k-1}| <
    eps``), so an element's root does not depend on the others it is solved
    with; the loop ends when all have, or after ``max_iter`` iterations.
    Brackets without a sign change return the end with the smaller ``|f|``.

    Returns:
        The roots (shape of the broadcast brackets) and the iterations used.
    """
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    a, b = a.copy(), b.copy()
    fa, fb = f(a), f(b)
    no_sign_change = fa * fb > 0
    best_end = np.where(np.abs(fa) <= np.abs(fb), a, b)
    x_prev = best_end
    side = np.zeros(a.shape, dtype=np.int8)
    x = x_prev
    stopped = no_sign_change.copy()
    iterations = 0
    for iterations in range(1, max_iter + 1):  # noqa: B007 - reported to the caller
        denom = fb - fa
        safe = np.abs(denom) > 1e-300
        x = np.where(safe, b - (b - a) / np.where(safe, denom, 1.0) * fb, 0.5 * (a + b))
        x = np.where(stopped, x_prev, x)  # a stopped element keeps its root
        fx = f(x)
        left = fa * fx < 0  # root in [a, x]: x becomes the new b
        # Illinois: halve the value at the end that is kept a second time.
        fa = np.where(left & (side == -1), 0.5 * fa, fa)
        fb = np.where(~left & (side == 1), 0.5 * fb, fb)
        b, fb, a, fa = (
            np.where(left, x, b), np.where(left, fx, fb),
            np.where(left, a, x), np.where(left, fa, fx),
        )
        side = np.where(left, -1, 1).astype(np.int8)
        exact = fx == 0
        a = np.where(exact, x, a)
        b = np.where(exact, x, b)
        stopped |= (np.abs(x - x_prev) < tol) | exact
        x_prev = x
        if np.all(stopped):
            break
    x = np.where(no_sign_change, best_end, x)
    return x, iterations
