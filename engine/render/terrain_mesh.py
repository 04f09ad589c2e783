"""A triangle grid sampled from any :class:`engine.terrain.base.Terrain` (no GL)."""

from __future__ import annotations

import numpy as np

from engine.maths.transforms import normalize
from engine.terrain.base import Terrain

Array = np.ndarray


def terrain_grid(
    terrain: Terrain,
    x_range: tuple[float, float],
    z_range: tuple[float, float],
    spacing: tuple[float, float] = (0.25, 0.25),
    x_extra: Array | None = None,
) -> tuple[Array, Array, Array]:
    """Sample the terrain on a grid and triangulate it.

    Normals come from the sampled grid itself (central differences), so a
    steep riser between two close samples is lit as a wall, not as a tread.

    Args:
        terrain: the ground to draw.
        x_range: ``(x_min, x_max)`` world metres.
        z_range: ``(z_min, z_max)`` world metres.
        spacing: sample spacing ``(dx, dz)`` in metres, both > 0.
        x_extra: extra world x sample positions ``(K,)`` inside ``x_range``,
            e.g. a profile's break points so that stair edges stay sharp.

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
    xs = np.linspace(x0, x1, max(2, int(np.ceil((x1 - x0) / dx)) + 1))
    if x_extra is not None:
        extra = np.asarray(x_extra, dtype=float).reshape(-1)
        xs = np.unique(np.concatenate([xs, extra[(extra > x0) & (extra < x1)]]))
    zs = np.linspace(z0, z1, max(2, int(np.ceil((z1 - z0) / dz)) + 1))
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    gy = np.asarray(terrain.height(gx, gz), dtype=float)
    dh_dx = np.gradient(gy, xs, axis=0)
    dh_dz = np.gradient(gy, zs, axis=1)
    normals = normalize(np.stack([-dh_dx, np.ones_like(gy), -dh_dz], axis=-1))
    positions = np.stack([gx, gy, gz], axis=-1)
    nx, nz = gx.shape
    idx = np.arange(nx * nz).reshape(nx, nz)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    # Seen from above (+Y) with x right and z down the screen, (a, d, c) and (a, c, b) are CCW.
    tris = np.concatenate([np.stack([a, d, c], -1).reshape(-1, 3), np.stack([a, c, b], -1).reshape(-1, 3)])
    return (positions.reshape(-1, 3).astype(np.float32), normals.reshape(-1, 3).astype(np.float32),
            tris.astype(np.uint32))
