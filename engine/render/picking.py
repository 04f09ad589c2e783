"""Pick-ray queries (no GL): ray against terrain and against walkers' bounding capsules."""

from __future__ import annotations

import numpy as np

from engine.terrain.base import Terrain

Array = np.ndarray


def ray_terrain(terrain: Terrain, origin: Array, direction: Array, max_distance: float = 300.0,
                step: float = 0.1, bisections: int = 40) -> Array | None:
    """First point where a ray meets the ground, or None.

    Marches the ray in steps of ``step`` metres (all samples in one batched
    height query) until it is below the terrain, then bisects that step.

    Args:
        terrain: the ground.
        origin: ray start ``(3,)``, world metres.
        direction: unit ray direction ``(3,)``.
        max_distance: how far to look, metres.
        step: marching step, metres (thin features narrower than this can be missed).
        bisections: bisection iterations on the bracketing step.

    Returns:
        The hit point ``(3,)`` or None if the ray stays above the ground.
    """
    origin = np.asarray(origin, dtype=float)
    direction = np.asarray(direction, dtype=float)
    t = np.arange(0.0, max_distance + step, step)
    p = origin + t[:, None] * direction
    above = p[:, 1] - terrain.height(p[:, 0], p[:, 2])
    below = np.nonzero(above <= 0.0)[0]
    if below.size == 0:
        return None
    k = int(below[0])
    if k == 0:
        return origin.copy()
    lo, hi = t[k - 1], t[k]
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        q = origin + mid * direction
        if q[1] - float(terrain.height(np.array(q[0]), np.array(q[2]))) > 0.0:
            lo = mid
        else:
            hi = mid
    return origin + hi * direction


def walker_capsules(joint_ws: Array, radius: float = 0.25) -> tuple[Array, Array, Array]:
    """Vertical bounding capsules of posed skeletons.

    Args:
        joint_ws: joint globals ``(W, J, 4, 4)``, world space.
        radius: capsule radius, metres.

    Returns:
        ``bottom (W, 3)``, ``top (W, 3)`` axis end points and ``radius (W,)``.
    """
    p = np.asarray(joint_ws, dtype=float)[..., :3, 3]
    centre = p.mean(axis=1)
    bottom, top = centre.copy(), centre.copy()
    bottom[:, 1], top[:, 1] = p[..., 1].min(axis=1), p[..., 1].max(axis=1)
    return bottom, top, np.full(p.shape[0], float(radius))


def ray_capsules(origin: Array, direction: Array, bottom: Array, top: Array,
                 radius: Array) -> int | None:
    """Index of the nearest capsule the ray passes through, or None.

    A capsule is hit when the ray's closest approach to its axis segment is
    within its radius; the nearest such approach along the ray wins.

    Args:
        origin: ray start ``(3,)``; direction: unit ``(3,)``.
        bottom: axis start points ``(K, 3)``; top: axis end points ``(K, 3)``.
        radius: radii ``(K,)``, metres.
    """
    o = np.asarray(origin, dtype=float)
    d = np.asarray(direction, dtype=float)
    a = np.asarray(bottom, dtype=float)
    u = np.asarray(top, dtype=float) - a
    if a.shape[0] == 0:
        return None
    w = o - a
    uu = np.einsum("ki,ki->k", u, u)
    ud = u @ d
    uw = np.einsum("ki,ki->k", u, w)
    dw = w @ d
    denom = uu - ud * ud
    s = np.where(denom > 1e-12, (uw - ud * dw) / np.where(denom > 1e-12, denom, 1.0), 0.0)
    s = np.clip(s, 0.0, 1.0)
    t = np.maximum(s * ud - dw, 0.0)
    gap = np.linalg.norm(o + t[:, None] * d - (a + s[:, None] * u), axis=-1)
    hit = gap <= np.asarray(radius, dtype=float)
    if not np.any(hit):
        return None
    return int(np.argmin(np.where(hit, t, np.inf)))
