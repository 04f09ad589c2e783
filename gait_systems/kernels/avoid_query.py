"""Asking the avoidance, the steering's side of it: which walkers ask this sub-step
(:func:`avoid_due`), the neighbours each weighs between its asks (:class:`NeighbourPools`), and the
bounded neighbour query the avoidance answers (:func:`avoid_neighbours`,
:mod:`gait_systems.kernels.avoidance`). Split from :mod:`gait_systems.kernels.steering`, whose pace and
frame-turn kernels the steering stage runs every sub-step.
"""

from __future__ import annotations

import numpy as np

from engine.maths.compiled import as_rows, jit
from gait_systems.kernels import avoidance, neighbours, safe_speed
from gait_systems.kernels.steering import AVOID_RADIUS, MAX_TURN

Array = np.ndarray

AVOID_REFRESH = 3.0 / 60.0
"""Longest time (s, three 60 Hz frames) a walker keeps the avoidance's answer before asking again
(:func:`avoid_due`); it asks too whenever one of its feet lands (its frame turns there), and at once
where the answer it holds no longer passes the velocity tests against its nearest or slows it though
the way it wishes is clear (:func:`held_clear`). So a frame asks the neighbour search and the
avoidance for about half a crowd (:class:`NeighbourPools`), and checks the rest: a walker's
heading changes only where a foot lands, and its speed eases by at most 0.05 / 0.25 m/s
(:data:`gait_systems.kernels.steering.ACCEL` / ``BRAKE``) over the interval. Asking every 2 or 3 frames
without the check let hips come 0.33 / 0.31 m apart in the corridor of
``tests/gait/test_crowd_avoidance.py``."""


def avoid_due(now: Array, step_dt: Array, age: Array) -> Array:
    """Whether each walker asks the avoidance this sub-step ``(N,)``: ``now`` ``(N,)`` (a foot landed, a
    new walker) or its last answer :data:`AVOID_REFRESH` old; ``age`` ``(N,)`` (s since that answer)
    grows by ``step_dt`` ``(N,)`` and restarts where it asks."""
    due = np.empty(now.shape[0], dtype=np.bool_)
    _avoid_due_rows(np.ascontiguousarray(now), as_rows(step_dt), age, due)
    return due


@jit
def _avoid_due_rows(now: Array, step_dt: Array, age: Array, due: Array) -> None:
    for i in range(now.size):
        age[i] += step_dt[i]
        due[i] = now[i] or age[i] >= AVOID_REFRESH * (1.0 - 1e-6)  # (three sub-steps of 1/60 s sum to it)
        if due[i]:
            age[i] = 0.0


class NeighbourPools:
    """Each steered walker's :data:`avoidance.NEIGHBOUR_POOL` nearest as the neighbour search last found
    them (rows of the positions it was given): found again wherever it asks the avoidance and at least
    every :data:`AVOID_REFRESH`, and between its asks its held answer is checked against the nearest few
    of them now (:func:`held_clear`), so a frame searches for the walkers that ask, not for every walker
    besides. Within the interval a pool changes little (hips move 2 cm a frame, and whoever it gains or
    loses is at its far edge, about 2 m off at 2 walkers per m^2): the nearest few now are among it. A
    change of who stands in which row (a walker spawned or removed, the level of detail's obstacles)
    has every walker searched for again."""

    def __init__(self) -> None:
        self.rows = np.empty((0, avoidance.NEIGHBOUR_POOL), dtype=np.int64)
        """``(M, P)`` the pools, -1 padded (M: the positions' rows)."""
        self.entity = np.empty(0, dtype=np.int64)
        """The walkers' entities when the pools were found (a different layout: search them all)."""
        self.age = np.empty(0)
        """Seconds since each walker's pool was found (``inf``: not while it was steered)."""

    def update(self, pos_xz: Array, ask: Array, steered: Array, entity: Array, step_dt: Array,
               reach: float) -> Array:
        """The pools ``(M, P)`` after searching for the ``steered`` ``(N,)`` walkers that ``ask`` ``(N,)``
        the avoidance now or whose pool is :data:`AVOID_REFRESH` old (ages grow by ``step_dt`` ``(N,)``),
        and for every steered walker where ``entity`` ``(N,)`` changed or obstacles follow the walkers
        (M > N rows: the level of detail's, never searched for); ``reach`` as :func:`search`'s."""
        if self.rows.shape[0] != pos_xz.shape[0] or pos_xz.shape[0] != entity.size or \
                not np.array_equal(self.entity, entity):
            self.rows = np.full((pos_xz.shape[0], avoidance.NEIGHBOUR_POOL), -1, dtype=np.int64)
            self.entity, self.age = entity.copy(), np.full(entity.size, np.inf)
        self.age[~steered] = np.inf
        self.search(pos_xz, np.nonzero(avoid_due(ask, step_dt, self.age) & steered)[0], reach)
        return self.rows

    def search(self, pos_xz: Array, rows: Array, reach: float) -> None:
        """The pools of walkers ``rows`` ``(R,)`` found now, within ``reach`` (m, :func:`reach`)."""
        if rows.size:
            self.rows[rows] = neighbours.nearest_neighbours(pos_xz, rows, reach, avoidance.NEIGHBOUR_POOL)[0]
            self.age[rows] = 0.0


def held_clear(pos_xz: Array, rows: Array, asked_h: Array, asked_v: Array, wish_h: Array, wish_v: Array,
               radius: float | Array, now_heading: Array, now_speed: Array, pool: Array) -> Array:
    """Whether walkers ``rows`` ``(R,)`` may keep walking their held answers ``asked_h``, ``asked_v``
    ``(N,)`` this sub-step rather than their wishes ``wish_h``, ``wish_v`` ``(N,)``:
    :func:`safe_speed.still_clear` against the nearest few of their ``pool`` rows (:class:`NeighbourPools`;
    the other arguments as :func:`avoid_neighbours`'s). ``(R,)``; where not, the walker asks again."""
    own = np.broadcast_to(np.asarray(radius, dtype=float), (pos_xz.shape[0],))
    return safe_speed.still_clear(pos_xz, now_heading, now_speed, own, asked_h, asked_v, wish_h, wish_v,
                                  pool, rows)


def reach(clearance: Array) -> float:
    """The neighbour search's reach (m): :data:`avoidance.NEIGHBOUR_DISTANCE` times the largest
    ``clearance`` ``(N,)``."""
    return avoidance.NEIGHBOUR_DISTANCE * float(np.max(clearance))


def speed_share(asked: Array, wish: Array) -> Array:
    """The avoidance's ``asked`` speed as a share of the ``wish`` ``(N,)`` each (1 where the wish is 0)."""
    return np.where(wish > 0.0, asked / np.where(wish > 0.0, wish, 1.0), 1.0)


def avoid_neighbours(pos_xz: Array, heading: Array, speed: Array, steered: Array,
                     radius: float | Array = AVOID_RADIUS, *, now_heading: Array | None = None,
                     now_speed: Array | None = None, target_xz: Array | None = None,
                     has_target: Array | None = None, pool: Array | None = None) -> tuple[Array, Array]:
    """Desired heading and speed ``(N,)`` bent to step aside for the nearest walkers (steered only).

    Each steered walker looks at its :data:`avoidance.NEIGHBOUR_POOL` nearest neighbours within
    :data:`avoidance.NEIGHBOUR_DISTANCE` times the largest clearance (:mod:`gait_systems.kernels.neighbours`),
    so the work per walker is bounded at any density, and steps aside for the most urgent
    :data:`avoidance.MAX_NEIGHBOURS` of them (:mod:`gait_systems.kernels.avoidance`: time to collision).
    Unsteered walkers are obstacles that keep their wish.

    Args:
        pos_xz: ``(N, 2)`` positions; heading, speed: ``(N,)`` desired motion; steered: ``(N,)`` bool.
        radius: wanted clearance between walkers, m: one for all, or ``(N,)`` each walker's own
            (a pair keeps the mean of its two: a 4.5 m robot keeps 2.5 times a person's distance).
        now_heading, now_speed: ``(N,)`` present motion (default: the desired one).
        target_xz, has_target: ``(N, 2)``, ``(N,)``: walkers sent to a point (default: none), which
            settle behind others standing at (about) the same point.
        pool: ``(N, P)`` the nearest each walker weighs (:class:`NeighbourPools`; default: searched now).
    """
    n = heading.shape[0]
    if not np.any(steered):
        return heading, speed
    own = np.broadcast_to(np.asarray(radius, dtype=float), (n,))
    if pool is None:
        query = np.nonzero(steered)[0]
        pool = np.full((n, avoidance.NEIGHBOUR_POOL), -1, dtype=np.int64)
        pool[query] = neighbours.nearest_neighbours(pos_xz, query, reach(own), avoidance.NEIGHBOUR_POOL)[0]
    return avoidance.avoid(pos_xz, heading if now_heading is None else now_heading,
                           speed if now_speed is None else now_speed, heading, speed, steered, own,
                           np.zeros((n, 2)) if target_xz is None else target_xz,
                           np.zeros(n, dtype=bool) if has_target is None else has_target, pool, MAX_TURN)
