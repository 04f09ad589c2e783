"""Smooth closed primitives the generated characters are made of.

Every primitive is a *tube*: a sequence of rings (superellipse cross-sections)
swept along a path of centres, closed at both ends by rounded caps that shrink
to a pole. Limbs, trunk and feet are tubes along their bones; the head and
the nose are tubes whose radii follow a half circle (ellipsoids). Each tube
carries its own UV square ``[0, 1]^2``: ``u`` runs once around the ring
(starting at the back, ``theta = pi``), ``v`` along the path by arc length.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.maths.transforms import normalize

Array = np.ndarray


@dataclass(eq=False)
class Part:
    """One closed primitive of a body.

    Attributes:
        name: part name, also its texture tile (``"leg.L"``, ``"head"``, ...).
        positions: ``(N, 3)`` model space, metres.
        normals: ``(N, 3)`` unit outward normals, smooth across UV seams and poles.
        uvs: ``(N, 2)`` coordinates in the part's own square ``[0, 1]^2``.
        indices: ``(T, 3)`` counter-clockwise (outward) triangles.
        bones: joints whose envelopes may weight this part (its own bones and
            their neighbours in the joint tree).
        landmarks: named ``v`` values along the part (e.g. where the wrist is),
            used to paint the texture.
    """

    name: str
    positions: Array
    normals: Array
    uvs: Array
    indices: Array
    bones: tuple[str, ...]
    landmarks: dict[str, float] = field(default_factory=dict)


def smooth_normals(positions: Array, indices: Array) -> Array:
    """Area-weighted vertex normals ``(N, 3)``; vertices at the same position share one normal.

    Args:
        positions: ``(N, 3)`` vertex positions.
        indices: ``(T, 3)`` triangles.
    """
    tri = positions[indices]
    face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # length = 2 * area
    _, weld = np.unique(np.round(positions, 9), axis=0, return_inverse=True)
    weld = weld.reshape(-1)
    acc = np.zeros((weld.max() + 1, 3))
    for corner in range(3):
        np.add.at(acc, weld[indices[:, corner]], face)
    return normalize(acc[weld])


def _grid_triangles(rings: int, sides: int, start_pole: bool, end_pole: bool) -> Array:
    """Triangles of a ``rings x (sides + 1)`` vertex grid; a pole row gets one triangle per column."""
    cols = sides + 1
    tris = []
    for k in range(rings - 1):
        a = k * cols + np.arange(sides)
        b, c, d = a + 1, a + cols, a + cols + 1
        if k == 0 and start_pole:
            tris.append(np.stack([a, d, c], axis=1))
        elif k == rings - 2 and end_pole:
            tris.append(np.stack([a, b, c], axis=1))
        else:
            tris.append(np.stack([a, b, d], axis=1))
            tris.append(np.stack([a, d, c], axis=1))
    return np.concatenate(tris).astype(np.int64)


def _cap_rings(count: int) -> tuple[Array, Array]:
    """Scale and offset (in units of the cap length) of ``count`` cap rings, pole last."""
    phi = np.linspace(0.0, 0.5 * np.pi, count + 1)[1:]
    return np.cos(phi), np.sin(phi)


def sweep_tube(
    name: str,
    centres: Array,
    forward: Array,
    radii: Array,
    bones: tuple[str, ...],
    *,
    sides: int,
    exponent: float | Array = 2.0,
    cap_rings: int = 4,
    cap_length: tuple[float, float] | None = None,
    landmarks: dict[str, float] | None = None,
    direction: Array | None = None,
) -> Part:
    """A closed tube of superellipse rings swept along ``centres``.

    Args:
        name: part name.
        centres: ``(K, 3)`` ring centres along the path, metres, K >= 2.
        forward: ``(3,)`` reference direction; each ring's first axis is this
            vector made perpendicular to the path (the ring's "front").
        radii: ``(K, 2)`` half extents along the ring's front axis and its side axis.
        bones: joints allowed to weight the part.
        sides: vertices around each ring.
        exponent: superellipse exponent, scalar or ``(K,)`` (2 = ellipse, larger = boxier).
        cap_rings: rings per rounded end cap (the last one is the pole).
        cap_length: how far each cap reaches past the end rings, metres; the
            default is the mean end radius (a hemisphere).
        landmarks: named arc lengths along ``centres`` (metres from the first
            centre), converted to ``v`` values.
        direction: ``(3,)`` unit sweep direction for every ring, instead of the
            path's own tangent (a shoe whose centre line rises and falls keeps
            upright rings and its exact length).

    Returns:
        The part, outward-facing.
    """
    centres = np.asarray(centres, dtype=float)
    radii = np.asarray(radii, dtype=float)
    exponent = np.broadcast_to(np.asarray(exponent, dtype=float), (centres.shape[0],))
    if direction is None:
        tangent = normalize(np.gradient(centres, axis=0))
    else:
        tangent = np.broadcast_to(normalize(np.asarray(direction, dtype=float)), centres.shape)
    front = normalize(forward - np.sum(forward * tangent, axis=1, keepdims=True) * tangent)
    side = np.cross(tangent, front)
    if cap_length is None:
        cap_length = (float(radii[0].mean()), float(radii[-1].mean()))
    scale, offset = _cap_rings(cap_rings)
    ring_c = [centres[0] - o * cap_length[0] * tangent[0] for o in offset[::-1]]
    ring_r = [s * radii[0] for s in scale[::-1]]
    ring_i = [0] * cap_rings
    ring_c += list(centres)
    ring_r += list(radii)
    ring_i += list(range(centres.shape[0]))
    ring_c += [centres[-1] + o * cap_length[1] * tangent[-1] for o in offset]
    ring_r += [s * radii[-1] for s in scale]
    ring_i += [centres.shape[0] - 1] * cap_rings
    ring_c, ring_r, ring_i = np.array(ring_c), np.array(ring_r), np.array(ring_i)
    theta = np.pi + np.linspace(0.0, 2.0 * np.pi, sides + 1)
    cos, sin = np.cos(theta), np.sin(theta)
    p = (2.0 / exponent[ring_i])[:, None]
    ca = np.sign(cos) * np.abs(cos)[None, :] ** p
    sa = np.sign(sin) * np.abs(sin)[None, :] ** p
    pos = (ring_c[:, None, :]
           + (ring_r[:, 0, None] * ca)[..., None] * front[ring_i][:, None, :]
           + (ring_r[:, 1, None] * sa)[..., None] * side[ring_i][:, None, :])
    rings = pos.shape[0]
    positions = pos.reshape(-1, 3)
    seg = np.linalg.norm(np.diff(ring_c, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    total = max(arc[-1], 1e-12)
    u, v = np.meshgrid(np.linspace(0.0, 1.0, sides + 1), arc / total)
    uvs = np.stack([u.reshape(-1), v.reshape(-1)], axis=1)
    indices = _grid_triangles(rings, sides, True, True)
    used = np.zeros(positions.shape[0], bool)
    used[indices] = True  # the poles' seam copies (u = 1) belong to no triangle: drop them
    positions, uvs = positions[used], uvs[used]
    indices = (np.cumsum(used) - 1)[indices]
    if _signed_volume(positions, indices) < 0:
        indices = indices[:, ::-1].copy()
    start = arc[cap_rings]  # the first path centre comes after the start cap's rings
    marks = {k: float((start + s) / total) for k, s in (landmarks or {}).items()}
    return Part(name, positions, smooth_normals(positions, indices), uvs, indices, bones, marks)


def ellipsoid(
    name: str,
    centre: Array,
    semi_axes: Array,
    bones: tuple[str, ...],
    *,
    sides: int,
    rings: int,
) -> Part:
    """An ellipsoid swept bottom to top (front = +X), poles on the Y axis.

    Args:
        centre: ``(3,)`` metres.
        semi_axes: ``(3,)`` half extents along X (front), Y (up) and Z, metres.
        bones: joints allowed to weight the part.
        sides: vertices around each ring.
        rings: rings between the poles.
    """
    centre = np.asarray(centre, dtype=float)
    ax, ay, az = (float(a) for a in semi_axes)
    phi = np.linspace(0.0, np.pi, rings + 2)[1:-1]
    centres = centre + np.stack([np.zeros_like(phi), -ay * np.cos(phi), np.zeros_like(phi)], axis=1)
    radii = np.stack([ax * np.sin(phi), az * np.sin(phi)], axis=1)
    cap = ay * (1.0 - np.cos(phi[0]))
    return sweep_tube(name, centres, np.array([1.0, 0.0, 0.0]), radii, bones, sides=sides,
                      cap_rings=1, cap_length=(cap, cap))


def _signed_volume(positions: Array, indices: Array) -> float:
    tri = positions[indices]
    return float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0)


def path_through(points: Array, spacing: float) -> tuple[Array, Array]:
    """Centres evenly spaced along a polyline, and each input point's arc length.

    Args:
        points: ``(P, 3)`` polyline vertices (e.g. hip, knee, ankle), metres.
        spacing: wanted distance between consecutive centres, metres.

    Returns:
        ``(K, 3)`` centres including every input point, and ``(P,)`` arc lengths.
    """
    points = np.asarray(points, dtype=float)
    out = [points[:1]]
    arcs = [0.0]
    for a, b in zip(points[:-1], points[1:], strict=True):
        length = float(np.linalg.norm(b - a))
        n = max(1, int(np.ceil(length / spacing)))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        out.append(a + t * (b - a))
        arcs.append(arcs[-1] + length)
    return np.concatenate(out), np.array(arcs)
