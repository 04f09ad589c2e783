"""Walking in a direction other than the facing (issue 23): steps planned along the travel direction.

The walker frame follows the body's facing; the pool column ``travel_yaw`` holds the walking direction
relative to it (about +Y, the headings' sign: positive is to the walker's left). The step planner
(:func:`gait_systems.kernels.planning.plan_steps`) plans along its frame's +x, so the legs of walkers
travelling another way are planned in a copy of their rows turned into the travel frame (the frame
turned by ``travel_yaw``, every walker-frame column transformed as a frame turn transforms it,
:func:`gait_systems.kernels.steering.reanchor`), with the body turned back by the travel angle
(the pelvic rotation curves shifted by it, so the planned hips are where the facing body carries them)
and the feet set out across the body (``body_yaw``); the plan is turned back and written to the pool.
Walkers travelling where they face are planned in the pool's rows as before, bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from gait_systems.kernels.frames import walker_to_world_xz
from gait_systems.kernels.spaces import TURNED
from gait_systems.kernels.steering import HEADING_TOLERANCE, reanchor, wrap_angle

Array = np.ndarray
Ground = Callable[[Array, Array], Array]
Heights = Callable[[Array, Array], Array]
Plan = Callable[[dict[str, Array], Array, Array, Array | None, Ground], None]
"""A planner run on a pool view: ``plan(s, walkers, legs, body_yaw, ground)`` (``body_yaw`` None: along
the frame)."""

ROTATION_CURVE = 0
"""Index of the pelvic rotation among the periodic curves (:data:`gait_systems.pool.PERIODIC_CURVES`)."""

SIDE_STEP_GAP = 0.08
"""Least distance (m) between the centre lines of the two feet (heel to toe tip) as the trailing foot of a
side step closes in on the leading one (:func:`side_step_width`): the issue's 5 cm and 3 cm for the toes
turned out and the swing's path."""


TURNED_GAP = 0.06
"""What a step on the foot turned round (:mod:`gait_systems.kernels.foot_turn`: a backward slant) adds to
:data:`SIDE_STEP_GAP`: its swing leads with the ball, the heel trailing, and passed the stance foot's toes
4.2 cm off on the stairs with the real foot's gap, 4.3 cm at 0.63 m/s with 3 cm more (6.5 now)."""


SIDE_CROUCH = 0.04
"""How much lower (m, for a walker of the reference size) the pelvis goes through a step straight
sideways, a share of it for a slanting one: the legs spread across the body reach the wider footholds
with a softer knee, and the heels need not rise fast at push-off."""


def side_step_width(width: Array, step: Array, body_yaw: Array, gap: Array | float = SIDE_STEP_GAP) -> Array:
    """Step width ``(N,)`` for steps of length ``step`` planned along a travel direction at ``body_yaw``
    from the facing (rad): the parameters' ``width`` walking forward or backward, growing with the
    sideways share of the step so that the trailing foot of a side step stops ``gap`` (m) short of the
    leading one (the feet never cross)."""
    return np.maximum(width, np.abs(np.sin(body_yaw)) * (step + gap))


SIDE_STEP_MOST = 0.37
"""Longest advance of a step's sideways share (m per metre of thigh + shin): a side step's lead foot lands
twice the advance and :data:`SIDE_STEP_GAP` beyond the other foot. From standing, the first lead step at
0.8 m/s sideways spanned 0.87 m (0.66 m after it) and, the pelvis dropping 8 cm into it, the trailing
foot turned 11-12.8 deg a frame as it lifted."""


def side_step_length(step: Array, body_yaw: Array, leg: Array) -> Array:
    """Step lengths ``(N,)`` of steps of length ``step`` along a travel direction at ``body_yaw`` (rad) from
    the facing, for legs of thigh + shin ``leg`` ``(N,)``: their sideways share at most
    :data:`SIDE_STEP_MOST` of the leg."""
    return np.minimum(step, SIDE_STEP_MOST * leg / np.maximum(np.abs(np.sin(body_yaw)), 1e-6))


SIDE_LIFT_SHARE = 0.76
"""Share of the walk's heel rise rate (the shape table's ``lift_rate``) of a heel-off foot stepping straight
sideways (:func:`lift_share`). Its heel rises as the hips move away across it, fastest in the last frames
of stance, where walking ahead the shin tilting forward takes up part of the ankle's turn; at the whole
rate the trailing foot turned 9.5-11.5 deg a frame at 0.8 m/s sideways."""


def lift_share(travel_yaw: Array) -> Array:
    """Rows' shares ``(N,)`` of the heel rise rate of walkers travelling ``travel_yaw`` ``(N,)`` (rad) from
    their facing: 1 ahead (exactly), :data:`SIDE_LIFT_SHARE` straight sideways, between with the sine."""
    return 1.0 - (1.0 - SIDE_LIFT_SHARE) * np.abs(np.sin(travel_yaw))


def swing_bulge(start: Array, target: Array, hip: Array) -> Array:
    """Sideways bulge ``(N,)`` (m) at mid-swing of swings from heel ``start`` to ``target`` ``(N, 3)`` each
    (walker frame): the hip ``hip`` ``(N, 3)`` at mid-swing off the line from one to the other, measured
    across it as :func:`gait_systems.kernels.legs.swing_at` bulges (toward the left of the path for
    positive). Walking ahead that is the hip's z off the foothold's; along another travel direction
    the frame's z says nothing of the path."""
    d = target[:, ::2] - start[:, ::2]
    length = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-6)
    off = hip[:, ::2] - target[:, ::2]
    return (d[:, 0] * off[:, 1] - d[:, 1] * off[:, 0]) / length


TURNING_SWING = 0.15
"""Least turn (rad) of a swinging foot's yaw, toe off to landing, for which its swing bulges as a step
along a travel direction does (:func:`swing_bulge`, toward the mid-swing hip across its path), not toward
the frame's hip line: a walker turned round from walking ahead crossed its swinging foot 1.0 cm from the
stance foot (2.2 cm now at the least, ``tests/gait/test_facing_turns.py``). Walking straight the feet
turn by none."""


def turning_swing(start_yaw: Array, target_yaw: Array) -> Array:
    """Whether swings from foot yaw ``start_yaw`` to ``target_yaw`` ``(N,)`` (rad) turn the foot by
    :data:`TURNING_SWING` or more."""
    return np.abs(wrap_angle(target_yaw - start_yaw)) >= TURNING_SWING


TURN_CLEAR = 0.08
"""Least distance (m) across the path of a swing along a travel direction or turning its foot
(:data:`TURNING_SWING`) from the stance foot's centre line (heel to toe tip) to the swinging heel's
mid-swing place (:func:`clear_of_stance`)."""


def clear_of_stance(bulge: Array, start: Array, target: Array, heel: Array, yaw: Array, length: Array,
                    start_yaw: Array, target_yaw: Array) -> Array:
    """The bulges ``bulge`` ``(N,)`` (m, :func:`swing_bulge`) of swings from heel ``start`` to ``target``
    ``(N, 3)`` each, the swinging foot turning from ``start_yaw`` to ``target_yaw`` ``(N,)``, moved at
    least :data:`TURN_CLEAR` away from the stance foot (its heel
    ``heel`` ``(N, 3)`` and yaw ``yaw`` ``(N,)``, walker frame, heel to toe tip ``length`` ``(N,)``, the
    swinging foot's too) where its centre line lies beside the middle of the path (its points between a
    tenth and nine tenths along it), and further by as much as the swinging foot's tip, at its mid-swing
    yaw, lies off its heel toward the stance foot: a walking turn's swing toward its mid-swing hip passed
    3.3 cm from the stance foot; bulged 8 cm at the heel, its tip, turned 6 degrees from the path toward
    the stance foot, passed the stance heel 3.8 cm off. The planning asks it of turning swings and of every
    swing along a travel direction: those not turning their foot (``turning_swing``) had kept their bulge
    toward the mid-swing hip, and where a changing travel or a stairs' edge shift had set the feet close, a
    swing passed the stance foot 0.6 cm off (circling on the stairs; 8.4 cm now)."""
    d = target[:, ::2] - start[:, ::2]
    size = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-6)
    run = length[:, None] * np.stack([np.cos(yaw), -np.sin(yaw)], 1)
    rel = [heel[:, ::2] + k * run - start[:, ::2] for k in (0.0, 0.25, 0.5, 0.75, 1.0)]
    side = np.stack([(d[:, 0] * r[:, 1] - d[:, 1] * r[:, 0]) / size for r in rel], 1)
    along = np.stack([(d[:, 0] * r[:, 0] + d[:, 1] * r[:, 1]) / size**2 for r in rel], 1)
    near = (along > 0.1) & (along < 0.9)
    # the swinging tip off its heel across the path at mid-swing (signed as ``side`` and the bulge)
    mid_yaw = start_yaw + 0.5 * wrap_angle(target_yaw - start_yaw)
    tip = length * np.sin(np.arctan2(-d[:, 1], d[:, 0]) - mid_yaw)
    left = side[:, 2] >= 0.0  # the stance foot's middle to the path's left: pass it on the right
    right_most = np.min(np.where(near, side, np.inf), axis=1) - TURN_CLEAR - np.maximum(tip, 0.0)
    left_most = np.max(np.where(near, side, -np.inf), axis=1) + TURN_CLEAR + np.maximum(-tip, 0.0)
    clear = np.where(left, np.minimum(bulge, right_most), np.maximum(bulge, left_most))
    return np.where(np.any(near, axis=1), clear, bulge)


ARM_CURVES = ((3, 4), (5, 6))
"""Indices of the left and right shoulder swings and elbow swings among the periodic curves
(:data:`gait_systems.pool.PERIODIC_CURVES`)."""

SWING_BACK_RATE = 1.0
"""Fastest change of :func:`swing_back_toward`'s share, per second: walking ahead to backward the arms
change over in a second (the travel direction turns round at once where the velocity passes zero)."""


def swing_back_toward(back: Array, travel: Array, dt: float) -> Array:
    """Rows' backward shares ``(N,)`` of the pelvis's and arms' swings (:func:`facing_swings`), one
    sub-step of ``dt`` on toward that of walking ``travel`` ``(N,)`` (rad) from the facing: the
    backward share of its direction, ``-cos`` (0 from ahead to sideways, exactly; 1 backward), at most
    :data:`SWING_BACK_RATE` a second. Side steps keep the forward walk's swings (issue 23), their legs
    leading neither way."""
    want = np.maximum(-np.cos(travel), 0.0)
    return back + np.clip(want - back, -SWING_BACK_RATE * dt, SWING_BACK_RATE * dt)


def facing_swings(values: Array, back: Array) -> None:
    """The periodic curves' values ``values`` ``(N, 7)`` of walkers whose swings' backward share is
    ``back`` ``(N,)`` (:func:`swing_back_toward`), turned to their travel in place: the pelvic rotation
    times ``1 - 2 back`` and each arm's swings ``back`` of the way to the other arm's (half a cycle on).
    Backward walking is the forward walk reversed in time (Grasso, Bianchi & Lacquaniti 1998): the hip
    of the leading foot ahead and each arm against its own leg, as ahead, though the legs' phases run
    as ahead's. Rows with ``back`` 0 are left as they are."""
    rows = np.nonzero(back != 0.0)[0]
    if rows.size == 0:
        return
    b = back[rows, None]
    v = values[rows]
    v[:, ROTATION_CURVE] *= 1.0 - 2.0 * b[:, 0]
    for left, right in ARM_CURVES:
        own = v[:, [left, right]]
        v[:, [left, right]] = (1.0 - b) * own + b * own[:, ::-1]
    values[rows] = v


LINE_DRIFT = 0.5
"""Distance (m, reference size) of the stance foot from the frame's walking line past which a step is
planned beside it (:func:`plan_along_travel`): walking ahead the feet keep within a step width of it."""


def plan_along_travel(s: Mapping[str, Array], walkers: Array, legs: Array, plan: Plan,
                      ground_wf: Callable[[Array], Ground], heights: Heights,
                      turned: Mapping[str, tuple[str, ...]], written: tuple[str, ...]) -> None:
    """Run ``plan`` for legs ``legs`` of walker rows ``walkers`` of the pool view ``s``, each along its
    travel direction (see the module docstring).

    Args:
        s: the planning stage's view of the pool (live rows).
        walkers, legs: ``(N,)`` rows and legs to plan.
        plan: the planner (``body_yaw``: ``(N,)`` the facing in the planner's frame, or None: along it).
        ground_wf: rows -> terrain heights at walker-frame ``(x, z)`` of those rows (the pool's frames).
        heights: the terrain's heights at world ``(x, z)``.
        turned: space -> the columns a frame turn transforms (:data:`gait_systems.pool.TURNED_COLUMNS`).
        written: the columns the planner writes (``keys`` per walker, those of a space the frame turn
            transforms for the planned leg only, the others whole rows).
    """
    travel = s["travel_yaw"][walkers]
    # a walker whose feet side-stepped off its frame's walking line (z = 0) plans beside its stance foot
    # (turned by 0), not back onto the line: after a side step a turn on the spot put the next foot 1.4 m
    # from the other and the pelvis 1.6 m down to reach both
    drift = np.abs(s["foothold_wf"][walkers, 1 - legs, 2]) > LINE_DRIFT * s["len_scale"][walkers]
    back = s["swing_back"][walkers]
    ahead = (travel == 0.0) & ~drift & (back == 0.0)
    if np.any(ahead):
        w, leg = walkers[ahead], legs[ahead]
        plan(s, w, leg, None, ground_wf(w))
    if np.all(ahead):
        return
    w, leg, turn, fore = walkers[~ahead], legs[~ahead], travel[~ahead], 1.0 - 2.0 * back[~ahead]
    rows = np.arange(w.size)
    sub = {name: arr[w] for name, arr in s.items()}
    spaces = {space: tuple(c for c in turned[space] if c in sub) for space in TURNED}
    reanchor(sub, rows, turn, np.zeros(w.size), spaces)
    for name in ("curves", "curves_target"):  # the body faces -turn in the travel frame, its pelvis turning
        # as facing_swings turns it
        rotation = sub[name][:, ROTATION_CURVE, :, 1]
        rotation[:] = fore[:, None] * rotation - turn[:, None]
    origin, heading = sub["origin_ws"], sub["heading"]

    def ground(x: Array, z: Array) -> Array:
        return heights(*walker_to_world_xz(origin, heading, x, z))

    plan(sub, rows, leg, -turn, ground)
    reanchor(sub, rows, -turn, np.zeros(w.size), spaces)
    moved = {name for names in spaces.values() for name in names}
    for name in written:
        # per walker, and columns the frame turn leaves alone (the other leg's heel-off shape level): the
        # rows as planned; turned per-leg columns: the planned leg's only (the other's came back rounded)
        if name == "keys" or name not in moved:
            s[name][w] = sub[name]
        else:
            s[name][w, leg] = sub[name][rows, leg]


STANDING_TURN = np.radians(90.0)
"""Largest turn of the frame (and feet) per step of a walker turning on the spot to a facing (issue 23: at
most two steps per 90 degrees, each foot turned once; walking, and without a facing, it is
:data:`gait_systems.kernels.steering.MAX_TURN`)."""

SPOT_TURN_RATE = STANDING_TURN / 1.05
"""Fastest a walker turning on the spot turns its frame, radians per second of its gait cycle
(:func:`standing_turn`): a quarter turn a step at cycles of 1.05 s or longer (normal's 1.10 s turned a
swinging thigh 8.7 deg a frame turned round); brisk's 0.94 s cycle, turned round from walking, turned it
10.2 deg a frame at a quarter turn a step, 9.2 at 81 degrees."""


def standing_turn(cycle_s: Array) -> Array:
    """Largest turn ``(N,)`` of the frame a step of walkers turning on the spot, their gait cycles
    ``cycle_s`` ``(N,)`` (s) long: :data:`STANDING_TURN`, less for quick cycles (:data:`SPOT_TURN_RATE`),
    which stay within the issue's two steps per 90 degrees (brisk's: three steps for a half turn)."""
    return np.minimum(STANDING_TURN, SPOT_TURN_RATE * cycle_s)


SPIN_GAP = 0.06
"""How far (m, for a walker of the reference size) beyond the stance foot's toe tip the first foot of a
spin turn lands (the foot away from the turn lifting first, the right foot of a turn to the left: it steps
across in front of the other's toes, turned, and the other turns about its own place after it; Hase &
Stein 1999's spin turn). A quarter turn so came 7.9 cm apart at the least (centre line to centre line; the
frame turned about the heels, 1.0 cm)."""

STEP_BACK = 0.1
"""How far (m, reference size) behind the heels a walker turning on the spot turns its frame about when
the foot on the side of the turn lifts first (a step turn: that foot opens the turn, stepping out and a
little back, the other closes in beside it). About the heels the swing came 4.6 cm from the stance foot,
10 cm behind them 7.2 cm."""

SPOT_BLEND_CYCLES = 1.0
"""Share of a gait cycle over which the body follows a turn on the spot (up to :data:`STANDING_TURN` at
once), about the two steps of a quarter turn: the pelvis stays between the feet, a stance foot at most 61
degrees from the pelvis's heading in normal's quarter and half turns (85 with the body following over half
a cycle, 74-85 with the old 65 + 25 degree steps). Walking it is
:data:`gait_systems.kernels.steering.BLEND_CYCLES`, whose 0.15 spun the hips 9 degrees a frame here."""


def opens_turn(err: Array, t: Array) -> Array:
    """Whether the foot to lift next (the later in its stance, legs at phase times ``t`` ``(N, 2)``) of
    walkers turning by ``err`` ``(N,)`` (rad, positive to the left) is on the side of the turn ``(N,)``:
    it opens the turn; the other way it steps across in front of the planted foot."""
    return (np.argmax(t, axis=1) == 0) == (err > 0.0)


CROSS_AHEAD = 0.5
"""Share of a foot's length (heel to ball) ahead of the foremost heel about which a walker walking a
WalkIntent's heading or a path turns its frame at a landing when its next foot steps across in front of
the planted one (:func:`walk_pivot`; about the heel, a path's 90-degree corner brought the planted toes
3.2 cm from the landing foot, 6.7 cm now). Over 36 walking turns (45, 60 and 90 degrees either way at
1.0 and 1.33 m/s, asked at three moments of the stride: ``python -m benchmarks.facing_pivot --turns 90
-90 60 -60 45 -45 --asks 180 200 220``) 3 swings passed within 5 cm of the stance foot, 3.4 cm at the
least (9 about the heel, 2.4 cm; 3 at a whole length, 2.8 cm). Those 3 pass it in mid-swing, and come
closer the further ahead the turn's point: a quarter turn left at 1.0 m/s, 5.0 cm about the heel, 4.1 at
half, 3.6 at a whole length."""


def walk_pivot(err: Array, t: Array, foot_len: Array) -> Array:
    """Walker-frame x ``(N,)`` (m, from the foremost heel) about which walking walkers turning by ``err``
    ``(N,)`` at a landing turn their frames: the heel where the next foot opens the turn
    (:func:`opens_turn`), :data:`CROSS_AHEAD` of the foot's length ``foot_len`` ``(N,)`` ahead where it
    steps across: about the heel the planted foot's toes, turned across the new walking line, came
    2.6 cm from the landing foot (1.33 m/s, turning 90 degrees right; 6.0 cm now)."""
    return np.where(opens_turn(err, t), 0.0, CROSS_AHEAD * foot_len)


def spot_pivot(err: Array, t: Array, foot_len: Array, scale: Array) -> Array:
    """Walker-frame x ``(N,)`` (m, from the foremost heel) of the point about which walkers turning on the
    spot by ``err`` ``(N,)`` (rad, positive to the left), their legs at phase times ``t`` ``(N, 2)``, turn
    their frames: a foot's length ``foot_len`` ``(N,)`` (heel to toe tip) and :data:`SPIN_GAP` ahead where
    the foot to lift next (the later in its stance) is the one away from the turn, :data:`STEP_BACK` behind
    where it is on the side of the turn (``scale`` ``(N,)``: the walkers' size). Their steps are planned
    in the frame (``travel_yaw`` 0), so the turn's pivot places the feet."""
    return np.where(opens_turn(err, t), -STEP_BACK * scale, foot_len + SPIN_GAP * scale)


def feet_square(foot_yaw: Array, fpa: Array) -> Array:
    """Whether both feet ``(N, 2)`` (walker-frame yaws) point along the frame ``(N,)``, toes out by the
    progression angle ``fpa`` ``(N,)`` (rad), within :data:`gait_systems.kernels.steering.HEADING_TOLERANCE`:
    a walker turning on the spot stands only then (not with one foot still turned the old way)."""
    square = foot_yaw + np.array([-1.0, 1.0]) * fpa[:, None]
    return np.all(np.abs(wrap_angle(square)) < HEADING_TOLERANCE, axis=1)


SHARP_TURN = np.radians(90.0)
"""A walking walker wishing a heading more than this away from its own takes a pivot step
(:func:`pivoting`), not an arc of :data:`gait_systems.kernels.steering.MAX_TURN` steps: turned round from
1.33 m/s the arc overshot 1.57 m and took 5.2 s to walk out along the new heading."""


def pivoting(wish_err: Array, err: Array, spot: Array, free: Array, square: Array) -> Array:
    """Walkers ``(N,)`` taking a pivot step: of those ``free`` to (walking gaits, steered by a WalkIntent's
    heading and a speed to walk at, no facing or target, or a PathFollower's at a corner,
    :func:`path_corner`; one asked to stop and turn turns as it stops, in the steps it has left), those
    wishing a heading ``wish_err`` (rad, from their own) past :data:`SHARP_TURN`, and those already
    turning on the spot (``spot``) whose heading error ``err`` is not yet within
    :data:`gait_systems.kernels.steering.HEADING_TOLERANCE` or whose feet are not yet ``square``
    (:func:`feet_square`). Such a walker stops (its frame unturned, the step share shrinking to a closing
    step beside the planted foot), turns on the spot as to a facing (:data:`STANDING_TURN` a step about
    :func:`spot_pivot`), then walks out (a foot left turned the old way, stepping off while it turned,
    passed 3.1 cm from the other)."""
    sharp = np.abs(wish_err) > SHARP_TURN
    return free & (sharp | (spot & ((np.abs(err) >= HEADING_TOLERANCE) | ~square)))


def path_corner(to_waypoint: Array, stride: Array) -> Array:
    """Which PathFollower walkers ``(N,)`` may take a pivot step (:func:`pivoting`) at a corner of their
    path: those whose present waypoint lies ``to_waypoint`` (m; NaN: no path) a ``stride`` (m) or more
    away. A waypoint nearer than that is passed in an arc however far round it lies (a circle's waypoints
    half a metre apart came past 90 degrees from the heading as the walker's step reached them)."""
    return to_waypoint >= stride


SIDE_SPEED = 0.8
"""Fastest walk straight sideways, m/s (issue 23's): the fastest the walking bounds are tested at."""

BACK_SPEED = 1.0
"""Fastest walk straight backward, m/s (issue 23's): the fastest the walking bounds are tested at."""

SLANT = 1.25
"""How much a forward slant's cap falls below its sideways share's (:func:`speed_cap`): 0.6 m/s at 45
degrees (0.7 turned a foot 11.5 deg a frame on the stairs, 0.9 a shin 15 up the 10-degree ramp)."""


def speed_cap(travel: Array) -> Array:
    """Fastest speed ``(N,)`` (m/s; infinite straight ahead) of walking at ``travel`` ``(N,)`` (rad) from the
    facing: :data:`SIDE_SPEED` sideways and :data:`BACK_SPEED` backward, between them a straight line
    (the sideways and backward shares' times summing to 1: 0.63 m/s at 135 degrees, where 0.7 turned a
    turned foot 12.9 deg a frame landing on the stairs), and open ahead, the forward slants capped by
    their sideways share and :data:`SLANT`."""
    c, s = np.cos(travel), np.abs(np.sin(travel))
    inv = np.where(c < 0.0, -c / BACK_SPEED + s / SIDE_SPEED, s * (1.0 + SLANT * c) / SIDE_SPEED)
    return np.where(inv > 1e-9, 1.0 / np.maximum(inv, 1e-9), np.inf)


TRAVEL_TURN_RATE = 3.0
"""Fastest the walking heading of a walker facing apart from it turns, radians per second
(:func:`blend_velocity`): the pelvis keys are interpolated along the travel, so a quick turn of it moves
the hips. Slowing through a reversal the velocity passes near zero and its direction swung 0.9 rad a
frame: the hips moved 7-9 cm and a knee 13.9-24.6 degrees in a frame (``benchmarks.random_intents``)."""


def blend_velocity(speed: Array, walking: Array, h: Array, v: Array, body: Array, limit: Array,
                   turn_limit: Array) -> tuple[Array, Array]:
    """Speed and walking heading ``(N,)`` each of walkers that face apart from where they walk, one
    sub-step on: the velocity (``speed`` along ``walking``, world heading) moves by at most ``limit``
    (m/s) toward the wished ``v`` along ``h``, ``v`` capped by :func:`speed_cap` of ``h`` from the
    body's heading ``body``; the heading turns at most ``turn_limit`` (rad) toward the new velocity's,
    the speed being the velocity's share along it. A change of direction so passes through the speeds
    between (backing off from walking ahead slows down, turns, then speeds up backward), never a jump;
    come to a stop, the walking heading stays (the wish's heading at no speed is no direction)."""
    v = np.minimum(v, speed_cap(h - body))
    cur = speed[:, None] * np.stack([np.cos(walking), -np.sin(walking)], 1)
    want = v[:, None] * np.stack([np.cos(h), -np.sin(h)], 1)
    d = want - cur
    size = np.hypot(d[:, 0], d[:, 1])
    new = cur + d * np.minimum(1.0, limit / np.maximum(size, 1e-12))[:, None]
    moving = np.hypot(new[:, 0], new[:, 1]) > 1e-6
    turn = np.where(moving, wrap_angle(np.arctan2(-new[:, 1], new[:, 0]) - walking), 0.0)
    heading = wrap_angle(walking + np.clip(turn, -turn_limit, turn_limit))
    along = new[:, 0] * np.cos(heading) - new[:, 1] * np.sin(heading)
    return np.maximum(along, 0.0), heading


BACK_CADENCE = 2.0
"""Backward steps come at the cadence of walking ahead this many times as fast: people's backward strides
are shorter than their forward ones at a speed, their cadence higher (Grasso, Bianchi & Lacquaniti 1998).
At 1.0 m/s backward the adult's pelvis rode 0.749 m above a 10-degree ramp at the cadence of the wish
(0.902 walking ahead up it), 0.844 at twice it; 2.5 times turned a thigh 12 deg a frame on the stairs."""


SIDE_CADENCE = 3.5
"""Side steps come at the cadence of walking ahead this many times as fast (at least the walker's own
speed's): at 0.8 m/s sideways at the own speed's the lead step spanned 1.0 m and the pelvis rode 0.457 m
above the 10-degree ramp (0.902 walking ahead up it), 0.783 now (2.5 times: 0.66, before
:data:`SIDE_STEP_MOST` and :func:`lift_share`)."""


def cadence_speed(wish: Array, own: Array, travel: Array) -> Array:
    """The speed ``(N,)`` whose cadence a walker wishing ``wish`` m/s at ``travel`` (rad) from its facing
    steps at (:func:`gait_systems.kernels.steering.tempo_for_speed`): the wish walking ahead; sideways at
    least the walker's ``own`` speed's cadence and :data:`SIDE_CADENCE` times the wish's (side steps are
    short, the feet kept under the body, and quick), backward :data:`BACK_CADENCE` times the wish's; a wish
    past :func:`speed_cap` counts as the cap."""
    wish = np.minimum(wish, speed_cap(travel))
    side, back = np.abs(np.sin(travel)), np.maximum(-np.cos(travel), 0.0)
    quick = wish * np.maximum(SIDE_CADENCE * side, BACK_CADENCE * back)
    return np.maximum(np.maximum(wish, own * side), quick)


def travel_aim(pos: Array, origin: Array, heading: Array, foothold_wf: Array, walking: Array) -> Array:
    """Where the next step of walkers travelling apart from their facing starts ``(N, 2)`` (world
    ``(x, z)``): the point of their line of travel through the pelvis ``pos`` ``(N, 2)``, along the
    walking heading ``walking`` ``(N,)``, level with the foremost of the footholds ``foothold_wf``
    ``(N, 2, 3)`` (frames ``origin`` ``(N, 3)``, ``heading`` ``(N,)``). Walking ahead it is
    :func:`gait_systems.kernels.steering.walker_points`' aim; the frame's +x is not the way they go."""
    x, z = walker_to_world_xz(origin, heading, foothold_wf[..., 0], foothold_wf[..., 2])
    t = np.stack([np.cos(walking), -np.sin(walking)], 1)
    ahead = np.max((x - pos[:, :1]) * t[:, :1] + (z - pos[:, 1:]) * t[:, 1:], axis=1)
    return pos + np.maximum(ahead, 0.0)[:, None] * t


ACROSS_SPREAD = 0.5
"""Share of the feet's distance across the facing that counts toward the heel rise of
:func:`foot_spread` (all of it raised the side steps' heels too late and fast, none the slanting
steps' on ramps)."""


def foot_spread(foothold_wf: Array) -> Array:
    """Distance ``(N,)`` along the facing (the frame's x) between the two footholds ``(N, 2, 3)`` of each
    walker: the step a heel-off of a walker travelling apart from its facing rises for
    (:func:`gait_systems.kernels.heel_off.heel_off_base`; walking ahead, the step length). The heel
    rises about the foot's cross axis, toward the hips behind it: a side step's feet side by side
    rise only as far as the knee's course asks."""
    d = foothold_wf[:, 0] - foothold_wf[:, 1]
    return np.hypot(d[:, 0], ACROSS_SPREAD * d[:, 2])


def heel_off_step(step: Array, share: Array, travel: Array, foothold_wf: Array) -> Array:
    """The step ``(N,)`` (m) a heel-off beginning rises for
    (:func:`gait_systems.kernels.heel_off.heel_off_base`) of walkers whose parameters' step is ``step``
    and the steering's step share ``share``, travelling ``travel`` (rad) from their facing, their
    footholds ``foothold_wf`` ``(N, 2, 3)``: the step they take now walking ahead, the feet's spread
    (:func:`foot_spread`) apart from the facing, and at least the spread while the steps shrink
    (braking: the hips go on over the foot ahead, a step planned at the old speed away; rising for the
    shorter step, brisk's trailing knee straightened to 5 degrees and bent 10-13 deg a frame at toe off,
    stopping or braking into a pivot step)."""
    spread = foot_spread(foothold_wf)
    own = step * share
    return np.where(travel != 0.0, spread, np.where(share < 1.0, np.maximum(own, spread), own))
