"""Polygon triangulation: fans for convex polygons, ear clipping for concave ones.

Triangles keep the winding of their polygon. Each polygon is triangulated in
its own best-fit plane (Newell normal), so slightly non-planar n-gons from
modelling tools work too. Convexity is checked for all polygons of one size at
once; only the concave (or self-overlapping) ones go through the per-polygon
ear clipper.
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray

_EPS = 1e-12


def newell_normal(points: Array) -> Array:
    """Area-weighted normals ``(..., 3)`` of polygons ``(..., n, 3)`` (length = twice the area).

    Points seen counter-clockwise from the normal's tip.
    """
    points = np.asarray(points, dtype=float)
    nxt = np.roll(points, -1, axis=-2)
    return np.sum(np.cross(points, nxt), axis=-2)


def _plane_coordinates(points: Array, normal: Array) -> Array:
    """2-D coordinates ``(..., n, 2)`` of ``(..., n, 3)`` points in the plane of ``normal`` ``(..., 3)``.

    The in-plane basis (u, v) makes (u, v, normal) right-handed, so a polygon that
    is counter-clockwise about its normal is counter-clockwise in 2-D.
    """
    n = normal / np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), _EPS)
    helper = np.where(np.abs(n[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    u = np.cross(helper, n)
    u /= np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), _EPS)
    v = np.cross(n, u)
    centred = points - points.mean(axis=-2, keepdims=True)
    return np.stack([np.einsum("...nk,...k->...n", centred, u),
                     np.einsum("...nk,...k->...n", centred, v)], axis=-1)


def _convex(points2d: Array) -> Array:
    """True per polygon ``(P,)`` for ``(P, n, 2)`` counter-clockwise polygons that are convex and simple."""
    edge = np.roll(points2d, -1, axis=-2) - points2d
    prev = np.roll(edge, 1, axis=-2)
    cross = prev[..., 0] * edge[..., 1] - prev[..., 1] * edge[..., 0]
    dot = np.sum(prev * edge, axis=-1)
    scale = np.max(np.abs(points2d), axis=(-2, -1)) ** 2 + _EPS
    turning = np.sum(np.arctan2(cross, dot), axis=-1)
    return np.all(cross >= -1e-9 * scale[..., None], axis=-1) & (np.abs(turning - 2 * np.pi) < 1e-3)


def ear_clip(points: Array) -> Array:
    """Triangulate one simple polygon by ear clipping.

    Args:
        points: ``(n, 2)`` or ``(n, 3)`` corners in order (any winding).

    Returns:
        ``(n - 2, 3)`` int corner indices, same winding as the polygon; fewer
        rows when collinear corners are dropped. A degenerate (zero-area)
        polygon falls back to a fan.
    """
    pts = np.asarray(points, dtype=float)
    n = pts.shape[0]
    if n < 3:
        return np.zeros((0, 3), dtype=np.int64)
    pts = pts - pts.mean(axis=0)
    extent = float(np.abs(pts).max())
    if not 0.0 < extent < np.inf:
        return _fan(n)
    pts = pts / extent  # unit size: the tolerances below are absolute
    if pts.shape[1] == 3:
        normal = newell_normal(pts)
        if np.linalg.norm(normal) <= _EPS:
            return _fan(n)
        pts = _plane_coordinates(pts, normal)
    area2 = float(np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1]))
    if abs(area2) <= 1e-12:
        return _fan(n)
    tol = 1e-10
    sign = 1.0 if area2 > 0 else -1.0  # work counter-clockwise, emit in the input's order
    remaining = list(range(n))
    triangles: list[tuple[int, int, int]] = []
    while len(remaining) > 3:
        m = len(remaining)
        best = None
        for k in range(m):
            a, b, c = remaining[k - 1], remaining[k], remaining[(k + 1) % m]
            turn = sign * _cross(pts[a], pts[b], pts[c])
            if turn <= tol:
                continue
            if not any(_inside(pts[q], pts[a], pts[b], pts[c], sign, tol)
                       for q in remaining if q not in (a, b, c)):
                best = k
                break
        if best is None:
            # No clean ear: drop the flattest corner (collinear, emits nothing) or clip the
            # most convex one (self-touching input).
            turns = [sign * _cross(pts[remaining[k - 1]], pts[remaining[k]], pts[remaining[(k + 1) % m]])
                     for k in range(m)]
            flat = int(np.argmin(np.abs(turns)))
            if abs(turns[flat]) <= tol:
                remaining.pop(flat)
                continue
            best = int(np.argmax(turns))
        a, b, c = remaining[best - 1], remaining[best], remaining[(best + 1) % m]
        triangles.append((a, b, c))
        remaining.pop(best)
    a, b, c = remaining
    if abs(_cross(pts[a], pts[b], pts[c])) > tol:
        triangles.append((a, b, c))
    return np.asarray(triangles, dtype=np.int64).reshape(-1, 3)


def _cross(a: Array, b: Array, c: Array) -> float:
    """z of (b - a) x (c - b): positive where a-b-c turns left."""
    return float((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]))


def _inside(q: Array, a: Array, b: Array, c: Array, sign: float, tol: float) -> bool:
    """Whether q lies inside or on the edge of triangle abc (orientation ``sign``)."""
    if np.array_equal(q, a) or np.array_equal(q, b) or np.array_equal(q, c):
        return False
    d1 = sign * _cross(a, b, q)
    d2 = sign * _cross(b, c, q)
    d3 = sign * _cross(c, a, q)
    return d1 >= -tol and d2 >= -tol and d3 >= -tol


def bridge_holes(outer: Array, holes: list[Array]) -> Array:
    """Join holes into their outer polygon by bridge edges, so ear clipping can fill the ring.

    Each hole is cut open at its rightmost corner (in the outer polygon's plane)
    and connected to a corner of the ring it can see (Eberly's method); the
    bridge runs there and back, so the result is one weakly simple polygon.

    Args:
        outer: ``(n, 3)`` outer corners in order.
        holes: ``(m_k, 3)`` corners of each hole (either winding), inside ``outer``.

    Returns:
        Indices into ``concatenate([outer, *holes])`` walking the bridged ring,
        wound like ``outer``; the two corners of each bridge appear twice.
    """
    everything = np.concatenate([outer, *holes]).astype(float)
    normal = newell_normal(np.asarray(outer, dtype=float))
    flat = _plane_coordinates(everything, normal)
    ring = list(range(len(outer)))
    starts = np.cumsum([len(outer), *(len(h) for h in holes)])[:-1]
    loops = []
    for start, hole in zip(starts, holes, strict=True):
        loop = list(range(int(start), int(start) + len(hole)))
        x, y = flat[loop, 0], flat[loop, 1]
        area2 = float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        loops.append(loop if area2 < 0 else loop[::-1])  # holes run clockwise
    loops.sort(key=lambda loop: -flat[loop, 0].max())
    for loop in loops:
        m = max(range(len(loop)), key=lambda k: flat[loop[k], 0])
        at = _visible_ring_position(flat, ring, flat[loop[m]])
        ring = ring[:at + 1] + loop[m:] + loop[:m] + [loop[m], ring[at]] + ring[at + 1:]
    return np.asarray(ring, dtype=np.int64)


def _visible_ring_position(flat: Array, ring: list[int], corner: Array) -> int:
    """Position in ``ring`` (counter-clockwise, 2-D ``flat``) of a corner visible from ``corner``."""
    mx, my = corner
    best, hit, edge = np.inf, None, None
    for k in range(len(ring)):
        a, b = flat[ring[k]], flat[ring[(k + 1) % len(ring)]]
        if (a[1] - my) * (b[1] - my) > 0 or a[1] == b[1]:
            continue
        x = a[0] + (my - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        if mx <= x < best:
            best, hit, edge = x, np.array([x, my]), k
    if edge is None:
        raise ValueError("a hole is not inside its outer polygon")
    k0, k1 = edge, (edge + 1) % len(ring)
    at = k0 if flat[ring[k0], 0] > flat[ring[k1], 0] else k1
    target = flat[ring[at]]
    if np.allclose(target, hit):
        return at
    # Reflex ring corners inside the triangle (corner, hit, target) would block the view: take the one
    # seen at the smallest angle from the ray.
    blockers = []
    n = len(ring)
    for k in range(n):
        p = flat[ring[k]]
        if k == at or _cross(flat[ring[k - 1]], p, flat[ring[(k + 1) % n]]) >= 0:
            continue
        inside = _cross(corner, hit, p), _cross(hit, target, p), _cross(target, corner, p)
        if all(d > 0 for d in inside) or all(d < 0 for d in inside):
            offset = p - corner
            blockers.append((-offset[0] / np.hypot(*offset), np.hypot(*offset), k))
    return min(blockers)[2] if blockers else at


def _fan(n: int) -> Array:
    k = np.arange(1, n - 1)
    return np.stack([np.zeros_like(k), k, k + 1], axis=-1)


def triangulate_polygons(points: Array, counts: Array) -> Array:
    """Triangulate many polygons given as one flat corner list.

    Args:
        points: ``(C, 3)`` corner positions, polygon after polygon, each in its winding order.
        counts: ``(P,)`` corners per polygon (``sum(counts) == C``); polygons with fewer
            than 3 corners produce no triangles.

    Returns:
        ``(T, 3)`` int64 indices into the corner list, polygon by polygon, each
        triangle wound like its polygon.
    """
    points = np.asarray(points, dtype=float)
    counts = np.asarray(counts, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]) if counts.size else counts
    pieces: list[Array] = []
    owners: list[Array] = []
    for n in np.unique(counts):
        if n < 3:
            continue
        which = np.nonzero(counts == n)[0]
        corners = starts[which, None] + np.arange(n)
        if n == 3:
            pieces.append(corners)
            owners.append(which)
            continue
        poly = points[corners]
        normal = newell_normal(poly)
        convex = _convex(_plane_coordinates(poly, normal))
        fan = _fan(int(n))
        pieces.append(corners[convex][:, fan].reshape(-1, 3))
        owners.append(np.repeat(which[convex], n - 2))
        for p in np.nonzero(~convex)[0]:
            local = ear_clip(poly[p])
            pieces.append(corners[p][local])
            owners.append(np.full(local.shape[0], which[p]))
    if not pieces:
        return np.zeros((0, 3), dtype=np.int64)
    tris = np.concatenate(pieces).astype(np.int64)
    order = np.argsort(np.concatenate(owners), kind="stable")
    return tris[order]
