"""Walking up and down slopes (ours, beyond the spec; issue 6's steep-slope ankle).

The spec keys the double-support pelvis minimum at the previous mid-stance
height less the vertical amplitude, and lowers it only for lower footholds. Up
a slope the new mid-stance key lies a step's rise higher, so the pelvis sinks
into double support and then climbs the whole rise during the new stance: the
landing knee folds (54 deg on a 10 deg ramp) and the shin of both stance legs
leans far over the foot (stance dorsiflexion up to 38 deg on 10 deg, 46 on 20).
People climbing raise the body steadily instead. Here the minimum sits at the
mean of the two mid-stance heights less the vertical amplitude whatever the
ground does; the double-support reach drop still lowers it where a leg would
not reach.
"""

from __future__ import annotations

import numpy as np

from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.ik import solve_two_bone_ik

Array = np.ndarray


def double_support_height(ms_other_y: Array, ms_new_y: Array, vertical: Array) -> Array:
    """Height ``(N,)`` of the double-support pelvis key between two mid-stance keys' heights ``(N,)``.

    Args:
        ms_other_y: previous mid-stance key height (the stance leg about to push off), metres.
        ms_new_y: new mid-stance key height (above the coming foothold), metres.
        vertical: ``(N,)`` pelvis vertical amplitude, metres.
    """
    return 0.5 * (ms_other_y + ms_new_y) - vertical


MAX_STANCE_DORSIFLEXION = np.radians(25.0)
"""Most dorsiflexion (shin forward over the foot) a foot in heel-off is left at, radians: the upper end
of uphill walking's stance peak (15-25 deg on 10 deg, 25-30 on 20; McIntosh et al. 2006) and above
level walking's (ours 23 deg), so level gait is unchanged."""

LIFT_STEPS = np.radians(np.arange(0.0, 41.0, 5.0))
"""Extra heel lifts tried (radians about the pinned toes), least first."""

REACH_SHARE = 0.99
"""Share of thigh + shin beyond which a heel-off ankle counts as out of reach (lifted too)."""

LIFT_RATE = np.radians(120.0)
"""Fastest change of the extra lift, rad/s (2 deg a 60 Hz frame): the knee, which bends as the ankle
rises, stays well under 10 deg a frame."""


def dorsiflexion(hip_wf: Array, ankle_wf: Array, yaw: Array, pitch: Array, thigh: Array,
                 shin: Array) -> Array:
    """Ankle dorsiflexion ``(...)`` (foot pitch minus the shin's forward lean) of legs reaching from
    ``hip_wf`` to ``ankle_wf`` ``(..., 3)``, in each foot's own sagittal plane, radians."""
    forward = np.stack([np.cos(yaw), np.zeros_like(yaw), -np.sin(yaw)], axis=-1)
    knee, ankle, _ = solve_two_bone_ik(hip_wf, ankle_wf, thigh, shin, forward)
    leg = ankle - knee
    return pitch - np.arctan2(np.sum(leg * forward, axis=-1), -leg[..., 1])


def limit_heel_off_dorsiflexion(hip_wf: Array, toe_anchor_wf: Array, yaw: Array, pitch: Array,
                                lift: Array, max_change: float, time_left: Array, toe_off_ms: Array,
                                thigh: Array, shin: Array) -> tuple[Array, Array, Array]:
    """Heel-off feet ``(N,)`` raised further about their pinned toes where the shin would lean more
    than :data:`MAX_STANCE_DORSIFLEXION` over them or the leg would not reach (steep slopes: the heel
    rises earlier, as people's does), moving toward that lift by at most ``max_change``.

    Args:
        hip_wf: ``(N, 3)`` hip joints; toe_anchor_wf: ``(N, 3)`` pinned toe points.
        yaw, pitch: ``(N,)`` foot yaw and heel-off pitch of the stride curve, radians.
        lift: ``(N,)`` the extra lift of the previous sub-step (0 at heel-off's start), radians.
        max_change: most the lift may change in this sub-step, radians.
        time_left: ``(N,)`` seconds to toe off: the lift is back to 0 by then at :data:`LIFT_RATE`, so
            the swing starts from the stride curve's foot it was planned from.
        toe_off_ms: ``(N, 3)`` toe point minus ankle in the rest foot; thigh, shin: ``(N,)``.

    Returns:
        ``(ankle_wf (N, 3), pitch (N,), lift (N,))``: the wanted lift is the least (interpolated
        between :data:`LIFT_STEPS`) that brings the ankle to the limit, or the largest tried.
    """
    trial = pitch[:, None] - LIFT_STEPS  # (N, K)
    k = LIFT_STEPS.size
    ankle = toe_anchor_wf[:, None] - apply(yaw_pitch_matrix(np.repeat(yaw[:, None], k, 1), trial),
                                           toe_off_ms[:, None])
    over = dorsiflexion(hip_wf[:, None], ankle, yaw[:, None], trial, thigh[:, None],
                        shin[:, None]) - MAX_STANCE_DORSIFLEXION
    # An ankle out of reach (the leg straight, its shin leaning less than it will) counts as over.
    stretch = np.linalg.norm(ankle - hip_wf[:, None], axis=-1) - REACH_SHARE * (thigh + shin)[:, None]
    over = np.maximum(over, stretch)
    ok = over <= 0.0
    first = np.where(np.any(ok, axis=1), np.argmax(ok, axis=1), k - 1)
    rows = np.arange(pitch.size)
    prev = np.maximum(first - 1, 0)
    hi, lo = over[rows, prev], over[rows, first]
    share = np.where((first > 0) & (hi > lo), hi / np.where(hi > lo, hi - lo, 1.0), 0.0)
    want = LIFT_STEPS[prev] + np.clip(share, 0.0, 1.0) * (LIFT_STEPS[first] - LIFT_STEPS[prev])
    want = np.minimum(want, np.maximum(LIFT_RATE * time_left - max_change, 0.0))
    lift = lift + np.clip(want - lift, -max_change, max_change)
    new_pitch = pitch - lift
    return toe_anchor_wf - apply(yaw_pitch_matrix(yaw, new_pitch), toe_off_ms), new_pitch, lift
