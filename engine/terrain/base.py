"""The query interface every terrain implements, and queries built on it."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

Array = np.ndarray


@runtime_checkable
class GroundHeight(Protocol):
    """What the walk needs of a terrain: ``height(x, z)`` alone (checked at every call, see
    :mod:`engine.terrain.checked`)."""

    def height(self, x: Array, z: Array) -> Array:
        """Ground height ``(S)`` in metres at world ``x``, ``z`` ``(S)``, all finite."""
        ...


@runtime_checkable
class Terrain(Protocol):
    """A height field y = h(x, z) in world space (metres), as the shipped terrains implement it.

    Both methods take arrays of any matching (broadcastable) shape ``S`` and
    must be vectorised: the gait samples every foot of every walker in one call.
    The walk calls only ``height`` (:class:`GroundHeight`); ``normal`` is for the
    renderer's ground mesh and :class:`engine.terrain.TerrainCourse`'s slopes.
    """

    def height(self, x: Array, z: Array) -> Array:
        """Ground height ``(S)`` at world ``x``, ``z`` ``(S)``."""
        ...

    def normal(self, x: Array, z: Array) -> Array:
        """Unit upward ground normal ``(S, 3)`` at world ``x``, ``z``."""
        ...


def foot_terrain_angle(terrain: Terrain, heel_ws: Array, toe_ws: Array) -> Array:
    """Signed angle between a foot and the ground below it, radians (what the walk keeps small).

    The angle is between the vector heel -> toe and the vector between the
    ground points below heel and toe, measured in the vertical plane through
    the foot: positive when the toe is higher relative to the ground than the
    heel (toes up), negative when the toe points into the slope.

    Args:
        terrain: the ground.
        heel_ws: heel points ``(..., 3)``, world space.
        toe_ws: toe points ``(..., 3)``, world space.

    Returns:
        Angles ``(...)``.
    """
    heel_ws = np.asarray(heel_ws, dtype=float)
    toe_ws = np.asarray(toe_ws, dtype=float)
    return foot_ground_angle(heel_ws, toe_ws, terrain.height(heel_ws[..., 0], heel_ws[..., 2]),
                             terrain.height(toe_ws[..., 0], toe_ws[..., 2]))


def foot_ground_angle(heel_ws: Array, toe_ws: Array, ground_heel: Array, ground_toe: Array) -> Array:
    """:func:`foot_terrain_angle` from the ground heights ``(...)`` below heel and toe, already
    queried (the gait samples them with other points in one terrain call)."""
    foot = toe_ws - heel_ws
    run = np.linalg.norm(foot[..., [0, 2]], axis=-1)
    foot_pitch = np.arctan2(foot[..., 1], run)
    ground_pitch = np.arctan2(ground_toe - ground_heel, run)
    return foot_pitch - ground_pitch
