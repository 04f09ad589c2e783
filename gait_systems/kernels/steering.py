"""Steering (issue 6): where each walker wants to go, its pace and walker-frame turns (asking the
neighbour avoidance: :mod:`gait_systems.kernels.avoid_query`).

Pure numpy kernels batched over walkers; :class:`gait_systems.steering_stage.SteeringProcessor`
is the glue. Angles are headings about +Y (0 walks toward +X, the walking
direction is ``(cos h, -sin h)`` in world ``(x, z)``); positions are world
``(x, z)`` metres.

Turning follows Chung & Hahn: the walker frame (origin, heading) turns by
at most :data:`MAX_TURN` per step, each time a foot lands (both feet are on
the ground then, so no swing curve is bent mid-flight). :func:`reanchor`
turns the frame about a point of the walking line and transforms every
stored walker-frame position and yaw, so nothing moves in the world; the
body's yaw is blended into the new heading over a part of the step.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from engine.maths.compiled import as_rows, flat_rows, jit, jit_inline, wrap_value
from gait_systems.kernels import obstacles
from gait_systems.kernels.avoidance import STOP_SPEED  # noqa: F401 - the steering's, shared with avoidance
from gait_systems.kernels.clock import LOADING, SWING
from gait_systems.kernels.frames import yawed
from gait_systems.kernels.gaits import TABLES, WALK_GAIT, WALK_PLANNER
from gait_systems.kernels.spaces import WF_POINT, WF_ROTATION, WF_X, WF_YAW
from gait_systems.params import param_ranges

Array = np.ndarray

MAX_TURN = np.radians(25.0)
"""Largest turn of the walker frame (and so of each foot) per step, radians."""

TURN_SHORTEN = 0.35
"""A step turning by :data:`MAX_TURN` is this share shorter (Chung & Hahn shorten turning steps)."""

MAX_STEP_SCALE = 1.4
"""Longest step, as a share of the parameters' step length, a faster wish may ask for."""

CADENCE_EXPONENT = 0.5
"""Cadence grows as speed to this power and the step length takes the rest (speed = step x cadence):
0.5 keeps the walker's own walk ratio (step / cadence), the law :meth:`GaitParams.for_speed` derives
step and cycle by (Terrier & Schutz 2003). For the default parameters: 85 / 100 / 113 / 128 steps/min
at 0.8 / 1.1 / 1.4 / 1.8 m/s (people: about 90 / 110 / 125 at 0.7 / 1.3 / 1.8; a smaller power,
closer to those, makes the fast steps longer and their ankle turn more than 10 degrees a frame)."""

CADENCE_FLOOR = 0.5
"""Wished speed (m/s) under which the cadence stays as at this speed and only the steps shorten."""

CYCLE_RANGE = param_ranges()["cycle_duration"]
"""Cycle durations (s, reference leg) a speed wish may ask for (the parameter's range)."""


MIN_STEP = 0.08
"""A step toward a target shorter than this (m) becomes the closing step (feet side by side)."""

ACCEL = 1.0
"""Largest change of a walker's speed per second, m/s^2 (speed changes are gradual, not jerks)."""

WALK_OUT_ACCEL = 2.0
"""Largest speeding up per second (m/s^2) of a walker walking out of a pivot step, its feet set the new
way (``steer_accel`` until it reaches its speed; else :data:`ACCEL`): people reach their walking speed
within two or three steps of setting off. At :data:`ACCEL` a walker turned round at 1.33 m/s took 1.35 s
from standing to its speed."""

BRAKE = 5.0
"""Largest slowing per second (m/s^2) of a walker slowing for others (people stop within a step or two)."""

ARRIVE_GAIN = 1.2
"""Near a target the desired speed is this many times the remaining distance (1/s)."""

TURN_SLOWEST = 0.3
"""Share of the wished speed kept while the wished heading is 90 degrees or more away."""

HOLD_DISTANCE = 0.4
"""Closer than this to its target (m), a walker keeps its heading (the pelvis sway would swing it)."""

HEADING_TOLERANCE = np.radians(8.0)
"""A standing walker asked to face more than this away from its heading turns on the spot."""

AVOID_RADIUS = 1.0
"""Clearance (m, pelvis to pelvis) walkers keep from each other."""

AVOID_AHEAD = 0.5
"""Share of the way from a walker's pelvis to the point of its walking line level with its foremost
foothold (:func:`walker_points`) at which the avoidance places it (:func:`avoidance_points`): halfway
to where the planned feet take the body. A slowing walker's pelvis lags its landing heel by about
0.22 m whatever the step (the walk lands on a nearly straight knee), so one told to stop still carries
its hips that far toward whoever it stops for. Two walkers sent through each other (11 lateral
offsets, -0.25 to 0.25 m) came 0.16-0.6 m apart placed at the pelvis (8 under 0.5), 0.41-0.70 at this
share (2 under 0.5); shares of 0.3-0.6 all gain there, but the crowd scenarios are chaotic in it (in
the corridor 2, 1, 0 and 3 of three seeds leave a walker late at 0.4, 0.45, 0.5 and 0.55)."""

_OWN_HOLD_T = np.minimum(TABLES.phase_ends[:, LOADING],
                         TABLES.phase_starts[:, SWING] - TABLES.leg_offsets[:, 1]) - 0.004
HOLD_T = np.where(TABLES.planner == WALK_PLANNER, _OWN_HOLD_T, _OWN_HOLD_T[WALK_GAIT])
"""Leg phase time ``(G,)``, per gait, of the closing step's foot at which a stopping walker's clock
halts: late in loading response, just before the other foot would lift (both feet down, side by side;
the fast walk's lifts earlier). A run holds at the walk's (it walks before it stands)."""

BLEND_CYCLES = 0.15
"""Share of a gait cycle over which the body's yaw follows a turn of the walker frame, from the
landing that turned it to just past the trailing foot's toe off. (Waiting for that toe off, as
before, cost 0.1 cycle of turn latency; the planning foresees the turning hips, so the trailing
leg does not stretch: the ankles still reach their IK targets.)"""

def wrap_angle(a: Array) -> Array:
    """Angles ``(...)`` wrapped into [-pi, pi)."""
    return np.mod(np.asarray(a, dtype=float) + np.pi, 2.0 * np.pi) - np.pi


def heading_to(pos_xz: Array, target_xz: Array) -> Array:
    """Heading ``(N,)`` from world points ``(N, 2)`` toward targets ``(N, 2)``."""
    d = target_xz - pos_xz
    return np.arctan2(-d[:, 1], d[:, 0])


def segment_distance(point: Array, start: Array, end: Array) -> Array:
    """Distance ``(N,)`` from world points ``(N, 2)`` to the segments ``start`` -> ``end`` ``(N, 2)`` each.

    A waypoint counts as reached by the walker's coming step when it lies near the
    stretch from the pelvis to the foothold the step lands on, even once that foothold
    is past it (heading toward a waypoint behind the landing foot would turn the walker
    round it).
    """
    d = end - start
    along = np.clip(np.einsum("ij,ij->i", point - start, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-12),
                    0.0, 1.0)
    return np.hypot(*(start + along[:, None] * d - point).T)


def desired_motion(pos_xz: Array, aim_xz: Array, heading: Array, wish_heading: Array, wish_speed: Array,
                   target_xz: Array, has_target: Array, arrive_radius: Array) -> tuple[Array, Array]:
    """Desired heading and speed ``(N,)`` each from the walkers' wishes.

    Args:
        pos_xz: ``(N, 2)`` walker positions (pelvis), world.
        aim_xz: ``(N, 2)`` where the next step starts (world): headings toward a target are taken
            from there, since a turn decided now bends the path from the foremost foot on.
        heading: ``(N,)`` current walker-frame headings.
        wish_heading, wish_speed: ``(N,)`` asked heading (rad) and speed (m/s).
        target_xz: ``(N, 2)`` target points (read where ``has_target``).
        has_target: ``(N,)`` bool: walk to ``target_xz`` and stop there instead of a heading.
        arrive_radius: ``(N,)`` distance to the target at which the walker stops, m.
    """
    h, v = np.empty(heading.shape[0]), np.empty(heading.shape[0])
    _desired_rows(as_rows(pos_xz), as_rows(aim_xz), as_rows(heading), as_rows(wish_heading),
                  as_rows(wish_speed), as_rows(target_xz), np.ascontiguousarray(has_target, dtype=np.bool_),
                  as_rows(arrive_radius), h, v)
    return h, v


@jit
def _desired_rows(pos: Array, aim: Array, heading: Array, wish_heading: Array, wish_speed: Array,
                  target: Array, has_target: Array, arrive_radius: Array, out_h: Array, out_v: Array) -> None:
    for i in range(heading.size):
        h, v = wish_heading[i], wish_speed[i]
        if has_target[i]:
            dist = math.hypot(target[i, 0] - pos[i, 0], target[i, 1] - pos[i, 1])
            dx, dz = target[i, 0] - aim[i, 0], target[i, 1] - aim[i, 1]
            h = heading[i] if min(dist, math.hypot(dx, dz)) < HOLD_DISTANCE else math.atan2(-dz, dx)
            v = min(v, ARRIVE_GAIN * max(dist - arrive_radius[i], 0.0))
        # Slow down to turn: a sharp turn is walked in short steps, so the walker does not circle its goal.
        facing = math.cos(min(abs(wrap_value(h - heading[i])), math.pi / 2))
        out_h[i], out_v[i] = h, v * max(facing, TURN_SLOWEST)


def reanchor(a: dict[str, Array], rows: Array, turn: Array, pivot_x: Array,
             columns: Mapping[str, Sequence[str]]) -> None:
    """Turn the walker frames of pool ``rows`` by ``turn`` about ``(pivot_x, 0, 0)`` (in place).

    The new frame's origin is the pivot (a point of the walking line, world)
    and its heading ``heading + turn``; every stored walker-frame point, x,
    yaw and rotation is transformed so that world positions stay exactly as
    they were, and the body-yaw offset (a walker-frame yaw) takes the turn up
    (the caller blends it out).

    Args:
        a: the pool arrays (full capacity).
        rows: ``(N,)`` walker rows.
        turn: ``(N,)`` frame turn, radians.
        pivot_x: ``(N,)`` walker-frame x of the pivot on the walking line (z = 0).
        columns: :mod:`gait_systems.kernels.spaces` space -> the columns declared in it
            (:data:`gait_systems.pool.TURNED_COLUMNS`).
    """
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    turn, pivot_x = np.ascontiguousarray(turn, dtype=float), np.ascontiguousarray(pivot_x, dtype=float)
    h = a["heading"][rows]
    a["origin_ws"][rows, 0] += np.cos(h) * pivot_x
    a["origin_ws"][rows, 2] -= np.sin(h) * pivot_x
    a["heading"][rows] = wrap_angle(h + turn)
    c, s = np.cos(turn), np.sin(turn)
    for name in columns[WF_X]:  # points at their foothold's z
        nominal = a[name][rows] - pivot_x[:, None]
        a[name][rows] = c[:, None] * nominal - s[:, None] * a["foothold_wf"][rows, :, 2]
    for name in columns[WF_POINT]:  # (one compiled pass a column: numpy took 0.5 ms a frame in a crowd)
        _turn_points(_in_place(a[name], (3,)), rows, c, s, pivot_x)
    for name in columns[WF_YAW]:
        a[name][rows] -= turn.reshape(-1, *([1] * (a[name].ndim - 1)))
    for name in columns[WF_ROTATION]:
        _unturn_rotations(_in_place(a[name], (3, 3)), rows, c, s)


def _in_place(column: Array, trailing: tuple[int, ...]) -> Array:
    """Pool ``column`` as rows of items of shape ``trailing`` ``(W, K, *trailing)``, a view (the kernels
    write the pool through it)."""
    if not column.flags.c_contiguous:
        raise ValueError(f"reanchor: a pool column of shape {column.shape} is not contiguous")
    return column.reshape(column.shape[0], -1, *trailing)


@jit
def _turn_points(pts: Array, rows: Array, cos: Array, sin: Array, pivot_x: Array) -> None:
    """Points ``pts[rows]`` ``(., K, 3)`` moved to the frame turned by the angles of cosines ``cos`` and
    sines ``sin`` about ``(pivot_x, 0, 0)``."""
    for r in range(rows.size):
        w, c, s = rows[r], cos[r], -sin[r]
        for k in range(pts.shape[1]):
            pts[w, k, 0], pts[w, k, 2] = yawed(pts[w, k, 0] - pivot_x[r], pts[w, k, 2], c, s)


@jit
def _unturn_rotations(rot: Array, rows: Array, cos: Array, sin: Array) -> None:
    """Rotations ``rot[rows]`` ``(., J, 3, 3)`` left-multiplied by ``Ry(-turn)`` of the turns' cosines
    ``cos`` and sines ``sin`` (the frame's turn undone)."""
    for r in range(rows.size):
        w, c, s = rows[r], cos[r], -sin[r]
        for j in range(rot.shape[1]):
            for k in range(3):
                rot[w, j, 0, k], rot[w, j, 2, k] = yawed(rot[w, j, 0, k], rot[w, j, 2, k], c, s)


def tempo_for_speed(wish: Array, own_speed: Array, cycle_ref: Array, tempo: Array) -> Array:
    """Cycle-duration factor ``(N,)`` for cruising at the wished ``wish`` (m/s), not at ``own_speed``.

    Cadence scales as ``(wish / own_speed) ** CADENCE_EXPONENT`` (wishes under
    :data:`CADENCE_FLOOR` count as the floor), so at its own speed a walker keeps
    its parameters' cycle exactly; where the steps would grow past :data:`MAX_STEP_SCALE`
    the cadence takes the rest. The wish is the asked cruising speed: slowing for a
    turn, an arrival or a neighbour shortens the steps instead (:func:`step_scale`), as
    does stopping, which keeps the present ``tempo`` ``(N,)`` (the closing step comes at
    the walking rhythm). ``cycle_ref`` ``(N,)``: the parameters' cycle duration (reference
    leg), kept within :data:`CYCLE_RANGE` after the factor.
    """
    shape, (wish, own_speed, cycle_ref, tempo) = flat_rows(wish, own_speed, cycle_ref, tempo)
    out = np.empty(wish.size)
    _tempo_rows(wish, own_speed, cycle_ref, tempo, out)
    return out.reshape(shape)


@jit_inline
def _tempo_at(wish: float, own_speed: float, cycle_ref: float, tempo: float) -> float:
    """:func:`tempo_for_speed` of one walker."""
    if wish < STOP_SPEED:
        return tempo
    ratio = max(wish, CADENCE_FLOOR) / max(own_speed, 1e-6)
    factor = min(ratio ** -CADENCE_EXPONENT, MAX_STEP_SCALE / ratio)  # steps past their longest
    return min(max(cycle_ref * factor, CYCLE_RANGE[0]), CYCLE_RANGE[1]) / cycle_ref


@jit
def _tempo_rows(wish: Array, own_speed: Array, cycle_ref: Array, tempo: Array, out: Array) -> None:
    for i in range(wish.size):
        out[i] = _tempo_at(wish[i], own_speed[i], cycle_ref[i], tempo[i])


def step_scale(speed: Array, nominal_speed: Array, turn: Array) -> Array:
    """Step length ``(N,)`` as a share of the parameters' step for walking at ``speed`` (m/s).

    ``nominal_speed``: the parameters' step at the walker's present cadence (m/s), so the
    step makes up whatever the cadence (still moving toward its tempo) does not. 0 (a
    closing step, feet side by side) below :data:`STOP_SPEED`; shorter by up to
    :data:`TURN_SHORTEN` for steps turning by up to :data:`MAX_TURN`.
    """
    shape, (speed, nominal_speed, turn) = flat_rows(speed, nominal_speed, turn)
    out = np.empty(speed.size)
    _share_rows(speed, nominal_speed, turn, out)
    return out.reshape(shape)


@jit_inline
def _share_at(speed: float, nominal_speed: float, turn: float) -> float:
    """:func:`step_scale` of one walker."""
    if speed < STOP_SPEED:
        return 0.0
    share = min(max(speed / max(nominal_speed, 1e-6), 0.0), MAX_STEP_SCALE)
    return share * (1.0 - TURN_SHORTEN * min(abs(turn) / MAX_TURN, 1.0))


@jit
def _share_rows(speed: Array, nominal_speed: Array, turn: Array, out: Array) -> None:
    for i in range(speed.size):
        out[i] = _share_at(speed[i], nominal_speed[i], turn[i])


PACE_COLUMNS = ("heading", "steer_turn", "steer_speed", "steer_tempo", "steer_scale", "steer_heading",
                "steer_accel")
"""The pool columns :func:`pace` reads and writes."""


def pace(h: Array, v: Array, free_v: Array, blocked: Array, steered: Array, wish_v: Array, own: Array,
         cycle_ref: Array, nominal: Array, step_dt: Array, a: dict[str, Array]) -> Array:
    """The steering's speed, tempo, step share and heading for the live rows, in one compiled pass,
    written to the pool columns :data:`PACE_COLUMNS` in ``a`` (their live rows); returns each walker's
    heading error ``(N,)`` (0 where not ``steered``).

    The speed rises toward the asked ``v`` at the row's ``steer_accel`` (:data:`ACCEL`, or
    :data:`WALK_OUT_ACCEL` walking out of a pivot step until it reaches ``v``), falls at :data:`ACCEL`, or
    :data:`BRAKE` where ``v`` is under the free ``free_v`` (slowing for others), and a walker ``blocked``
    by a wall slows to ``v`` at once;
    the tempo follows the wished cruising speed ``wish_v`` (:func:`tempo_for_speed`, ``own``: the
    parameters' speed, ``cycle_ref`` their cycle) and the ``steered`` walkers' step share the speed
    (:func:`step_scale` at the present cadence's ``nominal`` speed and the last turn ``steer_turn``)
    and their ``steer_heading`` the asked ``h``; the others keep a share of 1 and their frame's
    heading. All ``(N,)``; ``step_dt`` each row's sub-step, s."""
    err = np.empty(h.shape[0])
    _pace_rows(as_rows(h), as_rows(v), as_rows(free_v), np.ascontiguousarray(blocked),
               np.ascontiguousarray(steered), as_rows(wish_v), as_rows(own), as_rows(cycle_ref),
               as_rows(nominal), as_rows(step_dt), *(a[k] for k in PACE_COLUMNS), err)
    return err


@jit
def _pace_rows(h: Array, v: Array, free_v: Array, blocked: Array, steered: Array, wish_v: Array, own: Array,
               cycle_ref: Array, nominal: Array, step_dt: Array, heading: Array, turn: Array, speed: Array,
               tempo: Array, scale: Array, steer_heading: Array, accel: Array, err: Array) -> None:
    for i in range(v.size):
        brake = (BRAKE if v[i] < free_v[i] else ACCEL) * step_dt[i]
        speed[i] += min(max(v[i] - speed[i], -brake), accel[i] * step_dt[i])
        if speed[i] >= v[i]:
            accel[i] = ACCEL  # (a walk-out's ends at the asked speed)
        if blocked[i]:
            speed[i] = min(speed[i], v[i])  # a wall stops at once
        tempo[i] = _tempo_at(wish_v[i], own[i], cycle_ref[i], tempo[i])
        scale[i] = _share_at(speed[i], nominal[i], turn[i]) if steered[i] else 1.0
        steer_heading[i] = h[i] if steered[i] else heading[i]
        err[i] = wrap_value(h[i] - heading[i]) if steered[i] else 0.0


AHEAD_COLUMNS = ("ahead_ready", "ahead_wish", "ahead_heading", "ahead_blocked", "ahead_stop", "ahead_age")
"""The pool columns of the check for walls and ledges ahead (:mod:`gait_systems.kernels.obstacles`)."""


def ahead_due(wish: Array, landed: Array, step_dt: Array, a: dict[str, Array]) -> Array:
    """Rows ``(M,)`` whose ground ahead is to be checked now: not checked yet, a foot ``landed``, the
    wished heading ``wish`` ``(N,)`` moved by :data:`obstacles.RECHECK` since the check, or a walker
    stopped (blocked) at an edge checked :data:`obstacles.RECHECK_S` ago; each row's ``ahead_age``
    (seconds since its check, in the columns :data:`AHEAD_COLUMNS` of ``a``) grows by ``step_dt``
    and restarts at those rows."""
    due = np.empty(wish.shape[0], dtype=np.bool_)
    _ahead_due_rows(as_rows(wish), np.ascontiguousarray(landed), as_rows(step_dt), a["ahead_ready"],
                    a["ahead_wish"], a["ahead_blocked"], a["ahead_age"], due)
    return np.nonzero(due)[0]


@jit
def _ahead_due_rows(wish: Array, landed: Array, step_dt: Array, ready: Array, checked: Array, blocked: Array,
                    age: Array, due: Array) -> None:
    for i in range(wish.size):
        age[i] += step_dt[i]
        moved = abs(wrap_value(wish[i] - checked[i])) > obstacles.RECHECK
        due[i] = not ready[i] or landed[i] or moved or (blocked[i] and age[i] > obstacles.RECHECK_S)
        if due[i]:
            age[i] = 0.0


def ahead_bend(aim: Array, h: Array, v: Array, steered: Array, a: dict[str, Array]) -> tuple[Array, Array]:
    """The desired heading and speed ``h``, ``v`` ``(N,)`` after the check ahead (the columns
    :data:`AHEAD_COLUMNS` of ``a``): bent along a wall met at a slant (a walker standing, or not
    steered, turns freely instead), and for a walker blocked at an edge capped at its stop point
    (a target) and 0 once its foremost foothold ``aim`` ``(N, 2)`` is there (no tiny steps)."""
    out_h, out_v = np.empty(h.shape[0]), np.empty(h.shape[0])
    _ahead_bend_rows(as_rows(aim), as_rows(h), as_rows(v), np.ascontiguousarray(steered), a["ahead_heading"],
                     a["ahead_wish"], a["ahead_blocked"], a["ahead_stop"], out_h, out_v)
    return out_h, out_v


@jit
def _ahead_bend_rows(aim: Array, h: Array, v: Array, steered: Array, heading: Array, checked: Array,
                     blocked: Array, stop: Array, out_h: Array, out_v: Array) -> None:
    for i in range(h.size):
        bend = wrap_value(heading[i] - checked[i])
        if blocked[i] or not steered[i] or v[i] < STOP_SPEED:
            bend = 0.0  # standing: turn freely
        there = math.hypot(stop[i, 0] - aim[i, 0], stop[i, 1] - aim[i, 1]) < 2.0 * MIN_STEP
        out_h[i] = h[i] + bend
        out_v[i] = (0.0 if there else v[i]) if blocked[i] else v[i] * math.cos(bend)


def walker_points(origin: Array, heading: Array, pelvis_wf: Array, foothold_wf: Array) -> tuple[Array, Array]:
    """World ``(x, z)`` ``(N, 2)`` each of the walkers' pelvis and of the point of their walking line
    level with the foremost foothold (where the next step starts), from the frames' ``origin``
    ``(N, 3)`` and ``heading`` ``(N,)``, ``pelvis_wf`` ``(N, 3)`` and ``foothold_wf`` ``(N, 2, 3)``."""
    pos, aim = np.empty((heading.shape[0], 2)), np.empty((heading.shape[0], 2))
    _points_rows(as_rows(origin), as_rows(heading), as_rows(pelvis_wf), as_rows(foothold_wf), pos, aim)
    return pos, aim


@jit
def _points_rows(origin: Array, heading: Array, pelvis: Array, foothold: Array, pos: Array,
                 aim: Array) -> None:
    for w in range(heading.size):
        c, s = math.cos(heading[w]), math.sin(heading[w])
        x, z = pelvis[w, 0], pelvis[w, 2]
        pos[w, 0], pos[w, 1] = origin[w, 0] + c * x + s * z, origin[w, 2] - s * x + c * z
        x = max(foothold[w, 0, 0], foothold[w, 1, 0])
        aim[w, 0], aim[w, 1] = origin[w, 0] + c * x, origin[w, 2] - s * x


def avoidance_points(pos_xz: Array, aim_xz: Array) -> Array:
    """Where the avoidance places each walker ``(N, 2)``: :data:`AVOID_AHEAD` of the way from its pelvis
    ``pos_xz`` toward ``aim_xz`` (``(N, 2)`` each, world, as :func:`walker_points` gives them)."""
    return pos_xz + AVOID_AHEAD * (aim_xz - pos_xz)


def body_yaw_ahead(a: dict[str, Array], rows: Array, tau: Array) -> Array:
    """Body-yaw offset ``(N, S)`` walkers ``rows`` will still have at cycle times ``tau`` ``(N, S)``.

    The offset left by a frame turn shrinks linearly to 0 at its blend rate
    (over :data:`BLEND_CYCLES` from the turn); the planning adds it to the pelvic
    rotation so the hips it predicts are where the turning body will carry them.
    """
    offset = a["steer_yaw_offset"][rows]
    rate = a["steer_yaw_rate"][rows]
    ahead_s = np.maximum(tau - a["tau"][rows][:, None], 0.0) * a["cycle_s"][rows][:, None]
    left = np.maximum(np.abs(offset)[:, None] - rate[:, None] * ahead_s, 0.0)
    return np.sign(offset)[:, None] * left
