"""Trunk, head and arms (GAIT_SPEC §11), batched over walkers.

* Horizontal plane: the shoulders turn against the pelvis with the same
  amplitude; the difference is spread evenly over spine, chest and shoulder
  joints; neck and head turn back so the head faces forward.
* Frontal plane: spine and chest bend by ``alpha`` each so the neck sits
  above the pelvis, ``l1 sin(theta) + l2 sin(theta + alpha) + l3 sin(theta + 2 alpha) = 0``
  for pelvic list ``theta`` (solved by Regula Falsi); neck and head bring
  the head back to vertical.
* Sagittal: the trunk leans forward by the lean parameter (half at the spine,
  the rest at the chest); the neck and head return the head to level.
* Arms: hung by IK once (the rig), then each frame the hung arm is kept
  facing the walking direction (undoing pelvic rotation and list), abducted
  by the spread and swung at shoulder and elbow by the two arm curves.

All rotations are walker-frame deltas applied to the rest orientations.
"""

from __future__ import annotations

import numpy as np

from engine.maths.roots import regula_falsi
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.frames import apply, axis_angle_matrix, frame_delta, yaw_roll_pitch_matrix

Array = np.ndarray

ARM_JOINTS = {name: np.array([CJ[f"{name}.L"], CJ[f"{name}.R"]])
              for name in ("shoulder", "upper_arm", "forearm", "hand")}
"""Canonical rows of each arm joint, left and right."""

SIDE_SIGN = np.array([1.0, -1.0])
"""Sign of the arm abduction (roll) per side, left and right."""


def trunk_bend(pelvic_list: Array, lengths: Array) -> Array:
    """Spine and chest bend ``alpha`` ``(W,)`` that puts the neck above the pelvis (fig. 6.16).

    Args:
        pelvic_list: ``(W,)`` pelvic list theta, radians.
        lengths: ``(W, 3)`` hips->spine, spine->chest, chest->neck lengths.
    """
    th = pelvic_list
    l1, l2, l3 = lengths[:, 0], lengths[:, 1], lengths[:, 2]

    def f(alpha: Array) -> Array:
        return l1 * np.sin(th) + l2 * np.sin(th + alpha) + l3 * np.sin(th + 2 * alpha)

    alpha, _ = regula_falsi(f, np.full_like(th, -0.6), np.full_like(th, 0.6), tol=1e-7, max_iter=12)
    return alpha


def pose_upper_body(pos: Array, rot: Array, angles: Array, lean: Array, spread: Array,
                    elbow_min: Array, shoulder_swing: Array, elbow_swing: Array, rest_rel: Array,
                    trunk_lengths: Array, arm_hang: Array, arm_hinge: Array, arm_flexion: Array,
                    arm_lengths: Array, rest_frames: Array) -> None:
    """Write trunk, head and arm joints into ``pos`` ``(W, 21, 3)`` and ``rot`` ``(W, 21, 3, 3)``.

    Args:
        pos, rot: canonical joint positions / delta rotations, walker frame;
            the hips row must be set; the rest is written in place.
        angles: ``(W, 3)`` pelvic rotation, list, tilt (radians).
        lean: ``(W,)`` forward trunk lean; spread ``(W,)`` arm abduction;
            elbow_min ``(W,)`` least elbow flexion (radians).
        shoulder_swing, elbow_swing: ``(W, 2)`` arm curve values (left, right), radians.
        rest_rel: ``(W, 21, 3)`` rest joint positions relative to the hips (model space).
        trunk_lengths: ``(W, 3)``.
        arm_hang: ``(W, 2, 2, 3)`` hung upper-arm and forearm directions.
        arm_hinge: ``(W, 2, 3)`` hung elbow hinges; arm_flexion ``(W, 2)`` their flexion.
        arm_lengths: ``(W, 2, 2)`` upper-arm and forearm lengths.
        rest_frames: ``(W, 2, 4, 3, 3)`` rest bone frames (thigh, shin, upper arm, forearm; see
            :data:`gait_systems.pool.SCHEMA` ``rest_bone_frames_ms``).
    """
    r, th = angles[:, 0], angles[:, 1]
    alpha = trunk_bend(th, trunk_lengths)
    roll_chest = th + 2 * alpha
    zero = np.zeros_like(r)
    # Spine, chest, neck, head and shoulder deltas in one call (the head stays level).
    yaw = np.stack([r / 3, -r / 3, -r / 2, zero, -r], axis=1)
    roll = np.stack([th + alpha, roll_chest, 0.5 * roll_chest, zero, roll_chest], axis=1)
    pitch = np.stack([-0.5 * lean, -lean, -0.5 * lean, zero, -lean], axis=1)
    deltas = yaw_roll_pitch_matrix(yaw, roll, pitch)
    chain = [CJ[name] for name in ("hips", "spine", "chest", "neck", "head")]
    parents = np.concatenate([rot[:, chain[0], None], deltas[:, :3]], axis=1)
    offsets = apply(parents, rest_rel[:, chain[1:]] - rest_rel[:, chain[:-1]])
    for link, c in enumerate(chain[1:]):
        pos[:, c] = pos[:, chain[link]] + offsets[:, link]
    rot[:, chain[1:]] = deltas[:, :4]
    shoulder_rot = deltas[:, 4]
    chest = CJ["chest"]
    sh, ua, fa, hd = (ARM_JOINTS[n] for n in ("shoulder", "upper_arm", "forearm", "hand"))
    pos[:, sh] = pos[:, chest, None] + apply(rot[:, chest, None], rest_rel[:, sh] - rest_rel[:, chest, None])
    rot[:, sh] = shoulder_rot[:, None]
    pos[:, ua] = pos[:, sh] + apply(shoulder_rot[:, None], rest_rel[:, ua] - rest_rel[:, sh])
    swing = yaw_roll_pitch_matrix(zero[:, None], SIDE_SIGN * spread[:, None], shoulder_swing)
    upper = apply(swing, arm_hang[:, :, 0])
    hinge = apply(swing, arm_hinge)
    flex = np.maximum(arm_flexion + elbow_swing, elbow_min[:, None])
    fore = apply(axis_angle_matrix(hinge, flex - arm_flexion), apply(swing, arm_hang[:, :, 1]))
    pos[:, fa] = pos[:, ua] + arm_lengths[:, :, 0, None] * upper
    pos[:, hd] = pos[:, fa] + arm_lengths[:, :, 1, None] * fore
    bones = frame_delta(rest_frames[:, :, 2:], np.stack([upper, fore], axis=2), hinge[:, :, None])
    rot[:, ua], rot[:, fa], rot[:, hd] = bones[:, :, 0], bones[:, :, 1], bones[:, :, 1]
