"""Where the game is played: the drawn ground, the part of it a walker can reach, and places on it.

No esper, no GL: an :class:`Arena` is built once per terrain from its heights. Reachable ground is a
flood fill over a grid from the start, through neighbours whose heights differ by no more than an
edge the walkers' steps take (:func:`gait_systems.kernels.safety.edge_limits`): the stair hill's top
is reached by its stairs, never up its sheer sides. Beacons, wanderer waypoints and spawned walkers
only go where the fill reached; the player's walk is fenced in at the drawn ground's edge
(:meth:`Arena.fence`).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from engine.terrain.base import Terrain
from gait_systems.kernels.safety import edge_limits

Array = np.ndarray
Point = tuple[float, float]
Rect = tuple[float, float, float, float]

CELL = 0.25
"""Grid spacing of the reachable-ground fill, metres (stair treads are 0.35 m: one riser per cell)."""

STAND_CLEARANCE = 2
"""Grid cells all round a place that must be reachable too for a walker to stand there (0.5 m)."""

FENCE_MARGIN = 1.0
"""The player's walk keeps this far inside the drawn ground, metres."""

FENCE_LOOK = 1.5
"""How far ahead (m) the fence looks: a walk that would leave the ground within it is bent along it."""

SPAWN_SPACING = 1.0
"""Least distance (m, hips to hips) between a spawned walker and any other."""

SPAWN_SEARCH = 3.0
"""How far (m) from the asked place a spawn may move to find room."""


@dataclass
class Arena:
    """The playing area of one terrain.

    Attributes:
        x_range, z_range: the drawn ground, world metres.
        reachable: ``(nz, nx)`` grid nodes (spacing :data:`CELL` from the area's corner) a walker
            standing at the start can walk to.
        edge: ``(nz, nx)`` grid nodes beside an edge the walkers' steps do not take (a wall's foot or
            top, a ledge).
        heights: ``(nz, nx)`` the ground at the grid nodes, metres.
        limit: the largest height difference (m) between neighbouring nodes a walker passes.
        pieces: rectangles ``(x0, z0, x1, z1)`` of the course's stair hill and ramp (none elsewhere).
        start: where the fill began (the players' start), world ``(x, z)``.
    """

    x_range: tuple[float, float]
    z_range: tuple[float, float]
    reachable: Array
    edge: Array
    heights: Array
    limit: float
    pieces: list[Rect]
    start: Point

    @classmethod
    def build(cls, terrain: Terrain, x_range: tuple[float, float], z_range: tuple[float, float],
              start: Point, leg_length: float, pieces: list[Rect] | None = None) -> Arena:
        """The arena of ``terrain`` over the drawn ground, filled from ``start`` for legs of
        ``leg_length`` (thigh + shin, metres)."""
        xs = np.arange(x_range[0], x_range[1] + 1e-9, CELL)
        zs = np.arange(z_range[0], z_range[1] + 1e-9, CELL)
        gx, gz = np.meshgrid(xs, zs)
        heights = np.asarray(terrain.height(gx, gz), dtype=float)
        up, down = edge_limits(np.array([leg_length]))
        limit = float(min(up[0], down[0]))
        edge = np.zeros(heights.shape, dtype=bool)
        for axis in (0, 1):
            step = np.abs(np.diff(heights, axis=axis)) > limit
            lower = [slice(None)] * 2
            upper = [slice(None)] * 2
            lower[axis], upper[axis] = slice(None, -1), slice(1, None)
            edge[tuple(lower)] |= step
            edge[tuple(upper)] |= step
        arena = cls(x_range, z_range, np.zeros(heights.shape, dtype=bool), edge, heights, limit,
                    list(pieces or []), start)
        arena.reachable = _fill(heights, arena.node(*start), limit)
        return arena

    @property
    def clear(self) -> Array:
        """``(nz, nx)`` reachable grid nodes not beside an edge."""
        return self.reachable & ~self.edge

    def node(self, x: float, z: float) -> tuple[int, int]:
        """Grid ``(row, column)`` nearest world ``(x, z)``, clipped into the grid."""
        nz, nx = self.reachable.shape
        col = int(np.clip(round((x - self.x_range[0]) / CELL), 0, nx - 1))
        row = int(np.clip(round((z - self.z_range[0]) / CELL), 0, nz - 1))
        return row, col

    def passable(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        """True when a walker steps between neighbouring grid nodes ``a`` and ``b`` (no edge between)."""
        return bool(abs(self.heights[a] - self.heights[b]) <= self.limit)

    def point(self, row: int, col: int) -> Point:
        """World ``(x, z)`` of grid node ``(row, col)``."""
        return self.x_range[0] + col * CELL, self.z_range[0] + row * CELL

    def inside(self, x: float, z: float, margin: float = FENCE_MARGIN) -> bool:
        """True when world ``(x, z)`` lies ``margin`` metres or more inside the drawn ground."""
        return (self.x_range[0] + margin <= x <= self.x_range[1] - margin
                and self.z_range[0] + margin <= z <= self.z_range[1] - margin)

    def standable(self, x: float, z: float) -> bool:
        """True when a walker can walk to world ``(x, z)`` and stand there: inside the fence, reached by
        the fill and no edge within :data:`STAND_CLEARANCE` cells all round (not at a wall's foot or
        top)."""
        if not self.inside(x, z):
            return False
        row, col = self.node(x, z)
        c = STAND_CLEARANCE
        return bool(self.clear[max(row - c, 0):row + c + 1, max(col - c, 0):col + c + 1].all())

    def fence(self, x: float, z: float, heading: float) -> tuple[float, float]:
        """Heading and speed share for a walker at ``(x, z)`` wishing ``heading`` at the ground's edge.

        Where :data:`FENCE_LOOK` ahead lies beyond the fence, the part of the walk that leaves is taken
        away: the walker goes along the edge (slower, as much as it still goes along), or stands when
        it faces straight out. Returns ``(heading, share)``, share 1 well inside.
        """
        ahead = np.array([math.cos(heading), -math.sin(heading)]) * FENCE_LOOK
        m = FENCE_MARGIN
        low = np.array([self.x_range[0] + m, self.z_range[0] + m])
        high = np.array([self.x_range[1] - m, self.z_range[1] - m])
        here = np.array([x, z])
        keep = np.clip(here + ahead, low, high) - here  # from outside the fence this leads back in
        share = float(np.hypot(*keep) / FENCE_LOOK)
        if share < 0.1:
            return heading, 0.0
        return (heading, 1.0) if share > 0.999 else (math.atan2(-keep[1], keep[0]), share)

    def free_spot(self, x: float, z: float, others: list[Point], spacing: float = SPAWN_SPACING,
                  search: float = SPAWN_SEARCH) -> Point | None:
        """The standable place nearest ``(x, z)`` (within ``search`` m) at least ``spacing`` m from every
        point of ``others``; None when there is no room."""
        taken = np.asarray(others, dtype=float).reshape(-1, 2)
        for radius in np.arange(0.0, search + 1e-9, 0.25):
            count = 1 if radius == 0.0 else int(math.ceil(2.0 * math.pi * radius / 0.25))
            for a in np.linspace(0.0, 2.0 * math.pi, count, endpoint=False):
                px, pz = x + radius * math.cos(a), z + radius * math.sin(a)
                clear = taken.size == 0 or np.hypot(*(taken - (px, pz)).T).min() >= spacing
                if clear and self.standable(px, pz):
                    return float(px), float(pz)
        return None


def _fill(heights: Array, start: tuple[int, int], limit: float) -> Array:
    """Grid nodes ``(nz, nx)`` reached from ``start`` through 4-neighbours whose heights differ by at
    most ``limit`` (a breadth-first fill)."""
    reached = np.zeros(heights.shape, dtype=bool)
    reached[start] = True
    queue = deque([start])
    nz, nx = heights.shape
    while queue:
        r, c = queue.popleft()
        for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= rr < nz and 0 <= cc < nx and not reached[rr, cc] \
                    and abs(heights[rr, cc] - heights[r, c]) <= limit:
                reached[rr, cc] = True
                queue.append((rr, cc))
    return reached
