"""The terrain contract the gait relies on, checked at every call: one finite height per point.

The walk calls exactly one terrain method, ``height(x, z)``, with numpy arrays of
world x and z of one shape (every foot of every walker at once; rows of swing
samples when it plans steps). :class:`CheckedGround` calls the game's terrain and
checks what comes back: the shape of the points, real numbers, finite where the
points are; otherwise :class:`TerrainError` names the terrain's class and method,
the shape asked for and the first bad point. ``normal(x, z)`` is not part of the
walk's contract (the renderer's ground mesh and :class:`TerrainCourse` use it), so
:func:`check_normals` checks it where those call it.
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray


class TerrainError(ValueError):
    """A terrain broke its contract; the message names its class, the method and what was wrong."""


def _points(x: Array, z: Array) -> tuple[Array, Array]:
    x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
    return (x, z) if x.shape == z.shape else tuple(np.broadcast_arrays(x, z))


def _call(terrain: object, method: str, x: Array, z: Array) -> tuple[str, Array]:
    """``terrain.method(x, z)`` as float64, and the method's name for messages (TerrainError if the
    result is not numbers)."""
    name = f"{type(terrain).__name__}.{method}(x, z)"
    got = getattr(terrain, method)(x, z)
    try:
        return name, np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        raise TerrainError(f"terrain {name} returned {type(got).__name__} values that are not numbers "
                           f"for points of shape {x.shape}") from None


def _first_bad(where: Array, x: Array, z: Array) -> str:
    i = np.unravel_index(int(np.argmax(where)), where.shape)
    return f"x = {float(x[i]):.6g}, z = {float(z[i]):.6g}"


def checked_heights(terrain: object, x: Array, z: Array) -> Array:
    """``terrain.height(x, z)`` as float64 of the points' shape, checked (see the module docstring).

    Raises:
        TerrainError: a result of another shape, not numbers, or NaN / infinite at a finite point.
    """
    x, z = _points(x, z)
    name, heights = _call(terrain, "height", x, z)
    if heights.shape != x.shape:
        raise TerrainError(f"terrain {name} returned shape {heights.shape} for points of shape {x.shape}: it "
                           "must return one height (metres) per point, in the points' shape")
    if np.isfinite(heights).all():
        return heights
    bad = ~np.isfinite(heights) & np.isfinite(x) & np.isfinite(z)  # NaN points are the caller's
    if np.any(bad):
        i = np.unravel_index(int(np.argmax(bad)), bad.shape)
        raise TerrainError(f"terrain {name} returned {float(heights[i])} at {_first_bad(bad, x, z)} "
                           f"(points of shape {x.shape}): heights must be finite metres")
    return heights


def check_normals(terrain: object, x: Array, z: Array) -> Array:
    """``terrain.normal(x, z)`` as float64 ``(S, 3)`` for points of shape ``S``, checked: finite, unit
    length within 1e-3, not pointing down (y >= 0; a vertical wall has y = 0).

    Raises:
        TerrainError: a result of another shape, not numbers, not finite, not unit or not upward.
    """
    x, z = _points(x, z)
    name, normals = _call(terrain, "normal", x, z)
    if normals.shape != (*x.shape, 3):
        raise TerrainError(f"terrain {name} returned shape {normals.shape} for points of shape {x.shape}: it "
                           f"must return one unit normal per point, shape {(*x.shape, 3)}")
    for problem, bad in (("not finite", ~np.all(np.isfinite(normals), axis=-1)),
                         ("not of unit length", np.abs(np.linalg.norm(normals, axis=-1) - 1.0) > 1e-3),
                         ("pointing down (y < 0)", normals[..., 1] < 0.0)):
        if np.any(bad):
            i = np.unravel_index(int(np.argmax(bad)), bad.shape)
            raise TerrainError(f"terrain {name} returned {normals[i].tolist()} at {_first_bad(bad, x, z)}: "
                               f"{problem}")
    return normals


class CheckedGround:
    """What the gait queries: a game's terrain whose ``height`` is checked at every call
    (:func:`checked_heights`). ``terrain`` is the game's own object."""

    def __init__(self, terrain: object) -> None:
        height = getattr(terrain, "height", None)
        if not callable(height):
            raise TypeError(f"terrain must have a vectorised height(x, z) method (metres for arrays of world "
                            f"x and z), got {type(terrain).__name__}")
        self.terrain = terrain

    def height(self, x: Array, z: Array) -> Array:
        """Checked ground heights ``(S)`` at world ``x``, ``z`` ``(S)``."""
        return checked_heights(self.terrain, x, z)
