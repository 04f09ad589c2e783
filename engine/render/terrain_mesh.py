"""A triangle grid sampled from any :class:`engine.terrain.base.Terrain` (no GL)."""

from __future__ import annotations

import numpy as np

from engine.maths.transforms import normalize
from engine.terrain.base import Terrain

Array = np.ndarray


CREASE_SLOPE = 0.5
"""Where the slopes on either side of a grid line differ by more than this (27 degrees on level
ground), the line is a crease: stair edges, the stair hill's walls. Blending the two sides' slopes
there lit a band of tread as a slope (dark bands with a smeared edge from above) and the walls in
vertical stripes."""


def terrain_grid(
    terrain: Terrain,
    x_range: tuple[float, float],
    z_range: tuple[float, float],
    spacing: tuple[float, float] = (0.25, 0.25),
    x_extra: Array | None = None,
    apron: float = 0.0,
    z_extra: Array | None = None,
) -> tuple[Array, Array, Array]:
    """Sample the terrain on a grid and triangulate it.

    Normals come from the sampled grid itself: central differences where the
    ground bends gently, the slope of each cell's own side where it creases
    (:data:`CREASE_SLOPE`), so a riser between two close samples is lit as a
    wall and the treads beside it stay flat up to their edge (each cell has
    its own four corners).

    Args:
        terrain: the ground to draw.
        x_range: ``(x_min, x_max)`` world metres.
        z_range: ``(z_min, z_max)`` world metres.
        spacing: sample spacing ``(dx, dz)`` in metres, both > 0.
        x_extra: extra world x sample positions ``(K,)`` inside ``x_range``,
            e.g. a profile's break points so that stair edges stay sharp.
        z_extra: the same across, e.g. both sides of a stair flight so that its walls stand upright
            (sampled 0.1 m apart they were ramps, each step's at its own slope: vertical stripes).
        apron: metres of flat ground added around the grid at its border heights (0: none), so the
            ground reaches the fog at the horizon instead of ending as a plate.

    Returns:
        ``positions (N, 3)``, ``normals (N, 3)`` float32, ``indices (T, 3)`` uint32
        (counter-clockwise seen from above).

    Raises:
        ValueError: empty ranges or non-positive spacing.
    """
    (x0, x1), (z0, z1) = x_range, z_range
    dx, dz = spacing
    if not (x1 > x0 and z1 > z0):
        raise ValueError(f"terrain_grid: empty range x {x_range}, z {z_range}")
    if not (dx > 0 and dz > 0):
        raise ValueError(f"terrain_grid: spacing must be > 0, got {spacing}")
    xs = _samples(x0, x1, dx, x_extra)
    zs = _samples(z0, z1, dz, z_extra)
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    gy = np.asarray(terrain.height(gx, gz), dtype=float)
    positions, normals, tris = _creased_cells(xs, zs, gx, gz, gy)
    if apron > 0.0:
        positions, normals, tris = _with_apron(positions, normals, tris, gx, gz, gy, apron)
    return positions.astype(np.float32), normals.astype(np.float32), tris.astype(np.uint32)


def _samples(low: float, high: float, step: float, extra: Array | None) -> Array:
    """Evenly spaced samples from ``low`` to ``high`` at most ``step`` apart, with ``extra`` ones inside."""
    out = np.linspace(low, high, max(2, int(np.ceil((high - low) / step)) + 1))
    if extra is None:
        return out
    extra = np.asarray(extra, dtype=float).reshape(-1)
    return np.unique(np.concatenate([out, extra[(extra > low) & (extra < high)]]))


def _creased_cells(xs: Array, zs: Array, gx: Array, gz: Array, gy: Array) -> tuple[Array, Array, Array]:
    """Positions, normals and triangles of the grid, four corners per cell (see :data:`CREASE_SLOPE`)."""
    slope_x = np.diff(gy, axis=0) / np.diff(xs)[:, None]   # (nx-1, nz): along each cell's x sides
    slope_z = np.diff(gy, axis=1) / np.diff(zs)[None, :]   # (nx, nz-1): along its z sides
    smooth_x = np.gradient(gy, xs, axis=0)
    smooth_z = np.gradient(gy, zs, axis=1)
    crease_x = np.zeros(gy.shape, dtype=bool)
    crease_x[1:-1] = np.abs(np.diff(slope_x, axis=0)) > CREASE_SLOPE
    crease_z = np.zeros(gy.shape, dtype=bool)
    crease_z[:, 1:-1] = np.abs(np.diff(slope_z, axis=1)) > CREASE_SLOPE
    ci, cj = np.meshgrid(np.arange(len(xs) - 1), np.arange(len(zs) - 1), indexing="ij")
    corners = []
    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):  # counter-clockwise seen from above
        i, j = ci + di, cj + dj
        sx = np.where(crease_x[i, j], slope_x[ci, j], smooth_x[i, j])
        sz = np.where(crease_z[i, j], slope_z[i, cj], smooth_z[i, j])
        normal = np.stack([-sx, np.ones_like(sx), -sz], -1)
        corners.append((np.stack([gx[i, j], gy[i, j], gz[i, j]], -1), normal))
    positions = np.stack([c[0] for c in corners], axis=2).reshape(-1, 3)
    normals = normalize(np.stack([c[1] for c in corners], axis=2).reshape(-1, 3))
    base = 4 * np.arange(ci.size)[:, None]
    # Seen from above (+Y) with x right and z down the screen, corners 0, 3, 2 and 0, 2, 1 are CCW.
    tris = np.concatenate([base + [0, 3, 2], base + [0, 2, 1]])
    return positions, normals, tris


def _with_apron(positions: Array, normals: Array, tris: Array, gx: Array, gz: Array, gy: Array,
                reach: float) -> tuple[Array, Array, Array]:
    """The grid plus flat strips carrying its border heights ``reach`` metres outward on every side
    (corners at the corner heights), sharing the border's heights so no seam opens."""
    extra_p, extra_t = [], []
    count = len(positions)

    def add(points: Array, triangles: Array) -> None:
        nonlocal count
        extra_p.append(points)
        extra_t.append(triangles + count)
        count += len(points)

    def strip(inner: Array, outward: Array) -> None:
        """Quads from the border points ``inner`` ``(K, 3)`` to the same points moved by ``outward``."""
        k = len(inner)
        i = np.arange(k - 1)
        quads = np.stack([np.stack([i, i + 1, i + k + 1], -1), np.stack([i, i + k + 1, i + k], -1)], 1)
        add(np.concatenate([inner, inner + outward]), quads.reshape(-1, 3))

    border = np.stack([gx, gy, gz], axis=-1)
    strip(border[:, 0], np.array([0.0, 0.0, -reach]))   # low z side
    strip(border[:, -1], np.array([0.0, 0.0, reach]))   # high z side
    strip(border[0, :], np.array([-reach, 0.0, 0.0]))   # low x side
    strip(border[-1, :], np.array([reach, 0.0, 0.0]))   # high x side
    for corner, sx, sz in ((border[0, 0], -1, -1), (border[-1, 0], 1, -1), (border[-1, -1], 1, 1),
                           (border[0, -1], -1, 1)):
        square = np.array([[0.0, 0.0, 0.0], [sx, 0.0, 0.0], [sx, 0.0, sz], [0.0, 0.0, sz]]) * reach
        add(corner + square, np.array([[0, 1, 2], [0, 2, 3]]))
    apron = np.concatenate(extra_p)
    up = np.tile([0.0, 1.0, 0.0], (len(apron), 1))
    return (np.concatenate([positions, apron]), np.concatenate([normals, up]),
            np.concatenate([tris, *extra_t]))
