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

All rotations are walker-frame deltas applied to the rest orientations. The trunk is posed in the
walker frame's heading (the hips turned back by the body's yaw offset) and then turned with the pelvis
by that offset about the hips, whose row (the legs') is read, never written.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, jit_inline, jit_threaded, row_blocks
from engine.maths.roots import regula_falsi_at
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.frames import (
    apply_into,
    axis_angle_into,
    frame_delta_into,
    offset_into,
    yaw_roll_pitch_into,
    yawed,
)

Array = np.ndarray

ARM_JOINTS = {name: np.array([CJ[f"{name}.L"], CJ[f"{name}.R"]])
              for name in ("shoulder", "upper_arm", "forearm", "hand")}
"""Canonical rows of each arm joint, left and right."""

UPPER_JOINTS = np.array([i for name, i in CJ.items()
                         if name.split(".")[0] not in ("hips", "thigh", "shin", "foot", "toe")])
"""Canonical joints the upper body poses (trunk, head, arms): its rows of the pose, whose other rows (the
hips and the legs) are the legs stage's (:data:`gait_systems.pool.SCHEMA`)."""

SIDE_SIGN = np.array([1.0, -1.0])
"""Sign of the arm abduction (roll) per side, left and right."""


def trunk_bend(pelvic_list: Array, lengths: Array) -> Array:
    """Spine and chest bend ``alpha`` ``(W,)`` that puts the neck above the pelvis (fig. 6.16): the root
    of :func:`_neck_offset` by Regula Falsi in [-0.6, 0.6] rad, one compiled loop over the walkers.

    Args:
        pelvic_list: ``(W,)`` pelvic list theta, radians.
        lengths: ``(W, 3)`` hips->spine, spine->chest, chest->neck lengths.
    """
    th, lengths = as_rows(pelvic_list), as_rows(lengths)
    out = np.empty(th.size)
    _bend_rows(th, lengths, out, row_blocks(th.size))
    return out


@jit_inline
def _neck_offset(alpha: float, body: tuple[float, float, float, float]) -> float:
    """Sideways offset of the neck from above the pelvis for a spine and chest bent by ``alpha``, of a
    body ``(pelvic list, hips->spine, spine->chest, chest->neck)``."""
    th, l1, l2, l3 = body
    return l1 * math.sin(th) + l2 * math.sin(th + alpha) + l3 * math.sin(th + 2 * alpha)


@jit_threaded
def _bend_rows(th: Array, lengths: Array, out: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        lo, hi = block_span(block, blocks, th.size)
        for w in range(lo, hi):
            out[w] = regula_falsi_at(_neck_offset, (th[w], lengths[w, 0], lengths[w, 1], lengths[w, 2]),
                                     -0.6, 0.6, 1e-7, 12)


def pose_upper_body(pos: Array, rot: Array, angles: Array, lean: Array, spread: Array,
                    elbow_min: Array, shoulder_swing: Array, elbow_swing: Array, rest_rel: Array,
                    trunk_lengths: Array, arm_hang: Array, arm_hinge: Array, arm_flexion: Array,
                    arm_lengths: Array, rest_frames: Array, yaw_offset: Array) -> None:
    """Write the trunk, head and arm joints (:data:`UPPER_JOINTS`) into ``pos`` ``(W, 21, 3)`` and ``rot``
    ``(W, 21, 3, 3)``.

    Args:
        pos, rot: canonical joint positions / delta rotations, walker frame;
            the hips row must be set (it is read only); the upper rows are written in place.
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
        yaw_offset: ``(W,)`` the body's yaw against the walker frame's heading (the pool's
            ``steer_yaw_offset``): the trunk is posed on the hips turned back by it, then turned by it
            about the hips.
    """
    alpha = trunk_bend(angles[:, 1], trunk_lengths)
    _pose_upper_body(pos, rot, *(as_rows(a) for a in (
        angles, alpha, lean, spread, elbow_min, shoulder_swing, elbow_swing, rest_rel, arm_hang, arm_hinge,
        arm_flexion, arm_lengths, rest_frames, yaw_offset)), row_blocks(pos.shape[0]))


_CHAIN = tuple(CJ[name] for name in ("hips", "spine", "chest", "neck", "head"))
_UPPER = tuple(int(j) for j in UPPER_JOINTS)
_SHOULDER, _UPPER_ARM, _FOREARM, _HAND = (tuple(int(j) for j in ARM_JOINTS[n])
                                          for n in ("shoulder", "upper_arm", "forearm", "hand"))


@jit_threaded
def _pose_upper_body(pos: Array, rot: Array, angles: Array, alpha: Array, lean: Array, spread: Array,
                     elbow_min: Array, shoulder_swing: Array, elbow_swing: Array, rest_rel: Array,
                     arm_hang: Array, arm_hinge: Array, arm_flexion: Array, arm_lengths: Array,
                     rest_frames: Array, yaw: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        deltas = np.empty((5, 3, 3))
        hips_rot = np.empty((3, 3))  # the hips' rotation in the frame's heading
        swing, bend = np.empty((3, 3)), np.empty((3, 3))
        vectors = np.empty((4, 3))
        upper, hinge, hung, fore = vectors[0], vectors[1], vectors[2], vectors[3]
        hips, chest = _CHAIN[0], _CHAIN[2]
        lo, hi = block_span(block, blocks, pos.shape[0])
        for w in range(lo, hi):
            hips_rot[:, :] = rot[w, hips]
            if yaw[w] != 0.0:
                _turn_rotation(hips_rot, math.cos(-yaw[w]), math.sin(-yaw[w]))
            r, th, a, ln = angles[w, 0], angles[w, 1], alpha[w], lean[w]
            roll_chest = th + 2 * a
            # Spine, chest, neck, head and shoulder deltas (the head stays level).
            yaw_roll_pitch_into(r / 3, th + a, -0.5 * ln, deltas[0])
            yaw_roll_pitch_into(-r / 3, roll_chest, -ln, deltas[1])
            yaw_roll_pitch_into(-r / 2, 0.5 * roll_chest, -0.5 * ln, deltas[2])
            yaw_roll_pitch_into(0.0, 0.0, 0.0, deltas[3])
            yaw_roll_pitch_into(-r, roll_chest, -ln, deltas[4])
            offset_into(pos[w, hips], hips_rot, rest_rel[w, _CHAIN[1]], rest_rel[w, hips], pos[w, _CHAIN[1]])
            for link in range(1, 4):
                parent, child = _CHAIN[link], _CHAIN[link + 1]
                offset_into(pos[w, parent], deltas[link - 1], rest_rel[w, child], rest_rel[w, parent],
                            pos[w, child])
            for link in range(4):
                rot[w, _CHAIN[link + 1]] = deltas[link]
            for side in range(2):
                sh, ua, fa, hd = _SHOULDER[side], _UPPER_ARM[side], _FOREARM[side], _HAND[side]
                offset_into(pos[w, chest], rot[w, chest], rest_rel[w, sh], rest_rel[w, chest], pos[w, sh])
                rot[w, sh] = deltas[4]
                offset_into(pos[w, sh], deltas[4], rest_rel[w, ua], rest_rel[w, sh], pos[w, ua])
                yaw_roll_pitch_into(0.0, SIDE_SIGN[side] * spread[w], shoulder_swing[w, side], swing)
                apply_into(swing, arm_hang[w, side, 0], upper)
                apply_into(swing, arm_hinge[w, side], hinge)
                flex = max(arm_flexion[w, side] + elbow_swing[w, side], elbow_min[w])
                axis_angle_into(hinge[0], hinge[1], hinge[2], flex - arm_flexion[w, side], bend)
                apply_into(swing, arm_hang[w, side, 1], hung)
                apply_into(bend, hung, fore)
                for i in range(3):
                    pos[w, fa, i] = pos[w, ua, i] + arm_lengths[w, side, 0] * upper[i]
                    pos[w, hd, i] = pos[w, fa, i] + arm_lengths[w, side, 1] * fore[i]
                frame_delta_into(rest_frames[w, side, 2], upper, hinge, rot[w, ua])
                frame_delta_into(rest_frames[w, side, 3], fore, hinge, rot[w, fa])
                rot[w, hd] = rot[w, fa]
            if yaw[w] != 0.0:  # turned with the pelvis about the hips
                c, s = math.cos(yaw[w]), math.sin(yaw[w])
                for j in _UPPER:
                    _turn_rotation(rot[w, j], c, s)
                    x, z = yawed(pos[w, j, 0] - pos[w, hips, 0], pos[w, j, 2] - pos[w, hips, 2], c, s)
                    pos[w, j, 0], pos[w, j, 2] = pos[w, hips, 0] + x, pos[w, hips, 2] + z


@jit_inline
def _turn_rotation(rot: Array, c: float, s: float) -> None:
    """``rot`` ``(3, 3)`` left-multiplied in place by ``Ry`` of the angle of cosine ``c`` and sine ``s``."""
    for k in range(3):
        rot[0, k], rot[2, k] = yawed(rot[0, k], rot[2, k], c, s)
