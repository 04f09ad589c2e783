"""Terrain: height queries batched over any number of points.

Every terrain implements :class:`engine.terrain.base.Terrain` (``height`` and
``normal`` on arrays of world x and z). 1-D profiles (constant along z) and 2-D
height fields share that interface, and a game can supply its own terrain by
implementing the same two methods.
"""

from engine.terrain.base import Terrain, foot_terrain_angle

__all__ = ["Terrain", "foot_terrain_angle"]
