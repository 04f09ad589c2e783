"""Small batched rotation helpers shared by the gait kernels (walker frame, radians)."""

from __future__ import annotations

import numpy as np

from engine.maths.transforms import normalize

Array = np.ndarray


def yaw_pitch_matrix(yaw: Array, pitch: Array) -> Array:
    """``Ry(yaw) @ Rz(pitch)`` as ``(..., 3, 3)``: a foot turned by ``yaw``, toes up by ``pitch``."""
    cy, sy = np.cos(yaw), np.sin(yaw)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy, cp, sp = np.broadcast_arrays(cy, sy, cp, sp)
    zero = np.zeros_like(cy)
    return np.stack([
        np.stack([cy * cp, -cy * sp, sy], -1),
        np.stack([sp, cp, zero], -1),
        np.stack([-sy * cp, sy * sp, cy], -1),
    ], -2)


def yaw_roll_pitch_matrix(yaw: Array, roll: Array, pitch: Array) -> Array:
    """``Ry(yaw) @ Rx(roll) @ Rz(pitch)`` as ``(..., 3, 3)`` (body segment orientation deltas).

    ``roll`` > 0 lowers the +Z (right) side; ``pitch`` > 0 tips the top back
    (so a forward lean or anterior tilt is a negative ``pitch``).
    """
    cy, sy = np.cos(yaw), np.sin(yaw)
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy, cr, sr, cp, sp = np.broadcast_arrays(cy, sy, cr, sr, cp, sp)
    zero, one = np.zeros_like(cy), np.ones_like(cy)
    ry = np.stack([np.stack([cy, zero, sy], -1), np.stack([zero, one, zero], -1),
                   np.stack([-sy, zero, cy], -1)], -2)
    rx = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, cr, -sr], -1),
                   np.stack([zero, sr, cr], -1)], -2)
    rz = np.stack([np.stack([cp, -sp, zero], -1), np.stack([sp, cp, zero], -1),
                   np.stack([zero, zero, one], -1)], -2)
    return ry @ rx @ rz


def axis_angle_matrix(axis: Array, angle: Array) -> Array:
    """Rodrigues rotations ``(..., 3, 3)`` about unit ``axis`` ``(..., 3)`` by ``angle`` ``(...)``."""
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    c, s = np.cos(angle), np.sin(angle)
    k = 1.0 - c
    return np.stack([
        np.stack([c + x * x * k, x * y * k - z * s, x * z * k + y * s], -1),
        np.stack([y * x * k + z * s, c + y * y * k, y * z * k - x * s], -1),
        np.stack([z * x * k - y * s, z * y * k + x * s, c + z * z * k], -1),
    ], -2)


def apply(rot: Array, v: Array) -> Array:
    """``rot @ v`` for ``(..., 3, 3)`` rotations and ``(..., 3)`` vectors."""
    return np.einsum("...ij,...j->...i", rot, v)


def frame_delta(dir0: Array, axis0: Array, dir1: Array, axis1: Array) -> Array:
    """Rotation ``(..., 3, 3)`` taking the frame (bone ``dir0``, hinge ``axis0``) to (``dir1``, ``axis1``).

    Both hinges are made perpendicular to their bones first, so the bone
    direction maps exactly and the twist about it follows the hinge.
    """
    def basis(d: Array, n: Array) -> Array:
        d = normalize(d)
        n = normalize(n - np.sum(n * d, axis=-1, keepdims=True) * d)
        return np.stack([d, n, np.cross(d, n)], axis=-1)

    return basis(dir1, axis1) @ np.swapaxes(basis(dir0, axis0), -1, -2)
