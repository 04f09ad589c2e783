"""Small batched rotation helpers shared by the gait kernels (walker frame, radians).

Matrices are filled element by element (no nested ``np.stack``): these run
for every walker every frame.
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray


def _broadcast(*arrays: Array) -> tuple[Array, ...]:
    """``arrays`` broadcast to one shape (as given when they already share it: np.broadcast_arrays
    costs more than the small kernels that call this)."""
    shape = arrays[0].shape
    return arrays if all(a.shape == shape for a in arrays) else tuple(np.broadcast_arrays(*arrays))


def _empty(*arrays: Array) -> tuple[Array, tuple[Array, ...]]:
    arrays = _broadcast(*arrays)
    return np.empty((*arrays[0].shape, 3, 3)), arrays


def yaw_pitch_matrix(yaw: Array, pitch: Array) -> Array:
    """``Ry(yaw) @ Rz(pitch)`` as ``(..., 3, 3)``: a foot turned by ``yaw``, toes up by ``pitch``."""
    out, (yaw, pitch) = _empty(np.asarray(yaw, dtype=float), np.asarray(pitch, dtype=float))
    cy, sy, cp, sp = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    out[..., 0, 0], out[..., 0, 1], out[..., 0, 2] = cy * cp, -cy * sp, sy
    out[..., 1, 0], out[..., 1, 1], out[..., 1, 2] = sp, cp, 0.0
    out[..., 2, 0], out[..., 2, 1], out[..., 2, 2] = -sy * cp, sy * sp, cy
    return out


def yaw_roll_pitch_matrix(yaw: Array, roll: Array, pitch: Array) -> Array:
    """``Ry(yaw) @ Rx(roll) @ Rz(pitch)`` as ``(..., 3, 3)`` (body segment orientation deltas).

    ``roll`` > 0 lowers the +Z (right) side; ``pitch`` > 0 tips the top back
    (so a forward lean or anterior tilt is a negative ``pitch``).
    """
    out, (yaw, roll, pitch) = _empty(*(np.asarray(a, dtype=float) for a in (yaw, roll, pitch)))
    cy, sy = np.cos(yaw), np.sin(yaw)
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    out[..., 0, 0] = cy * cp + sy * sr * sp
    out[..., 0, 1] = -cy * sp + sy * sr * cp
    out[..., 0, 2] = sy * cr
    out[..., 1, 0], out[..., 1, 1], out[..., 1, 2] = cr * sp, cr * cp, -sr
    out[..., 2, 0] = -sy * cp + cy * sr * sp
    out[..., 2, 1] = sy * sp + cy * sr * cp
    out[..., 2, 2] = cy * cr
    return out


def axis_angle_matrix(axis: Array, angle: Array) -> Array:
    """Rodrigues rotations ``(..., 3, 3)`` about unit ``axis`` ``(..., 3)`` by ``angle`` ``(...)``."""
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    out, (x, y, z, angle) = _empty(x, y, z, np.asarray(angle, dtype=float))
    c, s = np.cos(angle), np.sin(angle)
    k = 1.0 - c
    out[..., 0, 0], out[..., 0, 1], out[..., 0, 2] = c + x * x * k, x * y * k - z * s, x * z * k + y * s
    out[..., 1, 0], out[..., 1, 1], out[..., 1, 2] = y * x * k + z * s, c + y * y * k, y * z * k - x * s
    out[..., 2, 0], out[..., 2, 1], out[..., 2, 2] = z * x * k - y * s, z * y * k + x * s, c + z * z * k
    return out


def apply(rot: Array, v: Array) -> Array:
    """``rot @ v`` for ``(..., 3, 3)`` rotations and ``(..., 3)`` vectors."""
    return np.matmul(rot, v[..., None])[..., 0]


def cross(a: Array, b: Array) -> Array:
    """Cross products along the last axis (``(..., 3)``), without ``np.cross``'s overhead."""
    a, b = _broadcast(a, b)
    out = np.empty(a.shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def unit(v: Array) -> Array:
    """Unit vectors along the last axis (zero stays zero)."""
    n = np.sqrt(np.add.reduce(v * v, axis=-1, keepdims=True))
    return v / np.maximum(n, 1e-12)


def bone_frame(d: Array, n: Array) -> Array:
    """Orthonormal frames ``(..., 3, 3)`` with columns: the bone direction ``d`` (unit), the hinge ``n``
    made perpendicular to it, and their cross product."""
    d = unit(d)
    n = unit(n - np.add.reduce(n * d, axis=-1, keepdims=True) * d)
    out = np.empty((*np.broadcast_shapes(d.shape, n.shape)[:-1], 3, 3))
    out[..., :, 0], out[..., :, 1], out[..., :, 2] = d, n, cross(d, n)
    return out


def frame_delta(rest_frame: Array, dir1: Array, axis1: Array) -> Array:
    """Rotation ``(..., 3, 3)`` taking a bone's rest frame (:func:`bone_frame` of its rest direction
    and hinge: a rig constant, made once per walker) to the frame of bone ``dir1``, hinge ``axis1``.

    Both hinges are perpendicular to their bones, so the bone direction maps exactly and the twist
    about it follows the hinge.
    """
    return bone_frame(dir1, axis1) @ np.swapaxes(rest_frame, -1, -2)
