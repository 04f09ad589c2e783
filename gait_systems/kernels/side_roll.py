"""Feet rolled to the terrain's side slope (inversion / eversion, ours beyond the spec): how far each
foot should roll for the ground under it, and the pose's foot and toe joints turned by it."""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, clip_value, jit, jit_threaded, row_blocks
from gait_systems.kernels.frames import apply_into, axis_angle_into

Array = np.ndarray


SIDE_ROLL_MAX = np.radians(20.0)
"""Largest inversion/eversion of a foot to the terrain's side slope (anatomical range, about 20 deg)."""

SIDE_ROLL_RATE = np.radians(240.0)
"""Fastest change of a foot's side roll, rad/s (a stair edge under a foot must not snap it)."""

SIDE_PROBE = 0.04
"""Half the sideways span (m) over which the side slope under heel and toe is measured."""


def side_roll_target(heel_wf: Array, toe_wf: Array, yaw: Array, lift: Array, ground) -> Array:
    """Side roll ``(W, 2)`` that lays each foot's sole on the terrain's side slope, radians.

    The slope is measured by heights :data:`SIDE_PROBE` to either side of the
    heel and of the toe (a tread, however it is turned, gives none), limited to
    :data:`SIDE_ROLL_MAX`, and faded out as the foot rises ``lift`` metres
    (0 on the ground, none from 5 cm up). Positive rolls the sole's top toward
    the foot's right (+Z at yaw 0), as the ground rising to the left asks.

    Args:
        heel_wf, toe_wf: ``(W, 2, 3)`` heel and toe points, walker frame.
        yaw: ``(W, 2)`` foot yaw; lift: ``(W, 2)`` height of the lower of heel and toe above the ground, m.
        ground: terrain height for walker-frame ``(x, z)`` arrays ``(W, ...)``.
    """
    w = yaw.shape[0]
    x, z = np.empty((w, 8)), np.empty((w, 8))  # per walker: leg, heel/toe, left/right of it
    _side_points(as_rows(heel_wf), as_rows(toe_wf), as_rows(yaw), x, z)
    out = np.empty((w, 2))
    _side_roll(as_rows(ground(x, z)), as_rows(lift), out)
    return out


@jit
def _side_points(heel: Array, toe: Array, yaw: Array, x: Array, z: Array) -> None:
    for w in range(yaw.shape[0]):
        for leg in range(2):
            rx, rz = math.sin(yaw[w, leg]), math.cos(yaw[w, leg])  # the foot's right
            for end in range(2):
                pt = heel[w, leg] if end == 0 else toe[w, leg]
                for side in range(2):
                    k = 4 * leg + 2 * end + side
                    off = -SIDE_PROBE if side == 0 else SIDE_PROBE
                    x[w, k], z[w, k] = pt[0] + off * rx, pt[2] + off * rz


@jit
def _side_roll(h: Array, lift: Array, out: Array) -> None:
    for w in range(h.shape[0]):
        for leg in range(2):
            k = 4 * leg
            rise_right = ((h[w, k + 1] - h[w, k]) + (h[w, k + 3] - h[w, k + 2])) / 2.0 / (2 * SIDE_PROBE)
            fade = clip_value(1.0 - lift[w, leg] / 0.05, 0.0, 1.0)
            out[w, leg] = clip_value(-math.atan(rise_right), -SIDE_ROLL_MAX, SIDE_ROLL_MAX) * fade


def roll_feet(pos: Array, rot: Array, roll: Array, yaw: Array, foot_idx: list[int],
              toe_idx: list[int]) -> None:
    """Roll the foot and toe joints ``(W, 2)`` by ``roll`` about each foot's forward axis (in place).

    The roll turns about the ankle (the foot joint), as the subtalar joint does;
    heel and toe points used for contact stay those of the unrolled foot. ``pos``, ``rot``:
    ``(W, J, 3)`` / ``(W, J, 3, 3)`` C-contiguous float arrays (the pool's), written in place.
    """
    _roll_rows(pos, rot, as_rows(roll), as_rows(yaw), np.asarray(foot_idx), np.asarray(toe_idx),
               row_blocks(pos.shape[0]))


@jit_threaded
def _roll_rows(pos: Array, rot: Array, roll: Array, yaw: Array, foot_idx: Array, toe_idx: Array,
               blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        turn, v, out, m = np.empty((3, 3)), np.empty(3), np.empty(3), np.empty((3, 3))
        lo, hi = block_span(block, blocks, roll.shape[0])
        for w in range(lo, hi):
            for leg in range(2):
                axis_angle_into(math.cos(yaw[w, leg]), 0.0, -math.sin(yaw[w, leg]), roll[w, leg], turn)
                foot, toe = foot_idx[leg], toe_idx[leg]
                for c in range(3):
                    v[c] = pos[w, toe, c] - pos[w, foot, c]
                apply_into(turn, v, out)
                for c in range(3):
                    pos[w, toe, c] = pos[w, foot, c] + out[c]
                for j in (foot, toe):
                    for r in range(3):
                        for c in range(3):
                            m[r, c] = turn[r, 0] * rot[w, j, 0, c] + turn[r, 1] * rot[w, j, 1, c] + \
                                turn[r, 2] * rot[w, j, 2, c]
                    rot[w, j] = m
