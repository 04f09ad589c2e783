"""The steering's wishes, gathered from the :class:`WalkIntent` / :class:`PathFollower` components into
arrays (issue 18), for :class:`gait_systems.steering_stage.SteeringProcessor`.

A game may change a component's fields at any time, so every frame reads them; but a thousand
walkers' fields read into numpy one by one took 2 ms a frame. Here the (row, component) pairs are
kept while esper's query result and the pool's entity column say they still hold, each frame's
fields are read as one tuple per component (tens of microseconds for a thousand), and only the
components whose tuple differs from last frame's are written into the arrays kept between frames.
"""

from __future__ import annotations

import math

import esper
import numpy as np

from gait_systems.components import PathFollower, Walker, WalkIntent
from gait_systems.kernels import steering, wishes
from gait_systems.state import GaitWorld

Array = np.ndarray

def _path_fields(c: PathFollower) -> tuple:
    """What the steering reads of a PathFollower (its present waypoint, radius, speed, loop, index,
    length and facing): kept a frame to see which changed."""
    return (c.waypoints[c.index], c.arrive_radius, c.speed, c.loop, c.index, len(c.waypoints), c.facing,
            c.look_at)


def _facing_values(facing: float | None, look_at: tuple[float, float] | None) -> tuple[float, float, float]:
    """A component's facing and look-at point as numbers (NaN: none)."""
    lx, lz = (math.nan, math.nan) if look_at is None else look_at
    return math.nan if facing is None else facing, lx, lz


def faced_headings(pos: Array, heading: Array, facing: Array, look: Array) -> Array:
    """The facing heading ``(N,)`` of walkers at world ``pos`` ``(N, 2)`` with frame headings ``heading``:
    toward ``look`` ``(N, 2)`` where it is a point (not NaN; the present heading within
    :data:`steering.HOLD_DISTANCE` of it), else ``facing`` ``(N,)`` (NaN: none, it faces where it walks)."""
    d = look - pos
    near = np.hypot(d[:, 0], d[:, 1]) < steering.HOLD_DISTANCE
    toward = np.where(near, heading, np.arctan2(-d[:, 1], d[:, 0]))
    return np.where(np.isnan(look[:, 0]), facing, toward)


def _changed(seen: list[tuple], last: list[tuple], rebuilt: bool) -> range | list[int]:
    """Indices of the components whose fields ``seen`` differ from ``last`` frame's (all of them
    when the list was rebuilt or changed length; none when every tuple is the same, one comparison)."""
    if rebuilt or len(seen) != len(last):
        return range(len(seen))
    if seen == last:
        return []
    return [i for i, (a, b) in enumerate(zip(seen, last, strict=True)) if a != b]


class ComponentRows:
    """The walkers with one component type: their pool slots, entities and components, in esper's
    order, rebuilt only when esper's (cached) query result is a new list or a slot's entity moved."""

    def __init__(self, component: type) -> None:
        self.component = component
        self.source: list | None = None
        self.slots = np.zeros(0, dtype=np.int64)
        self.entities = np.zeros(0, dtype=np.int64)
        self.comps: list = []

    def rows(self, gait: GaitWorld) -> tuple[Array, Array, bool]:
        """The pool rows ``(M,)`` (of the live, maybe narrowed pool) of the components simulated now,
        their indices ``(M,)`` into :attr:`comps`, and whether :attr:`comps` was rebuilt."""
        pairs = esper.get_components(Walker, self.component)
        rebuilt = pairs is not self.source
        for attempt in range(2):
            if rebuilt:
                self.source = pairs
                self.comps = [c for _, (_, c) in pairs]
                self.slots = np.array([w.slot for _, (w, _) in pairs], dtype=np.int64)
                self.entities = np.array([e for e, _ in pairs], dtype=np.int64)
            rows, index = self._live_rows(gait)
            if attempt or np.array_equal(gait.pool.view("entity")[rows], self.entities[index]):
                break
            rebuilt = True  # a walker was moved to another slot (another was removed)
        return rows, index, rebuilt

    def _live_rows(self, gait: GaitWorld) -> tuple[Array, Array]:
        index = np.arange(self.slots.size)
        lod = gait.lod
        if lod is None or lod.row_of_slot is None:
            live = self.slots < gait.pool.count
            return self.slots[live], index[live]
        safe = np.minimum(self.slots, lod.row_of_slot.size - 1)
        rows = np.where(self.slots < lod.row_of_slot.size, lod.row_of_slot[safe], -1)
        kept = rows >= 0
        return rows[kept], index[kept]


class WishGatherer:
    """Each frame's wishes of the steered walkers (see :meth:`gather`); one per steering stage."""

    def __init__(self) -> None:
        self.intents = ComponentRows(WalkIntent)
        self.paths = ComponentRows(PathFollower)
        self._intent_seen: list = []
        self._path_seen: list = []
        self.intent_values = np.zeros((0, wishes.INTENT_FIELDS))
        """Per intent: :data:`wishes.INTENT_FIELDS`."""
        self.path_values = np.zeros((0, wishes.PATH_FIELDS))
        """Per path: :data:`wishes.PATH_FIELDS`."""

    def gather(self, gait: GaitWorld, pos: Array, aim: Array, heading: Array,
               own: Array) -> tuple[Array, ...]:
        """Per-walker wishes ``(steered, wish heading, wish speed, target, has target, arrive radius,
        facing, by intent, to waypoint)`` for the pool's live rows (:func:`wishes.wish_rows`; facing: the
        heading faced, NaN where the walker faces where it walks; by intent: steered by a WalkIntent, not a
        PathFollower; to waypoint: how far (m) a PathFollower's present waypoint lies from ``aim``, NaN
        for the other rows), a PathFollower's waypoint advanced where its walker's coming step reaches it
        (:func:`steering.segment_distance`) and its ``done`` set at the last one."""
        intent_rows, index, rebuilt = self.intents.rows(gait)
        if intent_rows.size:
            self._read_intents(rebuilt)
        intents = self.intent_values[index]
        path_rows, index, rebuilt = self.paths.rows(gait)
        if path_rows.size:
            self._read_paths(rebuilt)
            self._advance(path_rows, index, pos, aim)
        paths = self.path_values[index]
        toward = steering.heading_to(aim[path_rows], paths[:, 0:2])
        steered, wish_h, wish_v, target, has_target, radius, faces, by_intent, looks = wishes.wish_rows(
            heading, own, intent_rows, intents, path_rows, paths, toward)
        final = paths[:, 4] > 0.5
        if np.any(final):
            hold = gait.pool.view("steer_hold")
            for r, i in zip(path_rows[final], index[final], strict=True):
                self.paths.comps[i].done = bool(hold[r])
        facing = faced_headings(pos, heading, faces[:, 0], faces[:, 1:]) if looks else faces[:, 0]
        to_waypoint = np.full(heading.shape[0], np.nan)
        to_waypoint[path_rows] = np.hypot(*(paths[:, 0:2] - aim[path_rows]).T)
        return steered, wish_h, wish_v, target, has_target, radius, facing, by_intent, to_waypoint

    def _read_intents(self, rebuilt: bool) -> None:
        seen = [(c.heading, c.speed, c.arrive_radius, c.target, c.facing, c.look_at)
                for c in self.intents.comps]
        if rebuilt or len(seen) != len(self._intent_seen):
            self.intent_values = np.zeros((len(seen), wishes.INTENT_FIELDS))
        for i in _changed(seen, self._intent_seen, rebuilt):
            h, speed, r, t, facing, look_at = seen[i]
            tx, tz = (math.nan, math.nan) if t is None else t
            self.intent_values[i] = (h, math.nan if speed is None else speed, r, tx, tz,
                                     *_facing_values(facing, look_at))
        self._intent_seen = seen

    def _read_paths(self, rebuilt: bool) -> None:
        seen = [(c.waypoints[c.index], c.arrive_radius, c.speed, c.loop, c.index, len(c.waypoints), c.facing,
                 c.look_at) for c in self.paths.comps]  # (as _path_fields, inlined: a call each costs more)
        if rebuilt or len(seen) != len(self._path_seen):
            self.path_values = np.zeros((len(seen), wishes.PATH_FIELDS))
        for i in _changed(seen, self._path_seen, rebuilt):
            self._write_path(i, seen[i])
        self._path_seen = seen

    def _write_path(self, i: int, fields: tuple) -> None:
        (gx, gz), r, speed, loop, at, size, facing, look_at = fields
        self.path_values[i] = (gx, gz, r, math.nan if speed is None else speed, not loop and at == size - 1,
                               *_facing_values(facing, look_at))

    def _advance(self, rows: Array, index: Array, pos: Array, aim: Array) -> None:
        """Move on the paths whose present waypoint lies near the walker's coming step."""
        v = self.path_values[index]
        near = steering.segment_distance(v[:, 0:2], pos[rows], aim[rows]) < v[:, 2]
        for i in index[near]:
            c = self.paths.comps[i]
            if c.loop or c.index < len(c.waypoints) - 1:
                c.index = (c.index + 1) % len(c.waypoints)
                fields = _path_fields(c)
                self._path_seen[i] = fields
                self._write_path(i, fields)
