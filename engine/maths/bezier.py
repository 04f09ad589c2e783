"""Piecewise cubic Bézier curves in 2-D (x = normalised time or distance, y = value).

A curve of ``n`` segments is an array of ``3 n + 1`` control points, shape
``(..., 3n+1, 2)``: segment ``k`` uses points ``3k .. 3k+3`` and shares its end
point with the next segment. Leading axes batch many curves (e.g. one per
walker). ``y(x)`` is found by solving ``x(t) = x`` with Regula Falsi on the
segment that contains ``x`` (GAIT_SPEC §6), so curves can change every frame
without re-tabulating.
"""

from __future__ import annotations

import numpy as np

from engine.maths.roots import regula_falsi

Array = np.ndarray


def segment_count(points: Array) -> int:
    """Number of cubic segments in control points of shape ``(..., 3n+1, 2)``."""
    n = points.shape[-2] - 1
    if n < 3 or n % 3:
        raise ValueError(f"control points: need 3n+1 points along axis -2, got {points.shape[-2]}")
    return n // 3


def bezier_cubic(p0: Array, p1: Array, p2: Array, p3: Array, t: Array) -> Array:
    """One cubic segment at parameter ``t`` ``(...)``; points ``(..., D)``."""
    t = np.asarray(t, dtype=float)[..., None]
    u = 1.0 - t
    return u**3 * p0 + 3 * u**2 * t * p1 + 3 * u * t**2 * p2 + t**3 * p3


def bezier_cubic_derivative(p0: Array, p1: Array, p2: Array, p3: Array, t: Array) -> Array:
    """Derivative d/dt of one cubic segment at ``t``."""
    t = np.asarray(t, dtype=float)[..., None]
    u = 1.0 - t
    return 3 * u**2 * (p1 - p0) + 6 * u * t * (p2 - p1) + 3 * t**2 * (p3 - p2)


def evaluate(points: Array, u: Array) -> Array:
    """Points on the curve at global parameter ``u`` in [0, n] (segment k spans [k, k+1]).

    Returns shape ``(..., 2)``; ``u`` broadcasts against the curve batch shape.
    """
    points = np.asarray(points, dtype=float)
    n = segment_count(points)
    u = np.asarray(u, dtype=float)
    seg = np.clip(np.floor(u).astype(int), 0, n - 1)
    t = np.clip(u - seg, 0.0, 1.0)
    p0, p1, p2, p3 = _segment_points(points, seg)
    return bezier_cubic(p0, p1, p2, p3, t)


def _segment_points(points: Array, seg: Array) -> tuple[Array, Array, Array, Array]:
    """Control points of segment ``seg`` (int array broadcasting with the batch shape)."""
    batch = np.broadcast_shapes(points.shape[:-2], np.shape(seg))
    pts = np.broadcast_to(points, (*batch, *points.shape[-2:]))
    seg = np.broadcast_to(seg, batch)
    base = (3 * seg)[..., None, None]
    idx = base + np.arange(4)[:, None]
    quad = np.take_along_axis(pts, np.broadcast_to(idx, (*batch, 4, 2)), axis=-2)
    return quad[..., 0, :], quad[..., 1, :], quad[..., 2, :], quad[..., 3, :]


def find_segment(points: Array, x: Array) -> Array:
    """Index of the segment whose x-span holds ``x`` (clamped to the first/last)."""
    points = np.asarray(points, dtype=float)
    n = segment_count(points)
    ends = points[..., 3:-1:3, 0]  # inner joins, shape (..., n-1)
    x = np.asarray(x, dtype=float)
    batch = np.broadcast_shapes(points.shape[:-2], x.shape)
    ends = np.broadcast_to(ends, (*batch, n - 1))
    return np.sum(np.broadcast_to(x, batch)[..., None] >= ends, axis=-1)


def y_at_x(
    points: Array, x: Array, tol: float = 1e-9, max_iter: int = 8, return_iterations: bool = False
) -> Array | tuple[Array, int]:
    """Value ``y`` of each curve at abscissa ``x`` (curves must be monotone in x per segment).

    ``x`` outside the curve's span is clamped to its ends. Batched: ``points``
    ``(..., 3n+1, 2)`` and ``x`` broadcast over the leading axes.
    """
    points = np.asarray(points, dtype=float)
    x = np.asarray(x, dtype=float)
    seg = find_segment(points, x)
    p0, p1, p2, p3 = _segment_points(points, seg)
    x = np.clip(np.broadcast_to(x, seg.shape), p0[..., 0], p3[..., 0])
    c = _power_basis(p0[..., 0], p1[..., 0], p2[..., 0], p3[..., 0])

    def fx(t: Array) -> Array:
        return ((c[0] * t + c[1]) * t + c[2]) * t + c[3] - x

    span = p3[..., 0] - p0[..., 0]
    t, iterations = regula_falsi(fx, np.zeros_like(x), np.ones_like(x), tol=tol, max_iter=max_iter)
    t = np.where(span > 0, t, 0.0)
    cy = _power_basis(p0[..., 1], p1[..., 1], p2[..., 1], p3[..., 1])
    y = ((cy[0] * t + cy[1]) * t + cy[2]) * t + cy[3]
    return (y, iterations) if return_iterations else y


def _power_basis(a: Array, b: Array, c: Array, d: Array) -> tuple[Array, Array, Array, Array]:
    """Coefficients of the cubic ``k3 t^3 + k2 t^2 + k1 t + k0`` for Bézier values a..d."""
    return (-a + 3 * b - 3 * c + d, 3 * a - 6 * b + 3 * c, -3 * a + 3 * b, a)


def slope_at_x(points: Array, x: Array, tol: float = 1e-9, max_iter: int = 8) -> Array:
    """dy/dx of each curve at ``x`` (one-sided at joins, from the segment holding ``x``)."""
    points = np.asarray(points, dtype=float)
    x = np.asarray(x, dtype=float)
    seg = find_segment(points, x)
    p0, p1, p2, p3 = _segment_points(points, seg)
    xc = np.clip(np.broadcast_to(x, seg.shape), p0[..., 0], p3[..., 0])
    c = _power_basis(p0[..., 0], p1[..., 0], p2[..., 0], p3[..., 0])
    t, _ = regula_falsi(lambda t: ((c[0] * t + c[1]) * t + c[2]) * t + c[3] - xc,
                        np.zeros_like(xc), np.ones_like(xc), tol=tol, max_iter=max_iter)
    d = bezier_cubic_derivative(p0, p1, p2, p3, t)
    return d[..., 1] / np.where(np.abs(d[..., 0]) > 1e-12, d[..., 0], 1e-12)


def apply_change_from_next_segment(current: Array, changed: Array, segment: Array | int) -> Array:
    """Blend a parameter change into a curve without a jump (GAIT_SPEC §6).

    The segment in progress (index ``segment``) and the next segment's first two
    control points (its start, shared with the current segment, and the handle
    that fixes the join's tangent) are kept from ``current``; every control
    point from the next segment's third one on comes from ``changed``.

    Args:
        current: curves in use, ``(..., 3n+1, 2)``.
        changed: the same curves built from the new parameters, same shape.
        segment: index of the segment in progress, broadcasting over the batch.

    Returns:
        New control points; equal to ``changed`` from index ``3 (segment+1) + 2`` on.
    """
    current = np.asarray(current, dtype=float)
    changed = np.asarray(changed, dtype=float)
    if current.shape != changed.shape:
        raise ValueError(f"curve shapes differ: {current.shape} vs {changed.shape}")
    first_changed = 3 * (np.asarray(segment) + 1) + 2
    idx = np.arange(current.shape[-2])
    take_new = idx >= np.asarray(first_changed)[..., None]
    return np.where(take_new[..., None], changed, current)
