"""Pose output: posed canonical joints to world matrices (batched over walkers)."""

from __future__ import annotations

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.frames import apply, frame_delta, yaw_pitch_matrix

Array = np.ndarray


LEG_JOINTS = {name: np.array([CJ[f"{name}.L"], CJ[f"{name}.R"]]) for name in ("thigh", "shin", "foot", "toe")}
"""Canonical rows of each leg joint, left and right."""


def pose_legs(pos: Array, rot: Array, knee: Array, ankle: Array, hinge: Array, foot_yaw: Array,
              foot_pitch: Array, toe_bend: Array, rest_rel: Array, rest_frames: Array) -> None:
    """Write thigh, shin, foot and toe joints into ``pos``/``rot`` (in place; hips row set), both legs
    in each numpy call.

    Args:
        pos, rot: ``(W, 21, 3)`` / ``(W, 21, 3, 3)`` walker-frame joints and deltas.
        knee, ankle, hinge: ``(W, 2, 3)`` IK results.
        foot_yaw, foot_pitch, toe_bend: ``(W, 2)`` radians.
        rest_rel: ``(W, 21, 3)`` rest positions relative to the hips.
        rest_frames: ``(W, 2, 4, 3, 3)`` rest bone frames (thigh, shin, upper arm, forearm; see
            :data:`gait_systems.pool.SCHEMA` ``rest_bone_frames_ms``).
    """
    hips = CJ["hips"]
    th, sh, ft, to = (LEG_JOINTS[n] for n in ("thigh", "shin", "foot", "toe"))
    thigh = pos[:, hips, None] + apply(rot[:, hips, None], rest_rel[:, th] - rest_rel[:, hips, None])
    pos[:, th], pos[:, sh], pos[:, ft] = thigh, knee, ankle
    bones = frame_delta(rest_frames[:, :, :2], np.stack([knee - thigh, ankle - knee], axis=2),
                        hinge[:, :, None])
    rot[:, th], rot[:, sh] = bones[:, :, 0], bones[:, :, 1]
    foot = yaw_pitch_matrix(foot_yaw, foot_pitch)
    rot[:, ft] = foot
    pos[:, to] = ankle + apply(foot, rest_rel[:, to] - rest_rel[:, ft])
    rot[:, to] = yaw_pitch_matrix(foot_yaw, foot_pitch + toe_bend)


def canonical_world_matrices(pos_wf: Array, rot_wf: Array, rest_rot_ms: Array | None, origin_ws: Array,
                             heading: Array, out: Array | None = None) -> Array:
    """World matrices ``(W, 21, 4, 4)`` of the canonical joints.

    ``G = [Ry(heading) @ delta @ rest_rot | Ry(heading) @ p_wf + origin]``.

    Args:
        pos_wf: ``(W, 21, 3)`` joint positions, walker frame.
        rot_wf: ``(W, 21, 3, 3)`` delta rotations, walker frame.
        rest_rot_ms: ``(W, 21, 3, 3)`` rest global linear parts; None where they are all the identity
            (as in the shipped characters): the product with them is then skipped (the same result
            for finite poses, at half the cost).
        origin_ws: ``(W, 3)`` walker frame origins; heading ``(W,)`` radians.
        out: where to write them (float32 for a model whose joints are the canonical ones, in
            order: computed in float64, rounded once); default a new float64 array.
    """
    # Ry(heading) written out (rows [c 0 s], [0 1 0], [-s 0 c]): a broadcast (W, 1) @ (W, 21) matmul
    # of 3 x 3 matrices costs several times the plain products.
    c, s = np.cos(heading)[:, None, None], np.sin(heading)[:, None, None]
    m = rot_wf if rest_rot_ms is None else rot_wf @ rest_rot_ms
    out = np.empty((*pos_wf.shape[:2], 4, 4)) if out is None else out
    out[..., 0, :3] = c * m[..., 0, :] + s * m[..., 2, :]
    out[..., 1, :3] = m[..., 1, :]
    out[..., 2, :3] = c * m[..., 2, :] - s * m[..., 0, :]
    c, s = c[..., 0], s[..., 0]
    out[..., 0, 3] = c * pos_wf[..., 0] + s * pos_wf[..., 2] + origin_ws[:, None, 0]
    out[..., 1, 3] = pos_wf[..., 1] + origin_ws[:, None, 1]
    out[..., 2, 3] = c * pos_wf[..., 2] - s * pos_wf[..., 0] + origin_ws[:, None, 2]
    out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
    return out
