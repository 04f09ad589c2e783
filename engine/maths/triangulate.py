"""Polygon triangulation: fans for convex polygons, ear clipping for concave ones.

Triangles keep the winding of their polygon. Each polygon is triangulated in
its own best-fit plane (Newell normal), so slightly non-planar n-gons from
modelling tools work too. Convexity is checked for all polygons of one size at
once; only the concave (or self-overlapping) ones go through the per-polygon
ear clipper.
"""

from __future__ import annotations

import numpy as np

from engine.maths.compiled import jit, jit_inline

Array = np.ndarray

_EPS = 1e-12

MAX_EAR_CLIP_CORNERS = 4096
"""Most corners of one concave polygon (holes' bridged rings included) that :func:`ear_clip` takes:
its time grows with the square of the corners (4,096: about 0.7 s on one core), so a larger one is
refused (:class:`PolygonTooLarge`) rather than left to run for minutes."""


class PolygonTooLarge(ValueError):
    """A concave polygon with more than :data:`MAX_EAR_CLIP_CORNERS` corners."""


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

    Raises:
        PolygonTooLarge: more than :data:`MAX_EAR_CLIP_CORNERS` corners.
    """
    pts = np.asarray(points, dtype=float)
    n = pts.shape[0]
    if n > MAX_EAR_CLIP_CORNERS:
        raise PolygonTooLarge(f"a concave polygon of {n} corners: at most {MAX_EAR_CLIP_CORNERS} are "
                              f"triangulated")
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
    return _clip_ears(pts, 1.0 if area2 > 0 else -1.0)


@jit
def _clip_ears(pts: Array, sign: float) -> Array:
    """Ear clipping of the unit-size 2-D polygon ``pts`` (orientation ``sign``): at each step the first
    corner in index order whose triangle turns left by more than the tolerance and holds no other
    corner is clipped; without one, the flattest corner is dropped (collinear: no triangle) or the
    most convex one clipped (self-touching input).

    O(n^2), not the O(n^3) of testing every corner at every step: each corner keeps the number of
    others inside its triangle; a removal recounts only its two neighbours (whose triangles change)
    and takes the removed corner off the counts of the triangles that held it.
    """
    n = pts.shape[0]
    tol = 1e-10
    prev = np.empty(n, dtype=np.int64)
    nxt = np.empty(n, dtype=np.int64)
    for k in range(n):
        prev[k] = (k - 1) % n
        nxt[k] = (k + 1) % n
    alive = np.ones(n, dtype=np.bool_)
    inside = np.zeros(n, dtype=np.int64)
    for v in range(n):
        inside[v] = _count_inside(pts, prev, nxt, alive, v, sign, tol)
    triangles = np.empty((max(n - 2, 0), 3), dtype=np.int64)
    emitted = 0
    head = 0
    m = n
    while m > 3:
        best = -1
        v = head
        for _ in range(m):
            if inside[v] == 0 and sign * _turn(pts, prev[v], v, nxt[v]) > tol:
                best = v
                break
            v = nxt[v]
        if best < 0:
            flat, sharpest = head, head
            flat_turn, sharpest_turn = np.inf, -np.inf
            v = head
            for _ in range(m):
                turn = sign * _turn(pts, prev[v], v, nxt[v])
                if abs(turn) < flat_turn:
                    flat, flat_turn = v, abs(turn)
                if turn > sharpest_turn:
                    sharpest, sharpest_turn = v, turn
                v = nxt[v]
            best = sharpest
            if flat_turn <= tol:
                best = flat
            else:
                triangles[emitted] = (prev[best], best, nxt[best])
                emitted += 1
        else:
            triangles[emitted] = (prev[best], best, nxt[best])
            emitted += 1
        a, c = prev[best], nxt[best]
        alive[best] = False
        nxt[a], prev[c] = c, a
        if best == head:
            head = c
        m -= 1
        v = c
        for _ in range(m):  # the removed corner leaves the counts of the unchanged triangles that held it
            if v != a and v != c and _inside(pts, best, prev[v], v, nxt[v], sign, tol):
                inside[v] -= 1
            v = nxt[v]
        inside[a] = _count_inside(pts, prev, nxt, alive, a, sign, tol)
        inside[c] = _count_inside(pts, prev, nxt, alive, c, sign, tol)
    a = head
    b = nxt[a]
    c = nxt[b]
    if m == 3 and abs(_turn(pts, a, b, c)) > tol:
        # The last three in index order, as the ring from the smallest survivor.
        triangles[emitted] = (a, b, c)
        emitted += 1
    return triangles[:emitted]


@jit_inline
def _turn(pts: Array, a: int, b: int, c: int) -> float:
    """z of (b - a) x (c - b): positive where a-b-c turns left."""
    return ((pts[b, 0] - pts[a, 0]) * (pts[c, 1] - pts[b, 1])
            - (pts[b, 1] - pts[a, 1]) * (pts[c, 0] - pts[b, 0]))


@jit_inline
def _same(pts: Array, p: int, q: int) -> bool:
    return pts[p, 0] == pts[q, 0] and pts[p, 1] == pts[q, 1]


@jit_inline
def _inside(pts: Array, q: int, a: int, b: int, c: int, sign: float, tol: float) -> bool:
    """Whether corner q lies inside or on the edge of triangle abc (orientation ``sign``); a corner at
    the same place as one of the triangle's does not count."""
    if _same(pts, q, a) or _same(pts, q, b) or _same(pts, q, c):
        return False
    return (sign * _turn(pts, a, b, q) >= -tol and sign * _turn(pts, b, c, q) >= -tol
            and sign * _turn(pts, c, a, q) >= -tol)


@jit_inline
def _count_inside(pts: Array, prev: Array, nxt: Array, alive: Array, v: int, sign: float, tol: float) -> int:
    """How many living corners other than v's triangle's own lie inside it."""
    a, c = prev[v], nxt[v]
    count = 0
    for q in range(pts.shape[0]):
        if alive[q] and q != a and q != v and q != c and _inside(pts, q, a, v, c, sign, tol):
            count += 1
    return count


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

    Raises:
        PolygonTooLarge: the bridged ring would have more than :data:`MAX_EAR_CLIP_CORNERS` corners
            (checked before bridging: each hole scans the ring).
        ValueError: a hole is not inside ``outer``.
    """
    corners = len(outer) + sum(len(h) + 2 for h in holes)
    if corners > MAX_EAR_CLIP_CORNERS:
        raise PolygonTooLarge(f"a polygon with {len(holes)} holes bridges into {corners} corners: at most "
                              f"{MAX_EAR_CLIP_CORNERS} are triangulated")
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
    at = _visible_position(flat, np.asarray(ring, dtype=np.int64), float(corner[0]), float(corner[1]))
    if at < 0:
        raise ValueError("a hole is not inside its outer polygon")
    return at


@jit
def _visible_position(flat: Array, ring: Array, mx: float, my: float) -> int:
    """:func:`_visible_ring_position`'s search, compiled (a ring grows by every bridged hole, and each
    hole scans it): the ring edge first hit by the ray +x from (mx, my), its rightmost end, and where
    reflex ring corners inside the triangle (corner, hit, that end) block the view, the one seen at the
    smallest angle from the ray; -1 where the ray hits no edge."""
    n = ring.shape[0]
    best, edge = np.inf, -1
    for k in range(n):
        a, b = ring[k], ring[(k + 1) % n]
        if (flat[a, 1] - my) * (flat[b, 1] - my) > 0 or flat[a, 1] == flat[b, 1]:
            continue
        x = flat[a, 0] + (my - flat[a, 1]) * (flat[b, 0] - flat[a, 0]) / (flat[b, 1] - flat[a, 1])
        if mx <= x < best:
            best, edge = x, k
    if edge < 0:
        return -1
    k0, k1 = edge, (edge + 1) % n
    at = k0 if flat[ring[k0], 0] > flat[ring[k1], 0] else k1
    tx, ty = flat[ring[at], 0], flat[ring[at], 1]
    if abs(tx - best) <= 1e-8 + 1e-5 * abs(best) and abs(ty - my) <= 1e-8 + 1e-5 * abs(my):
        return at
    found, key_angle, key_distance = -1, np.inf, np.inf
    for k in range(n):
        p, before, after = ring[k], ring[(k - 1) % n], ring[(k + 1) % n]
        if k == at or _turn(flat, before, p, after) >= 0:
            continue
        px, py = flat[p, 0], flat[p, 1]
        d1 = (best - mx) * (py - my) - (my - my) * (px - best)
        d2 = (tx - best) * (py - ty) - (ty - my) * (px - tx)
        d3 = (mx - tx) * (py - my) - (my - ty) * (px - mx)
        if (d1 > 0 and d2 > 0 and d3 > 0) or (d1 < 0 and d2 < 0 and d3 < 0):
            distance = np.hypot(px - mx, py - my)
            angle = -(px - mx) / distance
            if angle < key_angle or (angle == key_angle and distance < key_distance):
                found, key_angle, key_distance = k, angle, distance
    return found if found >= 0 else at


def compile_kernels() -> None:
    """Compile the ear clipper and the hole bridging now (or load them from numba's cache), on a small
    concave polygon with a hole: for warm-ups, so that the first concave model a game loads, or a
    fuzzer's first input, does not wait seconds for the compiler."""
    outline = np.array([[0, 0, 0], [4, 0, 0], [4, 4, 0], [2, 1, 0], [0, 4, 0]], dtype=float)
    hole = np.array([[1, 0.2, 0], [1.2, 0.2, 0], [1, 0.4, 0]])
    ring = bridge_holes(outline, [hole])
    ear_clip(np.concatenate([outline, hole])[ring])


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

    Raises:
        PolygonTooLarge: a concave polygon with more than :data:`MAX_EAR_CLIP_CORNERS` corners.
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
