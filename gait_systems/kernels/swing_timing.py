"""Swing retiming: the swing's path walked at a pace that spreads the leg's joint motion (ours).

The spec's swing (§8) moves along its curves with the swing's progress ``u``
proportional to time. Where the path turns the leg fast (the knee folding to
lift a foot over a stair nose, unfolding to land after a high step) a joint
then turned over 10 degrees in a 60 Hz frame while elsewhere the leg idled
(issue 4). The step's path stays as planned (so its clearance does too); only
the time at which the foot reaches each point of it changes: the pace slows
where the joints turn fast and quickens where they do not.

A step's timing is stored as ``u - s`` at :data:`~gait_systems.kernels.curves.TIMING_KNOTS` + 1
evenly spaced swing times ``s`` (0 at both ends, zeros = the spec's even pace), read by
:func:`gait_systems.kernels.curves.timed_progress`.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import as_rows, jit, jit_inline
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.curves import TIMING_KNOTS as KNOTS
from gait_systems.kernels.frames import apply_into, yaw_pitch_into
from gait_systems.kernels.legs import leg_ik_into, swing_at, trim_swing_ankle_into
from gait_systems.kernels.swing import SWING_REACH

Array = np.ndarray

RETIME_FROM = np.radians(540.0)
"""Joint rate (rad/s; 9 deg a 60 Hz frame) at the even pace below which a step keeps the spec's even
pace (and the planning its time): the retiming is for swings near issue 4's 10 deg a frame. At 7 deg
the toes' return alone retimed level walking's swings and the knee's swing peak came late (88 % of the
cycle, people's 72; ours 78 % at the even pace); from 8 to 9 the test lanes keep their figures and a
crowd on hills retimes fewer swings (0.74 -> 0.47 ms a frame at 1,000 walkers)."""

PACE_RANGE = (0.4, 2.5)
"""Least and most pace of the foot along its path, as multiples of the even pace."""

PACE_INTERVALS = KNOTS
"""Swing intervals the pace is found on, those of the stored table, so the feet walk the pace found
exactly: the planning's 50 samples, two or three per 60 Hz frame. At 25 the knee, unfolding fastest in
the first half of the swing's last interval, turned 11.2 deg in a brisk walker's last frame of swing on
stairs for a planned 9.0."""

ROUNDS = 4
"""Rounds of :func:`swing_pace`'s pace correction."""

BLENDS = (1.0, 0.75, 0.5, 0.25)
"""Shares of the retiming (blended with the even pace) :func:`swing_pace` tries, largest first."""

REACH_SLACK = 1e-3
"""Metres the retimed foot may pass beyond the reach the even pace keeps."""

_S = np.linspace(0.0, 1.0, KNOTS + 1)


_ROW_KEYS = ("swing_start_wf", "foothold_wf", "swing_ground_y", "swing_height", "swing_rotation",
             "swing_start_yaw", "foothold_yaw", "swing_toe_bend")
"""Swing rows (:func:`gait_systems.kernels.legs.swing_heel`'s) the kernels read, in their order."""


def joint_turns(rows: dict[str, Array], hip_wf: Array, u: Array, hip_z_wf: Array, thigh_len: Array,
                shin_len: Array, heel_off_ms: Array, toe_off_ms: Array) -> tuple[Array, Array]:
    """Largest turn ``(N, S-1)`` (radians) of thigh, knee, ankle or toes between neighbouring samples of
    a swing whose foot is at progress ``u`` ``(N, S)`` while the hip is at ``hip_wf`` ``(N, S, 3)``,
    and the ankle target's distance ``(N, S)`` beyond the swing's reach (negative within)."""
    n, s = hip_wf.shape[:2]
    turn, over = np.empty((n, s - 1)), np.empty((n, s))
    _turn_rows(*(as_rows(rows[k]) for k in _ROW_KEYS), as_rows(hip_z_wf), as_rows(hip_wf),
               as_rows(thigh_len), as_rows(shin_len), as_rows(heel_off_ms), as_rows(toe_off_ms),
               as_rows(np.broadcast_to(u, (n, s))), gs.rows_of(rows.get("swing_shape", gs.TABLE), n), turn,
               over)
    return turn, over


def swing_pace(rows: dict[str, Array], hip_wf: Array, hip_z_wf: Array, thigh_len: Array,
               shin_len: Array, heel_off_ms: Array, toe_off_ms: Array, swing_s: Array) -> Array:
    """Swing progress ``(N, S')`` at ``S'`` evenly spaced swing times, from push-off to landing, of
    planned steps walked at an even joint rate.

    ``hip_wf`` ``(N, S, 3)``: the hips at ``S`` evenly spaced times; every
    ``(S - 1) / (S' - 1)``-th is used, about :data:`PACE_INTERVALS` intervals.
    ``swing_s`` ``(N,)``: the swings' durations, seconds. A step whose joints
    turn slower than :data:`RETIME_FROM` at the even pace keeps it. Else, starting from the even
    pace, each of :data:`ROUNDS` walks the foot's path at the current pace,
    measures the leg's largest joint turn between samples (:func:`joint_turns`)
    and scales the pace there by the square root of the mean turn over that
    turn (within :data:`PACE_RANGE`; the root damps the rounds, as the moving
    hip turns the leg at any pace). Of that pace's :data:`BLENDS` with the even
    one, each step keeps the largest whose largest joint turn is less than the
    even pace's and that keeps the foot within the leg's reach wherever the
    even pace does (the retimed foot meets the hips elsewhere on its path, and
    near a straight knee the rounds can overshoot); the even pace is the
    fallback, so no step turns a joint faster than the spec's. Rows are
    independent; one compiled loop.
    """
    n, s = hip_wf.shape[:2]
    stride = max((s - 1) // PACE_INTERVALS, 1)
    while (s - 1) % stride:
        stride -= 1
    hip_wf = hip_wf[:, ::stride]
    out = np.empty(hip_wf.shape[:2])
    _pace_rows(*(as_rows(rows[k]) for k in _ROW_KEYS), as_rows(hip_z_wf), as_rows(hip_wf),
               as_rows(thigh_len), as_rows(shin_len), as_rows(heel_off_ms), as_rows(toe_off_ms),
               as_rows(swing_s), gs.rows_of(rows.get("swing_shape", gs.TABLE), n), out)
    return out


_BLENDS = np.array(BLENDS)
_SLOWEST, _FASTEST = PACE_RANGE


@jit_inline
def _angle_of(a: Array, b: Array, lengths: float) -> float:
    """Angle between two ``(3,)`` vectors whose lengths multiply to ``lengths``, radians."""
    return math.acos(min(max((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / lengths, -1.0), 1.0))


@jit_inline
def _turns_at(i: int, start: Array, target: Array, ground_y: Array, height: Array, rotation: Array,
              start_yaw: Array, target_yaw: Array, toe_bend: Array, hip_z: Array, hip: Array, thigh: Array,
              shin: Array, heel_off: Array, toe_off: Array, u: Array, shapes: Array, turn: Array,
              over: Array) -> None:
    """:func:`joint_turns` of step ``i`` of the rows at progress ``u`` ``(S,)`` into ``turn`` ``(S-1,)``
    and ``over`` ``(S,)``."""
    heel, rot, step, ankle_target = np.empty(3), np.empty((3, 3)), np.empty(3), np.empty(3)
    pole, knee, ankle, hinge = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    thigh_v, shin_v, foot_v, prev_thigh = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    heel_to_toe = np.empty(3)
    for c in range(3):
        heel_to_toe[c] = toe_off[i, c] - heel_off[i, c]
    foot = math.sqrt(heel_to_toe[0] ** 2 + heel_to_toe[1] ** 2 + heel_to_toe[2] ** 2)
    reach = (thigh[i] + shin[i]) * SWING_REACH
    prev_knee = prev_ankle = prev_bend = 0.0
    for k in range(u.size):
        pitch, yaw, bend = swing_at(start[i], target[i], ground_y[i], height[i], rotation[i], start_yaw[i],
                                    target_yaw[i], toe_bend[i], u[k], hip_z[i], shapes[i], heel)
        yaw_pitch_into(yaw, pitch, rot)
        apply_into(rot, heel_off[i], step)
        for c in range(3):
            ankle_target[c] = heel[c] - step[c]
        trim_swing_ankle_into(hip[i, k], ankle_target, thigh[i], shin[i], u[k], shapes[i])
        leg_ik_into(hip[i, k], ankle_target, yaw, thigh[i], shin[i], pole, knee, ankle, hinge)
        apply_into(rot, heel_to_toe, foot_v)
        for c in range(3):
            thigh_v[c], shin_v[c] = knee[c] - hip[i, k, c], ankle[c] - knee[c]
        # the IK keeps the bones' lengths, so the angles need no norms
        knee_a = _angle_of(thigh_v, shin_v, thigh[i] * shin[i])
        ankle_a = _angle_of(shin_v, foot_v, shin[i] * foot)
        dx, dy, dz = (ankle_target[0] - hip[i, k, 0], ankle_target[1] - hip[i, k, 1],
                      ankle_target[2] - hip[i, k, 2])
        over[k] = math.sqrt(dx * dx + dy * dy + dz * dz) - reach
        if k > 0:
            swung = _angle_of(thigh_v, prev_thigh, thigh[i] * thigh[i])
            turn[k - 1] = max(max(swung, abs(knee_a - prev_knee)), max(abs(ankle_a - prev_ankle),
                                                                       abs(bend - prev_bend)))
        prev_knee, prev_ankle, prev_bend = knee_a, ankle_a, bend
        for c in range(3):
            prev_thigh[c] = thigh_v[c]


@jit
def _turn_rows(start: Array, target: Array, ground_y: Array, height: Array, rotation: Array, start_yaw: Array,
               target_yaw: Array, toe_bend: Array, hip_z: Array, hip: Array, thigh: Array, shin: Array,
               heel_off: Array, toe_off: Array, u: Array, shapes: Array, turn: Array, over: Array) -> None:
    for i in range(hip.shape[0]):
        _turns_at(i, start, target, ground_y, height, rotation, start_yaw, target_yaw, toe_bend, hip_z, hip,
                  thigh, shin, heel_off, toe_off, u[i], shapes, turn[i], over[i])


@jit_inline
def _progress_into(pace: Array, out: Array) -> None:
    """Swing progress ``(S,)`` at evenly spaced times from the pace ``(S-1,)`` between them."""
    out[0] = 0.0
    for k in range(pace.size):
        out[k + 1] = out[k] + pace[k]
    total = out[-1]
    for k in range(out.size):
        out[k] /= total


@jit
def _pace_rows(start: Array, target: Array, ground_y: Array, height: Array, rotation: Array, start_yaw: Array,
               target_yaw: Array, toe_bend: Array, hip_z: Array, hip: Array, thigh: Array, shin: Array,
               heel_off: Array, toe_off: Array, swing_s: Array, shapes: Array, out: Array) -> None:
    s = hip.shape[1]
    even = np.empty(s)
    for k in range(s):
        even[k] = k / (s - 1)
    pace, progress, trial = np.empty(s - 1), np.empty(s), np.empty(s)
    turn, over, allowed = np.empty(s - 1), np.empty(s), np.empty(s)
    for i in range(hip.shape[0]):
        _turns_at(i, start, target, ground_y, height, rotation, start_yaw, target_yaw, toe_bend, hip_z, hip,
                  thigh, shin, heel_off, toe_off, even, shapes, turn, over)
        best_turn = turn.max()
        if best_turn * (s - 1) < RETIME_FROM * swing_s[i]:  # slow enough at the even pace
            out[i] = even
            continue
        for k in range(s):
            allowed[k] = max(over[k], 0.0) + REACH_SLACK
        pace[:] = 1.0
        for r in range(ROUNDS):
            if r > 0:
                _progress_into(pace, progress)
                _turns_at(i, start, target, ground_y, height, rotation, start_yaw, target_yaw, toe_bend,
                          hip_z, hip, thigh, shin, heel_off, toe_off, progress, shapes, turn, over)
            mean = turn.mean()
            for k in range(s - 1):
                pace[k] = min(max(pace[k] * math.sqrt(mean / max(turn[k], 1e-9)), _SLOWEST), _FASTEST)
            scale = pace.mean()
            for k in range(s - 1):
                pace[k] /= scale
        _progress_into(pace, progress)
        best = 0.0
        for share in _BLENDS:  # the largest share that fits and turns the joints less than the even pace
            for k in range(s):
                trial[k] = even[k] + (progress[k] - even[k]) * share
            _turns_at(i, start, target, ground_y, height, rotation, start_yaw, target_yaw, toe_bend, hip_z,
                      hip, thigh, shin, heel_off, toe_off, trial, shapes, turn, over)
            fits = True
            for k in range(s):
                fits = fits and over[k] <= allowed[k]
            if fits and turn.max() < best_turn:
                best = share
                break
        for k in range(s):
            out[i, k] = even[k] + (progress[k] - even[k]) * best


def timing_table(progress: Array) -> Array:
    """Timing tables ``(N, KNOTS + 1)`` (``u - s`` at the knots) of swing progress ``(N, S)`` at evenly
    spaced times."""
    if progress.shape[1] == KNOTS + 1:  # the pace's samples are the knots
        table = progress - _S
    else:
        times = np.linspace(0.0, 1.0, progress.shape[1])
        table = np.empty((progress.shape[0], KNOTS + 1))
        for i in range(progress.shape[0]):
            table[i] = np.interp(_S, times, progress[i]) - _S
    table[:, 0] = table[:, -1] = 0.0
    return table
