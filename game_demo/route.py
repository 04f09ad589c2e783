"""The way over walkable ground to the lit beacon: what the HUD's arrow points along and the bot walks.

A* on the arena's grid (:mod:`game_demo.arena`), through neighbours a walker steps between, over
ground that is reachable and clear of edges, kept off walls by a cost that grows toward them: on the
course the way to the stair hill's top goes round to its stairs, not up its sheer side. No esper, no GL.
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from game_demo.arena import CELL, Arena

Point = tuple[float, float]

WALL_CLEARANCE = (0.5, 1.0)
"""Ground nearer than the first (m) to an edge or unreachable ground costs much more to walk (the walk's
look-ahead stops or turns the walker there), and less up to the second: the way keeps off walls."""
REPLAN_S = 1.0
"""A guide plans its way again at least this often (seconds), and at once for a new goal."""
STRAY = 1.5
"""A walker further than this (m) from its way gets a new one at once."""
PASSED = 0.7
"""Way points this near (m) count as passed (a walker cannot circle a point inside its turn), and so do
those before the way's point nearest the walker within its first :data:`CUT_CORNER` metres."""
CUT_CORNER = 2.0
SWITCH_SHARE = 0.9
"""A way planned again replaces the one followed only when it is this share of its length or shorter:
where two ways round a hill are about as long, the arrow keeps to one instead of flipping between them
(the bot's game time to 5 beacons, seeds 1-3: 86, 79, 82 s; 79, 64, 77 s always taking the new way)."""


def wall_costs(clear: np.ndarray) -> np.ndarray:
    """Extra cost ``(nz, nx)`` of walking each grid node by its distance from nodes not ``clear``
    (unreachable or at an edge; a breadth-first distance in cells): 20 within :data:`WALL_CLEARANCE`'s
    first distance, falling from 4 to 0 up to its second."""
    near, far_m = WALL_CLEARANCE
    far = np.full(clear.shape, np.inf)
    queue = deque()
    for r, c in zip(*np.nonzero(~clear), strict=True):
        far[r, c] = 0.0
        queue.append((r, c))
    nz, nx = clear.shape
    limit = far_m / CELL + 1
    while queue:
        r, c = queue.popleft()
        if far[r, c] >= limit:
            continue
        for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= rr < nz and 0 <= cc < nx and far[rr, cc] > far[r, c] + 1:
                far[rr, cc] = far[r, c] + 1
                queue.append((rr, cc))
    metres = far * CELL
    return np.where(metres < near, 20.0, 4.0 * np.clip((far_m - metres) / (far_m - near), 0.0, 1.0))


def plan_way(arena: Arena, start: Point, goal: Point, extra: np.ndarray) -> list[Point]:
    """World points of the cheapest way over reachable ground clear of edges from ``start`` to ``goal`` (A*
    on the arena's grid, 8 neighbours, ``extra`` cost per node near walls), ``goal`` last; the straight
    line when none is found."""
    reach = arena.clear.copy()  # reachable, and off the edges' feet and tops (the walk stops there)
    s, g = arena.node(*start), arena.node(*goal)
    reach[s] = True
    if not reach[g]:
        return [goal]
    nz, nx = reach.shape
    best = {s: 0.0}
    came: dict[tuple[int, int], tuple[int, int]] = {}
    todo = [(0.0, s)]
    steps = [(dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    while todo:
        _, node = heapq.heappop(todo)
        if node == g:
            break
        r, c = node
        for dr, dc, length in steps:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < nz and 0 <= cc < nx) or not reach[rr, cc] or not arena.passable(node, (rr, cc)):
                continue
            if dr and dc and not all(reach[m] and arena.passable(node, m) and arena.passable(m, (rr, cc))
                                     for m in ((r + dr, c), (r, c + dc))):  # no cutting corners
                continue
            cost = best[node] + length * (1.0 + extra[rr, cc])
            if cost < best.get((rr, cc), math.inf):
                best[(rr, cc)], came[(rr, cc)] = cost, node
                heapq.heappush(todo, (cost + math.hypot(rr - g[0], cc - g[1]), (rr, cc)))
    if g not in came and g != s:
        return [goal]
    way, node = [goal], g
    while node in came:
        node = came[node]
        way.append(arena.point(*node))
    return way[::-1][1:] if len(way) > 1 else way


def point_along(here: Point, way: list[Point], distance: float) -> Point:
    """The point ``distance`` m along ``way`` from ``here`` (its end when shorter)."""
    left, prev = distance, here
    for p in way:
        step = math.dist(prev, p)
        if step >= left:
            t = left / max(step, 1e-9)
            return prev[0] + t * (p[0] - prev[0]), prev[1] + t * (p[1] - prev[1])
        left, prev = left - step, p
    return way[-1] if way else here


def way_length(here: Point, way: list[Point]) -> float:
    """Metres from ``here`` along ``way`` to its end."""
    points = [here, *way]
    return float(sum(math.dist(a, b) for a, b in zip(points, points[1:], strict=False)))


@dataclass
class Guide:
    """Keeps a way from a walker to a goal up to date (:func:`plan_way`).

    Attributes:
        way: world points still ahead, the goal last.
    """

    way: list[Point] = field(default_factory=list)
    _goal: Point | None = None
    _age: float = math.inf
    _costs: np.ndarray | None = None

    def update(self, arena: Arena, here: Point, goal: Point, dt: float) -> None:
        """Account ``dt`` seconds with the walker at ``here``: drop passed points, plan again when the
        goal moved or the walker strayed :data:`STRAY` from its way, and every :data:`REPLAN_S` (keeping
        the way followed unless the new one is :data:`SWITCH_SHARE` of its length or shorter)."""
        self._age += dt
        self._drop_passed(here)
        strayed = bool(self.way) and min(math.dist(here, p) for p in self.way) > STRAY
        fresh = goal != self._goal or not self.way or strayed
        if fresh or self._age > REPLAN_S:
            if self._costs is None or self._costs.shape != arena.clear.shape:
                self._costs = wall_costs(arena.clear)
            way = plan_way(arena, here, goal, self._costs)
            if fresh or way_length(here, way) <= SWITCH_SHARE * way_length(here, self.way):
                self.way = way
            self._goal, self._age = goal, 0.0

    def _drop_passed(self, here: Point) -> None:
        """Drop the way's points a walker at ``here`` has passed (:data:`PASSED`, :data:`CUT_CORNER`)."""
        along, nearest = 0.0, 0
        for i in range(1, len(self.way)):
            along += math.dist(self.way[i - 1], self.way[i])
            if along > CUT_CORNER:
                break
            if math.dist(here, self.way[i]) < math.dist(here, self.way[nearest]):
                nearest = i
        del self.way[:nearest]
        while len(self.way) > 1 and math.dist(here, self.way[0]) < PASSED:
            self.way.pop(0)

    def forget(self) -> None:
        """Plan afresh on the next :meth:`update` (the walker is stuck, or another arena came)."""
        self.way, self._age, self._costs = [], math.inf, None
