"""Bracketed root finding by Regula Falsi, batched over any array shape."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from engine.maths.compiled import jit, jit_inline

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
    fa, fb = np.asarray(f(a), dtype=float), np.asarray(f(b), dtype=float)
    # f may broadcast the brackets further (its own parameters per element)
    shape = np.broadcast_shapes(a.shape, fa.shape, fb.shape)
    a, b, fa, fb = (np.broadcast_to(v, shape) for v in (a, b, fa, fb))
    a, b, fa, fb = (v.ravel().copy() for v in (a, b, fa, fb))
    no_sign_change = fa * fb > 0
    best_end = np.where(np.abs(fa) <= np.abs(fb), a, b)
    x_prev = best_end.copy()
    side = np.zeros(a.shape, dtype=np.int8)
    stopped = no_sign_change.copy()
    x = x_prev.copy()
    iterations = 0
    for iterations in range(1, max_iter + 1):  # noqa: B007 - reported to the caller
        _secant_rows(a, b, fa, fb, stopped, x_prev, x)
        fx = np.asarray(f(x.reshape(shape)), dtype=float).ravel()
        _illinois_rows(a, b, fa, fb, side, x, fx, x_prev, stopped, tol)
        if np.all(stopped):
            break
    x = np.where(no_sign_change, best_end, x)
    return x.reshape(shape), iterations


@jit
def _secant_rows(a: Array, b: Array, fa: Array, fb: Array, stopped: Array, x_prev: Array, x: Array) -> None:
    for k in range(a.size):
        x[k] = secant(a[k], b[k], fa[k], fb[k], stopped[k], x_prev[k])


@jit
def _illinois_rows(a: Array, b: Array, fa: Array, fb: Array, side: Array, x: Array, fx: Array, x_prev: Array,
                   stopped: Array, tol: float) -> None:
    for k in range(a.size):
        a[k], b[k], fa[k], fb[k], side[k], stopped[k] = illinois(a[k], b[k], fa[k], fb[k], side[k], x[k],
                                                                 fx[k], x_prev[k], stopped[k], tol)
        x_prev[k] = x[k]


@jit_inline
def secant(a: float, b: float, fa: float, fb: float, stopped: bool, x_prev: float) -> float:
    """The next Regula Falsi point of one bracket (a stopped element keeps its root)."""
    if stopped:
        return x_prev
    denom = fb - fa
    return b - (b - a) / denom * fb if abs(denom) > 1e-300 else 0.5 * (a + b)


@jit_inline
def illinois(a: float, b: float, fa: float, fb: float, side: int, x: float, fx: float, x_prev: float,
             stopped: bool, tol: float) -> tuple[float, float, float, float, int, bool]:
    """One bracket after its point ``x`` (value ``fx``): the new ``(a, b, fa, fb, side, stopped)``."""
    left = fa * fx < 0  # root in [a, x]: x becomes the new b
    # Illinois: halve the value at the end that is kept a second time.
    if left and side == -1:
        fa = 0.5 * fa
    if not left and side == 1:
        fb = 0.5 * fb
    if left:
        b, fb = x, fx
    else:
        a, fa = x, fx
    exact = fx == 0
    if exact:
        a = b = x
    return a, b, fa, fb, -1 if left else 1, stopped or abs(x - x_prev) < tol or exact


@jit_inline
def regula_falsi_at(f, params: tuple, a: float, b: float, tol: float, max_iter: int) -> float:
    """:func:`regula_falsi` of one bracket inside compiled code: the root of compiled ``f(x, params)``
    in ``[a, b]``, by the same steps (so the same root as the batched call gives that element)."""
    fa, fb = f(a, params), f(b, params)
    if fa * fb > 0:  # no sign change: the end nearer a root
        return a if abs(fa) <= abs(fb) else b
    x_prev = a if abs(fa) <= abs(fb) else b
    side = 0
    for _ in range(max_iter):
        x = secant(a, b, fa, fb, False, x_prev)
        a, b, fa, fb, side, stopped = illinois(a, b, fa, fb, side, x, f(x, params), x_prev, False, tol)
        x_prev = x
        if stopped:
            break
    return x_prev
