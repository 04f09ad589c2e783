"""Walkers stepping aside for each other (issue 18): each steered walker's asked heading and speed.

Each steered walker weighs its :data:`MAX_NEIGHBOURS` most urgent neighbours among its
:data:`NEIGHBOUR_POOL` nearest within :data:`NEIGHBOUR_DISTANCE` (:mod:`gait_systems.kernels.neighbours`),
so the work per walker is bounded at any density. Three ideas, a module each, make its answer: the
time-to-collision law's force bends the wished velocity (:mod:`gait_systems.kernels.avoid_force`),
velocity tests say how fast a heading is safe (:mod:`gait_systems.kernels.safe_speed`), and the step
takes the detour round the bent heading that goes furthest, or the walker stands and may turn on the
spot (:mod:`gait_systems.kernels.detours`). Their inputs are the walkers' present motions (frame
heading and speed), so a walker turning only where a foot lands
(:func:`gait_systems.kernels.steering.reanchor`) is foreseen as it really walks; walkers nobody
steers, and ones standing, are obstacles that keep their motion. A walker sent to a point where
another walker with (about) the same goal already stands in its way stops there too, so a crowd sent
to one point settles round it instead of treading in place. Between its asks a walker keeps its last
answer while :func:`gait_systems.kernels.safe_speed.still_clear` passes it
(:data:`gait_systems.kernels.avoid_query.AVOID_REFRESH`).

Positions are world ``(x, z)``; headings as :mod:`gait_systems.kernels.steering`'s (direction
``(cos h, -sin h)``, positive turns left, the walker's right is ``(sin h, cos h)``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import block_span, jit_inline, jit_threaded, row_blocks, wrap_value
from gait_systems.kernels.avoid_force import REACTION, force_into, motions, urgent_into
from gait_systems.kernels.detours import turn_on_the_spot, way_through
from gait_systems.kernels.safe_speed import STOP_SPEED, TABLE_ROWS, neighbour_table

Array = np.ndarray

MAX_NEIGHBOURS = 10
"""Neighbours each walker weighs its candidate motions against (RVO2's default ``maxNeighbors``): the
most urgent of its :data:`NEIGHBOUR_POOL` nearest."""

NEIGHBOUR_POOL = 24
"""Nearest neighbours looked at, of which the :data:`MAX_NEIGHBOURS` that would come closest soonest
at their present motions are weighed: in a group walking together the nearest are one's own, and
someone crossing the group's path would otherwise be seen only at arm's length."""

NEIGHBOUR_DISTANCE = 6.0
"""Reach (m) of the neighbour search for a person-sized clearance (1 m); scaled by the largest clearance."""

MAX_BEND = np.pi / 2
"""Largest angle (rad) between the wished heading and the asked one: past it the walker slows."""

SHARED_GOAL = 0.5
"""Goals closer than this share of the pair's clearance count as one (walkers sent to one point)."""

SETTLE_CONE = 0.5
"""Cosine of the half angle about the way to its goal within which a standing neighbour sent to the same
point stops a walker there (60 degrees)."""


def avoid(pos_xz: Array, heading: Array, speed: Array, wish_heading: Array, wish_speed: Array,
          steered: Array, clearance: Array, target_xz: Array, has_target: Array,
          pool: Array, max_turn: float) -> tuple[Array, Array]:
    """Asked heading and speed ``(N,)`` of every walker (its wish where not steered or nobody is near).

    Args:
        pos_xz: ``(N, 2)`` positions; heading, speed: ``(N,)`` present motion (frame heading, speed).
        wish_heading, wish_speed: ``(N,)`` the wished motion (:func:`steering.desired_motion`).
        steered: ``(N,)`` bool: these walkers avoid; the others keep their wish and are obstacles.
        clearance: ``(N,)`` each walker's wanted distance, hips to hips (a pair keeps its mean).
        target_xz, has_target: ``(N, 2)`` and ``(N,)`` where walkers are sent (shared goals settle).
        pool: ``(N, P)`` each walker's nearest neighbours' rows (-1 padded,
            :func:`neighbours.nearest_neighbours` with :data:`NEIGHBOUR_POOL`).
        max_turn: largest turn (rad) of a walker's heading per step (``steering.MAX_TURN``).
    """
    out_h, out_v = wish_heading.astype(float).copy(), wish_speed.astype(float).copy()
    _avoid_rows(np.ascontiguousarray(pos_xz, dtype=float), np.ascontiguousarray(heading, dtype=float),
                np.ascontiguousarray(speed, dtype=float), np.ascontiguousarray(steered, dtype=np.bool_),
                np.ascontiguousarray(clearance, dtype=float), np.ascontiguousarray(target_xz, dtype=float),
                np.ascontiguousarray(has_target, dtype=np.bool_), np.ascontiguousarray(pool, dtype=np.int64),
                float(max_turn), out_h, out_v, row_blocks(pos_xz.shape[0]))
    return out_h, out_v


@jit_threaded
def _avoid_rows(pos: Array, heading: Array, speed: Array, steered: Array, clearance: Array, target: Array,
                has_target: Array, pool: Array, max_turn: float, out_h: Array, out_v: Array,
                blocks: int) -> None:
    n = pos.shape[0]
    now_x, now_z = motions(heading, speed)
    idx = np.full((n, MAX_NEIGHBOURS), -1, np.int64)
    for block in prange(blocks):  # (rows apart: each writes only its own idx, out_h and out_v)
        score = np.empty(MAX_NEIGHBOURS)
        force = np.empty(2)
        near = np.empty((TABLE_ROWS, MAX_NEIGHBOURS))
        lo, hi = block_span(block, blocks, n)
        for i in range(lo, hi):
            if steered[i] and pool[i, 0] >= 0:
                _avoid_row(i, pos, heading, speed, clearance, target, has_target, pool, max_turn, now_x,
                           now_z, idx, score, force, near, out_h, out_v)


@jit_inline
def _avoid_row(i: int, pos: Array, heading: Array, speed: Array, clearance: Array, target: Array,
               has_target: Array, pool: Array, max_turn: float, now_x: Array, now_z: Array, idx: Array,
               score: Array, force: Array, near: Array, out_h: Array, out_v: Array) -> None:
    """Steered walker ``i``'s asked heading and speed into ``out_h[i]``, ``out_v[i]`` (its wish there)."""
    if has_target[i] and _goal_taken(i, pos, speed, clearance, target, has_target, pool, SETTLE_CONE):
        out_h[i], out_v[i] = heading[i], 0.0  # settle behind those already standing at the goal
        return
    wish = out_v[i]
    if wish < STOP_SPEED:
        return  # a walker wishing to stand keeps its wished heading (and may turn on the spot)
    urgent_into(i, pool, pos, now_x, now_z, clearance, score, idx, True)
    force_into(i, idx, pos, now_x, now_z, heading, clearance, force)
    ax = wish * math.cos(out_h[i]) + REACTION * force[0]
    az = -wish * math.sin(out_h[i]) + REACTION * force[1]
    bend = math.atan2(-az, ax) - out_h[i]
    bend = wrap_value(bend)
    bent = min(max(bend, -MAX_BEND), MAX_BEND)
    asked = out_h[i] + bent
    free = min(math.sqrt(ax * ax + az * az) * max(math.cos(bend - bent), 0.0), wish)
    count = neighbour_table(i, idx, pos, now_x, now_z, clearance, free, near)
    out_h[i], out_v[i] = way_through(asked, free, heading[i], max_turn, near, count)
    if out_v[i] <= 0.0 and not (has_target[i] and _goal_taken(i, pos, speed, clearance, target, has_target,
                                                              pool, -1.0)):
        # (beside those standing at its goal, a blocked walker waits there rather than turning away)
        out_h[i] = turn_on_the_spot(asked, free, heading[i], max_turn, near, count)


@jit_inline
def _goal_taken(i: int, pos: Array, speed: Array, clearance: Array, target: Array, has_target: Array,
                idx: Array, cone: float) -> bool:
    """Whether a standing neighbour sent to (about) walker ``i``'s goal stands within touching distance
    and within the angle of cosine ``cone`` of the way to the goal (:data:`SETTLE_CONE`: between it and
    the goal, so ``i`` has arrived as near as the crowd lets it; -1: anywhere round it)."""
    gx, gz = target[i, 0] - pos[i, 0], target[i, 1] - pos[i, 1]
    to_goal = math.hypot(gx, gz)
    for m in range(idx.shape[1]):
        j = idx[i, m]
        if j < 0:
            break
        pair = 0.5 * (clearance[i] + clearance[j])
        px, pz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        d = math.hypot(px, pz)
        if d > pair:
            break  # nearest first: the others are farther still
        same = math.hypot(target[j, 0] - target[i, 0], target[j, 1] - target[i, 1]) < SHARED_GOAL * pair
        if has_target[j] and same and speed[j] < STOP_SPEED and px * gx + pz * gz > cone * d * to_goal:
            return True
    return False
