"""The avoidance's velocity tests (issue 18): at what speed a heading is safe, whatever the forces say.

A walker may walk a heading at the fastest of :data:`SPEED_SHARES` of its free speed that comes no
nearer than :data:`GAP_SHARE` of a clearance to any neighbour within :data:`HEADWAY` at their present
motions, nor within :data:`STOP_AHEAD` should they stop (:func:`safe_speed`: a velocity-obstacle test,
so nobody walks into anyone): a step already planned when a walker slows still lands, and the other
walker may not have seen it. :func:`still_clear` runs the same tests on a walker's held answer between
its asks (:mod:`gait_systems.kernels.avoid_query`). Positions and headings as
:mod:`gait_systems.kernels.avoid_force`'s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import block_span, jit_inline, jit_threaded, row_blocks
from gait_systems.kernels.avoid_force import motions, urgent_into

Array = np.ndarray

STOP_SPEED = 0.12
"""Desired speed (m/s) below which the next step closes the feet side by side and the walker stands
(:mod:`gait_systems.kernels.steering`'s; here a walker this slow counts as standing)."""

GAP_SHARE = 0.6
"""Hips closer than this share of a pair's clearance are a contact to keep out of (0.6 m for two adults)."""

STAND_GAP_SHARE = 0.53
"""The same for a neighbour standing (0.53 m for two adults): a walker may pass between two people
standing 1.06 m apart. (With :data:`GAP_SHARE`, walkers of a group standing at their goals, 1.2 m apart
give or take, walled in the goal of one still coming: the corridor's walker stood behind them for good,
and with 0.55 behind two 1.09 m apart, seed 1 of ``tests/gait/test_crowd_avoidance.py`` with the level
walk of issue 16; 0.5 let hips pass 0.30 m apart.)"""

HEADWAY = 1.0
"""Contacts (within :data:`GAP_SHARE` of a clearance) a walker's next step may not lead to this soon (s):
a step already planned when it slows still lands, and the other walker may not have seen it."""

STOP_AHEAD = 0.8
"""Nor this soon (s) should the neighbour stop where it is (it may be slowing for someone else)."""

PERSON_CLEARANCE = 1.0
"""A person's clearance (m, ``steering.AVOID_RADIUS``): the times above are a person's; a pair keeping
more keeps them times the square root of its clearance over this (steps of bigger bodies take longer)."""

SPEED_SHARES = np.array([1.0, 0.65, 0.35])
"""Shares of its free speed a walker whose way is taken tries, fastest first (then it stands)."""

TABLE_ROWS = 8
"""Rows of a walker's neighbour table (:func:`neighbour_table`)."""

MEETS_MARGIN = 1e-6
"""Slack (m, and per metre of distance) by which a neighbour must be out of reach of a velocity test
to be left out of it (:func:`neighbour_table`): far more than the tests' rounding."""


@jit_inline
def neighbour_table(i: int, idx: Array, pos: Array, now_x: Array, now_z: Array, clearance: Array,
                    free: float, near: Array) -> int:
    """Columns of ``near`` ``(TABLE_ROWS, K)`` for walker ``i``'s neighbours ``idx[i]`` that a step at
    up to ``free`` (m/s) could bring within contact reach in time: relative position x, z, motion x,
    z, the contact test's constant (squared distance less the squared reach: :data:`GAP_SHARE` of the
    pair's clearance, or :data:`STAND_GAP_SHARE`), the :data:`HEADWAY` and :data:`STOP_AHEAD` times for
    the pair's size, and 0 / 1 / 2 / 3: in reach of neither test, of the test at the present motions,
    of the test should it stop, of both. Returns how many columns there are. A neighbour farther than
    the reach plus what the fastest step closes in a test's time never meets in it (the tests'
    closing speed is at most the step's plus its own), so the tests skip it: the same answers."""
    count = 0
    for m in range(idx.shape[1]):
        j = idx[i, m]
        if j < 0:
            break
        pair = 0.5 * (clearance[i] + clearance[j])
        slow = math.sqrt(pair / PERSON_CLEARANCE)  # a bigger body's steps take longer (Froude)
        px, pz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        moving = now_x[j] * now_x[j] + now_z[j] * now_z[j] >= STOP_SPEED * STOP_SPEED
        reach = (GAP_SHARE if moving else STAND_GAP_SHARE) * pair
        headway, stop = HEADWAY * slow, STOP_AHEAD * slow
        out = math.sqrt(px * px + pz * pz) - reach - MEETS_MARGIN * (1.0 + math.sqrt(px * px + pz * pz))
        tests = (out <= (free + math.sqrt(now_x[j] * now_x[j] + now_z[j] * now_z[j])) * headway) + \
            2 * (out <= free * stop)
        if tests == 0:
            continue
        near[0, count], near[1, count], near[2, count], near[3, count] = px, pz, now_x[j], now_z[j]
        near[4, count] = px * px + pz * pz - reach * reach
        near[5, count], near[6, count], near[7, count] = headway, stop, tests
        count += 1
    return count


@jit_inline
def meets(px: float, pz: float, wx: float, wz: float, c: float, within: float) -> bool:
    """Whether a neighbour at ``(px, pz)`` (m) comes within contact reach (``c``: its squared distance
    less the reach's square) at relative velocity ``(wx, wz)`` (the walker's minus the neighbour's)
    within ``within`` seconds; pairs already closer meet unless they draw apart."""
    b = px * wx + pz * wz
    if b <= 0.0:
        return False  # drawing apart
    if c < 0.0:
        return True
    a = wx * wx + wz * wz
    disc = b * b - a * c
    return disc > 0.0 and b - math.sqrt(disc) < within * a


@jit_inline
def safe_speed(h: float, free: float, near: Array, count: int) -> float:
    """Fastest of :data:`SPEED_SHARES` of ``free`` at which a walker may walk along heading ``h``
    and come no nearer than :data:`GAP_SHARE` of a clearance to any of its ``count`` neighbours
    ``near`` (:func:`neighbour_table`) within :data:`HEADWAY` at their present motions, nor within
    :data:`STOP_AHEAD` should they stop (0 if none is): a velocity-obstacle test, so nobody walks
    into anyone, whatever the forces say. A neighbour that blocks a speed moves to the table's first
    column, where the next speed and heading test it first (the answer is the same in any order; in a
    crowd the one ahead blocks most of the headings tried)."""
    ex, ez = math.cos(h), -math.sin(h)
    for s in range(SPEED_SHARES.size):
        v = free * SPEED_SHARES[s]
        if clear(v * ex, v * ez, near, count):
            return v
    return 0.0


@jit_inline
def clear(ux: float, uz: float, near: Array, count: int) -> bool:
    """Whether velocity ``(ux, uz)`` passes :func:`safe_speed`'s tests against the ``count``
    neighbours ``near``; the first that fails moves to the table's first column."""
    for m in range(count):
        px, pz, tests = near[0, m], near[1, m], near[7, m]
        if (tests != 2.0 and meets(px, pz, ux - near[2, m], uz - near[3, m], near[4, m], near[5, m])) or \
                (tests >= 2.0 and meets(px, pz, ux, uz, near[4, m], near[6, m])):
            for r in range(TABLE_ROWS if m else 0):
                near[r, 0], near[r, m] = near[r, m], near[r, 0]
            return False
    return True


HELD_NEIGHBOURS = 6
"""Nearest neighbours a walker's held answer is checked against at every sub-step between its asks
(:func:`still_clear`; DetourCrowd's agents weigh 6)."""


def still_clear(pos_xz: Array, heading: Array, speed: Array, clearance: Array, asked_h: Array,
                asked_v: Array, wish_h: Array, wish_v: Array, pool: Array, rows: Array) -> Array:
    """Whether walkers ``rows`` ``(R,)`` may keep walking their held answers ``asked_h`` at ``asked_v``
    ``(N,)``, ``(R,)`` bool: each passes the velocity tests of :func:`safe_speed` against its
    :data:`HELD_NEIGHBOURS` nearest now, of its ``pool`` row (its nearest at its last ask: the nearest
    few now are among them), at their present motions (``heading``, ``speed`` ``(N,)``), and, where
    it is slower than the wish ``wish_h``, ``wish_v`` ``(N,)``, the wish does not (a walker slowed for
    someone walks on as soon as the way is clear). A walker asked to stand passes the first test; one
    with an empty pool passes both. The same tests as a full answer's, on fewer neighbours."""
    out = np.ones(rows.size, dtype=np.bool_)
    if rows.size:
        _still_clear_rows(*(np.ascontiguousarray(a, dtype=float) for a in
                            (pos_xz, heading, speed, clearance, asked_h, asked_v, wish_h, wish_v)),
                          np.ascontiguousarray(pool, dtype=np.int64),
                          np.ascontiguousarray(rows, dtype=np.int64), out, row_blocks(rows.size))
    return out


@jit_threaded
def _still_clear_rows(pos: Array, heading: Array, speed: Array, clearance: Array, asked_h: Array,
                      asked_v: Array, wish_h: Array, wish_v: Array, pool: Array, rows: Array, out: Array,
                      blocks: int) -> None:
    n = pos.shape[0]
    now_x, now_z = motions(heading, speed)
    nearest = np.full((n, HELD_NEIGHBOURS), -1, np.int64)
    for block in prange(blocks):  # (rows apart: each writes only its own nearest row and out)
        dist2 = np.empty(HELD_NEIGHBOURS)
        near = np.empty((TABLE_ROWS, HELD_NEIGHBOURS))
        lo, hi = block_span(block, blocks, rows.size)
        for r in range(lo, hi):
            i = rows[r]
            if pool[i, 0] < 0:
                continue
            urgent_into(i, pool, pos, now_x, now_z, clearance, dist2, nearest, False)
            v, w = asked_v[i], wish_v[i]
            count = neighbour_table(i, nearest, pos, now_x, now_z, clearance, max(v, w), near)
            if v >= STOP_SPEED:
                out[r] = clear(v * math.cos(asked_h[i]), -v * math.sin(asked_h[i]), near, count)
            if out[r] and v < w and w >= STOP_SPEED:
                out[r] = not clear(w * math.cos(wish_h[i]), -w * math.sin(wish_h[i]), near, count)
