"""Leg phases (GAIT_SPEC §8): where each foot goes, phase by phase, batched over all legs.

Feet are rigid: a foot's pose is its ankle position, its yaw (toe-out, about
+Y) and pitch (toes up, about the walker's right axis), plus the toe joint's
bend. Heel and toe points are the rig's points carried by that pose. The
stance phases pin a point to the ground (heel, whole foot, toes); the swing
follows the step's four planned curves. Every function takes walker-frame
arrays with leading axes ``(W, 2)`` (walker, left/right).
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, clip_value, jit, jit_inline, jit_threaded, row_blocks
from gait_systems.canonical import CANONICAL_INDEX
from gait_systems.kernels import curves
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.foot_turn import turn_foot_round_into
from gait_systems.kernels.frames import apply, apply_into, yaw_pitch_into, yaw_pitch_matrix
from gait_systems.kernels.gaits import AIRBORNE, FLAT, HEEL_PIVOT, TABLES, TOE_PIVOT
from gait_systems.kernels.heel_off import advance_lift, heel_lift_at, heel_off_ankle_into
from gait_systems.kernels.ik import solve_two_bone_ik, two_bone_into

Array = np.ndarray

def foot_points(ankle_wf: Array, yaw: Array, pitch: Array, heel_off_ms: Array,
                toe_off_ms: Array) -> tuple[Array, Array]:
    """Heel and toe positions ``(..., 3)`` of feet posed at ``ankle_wf`` with ``yaw``/``pitch`` (rad)."""
    rot = yaw_pitch_matrix(yaw, pitch)
    return ankle_wf + apply(rot, heel_off_ms), ankle_wf + apply(rot, toe_off_ms)


@jit_inline
def foot_points_into(ankle: Array, rot: Array, heel_off: Array, toe_off: Array, step: Array, heel: Array,
                     toe: Array) -> None:
    """:func:`foot_points` of one foot turned by ``rot`` (its yaw-pitch matrix) into ``heel`` and ``toe``
    (``step``: scratch)."""
    apply_into(rot, heel_off, step)
    for c in range(3):
        heel[c] = ankle[c] + step[c]
    apply_into(rot, toe_off, step)
    for c in range(3):
        toe[c] = ankle[c] + step[c]


_THIGHS = np.array([CANONICAL_INDEX["thigh.L"], CANONICAL_INDEX["thigh.R"]])


TRIM_SOFTNESS = 0.004
"""Metres over which the swing ankle's hold within reach (:func:`trim_swing_ankle_into`) eases in, so a
straightening knee is not stopped at once (4 mm of hip-ankle distance is about 8 deg of a nearly straight
knee)."""

TRIM_SOFT_UNTIL = 0.1
"""Share of the swing before the landing over which that easing narrows to none: the foot lands where
planned."""


@jit_inline
def trim_swing_ankle_into(hip: Array, ankle: Array, thigh: float, shin: float, u: float,
                          shape: Array) -> None:
    """Pull a swing ankle target ``ankle`` ``(3,)`` toward ``hip`` (in place) where the swing would stretch
    the leg straighter than a least knee flexion: the table's ``early_knee`` eased in from none at toe off
    over its ``early_full`` (a trailing knee that left the ground nearly straight was folded 12 deg in the
    swing's first frame), and never more than its ``landing_knee`` + ``trim_slope`` ``(1 - u)`` (ours:
    people's leg swings out to its full length over the last tenth of the swing while the pelvis still
    falls toward heel strike, and the planned path, landing nearly straight, passed a few millimetres
    beyond reach there; a long stride's pushed-off foot trailed out of reach as the pelvis rose after
    double support; a long step down on rough ground stretched the knee to 0 in mid-swing, 13 deg a
    frame, where the floor stopped at 35 % of the swing). Lands where planned: at ``u = 1`` the
    landing reach is ``landing_knee``'s."""
    knee = min(shape[gs.EARLY_KNEE] * u / shape[gs.EARLY_FULL],
               shape[gs.LANDING_KNEE] + shape[gs.TRIM_SLOPE] * (1.0 - u))
    allowed = math.sqrt(thigh * thigh + shin * shin + 2.0 * thigh * shin * math.cos(knee))
    dx, dy, dz = ankle[0] - hip[0], ankle[1] - hip[1], ankle[2] - hip[2]
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    soft = TRIM_SOFTNESS * clip_value((1.0 - u) / TRIM_SOFT_UNTIL, 0.0, 1.0)
    if soft > 0.0:  # a smooth smaller-of: allowed - soft * log(1 + exp((allowed - d) / soft))
        x = (allowed - d) / soft
        held = allowed - soft * (x + math.log1p(math.exp(-x)) if x > 0.0 else math.log1p(math.exp(x)))
    else:
        held = min(d, allowed)
    if d > held:
        f = held / d
        ankle[0], ankle[1], ankle[2] = hip[0] + dx * f, hip[1] + dy * f, hip[2] + dz * f


def swing_heel(s: dict[str, Array], u: Array, hip_z_wf: Array,
               shape: Array = gs.TABLE) -> tuple[Array, Array, Array, Array]:
    """Swing foot from its four curves at swing progress ``u`` in [0, 1] (fig. 6.6-6.10).

    Forward along the start-target line (not the frame's x, so a step planned before a turn of the
    frame keeps its path), bulging sideways toward the hip line at mid-swing; height above the
    starting foothold's ground and pitch from the step's curves; yaw eased from the start's to the
    foothold's; the bent toes return to rest over the table's ``toe_return`` of the swing (``shape``:
    :mod:`gait_systems.kernels.gait_shape`'s table, which also gives the forward curve). One compiled
    loop.

    Args:
        s: leg state rows (``swing_*``, ``foothold_*``) for the legs evaluated, leading shape ``(N,)``.
        u: ``(N,)`` swing progress, or ``(N, S)``: ``S`` samples of each row's step.
        hip_z_wf: ``(N,)`` lateral position of the leg's hip line the foot passes at mid-swing.
        shape: the steps' shape row ``(K,)`` or rows ``(N, K)`` (their forward travel and toes' return).

    Returns:
        ``(heel_wf (*u.shape, 3), pitch, yaw, toe_bend (*u.shape,))``.
    """
    u = np.asarray(u, dtype=float)
    n = s["swing_start_wf"].shape[0]
    samples = as_rows(u.reshape(n, -1))
    heel = np.empty((*samples.shape, 3))
    pitch, yaw, toe = np.empty(samples.shape), np.empty(samples.shape), np.empty(samples.shape)
    _swing_rows(*(as_rows(s[k]) for k in ("swing_start_wf", "foothold_wf", "swing_ground_y", "swing_height",
                                          "swing_rotation", "swing_start_yaw", "foothold_yaw",
                                          "swing_toe_bend")),
                samples, as_rows(hip_z_wf), gs.rows_of(shape, n), heel, pitch, yaw, toe)
    return heel.reshape(*u.shape, 3), pitch.reshape(u.shape), yaw.reshape(u.shape), toe.reshape(u.shape)


_EASE = curves.EASE_Y


@jit
def _swing_rows(start: Array, target: Array, ground_y: Array, height: Array, rotation: Array,
                start_yaw: Array, target_yaw: Array, toe_bend: Array, u: Array, hip_z: Array, shapes: Array,
                heel: Array, pitch: Array, yaw: Array, toe: Array) -> None:
    for i in range(u.shape[0]):
        for j in range(u.shape[1]):
            pitch[i, j], yaw[i, j], toe[i, j] = swing_at(
                start[i], target[i], ground_y[i], height[i], rotation[i], start_yaw[i], target_yaw[i],
                toe_bend[i], u[i, j], hip_z[i], shapes[i], heel[i, j])


@jit_inline
def swing_at(start: Array, target: Array, ground_y: float, height: Array, rotation: Array, start_yaw: float,
             target_yaw: float, toe_bend: float, u: float, hip_z: float, shape: Array,
             heel: Array) -> tuple[float, float, float]:
    """:func:`swing_heel` of one step at one progress ``u``: the heel into ``heel`` ``(3,)``, and
    ``(pitch, yaw, toe_bend)``."""
    dx, dz = target[0] - start[0], target[2] - start[2]
    length = math.hypot(dx, dz)
    cx, cz = (dx / length, dz / length) if length > 1e-6 else (1.0, 0.0)
    t = clip_value(u, 0.0, 1.0)
    forward = curves._cubic(0.0, shape[gs.FORWARD_1], shape[gs.FORWARD_2], 1.0, t)
    first = u < 0.5
    e = curves._cubic(_EASE[0], _EASE[1], _EASE[2], _EASE[3], clip_value(2.0 * u if first else 2.0 * u - 1.0,
                                                                          0.0, 1.0))
    bulge = (hip_z - target[2]) * (e if first else 1.0 - e)
    heel[0] = start[0] + dx * forward - cz * bulge
    heel[1] = ground_y + curves.thirds_at(height, u)
    heel[2] = start[2] + dz * forward + cx * bulge
    turn = curves._cubic(_EASE[0], _EASE[1], _EASE[2], _EASE[3], t)
    return (curves.thirds_at(rotation, u), start_yaw + (target_yaw - start_yaw) * turn,
            toe_bend * min(max(1.0 - u / shape[gs.TOE_RETURN], 0.0), 1.0))


def _lift_share(share: Array | None, step_dt: Array) -> Array:
    """Rows' shares ``(W,)`` of the table's heel rise rate (``lift_share``; None: 1, the whole rate)."""
    return np.ones(np.shape(step_dt)) if share is None else as_rows(share)


def enter_phases(s: dict[str, Array], phase_new: Array, crossed: Array, hip_wf: Array,
                 step_dt: Array, shapes: Array = gs.SHAPES, lift_share: Array | None = None) -> None:
    """Entry actions of legs that just crossed a boundary, at the exact boundary (in place).

    The old phase is finished as if time were at its end, then the new one records its anchor: loading
    response the landed heel and the landing angle, mid-stance the ankle, heel-off the toes and the knee's
    flexion (which :func:`gait_systems.kernels.heel_off.heel_off_knee_at` eases from; its least heel rise
    ``ho_base``: the planning stage's), swing its start heel:
    the heel-off foot carried on to the phase's end at its rate limit, for the hips ``hip_wf``
    ``(W, 2, 3)`` and the rows' sub-steps ``step_dt`` ``(W,)`` seconds (at ``lift_share`` ``(W,)`` of the
    table's rate; None: all of it); a swing planned for the push-off
    the pelvis keys foresaw starts from the foot as it is (``swing_rise``: its height curve's first point
    and handle move, ``swing_turn``: its pitch curve's first point; counted in ``swings``, and moved by
    :func:`evaluate_feet` until the planning stage moves the planned curves,
    :func:`gait_systems.kernels.planning.start_swings_from_feet`). ``s`` holds ``(W, 2, ...)`` leg arrays
    (the pool's own, written in place by one compiled loop); ``shapes``:
    :mod:`gait_systems.kernels.gait_shape`'s rows, each row reading its ``gait``'s (a heel-off its blend
    toward the gait's rough row by the leg's ``ho_level``)."""
    _enter_rows(*(as_rows(s[k]) for k in ("heel_off_ms", "toe_off_ms", "foothold_wf", "foothold_yaw",
                                          "ground_pitch", "ground_toe_y", "knee_flex", "toe_len", "thigh_len",
                                          "shin_len", "t", "cycle_s", "heel_rest_ms", "toe_rest_ms",
                                          "toe_len_rest", "foot_turn_next", "swing_height",
                                          "swing_rotation")),
                as_rows(s["ho_base"]), as_rows(hip_wf), as_rows(step_dt), _lift_share(lift_share, step_dt),
                shapes, gs.ROUGH_SHAPES, as_rows(s["ho_level"]), s["gait"], TABLES.phase_starts,
                TABLES.foot, phase_new, crossed,
                *(s[k] for k in ("heel_anchor_wf", "foot_yaw", "land_rel", "ankle_anchor_wf",
                                 "anchor_pitch", "toe_anchor_wf", "ho_knee0", "ho_lift",
                                 "swing_start_wf",
                                 "swing_start_yaw", "swing_toe_bend", "swing_ground_y", "swing_rise",
                                 "swing_turn", "swings", "foot_turned")), row_blocks(crossed.shape[0]))


@jit_threaded
def _enter_rows(heel_off: Array, toe_off: Array, foothold: Array, foothold_yaw: Array, ground_pitch: Array,
                ground_toe_y: Array, knee_flex: Array, toe_len: Array, thigh: Array, shin: Array, t: Array,
                cycle_s: Array, heel_rest: Array, toe_rest: Array, toe_len_rest: Array, turn_next: Array,
                swing_height: Array, swing_rotation: Array, ho_base: Array, hip: Array, step_dt: Array,
                lift_share: Array, shapes: Array, rough: Array,
                ho_level: Array, gait: Array,
                phase_starts: Array, foot: Array, phase_new: Array, crossed: Array, heel_anchor: Array,
                foot_yaw: Array, land_rel: Array, ankle_anchor: Array, anchor_pitch: Array,
                toe_anchor: Array, ho_knee0: Array, ho_lift: Array, swing_start: Array,
                swing_start_yaw: Array, swing_toe_bend: Array, swing_ground_y: Array, swing_rise: Array,
                swing_turn: Array, swings: Array, turned: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        rot, step, ankle, scratch = np.empty((3, 3)), np.empty(3), np.empty(3), np.empty(3)
        heel_pt, toe_pt, ho_shape = np.empty(3), np.empty(3), np.empty(shapes.shape[1])
        lo, hi = block_span(block, blocks, crossed.shape[0])
        for w in range(lo, hi):
            for leg in range(2):
                if not crossed[w, leg]:
                    continue
                ph = phase_new[w, leg]
                kind = foot[gait[w], ph]
                if kind == HEEL_PIVOT:
                    heel_anchor[w, leg] = foothold[w, leg]
                    foot_yaw[w, leg] = foothold_yaw[w, leg]
                    land_rel[w, leg] = swing_rotation[w, leg, -1, 1] - ground_pitch[w, leg]
                elif kind == FLAT:
                    yaw_pitch_into(foot_yaw[w, leg], ground_pitch[w, leg], rot)
                    apply_into(rot, heel_off[w, leg], step)
                    for c in range(3):
                        ankle_anchor[w, leg, c] = heel_anchor[w, leg, c] - step[c]
                    anchor_pitch[w, leg] = ground_pitch[w, leg]
                elif kind == TOE_PIVOT:
                    yaw_pitch_into(foot_yaw[w, leg], anchor_pitch[w, leg], rot)
                    apply_into(rot, toe_off[w, leg], step)
                    for c in range(3):
                        toe_anchor[w, leg, c] = ankle_anchor[w, leg, c] + step[c]
                    # the toes pivot on the ground: a flat foot on jagged ground can hold its toe point
                    # up to ~1 mm under it (the foot lies on the heel-toe chord), which the swing then
                    # started from
                    toe_anchor[w, leg, 1] = max(toe_anchor[w, leg, 1], ground_toe_y[w, leg])
                    ho_knee0[w, leg] = knee_flex[w, leg]
                    ho_lift[w, leg] = 0.0
                elif kind == AIRBORNE:  # the heel where heel-off ends: its last lift carried on to the end
                    gs.blend_into(shapes, rough, gait[w], ho_level[w, leg], ho_shape)
                    want = heel_lift_at(hip[w, leg], toe_anchor[w, leg], foot_yaw[w, leg],
                                        anchor_pitch[w, leg], ho_knee0[w, leg], ho_base[w, leg], 1.0,
                                        toe_off[w, leg], toe_len[w, leg], thigh[w, leg], shin[w, leg],
                                        ho_shape, rot, step, scratch)
                    before = max(step_dt[w] - (t[w, leg] - phase_starts[gait[w], ph]) * cycle_s[w], 0.0)
                    ho_lift[w, leg] = advance_lift(ho_lift[w, leg], want, before * lift_share[w], ho_shape)
                    pitch, angle = heel_off_ankle_into(toe_anchor[w, leg], foot_yaw[w, leg],
                                                       anchor_pitch[w, leg], ho_lift[w, leg], toe_off[w, leg],
                                                       toe_len[w, leg], rot, step, ankle)
                    if turn_next[w, leg] != turned[w, leg]:  # in the air: onto the foot turned round, or back
                        foot_yaw[w, leg], pitch, toe_len[w, leg] = turn_foot_round_into(
                            foot_yaw[w, leg], pitch, turn_next[w, leg] != 0.0, heel_rest[w, leg],
                            toe_rest[w, leg], toe_len_rest[w, leg], heel_off[w, leg], toe_off[w, leg], rot)
                        foot_points_into(ankle, rot, heel_off[w, leg], toe_off[w, leg], step, heel_pt, toe_pt)
                        turned[w, leg] = turn_next[w, leg]
                        for c in range(3):  # as a heel-off ended on it (the swing's planning reads these)
                            toe_anchor[w, leg, c] = toe_pt[c]
                        anchor_pitch[w, leg] = pitch
                        ho_lift[w, leg] = 0.0
                    apply_into(rot, heel_off[w, leg], step)
                    for c in range(3):
                        swing_start[w, leg, c] = ankle[c] + step[c]
                    swing_start_yaw[w, leg] = foot_yaw[w, leg]
                    swing_toe_bend[w, leg] = angle
                    swing_ground_y[w, leg] = heel_anchor[w, leg, 1]
                    swing_rise[w, leg] = swing_start[w, leg, 1] - swing_ground_y[w, leg] \
                        - swing_height[w, leg, 0, 1]
                    # the pitch's first point only: its one cubic spans the swing, and moving its first handle
                    # too moved the mid-swing pitch by half the difference
                    swing_turn[w, leg] = pitch - swing_rotation[w, leg, 0, 1]
                    swings[w, leg] += 1


def evaluate_feet(s: dict[str, Array], t: Array, phase: Array, hip_wf: Array, step_dt: Array,
                  shapes: Array = gs.SHAPES, lift_share: Array | None = None) -> None:
    """Foot pose of every leg at leg phase time ``t`` ``(W, 2)`` (in place), in one compiled loop.

    Loading response turns the foot down about its landed heel, mid-stance holds it flat, heel-off
    raises the heel about the pinned ball as far as the leg's knee course asks
    (:func:`gait_systems.kernels.heel_off.heel_lift_at`, for the hips ``hip_wf`` ``(W, 2, 3)``; at the
    table's rate, or ``lift_share`` ``(W,)`` of it, over each row's ``step_dt`` ``(W,)`` seconds, ``ho_lift``
    keeping it), the swing follows
    its curves (:func:`swing_heel`) at the step's planned pace (:mod:`gait_systems.kernels.swing_timing`),
    held within reach (:func:`trim_swing_ankle_into`). Writes ``ankle_target_wf``, ``foot_pitch``,
    ``foot_yaw``, ``toe_bend``, ``heel_wf`` and ``toe_wf`` (the latter two for the pose the IK aims at);
    these must be the pool's own (C-contiguous) arrays. ``shapes``: :mod:`gait_systems.kernels.gait_shape`'s
    rows, each row reading its ``gait``'s (a heel-off its blend toward the gait's rough row by the leg's
    ``ho_level``, :func:`gait_systems.kernels.gait_shape.blend_into`).
    """
    _feet_rows(*(as_rows(s[k]) for k in (
        "heel_off_ms", "toe_off_ms", "ground_pitch", "land_rel", "heel_anchor_wf", "anchor_pitch",
        "ankle_anchor_wf", "toe_anchor_wf", "ho_knee0", "swing_start_wf", "foothold_wf", "swing_ground_y",
        "swing_height", "swing_rotation", "swing_start_yaw", "foothold_yaw", "swing_toe_bend",
        "swing_timing", "swing_along", "swing_bulge", "rest_rel_ms", "thigh_len", "shin_len", "toe_len",
        "ho_base", "swing_rise", "swing_turn")),
        s["swings"], s["swings_started"], as_rows(t), phase, s["gait"], TABLES.phase_starts,
        TABLES.phase_ends, TABLES.foot, as_rows(hip_wf),
        as_rows(step_dt), _lift_share(lift_share, step_dt), shapes, gs.ROUGH_SHAPES, as_rows(s["ho_level"]),
        as_rows(s["swing_level"]), s["ho_lift"],
        *(s[k] for k in ("ankle_target_wf", "foot_pitch", "foot_yaw", "toe_bend", "heel_wf", "toe_wf")),
        row_blocks(t.shape[0]))


@jit_threaded
def _feet_rows(heel_off: Array, toe_off: Array, ground_pitch: Array, land_rel: Array, heel_anchor: Array,
               anchor_pitch: Array, ankle_anchor: Array, toe_anchor: Array, ho_knee0: Array,
               swing_start: Array, foothold: Array, swing_ground_y: Array, swing_height: Array,
               swing_rotation: Array, swing_start_yaw: Array, foothold_yaw: Array, swing_toe_bend: Array,
               swing_timing: Array, swing_along: Array, swing_bulge: Array, rest_rel: Array, thigh: Array,
               shin: Array, toe_len: Array, ho_base: Array, swing_rise: Array, swing_turn: Array,
               swings: Array, started: Array, t: Array, phase: Array, gait: Array,
               phase_starts: Array, phase_ends: Array,
               foot: Array, hip: Array, step_dt: Array, lift_share: Array, shapes: Array, rough: Array,
               ho_level: Array, swing_level: Array, ho_lift: Array,
               ankle: Array,
               pitch: Array, yaw: Array, toe_bend: Array, heel_wf: Array, toe_wf: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        rot, step, heel, scratch = np.empty((3, 3)), np.empty(3), np.empty(3), np.empty(3)
        ho_shape, sw_shape = np.empty(shapes.shape[1]), np.empty(shapes.shape[1])
        own_height, own_turning = np.empty(swing_height.shape[2:]), np.empty(swing_rotation.shape[2:])
        lo, hi = block_span(block, blocks, t.shape[0])
        for w in range(lo, hi):
            for leg in range(2):
                g, ph = gait[w], phase[w, leg]
                kind = foot[g, ph]
                u = (t[w, leg] - phase_starts[g, ph]) / (phase_ends[g, ph] - phase_starts[g, ph])
                if kind == HEEL_PIVOT:  # the foot turns down about the landed heel
                    pitch[w, leg] = ground_pitch[w, leg] + land_rel[w, leg] * (1.0 - u)
                    yaw_pitch_into(yaw[w, leg], pitch[w, leg], rot)
                    apply_into(rot, heel_off[w, leg], step)
                    for c in range(3):
                        ankle[w, leg, c] = heel_anchor[w, leg, c] - step[c]
                    toe_bend[w, leg] = 0.0
                elif kind == FLAT:
                    pitch[w, leg] = anchor_pitch[w, leg]
                    ankle[w, leg] = ankle_anchor[w, leg]
                    toe_bend[w, leg] = 0.0
                    yaw_pitch_into(yaw[w, leg], pitch[w, leg], rot)
                elif kind == TOE_PIVOT:  # ball pinned, heel raised as far as the knee's course asks
                    gs.blend_into(shapes, rough, g, ho_level[w, leg], ho_shape)
                    want = heel_lift_at(hip[w, leg], toe_anchor[w, leg], yaw[w, leg], anchor_pitch[w, leg],
                                        ho_knee0[w, leg], ho_base[w, leg], u, toe_off[w, leg],
                                        toe_len[w, leg], thigh[w, leg], shin[w, leg], ho_shape, rot, step,
                                        scratch)
                    ho_lift[w, leg] = advance_lift(ho_lift[w, leg], want, step_dt[w] * lift_share[w],
                                                   ho_shape)
                    pitch[w, leg], toe_bend[w, leg] = heel_off_ankle_into(
                        toe_anchor[w, leg], yaw[w, leg], anchor_pitch[w, leg], ho_lift[w, leg],
                        toe_off[w, leg], toe_len[w, leg], rot, step, ankle[w, leg])
                else:
                    progress = curves.timed_progress(swing_timing[w, leg], u)
                    hip_z = rest_rel[w, _THIGHS[leg], 2]
                    if swing_along[w, leg]:  # a step along a travel direction bulges as planned
                        hip_z = foothold[w, leg, 2] + swing_bulge[w, leg]
                    gs.blend_into(shapes, rough, g, swing_level[w, leg], sw_shape)
                    height, turning = swing_height[w, leg], swing_rotation[w, leg]
                    if swings[w, leg] != started[w, leg]:  # begun since the planning moved its curves' start
                        own_height[:, :] = height
                        own_turning[:, :] = turning
                        for i in range(2):
                            own_height[i, 1] += swing_rise[w, leg]
                        own_turning[0, 1] += swing_turn[w, leg]
                        height, turning = own_height, own_turning
                    pitch[w, leg], yaw[w, leg], toe_bend[w, leg] = swing_at(
                        swing_start[w, leg], foothold[w, leg], swing_ground_y[w, leg], height,
                        turning, swing_start_yaw[w, leg], foothold_yaw[w, leg],
                        swing_toe_bend[w, leg], progress, hip_z, sw_shape, heel)
                    yaw_pitch_into(yaw[w, leg], pitch[w, leg], rot)
                    apply_into(rot, heel_off[w, leg], step)
                    for c in range(3):
                        ankle[w, leg, c] = heel[c] - step[c]
                    trim_swing_ankle_into(hip[w, leg], ankle[w, leg], thigh[w, leg], shin[w, leg], progress,
                                          sw_shape)
                foot_points_into(ankle[w, leg], rot, heel_off[w, leg], toe_off[w, leg], step, heel_wf[w, leg],
                                 toe_wf[w, leg])


def terrain_sample_points(phase: Array, gait: Array, foothold_wf: Array, heel_anchor_wf: Array,
                          foothold_yaw: Array, foot_yaw: Array, heel_off_ms: Array, toe_off_ms: Array,
                          heel_wf: Array, toe_wf: Array) -> tuple[Array, Array]:
    """Walker-frame points ``(W, 2, 4, 3)`` each foot's terrain query reads (heel, toe, planted heel,
    planted toe laid flat) and the planted foot's horizontal heel-toe run ``(W, 2)``.

    The planted heel is the planned landing in the air and while the foot turns down about its heel
    (``phase`` read by each row's ``gait`` table; where it is the heel
    anchor, also on the landing frame, before the legs record it), later the anchor; its flat toe is
    the rest foot's heel-toe offset turned by the foot's (planned) yaw. One compiled loop.
    """
    w = phase.shape[0]
    pts, run = np.empty((w, 2, 4, 3)), np.empty((w, 2))
    _sample_rows(phase, gait, TABLES.foot, *(as_rows(a) for a in (
        foothold_wf, heel_anchor_wf, foothold_yaw, foot_yaw, heel_off_ms, toe_off_ms, heel_wf, toe_wf)),
        pts, run)
    return pts, run


@jit
def _sample_rows(phase: Array, gait: Array, foot: Array, foothold: Array, heel_anchor: Array,
                 foothold_yaw: Array, foot_yaw: Array, heel_off: Array, toe_off: Array, heel: Array,
                 toe: Array, pts: Array, run: Array) -> None:
    rot, off, step = np.empty((3, 3)), np.empty(3), np.empty(3)
    for w in range(phase.shape[0]):
        for leg in range(2):
            kind = foot[gait[w], phase[w, leg]]
            coming = kind == AIRBORNE or kind == HEEL_PIVOT
            planted = foothold[w, leg] if coming else heel_anchor[w, leg]
            yaw_pitch_into(foothold_yaw[w, leg] if coming else foot_yaw[w, leg], 0.0, rot)
            for c in range(3):
                off[c] = toe_off[w, leg, c] - heel_off[w, leg, c]
            apply_into(rot, off, step)
            for c in range(3):
                pts[w, leg, 0, c] = heel[w, leg, c]
                pts[w, leg, 1, c] = toe[w, leg, c]
                pts[w, leg, 2, c] = planted[c]
                pts[w, leg, 3, c] = planted[c] + step[c]
            run[w, leg] = max(math.hypot(step[0], step[2]), 1e-6)


def solve_leg_ik(hip_wf: Array, ankle_target_wf: Array, foot_yaw: Array, thigh_len: Array,
                 shin_len: Array) -> tuple[Array, Array, Array]:
    """Two-bone IK of the legs with the horizontal reference turned by the foot's yaw (spec §9).

    Args:
        hip_wf, ankle_target_wf: ``(..., 3)`` hip joints and ankle targets.
        foot_yaw: ``(...)`` foot yaw (the progression angle turns the reference vector).
        thigh_len, shin_len: ``(...)`` bone lengths.

    Returns:
        ``(knee_wf, ankle_wf, hinge)`` as :func:`gait_systems.kernels.ik.solve_two_bone_ik`.
    """
    pole = np.stack([np.cos(foot_yaw), np.zeros_like(foot_yaw), -np.sin(foot_yaw)], axis=-1)
    return solve_two_bone_ik(hip_wf, ankle_target_wf, thigh_len, shin_len, pole)


@jit_inline
def leg_ik_into(hip: Array, target: Array, yaw: float, thigh: float, shin: float, pole: Array, knee: Array,
                ankle: Array, hinge: Array) -> None:
    """:func:`solve_leg_ik` of one leg (``pole`` a scratch ``(3,)``): the pole is the foot's forward."""
    pole[0], pole[1], pole[2] = math.cos(yaw), 0.0, -math.sin(yaw)
    two_bone_into(hip, target, thigh, shin, pole, knee, ankle, hinge)


def leg_chains(hip_wf: Array, ankle_target_wf: Array, foot_yaw: Array, foot_pitch: Array, thigh_len: Array,
               shin_len: Array, heel_off_ms: Array, toe_off_ms: Array, knee_flex: Array,
               foot_turned: Array) -> tuple[Array, Array, Array, Array, Array]:
    """Every leg ``(W, 2)`` solved for its ankle target (:func:`solve_leg_ik`; a foot turned round,
    ``foot_turned`` ``(W, 2)`` 1, bends the knee toward its real front:
    :mod:`gait_systems.kernels.foot_turn`), its knee flexion written into ``knee_flex`` (in place, radians,
    0 straight) and its foot's heel and toe points placed (:func:`foot_points`), in one compiled loop.

    Returns:
        ``(knee_wf, ankle_wf, hinge, heel_wf, toe_wf)``, ``(W, 2, 3)`` each.
    """
    w = foot_yaw.shape[0]
    out = [np.empty((w, 2, 3)) for _ in range(5)]
    _chain_rows(*(as_rows(a) for a in (hip_wf, ankle_target_wf, foot_yaw, foot_pitch, thigh_len, shin_len,
                                       heel_off_ms, toe_off_ms, foot_turned)), knee_flex, *out, row_blocks(w))
    return tuple(out)


@jit_threaded
def _chain_rows(hip: Array, target: Array, yaw: Array, pitch: Array, thigh: Array, shin: Array,
                heel_off: Array, toe_off: Array, turned: Array, knee_flex: Array, knee: Array, ankle: Array,
                hinge: Array, heel: Array, toe: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        pole, rot, step = np.empty(3), np.empty((3, 3)), np.empty(3)
        lo, hi = block_span(block, blocks, yaw.shape[0])
        for w in range(lo, hi):
            for leg in range(2):
                front = yaw[w, leg] - math.pi if turned[w, leg] != 0.0 else yaw[w, leg]
                leg_ik_into(hip[w, leg], target[w, leg], front, thigh[w, leg], shin[w, leg], pole,
                            knee[w, leg], ankle[w, leg], hinge[w, leg])
                dot = 0.0
                for c in range(3):
                    dot += (hip[w, leg, c] - knee[w, leg, c]) * (ankle[w, leg, c] - knee[w, leg, c])
                cos_flex = clip_value(dot / (thigh[w, leg] * shin[w, leg]), -1.0, 1.0)
                knee_flex[w, leg] = math.pi - math.acos(cos_flex)
                yaw_pitch_into(yaw[w, leg], pitch[w, leg], rot)
                foot_points_into(ankle[w, leg], rot, heel_off[w, leg], toe_off[w, leg], step, heel[w, leg],
                                 toe[w, leg])


def sagittal_leg_angles(hip_wf: Array, knee_wf: Array, ankle_wf: Array, foot_pitch: Array) -> Array:
    """Hip flexion, knee flexion and ankle dorsiflexion ``(..., 3)`` in the walker's sagittal plane.

    Radians: hip > 0 thigh forward of vertical, knee > 0 flexed, ankle > 0
    dorsiflexed (foot toes-up relative to the perpendicular of the shin).
    """
    thigh = knee_wf - hip_wf
    shin = ankle_wf - knee_wf
    thigh_incl = np.arctan2(thigh[..., 0], -thigh[..., 1])
    shin_incl = np.arctan2(shin[..., 0], -shin[..., 1])
    return np.stack([thigh_incl, thigh_incl - shin_incl, foot_pitch - shin_incl], axis=-1)
