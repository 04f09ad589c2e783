"""Pose output: posed canonical joints to world matrices (batched over walkers, compiled loops)."""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, jit_threaded, row_blocks
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.frames import frame_delta_into, offset_into, yaw_pitch_into

Array = np.ndarray


LEG_JOINTS = {name: np.array([CJ[f"{name}.L"], CJ[f"{name}.R"]]) for name in ("thigh", "shin", "foot", "toe")}
"""Canonical rows of each leg joint, left and right."""

_HIPS = CJ["hips"]
_THIGH, _SHIN, _FOOT, _TOE = (tuple(int(j) for j in LEG_JOINTS[n]) for n in ("thigh", "shin", "foot", "toe"))


def pose_legs(pos: Array, rot: Array, knee: Array, ankle: Array, hinge: Array, foot_yaw: Array,
              foot_pitch: Array, toe_bend: Array, rest_rel: Array, rest_frames: Array) -> None:
    """Write thigh, shin, foot and toe joints into ``pos``/``rot`` (in place; hips row set), both legs
    of every walker in one compiled loop.

    Args:
        pos, rot: ``(W, 21, 3)`` / ``(W, 21, 3, 3)`` walker-frame joints and deltas.
        knee, ankle, hinge: ``(W, 2, 3)`` IK results.
        foot_yaw, foot_pitch, toe_bend: ``(W, 2)`` radians.
        rest_rel: ``(W, 21, 3)`` rest positions relative to the hips.
        rest_frames: ``(W, 2, 4, 3, 3)`` rest bone frames (thigh, shin, upper arm, forearm; see
            :data:`gait_systems.pool.SCHEMA` ``rest_bone_frames_ms``).
    """
    _pose_legs(pos, rot, *(as_rows(a) for a in (knee, ankle, hinge, foot_yaw, foot_pitch, toe_bend,
                                                rest_rel, rest_frames)), row_blocks(pos.shape[0]))


@jit_threaded
def _pose_legs(pos: Array, rot: Array, knee: Array, ankle: Array, hinge: Array, foot_yaw: Array,
               foot_pitch: Array, toe_bend: Array, rest_rel: Array, rest_frames: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        bone = np.empty(3)
        lo, hi = block_span(block, blocks, pos.shape[0])
        for w in range(lo, hi):
            for leg in range(2):
                th, sh, ft, to = _THIGH[leg], _SHIN[leg], _FOOT[leg], _TOE[leg]
                offset_into(pos[w, _HIPS], rot[w, _HIPS], rest_rel[w, th], rest_rel[w, _HIPS], pos[w, th])
                for i in range(3):
                    bone[i] = knee[w, leg, i] - pos[w, th, i]
                    pos[w, sh, i], pos[w, ft, i] = knee[w, leg, i], ankle[w, leg, i]
                frame_delta_into(rest_frames[w, leg, 0], bone, hinge[w, leg], rot[w, th])
                for i in range(3):
                    bone[i] = ankle[w, leg, i] - knee[w, leg, i]
                frame_delta_into(rest_frames[w, leg, 1], bone, hinge[w, leg], rot[w, sh])
                yaw_pitch_into(foot_yaw[w, leg], foot_pitch[w, leg], rot[w, ft])
                offset_into(ankle[w, leg], rot[w, ft], rest_rel[w, to], rest_rel[w, ft], pos[w, to])
                yaw_pitch_into(foot_yaw[w, leg], foot_pitch[w, leg] + toe_bend[w, leg], rot[w, to])


def canonical_world_matrices(pos_wf: Array, rot_wf: Array, rest_rot_ms: Array | None, origin_ws: Array,
                             heading: Array, out: Array | None = None) -> Array:
    """World matrices ``(W, 21, 4, 4)`` of the canonical joints.

    ``G = [Ry(heading) @ delta @ rest_rot | Ry(heading) @ p_wf + origin]``.

    Args:
        pos_wf: ``(W, 21, 3)`` joint positions, walker frame.
        rot_wf: ``(W, 21, 3, 3)`` delta rotations, walker frame.
        rest_rot_ms: ``(W, 21, 3, 3)`` (or ``(21, 3, 3)`` for all) rest global linear parts; None where
            they are all the identity (as in the shipped characters): the product with them is then
            skipped (the same result for finite poses, at half the cost).
        origin_ws: ``(W, 3)`` walker frame origins; heading ``(W,)`` radians.
        out: where to write them (float32 for a model whose joints are the canonical ones, in
            order: computed in float64, rounded once); default a new float64 array.
    """
    out = np.empty((*pos_wf.shape[:2], 4, 4)) if out is None else out
    joints = pos_wf.shape[1]
    rest = np.empty((0, joints, 3, 3)) if rest_rot_ms is None else \
        as_rows(rest_rot_ms).reshape(-1, joints, 3, 3)
    _world_matrices(as_rows(pos_wf), as_rows(rot_wf), rest, as_rows(origin_ws), as_rows(heading), out,
                    row_blocks(out.shape[0]))
    return out


@jit_threaded
def _world_matrices(pos: Array, rot: Array, rest: Array, origin: Array, heading: Array, out: Array,
                    blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        # Ry(heading) written out (rows [c 0 s], [0 1 0], [-s 0 c]).
        m = np.empty((3, 3))
        lo, hi = block_span(block, blocks, pos.shape[0])
        for w in range(lo, hi):
            c, s = math.cos(heading[w]), math.sin(heading[w])
            r = w if rest.shape[0] > 1 else 0  # one rest set per walker, or one for all
            for j in range(pos.shape[1]):
                for i in range(3):
                    for k in range(3):
                        if rest.shape[0] == 0:
                            m[i, k] = rot[w, j, i, k]
                        else:
                            m[i, k] = rot[w, j, i, 0] * rest[r, j, 0, k] \
                                + rot[w, j, i, 1] * rest[r, j, 1, k] + rot[w, j, i, 2] * rest[r, j, 2, k]
                g = out[w, j]
                for k in range(3):
                    g[0, k] = c * m[0, k] + s * m[2, k]
                    g[1, k] = m[1, k]
                    g[2, k] = c * m[2, k] - s * m[0, k]
                p = pos[w, j]
                g[0, 3] = c * p[0] + s * p[2] + origin[w, 0]
                g[1, 3] = p[1] + origin[w, 1]
                g[2, 3] = c * p[2] - s * p[0] + origin[w, 2]
                g[3, 0], g[3, 1], g[3, 2], g[3, 3] = 0.0, 0.0, 0.0, 1.0
