"""Where the hips are for given pelvis angles: the pelvis rotation curves read at planned times
(GAIT_SPEC §8) and the hip joints placed by them, batched over walkers and instants."""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, jit, jit_threaded, row_blocks
from gait_systems.kernels.curves import thirds_at
from gait_systems.kernels.frames import apply_into, yaw_roll_pitch_into
from gait_systems.kernels.pelvis import next_cycle_curves

Array = np.ndarray

def pelvis_angles(periodic: Array, tau: Array, later: tuple[Array, Array] | None = None) -> Array:
    """Pelvic rotation, list, tilt ``(N, S, 3)`` from the periodic curves ``(N, >=3, 13, 2)`` at cycle
    times ``tau`` ``(N, S)``.

    ``later``: ``(target curves (N, >=3, 13, 2), tau_now (N,))``; times in a later cycle than
    ``tau_now`` then read the target curves, which replace the current ones when their cycle wraps
    (a parameter change is in the target at once, in the current curves from their next segment):
    a step planned after a change and landing in the next cycle gets the hips it will have. They
    read them as the wrap makes them, their first point and handle continuing the current curves
    (:func:`gait_systems.kernels.pelvis.next_cycle_curves`): read as they stand, a step planned just
    before its walker's cycle wrapped got other hips than one planned just after (0.1 deg of list).
    """
    tau = as_rows(tau)
    if later is None:
        target, tau_now = periodic, np.full(tau.shape[0], np.inf)
    else:
        target, tau_now = next_cycle_curves(periodic, later[0]), later[1]
    out = np.empty((*tau.shape, 3))
    _angle_rows(as_rows(periodic), as_rows(target), tau, as_rows(tau_now), out)
    return out


@jit
def _angle_rows(periodic: Array, target: Array, tau: Array, tau_now: Array, out: Array) -> None:
    for i in range(tau.shape[0]):
        for j in range(tau.shape[1]):
            curves = target[i] if math.floor(tau[i, j]) > math.floor(tau_now[i]) else periodic[i]
            x = tau[i, j] % 1.0
            for c in range(3):
                out[i, j, c] = thirds_at(curves[c], x)


def hip_offsets(angles: Array, hip_rel_ms: Array) -> Array:
    """Hip joint minus pelvis ``(N, S, 3)`` for pelvis angles ``(N, S, 3)`` and rest offsets ``(N, 3)``."""
    angles = as_rows(angles)
    out = np.empty(angles.shape)
    _hip_rows(angles, as_rows(hip_rel_ms), out, row_blocks(angles.shape[0]))
    return out


@jit_threaded
def _hip_rows(angles: Array, hip_rel: Array, out: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        rot = np.empty((3, 3))
        lo, hi = block_span(block, blocks, angles.shape[0])
        for i in range(lo, hi):
            for j in range(angles.shape[1]):
                yaw_roll_pitch_into(angles[i, j, 0], angles[i, j, 1], -angles[i, j, 2], rot)
                apply_into(rot, hip_rel[i], out[i, j])
