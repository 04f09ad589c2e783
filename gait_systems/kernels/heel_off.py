"""The heel-off foot (GAIT_SPEC §8, heel-off; ours beyond it): how far the heel rises about the pinned
ball of the foot, and the roll onto the toes' tip in late pre-swing.

The spec raises the heel along one fixed curve and leaves the knee to the IK, so the knee bent
wherever the curve lifted the heel before the leg needed it (a crouch through terminal stance). Ours
turns it round, as people do: the knee keeps a course (:func:`heel_off_knee_at`: nearly straight
through terminal stance, then flexing to toe off) and the heel rises as far as that course asks for
the hips where they are (:func:`heel_lift_at`, a closed form about the ball and a bisection on the
toes' roll), at least as far as a floor that grows with the stride as the spec's curve does
(:func:`heel_off_floor_at`), at a bounded rate (the legs stage). Every shape constant comes from
:mod:`gait_systems.kernels.gait_shape`'s table, handed in as ``shape``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import (
    block_span,
    broadcast_rows,
    clip_value,
    jit,
    jit_inline,
    jit_threaded,
    row_blocks,
)
from gait_systems.kernels import curves
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.frames import apply_into, yaw_pitch_into

Array = np.ndarray

BALL_LIFT = math.radians(50.0)
"""Heel rise about the ball up to which the toes bend and stay flat (people's toes extend 50-55 deg in
pre-swing); beyond it the foot rolls on about the toes' tip."""

MAX_LIFT = math.radians(80.0)
"""Largest heel rise (radians, about the ball and then the toes' tip)."""

BASE_LIFT = math.radians(66.0)
"""Least heel rise at toe off, radians, for a stride of :data:`BASE_STRIDE` leg lengths (people's foot
stands 60 deg at toe off at their preferred speed); it goes with the stride squared as the spec's
heel-off curve does (people's: 37 deg at 0.8 m/s), up to :data:`BASE_MOST` of it."""

BASE_STRIDE = 1.65
"""Stride over thigh + shin for which the least heel rise at toe off is :data:`BASE_LIFT` (the adult's at
1.3 m/s: 1.42 m on 0.86 m)."""

BASE_MOST = 1.35
"""Largest share of :data:`BASE_LIFT` the least heel rise reaches for long strides (their knees' course
lifts their heels further)."""

BASE_BALL = 0.18
"""Ankle-to-ball distance over thigh + shin up to which a foot takes the whole least rise (the adult's
0.147 m on 0.859 m; people's 0.15-0.19). A longer foot (the shared robots and toy figures: 0.25-0.49)
rises by the angle that lifts its ankle as far for its leg (the sine scaled): at people's angles their
ankles rose two to three times as far, bent the knees 70 deg at toe off and turned a foot 10 deg a frame."""

HANDOFF = math.radians(4.0)
"""Width (radians) of the smooth larger-of between the rise that holds the knee's course and the least
rise (:func:`heel_lift_at`): where the least rise took over with a kink, the heel's rate went from 1 to
5 deg a frame at once and the knee, nearly straight, turned 12.5 deg in that frame (1 cm of the
hip-ankle distance is 20 deg of knee at 7 deg of flexion). The width narrows with the least rise
(``HANDOFF f / (f + HANDOFF)``) so that it is 0 while the least rise is: at full width the smooth max of
two zeros raised the heel 2 deg as heel-off began, and a small robot's straight knee bent 12 deg in that
frame."""

SOLVE_STEPS = 16
"""Bisection steps of the heel rise on the toes' roll (80 deg / 2^16)."""

_EASE = curves.EASE_Y


@jit_inline
def heel_off_knee_at(knee0: float, u: float, shape: Array) -> float:
    """Knee flexion (radians) the heel-off leg is held at, at heel-off progress ``u`` in [0, 1]: from
    ``knee0`` (its flexion as heel-off began) into the table's ``knee_terminal``, then up to its
    ``knee_toe_off``."""
    start, end = shape[gs.HEEL_OFF_START], shape[gs.HEEL_OFF_END]
    t = start + u * (end - start)
    rise = shape[gs.KNEE_RISE]
    r = clip_value((t - rise) / (end - rise), 0.0, 1.0)
    terminal = shape[gs.KNEE_TERMINAL]
    ease = curves._cubic(0.0, 0.0, shape[gs.KNEE_SHAPE], 1.0, r)
    knee = terminal + (shape[gs.KNEE_TOE_OFF] - terminal) * ease
    e = curves._cubic(_EASE[0], _EASE[1], _EASE[2], _EASE[3],
                      clip_value((t - start) / shape[gs.KNEE_ENTRY], 0.0, 1.0))
    return knee + (knee0 - terminal) * (1.0 - e)


def _pairwise(rows, a: Array, b: Array, shape: Array) -> Array:
    """``rows(a, b, shapes, out)`` (a compiled loop over scalar pairs) with ``a``, ``b`` and the shape
    rows ``shape`` (``(K,)``, or ``(..., K)`` per pair) broadcast."""
    lead, (aa, bb, ss) = broadcast_rows([(a, 0), (b, 0), (np.asarray(shape, dtype=float), 1)])
    out = np.empty(bb.size)
    rows(aa, bb, ss, out)
    return out.reshape(lead)


def heel_off_knee(knee0: Array, u: Array, shape: Array = gs.TABLE) -> Array:
    """:func:`heel_off_knee_at` broadcast over ``knee0``, ``u`` and shape rows (radians)."""
    return _pairwise(_knee_rows, knee0, u, shape)


@jit
def _knee_rows(knee0: Array, u: Array, shapes: Array, out: Array) -> None:
    for k in range(u.size):
        out[k] = heel_off_knee_at(knee0[k], u[k], shapes[k])


def knee_reach(thigh_len: Array, shin_len: Array, knee: Array) -> Array:
    """Hip-ankle distance ``(...)`` of legs flexed ``knee`` radians at the knee (law of cosines)."""
    return np.sqrt(thigh_len**2 + shin_len**2 + 2.0 * thigh_len * shin_len * np.cos(knee))


def heel_off_base(step_len: Array, leg_len: Array, ball_len: Array) -> Array:
    """Least heel rise at toe off ``(...)``, radians, of a heel-off foot whose step is ``step_len`` metres
    on legs of thigh + shin ``leg_len`` with the ball ``ball_len`` metres from the ankle
    (:data:`BASE_LIFT`; a foot longer for its leg than :data:`BASE_BALL` rises less, to lift its
    ankle the same share of its leg)."""
    leg = np.asarray(leg_len, dtype=float)
    share = 2.0 * np.asarray(step_len, dtype=float) / (leg * BASE_STRIDE)
    base = BASE_LIFT * np.minimum(share**2, BASE_MOST)
    long_foot = people_foot(leg, ball_len)
    return np.arcsin(np.minimum(np.sin(np.minimum(base, 0.5 * math.pi)) * long_foot, 1.0))


def people_foot(leg_len: Array, ball_len: Array) -> Array:
    """How people-like ``(...)`` in [0, 1] a foot's length is for its leg: 1 up to :data:`BASE_BALL` of
    thigh + shin from ankle to ball, less in proportion for longer feet."""
    return np.minimum(1.0, BASE_BALL * np.asarray(leg_len, dtype=float)
                      / np.maximum(np.asarray(ball_len, dtype=float), 1e-9))


def stride_excess(base: Array) -> Array:
    """How much longer ``(...)`` in [-1, 1] than the walk's own the stride of a heel-off is whose least
    rise at toe off is ``base`` (:func:`heel_off_base`): ``base / BASE_LIFT - 1`` (negative for shorter
    strides; the floor's ``..._long`` fields read its positive part)."""
    return np.clip(np.asarray(base, dtype=float) / BASE_LIFT - 1.0, -1.0, 1.0)


@jit_inline
def heel_off_floor_at(base: float, t: float, shape: Array) -> float:
    """Least heel rise (radians) at leg phase time ``t`` of a heel-off foot whose least rise at toe off is
    ``base`` (:func:`heel_off_base`) times the table's ``floor_share``: its ``floor_power`` of the time since
    its ``floor_from``, later by its ``floor_from_slow`` for short strides (``base`` under
    :data:`BASE_LIFT`), and moved by its ``floor_from_long`` and ``floor_power_long`` for long ones (over
    it)."""
    long = clip_value(base / BASE_LIFT - 1.0, 0.0, 1.0)
    start = shape[gs.FLOOR_FROM] + shape[gs.FLOOR_FROM_SLOW] * clip_value(1.0 - base / BASE_LIFT, 0.0, 1.0) \
        + shape[gs.FLOOR_FROM_LONG] * long
    r = clip_value((t - start) / (shape[gs.HEEL_OFF_END] - start), 0.0, 1.0)
    return base * shape[gs.FLOOR_SHARE] * r ** (shape[gs.FLOOR_POWER] + shape[gs.FLOOR_POWER_LONG] * long)


def heel_off_floor(base: Array, t: Array, shape: Array = gs.TABLE) -> Array:
    """:func:`heel_off_floor_at` broadcast over ``base``, ``t`` and shape rows (radians)."""
    return _pairwise(_floor_rows, base, t, shape)


@jit
def _floor_rows(base: Array, t: Array, shapes: Array, out: Array) -> None:
    for k in range(t.size):
        out[k] = heel_off_floor_at(base[k], t[k], shapes[k])


@jit_inline
def heel_off_ankle_into(toe_anchor: Array, yaw: float, anchor_pitch: float, lift: float, toe_off: Array,
                        toe_len: float, rot: Array, step: Array, ankle: Array) -> tuple[float, float]:
    """A heel-off foot raised ``lift`` radians: about the ball (``toe_anchor``, pinned) up to
    :data:`BALL_LIFT`, the toes bending to stay flat, then the foot and its bent toes roll on about the
    toes' tip, ``toe_len`` ahead of the ball (people's pre-swing: the toes leave the ground last). Its
    ankle into ``ankle``, ``rot`` left as the foot's yaw-pitch matrix (``step``: scratch); returns
    ``(pitch, toe_bend)``; a foot without toes (``toe_len`` 0: a backward step's foot turned round,
    rolling onto the real heel, :mod:`gait_systems.kernels.foot_turn`) bends none."""
    roll = max(lift - BALL_LIFT, 0.0)
    tilted = anchor_pitch - roll
    cy, sy = math.cos(yaw), math.sin(yaw)
    dc, ds = math.cos(anchor_pitch) - math.cos(tilted), math.sin(anchor_pitch) - math.sin(tilted)
    pitch = anchor_pitch - lift
    yaw_pitch_into(yaw, pitch, rot)
    apply_into(rot, toe_off, step)
    ankle[0] = toe_anchor[0] + toe_len * cy * dc - step[0]
    ankle[1] = toe_anchor[1] + toe_len * ds - step[1]
    ankle[2] = toe_anchor[2] - toe_len * sy * dc - step[2]
    return pitch, (lift - roll) if toe_len > 0.0 else 0.0


def heel_off_ankle(toe_anchor_wf: Array, yaw: Array, anchor_pitch: Array, lift: Array, toe_off_ms: Array,
                   toe_len: Array) -> Array:
    """Ankles ``(..., 3)`` of heel-off feet raised ``lift`` radians (:func:`heel_off_ankle_into`),
    arguments broadcast over leading axes."""
    lead, (toe, yaw, anchor, lift, toe_off, toe_len) = broadcast_rows(
        [(toe_anchor_wf, 1), (yaw, 0), (anchor_pitch, 0), (lift, 0), (toe_off_ms, 1), (toe_len, 0)])
    ankle = np.empty((lift.size, 3))
    _lifted_rows(toe, yaw, anchor, lift, toe_off, toe_len, ankle)
    return ankle.reshape(*lead, 3)


@jit
def _lifted_rows(toe: Array, yaw: Array, anchor: Array, lift: Array, toe_off: Array, toe_len: Array,
                 ankle: Array) -> None:
    rot, step = np.empty((3, 3)), np.empty(3)
    for k in range(lift.size):
        heel_off_ankle_into(toe[k], yaw[k], anchor[k], lift[k], toe_off[k], toe_len[k], rot, step, ankle[k])


@jit_inline
def _ball_lift_for_reach(hip: Array, toe_anchor: Array, yaw: float, anchor_pitch: float, toe_off: Array,
                         reach: float) -> float:
    """Least rise ``a`` about the ball alone that puts the ankle ``reach`` from ``hip`` (0 where the flat
    foot reaches; -1 where no rise does). Closed form: the ankle runs on a circle about the ball, and its
    squared distance to the hip is ``K + 2 (A cos p + B sin p)`` in the foot's pitch ``p``."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    wx, wy, wz = hip[0] - toe_anchor[0], hip[1] - toe_anchor[1], hip[2] - toe_anchor[2]
    qx, qy, qz = cy * wx - sy * wz, wy, sy * wx + cy * wz  # the hip from the ball, in the foot's yaw
    vx, vy, vz = toe_off[0], toe_off[1], toe_off[2]
    k = qx * qx + qy * qy + qz * qz + vx * vx + vy * vy + vz * vz + 2.0 * qz * vz
    a_, b_ = qx * vx + qy * vy, qy * vx - qx * vy
    if k + 2.0 * (a_ * math.cos(anchor_pitch) + b_ * math.sin(anchor_pitch)) <= reach * reach:
        return 0.0
    amp = math.sqrt(a_ * a_ + b_ * b_)
    r = 0.5 * (reach * reach - k)
    if amp < 1e-12 or abs(r) > amp:
        return -1.0
    phi, spread = math.atan2(b_, a_), math.acos(r / amp)
    best = -1.0
    for root in (phi + spread, phi - spread):
        lift = (anchor_pitch - root) % (2.0 * math.pi)
        if best < 0.0 or lift < best:
            best = lift
    return best


@jit_inline
def _too_far(hip: Array, toe_anchor: Array, yaw: float, anchor_pitch: float, lift: float, toe_off: Array,
             toe_len: float, reach: float, rot: Array, step: Array, ankle: Array) -> bool:
    """Whether the ankle of the foot raised ``lift`` lies beyond ``reach`` from ``hip``."""
    heel_off_ankle_into(toe_anchor, yaw, anchor_pitch, lift, toe_off, toe_len, rot, step, ankle)
    return (ankle[0] - hip[0]) ** 2 + (ankle[1] - hip[1]) ** 2 + (ankle[2] - hip[2]) ** 2 > reach * reach


@jit_inline
def heel_lift_for_reach(hip: Array, toe_anchor: Array, yaw: float, anchor_pitch: float, toe_off: Array,
                        toe_len: float, reach: float, rot: Array, step: Array, ankle: Array) -> float:
    """Least heel rise in [0, :data:`MAX_LIFT`] (radians, :func:`heel_off_ankle_into`'s) that puts the
    ankle ``reach`` metres from ``hip``: 0 where the flat foot's ankle is within it, the largest where
    not even that reaches. Closed form about the ball, then bisection on the toes' roll (``rot``,
    ``step``, ``ankle``: scratch)."""
    ball = _ball_lift_for_reach(hip, toe_anchor, yaw, anchor_pitch, toe_off, reach)
    if 0.0 <= ball <= BALL_LIFT:
        return ball
    lo, hi = BALL_LIFT, MAX_LIFT
    if _too_far(hip, toe_anchor, yaw, anchor_pitch, hi, toe_off, toe_len, reach, rot, step, ankle):
        return hi
    for _ in range(SOLVE_STEPS):
        mid = 0.5 * (lo + hi)
        if _too_far(hip, toe_anchor, yaw, anchor_pitch, mid, toe_off, toe_len, reach, rot, step, ankle):
            lo = mid
        else:
            hi = mid
    return hi


@jit_inline
def heel_lift_at(hip: Array, toe_anchor: Array, yaw: float, anchor_pitch: float, knee0: float, base: float,
                 u: float, toe_off: Array, toe_len: float, thigh: float, shin: float, shape: Array,
                 rot: Array, step: Array, ankle: Array) -> float:
    """Heel rise (radians, :func:`heel_off_ankle_into`'s) a heel-off foot at progress ``u`` asks for with
    its leg's hip at ``hip``: what holds the knee at :func:`heel_off_knee_at`, and at least
    :func:`heel_off_floor_at` of ``base``, the larger of the two smoothed over up to :data:`HANDOFF`
    (``rot``, ``step``, ``ankle``: scratch)."""
    if u <= 0.0:
        return 0.0
    knee = heel_off_knee_at(knee0, u, shape)
    reach = math.sqrt(max(thigh * thigh + shin * shin + 2.0 * thigh * shin * math.cos(knee), 0.0))
    held = heel_lift_for_reach(hip, toe_anchor, yaw, anchor_pitch, toe_off, toe_len, reach, rot, step, ankle)
    start = shape[gs.HEEL_OFF_START]
    floor = heel_off_floor_at(base, start + u * (shape[gs.HEEL_OFF_END] - start), shape)
    width = HANDOFF * floor / (floor + HANDOFF)
    return 0.5 * (held + floor + math.sqrt((held - floor) ** 2 + width * width))


def heel_off_foot(toe_anchor_wf: Array, yaw: Array, anchor_pitch: Array, knee0: Array, base: Array, u: Array,
                  toe_off_ms: Array, toe_len: Array, hip_wf: Array, thigh_len: Array, shin_len: Array,
                  shape: Array = gs.TABLE) -> tuple[Array, Array, Array]:
    """Foot in heel-off: ball pinned, heel raised as :func:`heel_lift_at` asks, rolling onto the toes'
    tip late (what the legs do but for their rate limit, the table's ``lift_rate``).

    Returns ``(ankle_wf, pitch, toe_bend)``; the toe joint bends so the toes stay on the ground.
    Arguments broadcast over leading axes (``_wf`` arrays ``(..., 3)``, ``shape`` rows ``(..., K)``).
    """
    lead, (toe, yaw, anchor, knee0, base, u, toe_off, toe_len, hip, thigh, shin, shapes) = broadcast_rows(
        [(toe_anchor_wf, 1), (yaw, 0), (anchor_pitch, 0), (knee0, 0), (base, 0), (u, 0), (toe_off_ms, 1),
         (toe_len, 0), (hip_wf, 1), (thigh_len, 0), (shin_len, 0), (np.asarray(shape, dtype=float), 1)])
    ankle, pitch, angle = np.empty((u.size, 3)), np.empty(u.size), np.empty(u.size)
    _heel_off_foot_rows(toe, yaw, anchor, knee0, base, u, toe_off, toe_len, hip, thigh, shin, shapes, ankle,
                        pitch, angle, row_blocks(u.size))
    return ankle.reshape(*lead, 3), pitch.reshape(lead), angle.reshape(lead)


@jit_threaded
def _heel_off_foot_rows(toe: Array, yaw: Array, anchor: Array, knee0: Array, base: Array, u: Array,
                        toe_off: Array, toe_len: Array, hip: Array, thigh: Array, shin: Array, shapes: Array,
                        ankle: Array, pitch: Array, angle: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        rot, step, scratch = np.empty((3, 3)), np.empty(3), np.empty(3)
        lo, hi = block_span(block, blocks, u.size)
        for k in range(lo, hi):
            lift = heel_lift_at(hip[k], toe[k], yaw[k], anchor[k], knee0[k], base[k], u[k], toe_off[k],
                                toe_len[k], thigh[k], shin[k], shapes[k], rot, step, scratch)
            pitch[k], angle[k] = heel_off_ankle_into(toe[k], yaw[k], anchor[k], lift, toe_off[k],
                                                     toe_len[k], rot, step, ankle[k])


def lift_at_toe_off(lift: Array, t_from: Array, hips_wf: Array, cycle_s: Array, toe_anchor_wf: Array,
                    yaw: Array, anchor_pitch: Array, knee0: Array, base: Array, toe_off_ms: Array,
                    toe_len: Array, thigh_len: Array, shin_len: Array, shape: Array = gs.TABLE) -> Array:
    """Heel rise ``(N,)`` (radians) a heel-off foot reaches at toe off, from ``lift`` at leg phase time
    ``t_from`` ``(N,)``: it chases what :func:`heel_lift_at` asks for the hips ``hips_wf`` ``(N, M, 3)`` at
    ``M`` evenly spaced instants after ``t_from``, the last at toe off, at most as fast as the legs raise
    it (:func:`advance_lift`, cycles of ``cycle_s`` seconds). The swing is planned from this foot: planned
    from the unhurried rise (a brisk walker's heel 80 deg at toe off, where the legs got it to 68) its
    curves started above the foot, and the first frames of swing folded the knee 13-15 deg a frame.
    ``shape``: the heel-off's shape row ``(K,)`` or rows ``(N, K)``."""
    n = hips_wf.shape[0]
    rows = [np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), (n, *tail)))
            for a, tail in ((lift, ()), (t_from, ()), (cycle_s, ()), (toe_anchor_wf, (3,)), (yaw, ()),
                            (anchor_pitch, ()), (knee0, ()), (base, ()), (toe_off_ms, (3,)), (toe_len, ()),
                            (thigh_len, ()), (shin_len, ()))]
    out = np.empty(n)
    _chase_rows(np.ascontiguousarray(hips_wf, dtype=float), *rows, gs.rows_of(shape, n), out, row_blocks(n))
    return out


@jit_threaded
def _chase_rows(hips: Array, lift: Array, t_from: Array, cycle_s: Array, toe: Array, yaw: Array,
                anchor: Array, knee0: Array, base: Array, toe_off: Array, toe_len: Array, thigh: Array,
                shin: Array, shapes: Array, out: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        rot, step, scratch = np.empty((3, 3)), np.empty(3), np.empty(3)
        steps = hips.shape[1]
        lo, hi = block_span(block, blocks, hips.shape[0])
        for k in range(lo, hi):
            start, end = shapes[k, gs.HEEL_OFF_START], shapes[k, gs.HEEL_OFF_END]
            dt = (end - t_from[k]) / steps
            now = lift[k]
            for m in range(steps):
                u = (t_from[k] + (m + 1) * dt - start) / (end - start)
                want = heel_lift_at(hips[k, m], toe[k], yaw[k], anchor[k], knee0[k], base[k], u, toe_off[k],
                                    toe_len[k], thigh[k], shin[k], shapes[k], rot, step, scratch)
                now = advance_lift(now, want, dt * cycle_s[k], shapes[k])
            out[k] = now


@jit_inline
def advance_lift(lift: float, want: float, dt: float, shape: Array) -> float:
    """The heel rise ``lift`` moved toward ``want`` over ``dt`` seconds: up at most the table's
    ``lift_rate``, down at most its ``lower_share`` of that (a heel dropping at the full rate, as the
    pelvis rose or a step was replanned shorter, bent the knee 15 deg a frame)."""
    most = shape[gs.LIFT_RATE] * dt
    return lift + clip_value(want - lift, -shape[gs.LOWER_SHARE] * most, most)
