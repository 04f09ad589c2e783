"""Walkers stepping aside for each other (issue 18): anticipation by time to collision.

Each steered walker weighs its :data:`MAX_NEIGHBOURS` most urgent neighbours among its
:data:`NEIGHBOUR_POOL` nearest within :data:`NEIGHBOUR_DISTANCE` (:mod:`gait_systems.kernels.neighbours`),
so the work per walker is bounded at any density. The avoidance is Karamouzas, Skinner and Guy's
time-to-collision law (Physical Review Letters 113, 2014: pedestrians' interaction energy falls with
the time to their next collision, ``E = k / t^2 exp(-t / t0)``), whose force on each walker, over its
reaction time :data:`REACTION`, bends the wished velocity into the velocity asked of the gait. Its
inputs are the walkers' present motions (frame heading and speed), so a walker turning only where a
foot lands (:func:`gait_systems.kernels.steering.reanchor`) is foreseen as it really walks; walkers
nobody steers, and ones standing, are obstacles that keep their motion. The law is smooth in the
positions and motions, so the asked heading does not flip between two choices (no turning back and
forth); a slight preference for stepping to the right (:data:`RIGHT_BIAS`) breaks exact head-on
symmetry the same way for everyone. A walker sent to a point where another walker with (about) the
same goal already stands in its way stops there too, so a crowd sent to one point settles round it
instead of treading in place. Between its asks a walker keeps its last answer while
:func:`still_clear` passes it (:data:`gait_systems.kernels.avoid_query.AVOID_REFRESH`).

Positions are world ``(x, z)``; headings as :mod:`gait_systems.kernels.steering`'s (direction
``(cos h, -sin h)``, positive turns left, the walker's right is ``(sin h, cos h)``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import block_span, jit_inline, jit_threaded, row_blocks, wrap_value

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

HORIZON = 4.0
"""Contacts foreseen later than this (s) are ignored (the law's force is negligible by then)."""

K, TAU0, POWER = 1.5, 3.0, 2.0
"""The law's strength (m^2/s^2), its anticipation time (s) and the power of ``t`` (Karamouzas et al.)."""

REACTION = 0.54
"""Reaction time (s) over which the force bends the wished velocity (the law's relaxation time)."""

MAX_FORCE = 10.0
"""Largest avoidance force (m/s^2) one walker feels."""

RADIUS_SHARE = 0.65
"""Hips closer than this share of a pair's clearance count as a collision (0.65 m for two adults)."""

PUSH = 4.0
"""Force (m/s^2 per metre of overlap) pushing apart two walkers already closer than that."""

RIGHT_BIAS = 0.15
"""Share of each neighbour's force turned toward the walker's right (right-hand traffic: a symmetric
meeting, head on or at right angles, resolves the same way for both)."""

MAX_BEND = np.pi / 2
"""Largest angle (rad) between the wished heading and the asked one: past it the walker slows."""

STOP_SPEED = 0.12
"""Desired speed (m/s) below which the next step closes the feet side by side and the walker stands
(:mod:`gait_systems.kernels.steering`'s; here a walker this slow counts as standing)."""

SHARED_GOAL = 0.5
"""Goals closer than this share of the pair's clearance count as one (walkers sent to one point)."""

SETTLE_CONE = 0.5
"""Cosine of the half angle about the way to its goal within which a standing neighbour sent to the same
point stops a walker there (60 degrees)."""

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

DETOURS = np.radians(np.array([0.0, -20.0, 20.0, -40.0, 40.0, -60.0, 60.0, -80.0, 80.0]))
"""Headings (rad, from the asked one; negative: to the right) a walker whose way is taken may detour by
(DetourCrowd samples its candidate velocities the same way)."""

KEEP_HEADING = 0.05
"""Score lost per radian a detour turns from the present heading (shares of the free speed)."""

RIGHT_DETOUR = 0.02
"""Score lost per radian of detour to the left (shares of the free speed): ties go right, and a walker
turned as far as a step turns keeps asking for the right's widest detour, so a blocked crowd forms lanes."""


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


@jit_inline
def _force_into(i: int, idx: Array, pos: Array, now_x: Array, now_z: Array, heading: Array,
                clearance: Array, force: Array) -> None:
    """The avoidance force ``force`` ``(2,)`` on walker ``i`` from its neighbours ``idx[i]`` (m/s^2)."""
    fx, fz = 0.0, 0.0
    rx, rz = math.sin(heading[i]), math.cos(heading[i])  # the walker's right
    for m in range(idx.shape[1]):
        j = idx[i, m]
        if j < 0:
            break
        wx, wz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        vx, vz = now_x[i] - now_x[j], now_z[i] - now_z[j]
        radius = RADIUS_SHARE * 0.5 * (clearance[i] + clearance[j])
        dist = math.sqrt(wx * wx + wz * wz)
        if dist < radius:  # already too close: push apart, and foresee the rest of the overlap
            push = PUSH * (radius - dist) / max(dist, 1e-6)
            fx -= push * wx
            fz -= push * wz
            radius = radius - dist
        a = vx * vx + vz * vz
        b = wx * vx + wz * vz
        c = wx * wx + wz * wz - radius * radius
        disc = b * b - a * c
        if disc <= 0.0 or a < 1e-9:
            continue
        root = math.sqrt(disc)
        t = (b - root) / a
        if t <= 0.0 or t > HORIZON:
            continue
        scale = -K * math.exp(-t / TAU0) / (a * t ** POWER) * (POWER / t + 1.0 / TAU0)
        px, pz = scale * (vx - (b * vx - a * wx) / root), scale * (vz - (b * vz - a * wz) / root)
        side = RIGHT_BIAS * math.sqrt(px * px + pz * pz)  # the same way for everyone: no symmetric standoff
        fx += px + side * rx
        fz += pz + side * rz
    size = math.sqrt(fx * fx + fz * fz)
    if size > MAX_FORCE:
        fx, fz = fx * MAX_FORCE / size, fz * MAX_FORCE / size
    force[0], force[1] = fx, fz


@jit_inline
def _urgent_into(i: int, pool: Array, pos: Array, now_x: Array, now_z: Array, clearance: Array,
                 score: Array, idx: Array, by_time: bool) -> None:
    """Row ``i`` of ``idx`` ``(N, K)``: the ``K`` neighbours of ``pool[i]`` (nearest first, -1 padded)
    whose hips would come nearest, soonest, at the present motions (gap at the closest approach within
    :data:`HORIZON`, over the pair's clearance, plus the time to it over the horizon), most urgent first;
    not ``by_time``: the ``K`` nearest now, nearest first (``score``: scratch of ``K``)."""
    k = idx.shape[1]
    found = 0
    for m in range(pool.shape[1]):
        j = pool[i, m]
        if j < 0:
            break
        px, pz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        if not by_time:
            found = _keep_least(i, found, px * px + pz * pz, j, score, idx)
            continue
        wx, wz = now_x[i] - now_x[j], now_z[i] - now_z[j]
        a = wx * wx + wz * wz
        t = min(max((wx * px + wz * pz) / a, 0.0), HORIZON) if a > 1e-12 else 0.0
        gx, gz = px - wx * t, pz - wz * t  # (sqrt, not hypot: this loop is half the kernel's time)
        u = math.sqrt(gx * gx + gz * gz) / (0.5 * (clearance[i] + clearance[j])) + t / HORIZON
        found = _keep_least(i, found, u, j, score, idx)
    for m in range(found, k):
        idx[i, m] = -1


@jit_inline
def _keep_least(i: int, found: int, key: float, j: int, keys: Array, idx: Array) -> int:
    """Neighbour ``j`` of score ``key`` into row ``i`` of ``idx`` ``(N, K)``, whose first ``found`` entries
    hold the least scores so far (``keys`` ``(K,)``), least first, where it is among the ``K`` least;
    returns how many entries hold neighbours now."""
    k = idx.shape[1]
    if found == k and key >= keys[k - 1]:
        return found
    slot = found if found < k else k - 1
    while slot > 0 and keys[slot - 1] > key:
        keys[slot], idx[i, slot] = keys[slot - 1], idx[i, slot - 1]
        slot -= 1
    keys[slot], idx[i, slot] = key, j
    return found + 1 if found < k else k


@jit_threaded
def _avoid_rows(pos: Array, heading: Array, speed: Array, steered: Array, clearance: Array, target: Array,
                has_target: Array, pool: Array, max_turn: float, out_h: Array, out_v: Array,
                blocks: int) -> None:
    n = pos.shape[0]
    now_x, now_z = np.empty(n), np.empty(n)
    for i in range(n):
        now_x[i], now_z[i] = speed[i] * math.cos(heading[i]), -speed[i] * math.sin(heading[i])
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
    _urgent_into(i, pool, pos, now_x, now_z, clearance, score, idx, True)
    _force_into(i, idx, pos, now_x, now_z, heading, clearance, force)
    ax = wish * math.cos(out_h[i]) + REACTION * force[0]
    az = -wish * math.sin(out_h[i]) + REACTION * force[1]
    bend = math.atan2(-az, ax) - out_h[i]
    bend = wrap_value(bend)
    bent = min(max(bend, -MAX_BEND), MAX_BEND)
    asked = out_h[i] + bent
    free = min(math.sqrt(ax * ax + az * az) * max(math.cos(bend - bent), 0.0), wish)
    count = _neighbour_table(i, idx, pos, now_x, now_z, clearance, free, near)
    out_h[i], out_v[i] = _way_through(asked, free, heading[i], max_turn, near, count)
    if out_v[i] <= 0.0 and not (has_target[i] and _goal_taken(i, pos, speed, clearance, target,
                                                              has_target, pool, -1.0)):
        # (beside those standing at its goal, a blocked walker waits there rather than turning away)
        out_h[i] = _turn_on_the_spot(asked, free, heading[i], max_turn, near, count)


@jit_inline
def _way_through(asked: float, free: float, now: float, max_turn: float, near: Array,
                 count: int) -> tuple[float, float]:
    """Heading and speed of a walker's next step among :data:`DETOURS` around the ``asked``
    heading. The step walks at most ``max_turn`` from the present heading ``now`` (the frame turns
    where a foot lands), at the speed its way allows (:func:`_safe_speed`, at most ``free``). A walker
    whose asked step is clear at full speed takes it; else the detour whose step goes furthest along
    the asked heading wins, a little in favour of ``now`` (no flipping) and of the right (no standoff);
    ``now`` itself is one of the detours (a walker that stepped aside walks on beside the one it passes
    instead of turning back toward it every other step). ``near``, ``count``: its neighbours
    (:func:`_neighbour_table`). Detours past the step's largest turn all walk that turn, so its speed
    is found once for each side."""
    best_h, best_v, best = asked, 0.0, -np.inf
    v_left, v_right = -1.0, -1.0
    for m in range(DETOURS.size):
        turn = min(max(wrap_value(asked + DETOURS[m] - now), -max_turn), max_turn)
        if turn == max_turn and v_left >= 0.0:
            v = v_left
        elif turn == -max_turn and v_right >= 0.0:
            v = v_right
        else:
            v = _safe_speed(now + turn, free, near, count)
            if turn == max_turn:
                v_left = v
            elif turn == -max_turn:
                v_right = v
        if m == 0 and v >= free:
            return asked, v  # the way asked is clear (as far as this step turns)
        off = wrap_value(now + turn - asked)
        score = v * math.cos(off) - free * (KEEP_HEADING * abs(turn) + RIGHT_DETOUR * DETOURS[m])
        if score > best:
            best_h, best_v, best = asked + DETOURS[m], v, score
    off = wrap_value(now - asked)  # the present heading, a detour of its own (no turn)
    v = _safe_speed(now, free, near, count)
    if v * math.cos(off) - free * RIGHT_DETOUR * off > best:
        best_h, best_v = now, v
    return best_h, best_v


@jit_inline
def _turn_on_the_spot(asked: float, free: float, now: float, max_turn: float, near: Array,
                      count: int) -> float:
    """Heading to stand and turn toward for a walker whose every step within a step's turn is blocked
    (:func:`_way_through` gave speed 0): the detour of :data:`DETOURS` whose own heading is clear at the
    full ``free`` speed and goes furthest along ``asked``, turning least from ``now``; ``now`` (standing
    as it is) when none is. Two walkers stopped face to face would otherwise each keep facing the other
    for good. In a jam, turning toward a heading clear only at a slower share, or toward the blocked
    asked heading, kept walkers stepping in place (29 % of the walker-frames of the 200 + 200 crossing of
    ``benchmarks.crowd_scenarios``; one of the pair did so in 77 % of its pair-frames under 0.35 m): each
    such step turns the frame about the foremost foothold, which carried the hips into the neighbours'
    (0.01-0.10 m apart at the closest). (Detours within ``max_turn`` of ``now`` were tried as steps,
    and blocked.)"""
    best_h, best = now, -np.inf
    for m in range(DETOURS.size):
        h = asked + DETOURS[m]
        if abs(wrap_value(h - now)) <= max_turn:
            continue
        v = _safe_speed(h, free, near, count)
        if v < free:  # (clear only at a slower share: it stands instead)
            continue
        score = v * math.cos(DETOURS[m]) - free * (KEEP_HEADING * abs(wrap_value(h - now))
                                                    + RIGHT_DETOUR * DETOURS[m])
        if score > best:
            best_h, best = h, score
    return best_h


TABLE_ROWS = 8
"""Rows of a walker's neighbour table (:func:`_neighbour_table`)."""

MEETS_MARGIN = 1e-6
"""Slack (m, and per metre of distance) by which a neighbour must be out of reach of a velocity test
to be left out of it (:func:`_neighbour_table`): far more than the tests' rounding."""


@jit_inline
def _neighbour_table(i: int, idx: Array, pos: Array, now_x: Array, now_z: Array, clearance: Array,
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
def _meets(px: float, pz: float, wx: float, wz: float, c: float, within: float) -> bool:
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
def _safe_speed(h: float, free: float, near: Array, count: int) -> float:
    """Fastest of :data:`SPEED_SHARES` of ``free`` at which a walker may walk along heading ``h``
    and come no nearer than :data:`GAP_SHARE` of a clearance to any of its ``count`` neighbours
    ``near`` (:func:`_neighbour_table`) within :data:`HEADWAY` at their present motions, nor within
    :data:`STOP_AHEAD` should they stop (0 if none is): a velocity-obstacle test, so nobody walks
    into anyone, whatever the forces say. A neighbour that blocks a speed moves to the table's first
    column, where the next speed and heading test it first (the answer is the same in any order; in a
    crowd the one ahead blocks most of the headings tried)."""
    ex, ez = math.cos(h), -math.sin(h)
    for s in range(SPEED_SHARES.size):
        v = free * SPEED_SHARES[s]
        if _clear(v * ex, v * ez, near, count):
            return v
    return 0.0


@jit_inline
def _clear(ux: float, uz: float, near: Array, count: int) -> bool:
    """Whether velocity ``(ux, uz)`` passes :func:`_safe_speed`'s tests against the ``count``
    neighbours ``near``; the first that fails moves to the table's first column."""
    for m in range(count):
        px, pz, tests = near[0, m], near[1, m], near[7, m]
        if (tests != 2.0 and _meets(px, pz, ux - near[2, m], uz - near[3, m], near[4, m], near[5, m])) or \
                (tests >= 2.0 and _meets(px, pz, ux, uz, near[4, m], near[6, m])):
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
    ``(N,)``, ``(R,)`` bool: each passes the velocity tests of :func:`_safe_speed` against its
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
    now_x, now_z = np.empty(n), np.empty(n)
    for i in range(n):
        now_x[i], now_z[i] = speed[i] * math.cos(heading[i]), -speed[i] * math.sin(heading[i])
    nearest = np.full((n, HELD_NEIGHBOURS), -1, np.int64)
    for block in prange(blocks):  # (rows apart: each writes only its own nearest row and out)
        dist2 = np.empty(HELD_NEIGHBOURS)
        near = np.empty((TABLE_ROWS, HELD_NEIGHBOURS))
        lo, hi = block_span(block, blocks, rows.size)
        for r in range(lo, hi):
            i = rows[r]
            if pool[i, 0] < 0:
                continue
            _urgent_into(i, pool, pos, now_x, now_z, clearance, dist2, nearest, False)
            v, w = asked_v[i], wish_v[i]
            count = _neighbour_table(i, nearest, pos, now_x, now_z, clearance, max(v, w), near)
            if v >= STOP_SPEED:
                out[r] = _clear(v * math.cos(asked_h[i]), -v * math.sin(asked_h[i]), near, count)
            if out[r] and v < w and w >= STOP_SPEED:
                out[r] = not _clear(w * math.cos(wish_h[i]), -w * math.sin(wish_h[i]), near, count)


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
