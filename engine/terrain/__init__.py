"""Terrain: height queries batched over any number of points.

Every terrain implements :class:`engine.terrain.base.Terrain` (``height`` and
``normal`` on arrays of world x and z). 1-D profiles (constant along z, see
:mod:`engine.terrain.profile`) and 2-D height fields share that interface, and
a game can supply its own terrain by implementing the same two methods. The
walk calls only ``height`` (:class:`GroundHeight`) and checks what it returns
(:class:`TerrainError`, :mod:`engine.terrain.checked`); ``normal`` is for drawing
the ground and for :class:`TerrainCourse`.
"""

from engine.terrain.base import GroundHeight, Terrain, foot_terrain_angle
from engine.terrain.checked import CheckedGround, TerrainError, check_normals, checked_heights
from engine.terrain.heightfield import HeightField, heightfield_from_grid
from engine.terrain.heightfield_generators import (
    TerrainCourse,
    TerrainFeature,
    flat_heightfield,
    hills_heightfield,
    ramp_heightfield,
    stairs_heightfield,
)
from engine.terrain.profile import (
    HeightProfile,
    flat_profile,
    midpoint_displacement_profile,
    profile_from_samples,
    stair_flights_profile,
    stairs_profile,
)

__all__ = [
    "CheckedGround",
    "GroundHeight",
    "HeightField",
    "HeightProfile",
    "Terrain",
    "TerrainCourse",
    "TerrainError",
    "TerrainFeature",
    "check_normals",
    "checked_heights",
    "flat_heightfield",
    "flat_profile",
    "foot_terrain_angle",
    "heightfield_from_grid",
    "hills_heightfield",
    "midpoint_displacement_profile",
    "profile_from_samples",
    "ramp_heightfield",
    "stairs_heightfield",
    "stair_flights_profile",
    "stairs_profile",
]
