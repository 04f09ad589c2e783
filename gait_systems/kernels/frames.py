"""Small batched rotation helpers shared by the gait kernels (walker frame, radians).

The matrices are filled by compiled per-row loops (numba): these run for every
walker every frame, where numpy spent its time on temporaries and per-call
overhead. The ``*_into`` functions are the per-row maths, callable from the
other compiled kernels.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import as_rows, flat_rows, jit, jit_inline, shared_rows

Array = np.ndarray


@jit_inline
def yaw_pitch_into(yaw: float, pitch: float, out: Array) -> None:
    """``Ry(yaw) @ Rz(pitch)`` into ``out`` ``(3, 3)``."""
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    out[0, 0], out[0, 1], out[0, 2] = cy * cp, -cy * sp, sy
    out[1, 0], out[1, 1], out[1, 2] = sp, cp, 0.0
    out[2, 0], out[2, 1], out[2, 2] = -sy * cp, sy * sp, cy


@jit_inline
def yawed(x: float, z: float, c: float, s: float) -> tuple[float, float]:
    """The ``x``, ``z`` of a vector (a point's, or a rotation's column) turned about +Y by the angle of
    cosine ``c`` and sine ``s``: ``Ry @ (x, y, z)``."""
    return c * x + s * z, c * z - s * x


@jit_inline
def yaw_roll_pitch_into(yaw: float, roll: float, pitch: float, out: Array) -> None:
    """``Ry(yaw) @ Rx(roll) @ Rz(pitch)`` into ``out`` ``(3, 3)``."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    out[0, 0] = cy * cp + sy * sr * sp
    out[0, 1] = -cy * sp + sy * sr * cp
    out[0, 2] = sy * cr
    out[1, 0], out[1, 1], out[1, 2] = cr * sp, cr * cp, -sr
    out[2, 0] = -sy * cp + cy * sr * sp
    out[2, 1] = sy * sp + cy * sr * cp
    out[2, 2] = cy * cr


@jit_inline
def axis_angle_into(x: float, y: float, z: float, angle: float, out: Array) -> None:
    """Rodrigues rotation about unit axis ``(x, y, z)`` by ``angle`` into ``out`` ``(3, 3)``."""
    c, s = math.cos(angle), math.sin(angle)
    k = 1.0 - c
    out[0, 0], out[0, 1], out[0, 2] = c + x * x * k, x * y * k - z * s, x * z * k + y * s
    out[1, 0], out[1, 1], out[1, 2] = y * x * k + z * s, c + y * y * k, y * z * k - x * s
    out[2, 0], out[2, 1], out[2, 2] = z * x * k - y * s, z * y * k + x * s, c + z * z * k


@jit_inline
def apply_into(rot: Array, v: Array, out: Array) -> None:
    """``rot @ v`` for one ``(3, 3)`` rotation and ``(3,)`` vector into ``out`` ``(3,)`` (not ``v``)."""
    for i in range(3):
        out[i] = rot[i, 0] * v[0] + rot[i, 1] * v[1] + rot[i, 2] * v[2]


@jit_inline
def offset_into(origin: Array, rot: Array, a: Array, b: Array, out: Array) -> None:
    """``origin + rot @ (a - b)`` into ``out`` ``(3,)``: a child joint placed from its parent's position
    and rotation and the two rest positions."""
    r0, r1, r2 = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    for i in range(3):
        out[i] = origin[i] + (rot[i, 0] * r0 + rot[i, 1] * r1 + rot[i, 2] * r2)


@jit_inline
def frame_delta_into(rest_frame: Array, d: Array, n: Array, out: Array) -> None:
    """:func:`frame_delta` of one bone into ``out`` ``(3, 3)``: ``bone_frame(d, n) @ rest_frame.T``."""
    dl = max(math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 1e-12)
    d0, d1, d2 = d[0] / dl, d[1] / dl, d[2] / dl
    dot = n[0] * d0 + n[1] * d1 + n[2] * d2
    m0, m1, m2 = n[0] - dot * d0, n[1] - dot * d1, n[2] - dot * d2
    ml = max(math.sqrt(m0 * m0 + m1 * m1 + m2 * m2), 1e-12)
    m0, m1, m2 = m0 / ml, m1 / ml, m2 / ml
    c0, c1, c2 = d1 * m2 - d2 * m1, d2 * m0 - d0 * m2, d0 * m1 - d1 * m0
    for j in range(3):
        r0, r1, r2 = rest_frame[j, 0], rest_frame[j, 1], rest_frame[j, 2]
        out[0, j] = d0 * r0 + m0 * r1 + c0 * r2
        out[1, j] = d1 * r0 + m1 * r1 + c1 * r2
        out[2, j] = d2 * r0 + m2 * r1 + c2 * r2


@jit
def _frame_delta_rows(rest: Array, d: Array, n: Array, out: Array) -> None:
    for i in range(d.shape[0]):
        frame_delta_into(rest[i], d[i], n[i], out[i])


@jit
def _yaw_pitch_rows(yaw: Array, pitch: Array, out: Array) -> None:
    for i in range(yaw.size):
        yaw_pitch_into(yaw[i], pitch[i], out[i])


@jit
def _yaw_roll_pitch_rows(yaw: Array, roll: Array, pitch: Array, out: Array) -> None:
    for i in range(yaw.size):
        yaw_roll_pitch_into(yaw[i], roll[i], pitch[i], out[i])


@jit
def _axis_angle_rows(x: Array, y: Array, z: Array, angle: Array, out: Array) -> None:
    for i in range(x.size):
        axis_angle_into(x[i], y[i], z[i], angle[i], out[i])


def yaw_pitch_matrix(yaw: Array, pitch: Array) -> Array:
    """``Ry(yaw) @ Rz(pitch)`` as ``(..., 3, 3)``: a foot turned by ``yaw``, toes up by ``pitch``."""
    shape, (yaw, pitch) = flat_rows(yaw, pitch)
    out = np.empty((yaw.size, 3, 3))
    _yaw_pitch_rows(yaw, pitch, out)
    return out.reshape(*shape, 3, 3)


def yaw_roll_pitch_matrix(yaw: Array, roll: Array, pitch: Array) -> Array:
    """``Ry(yaw) @ Rx(roll) @ Rz(pitch)`` as ``(..., 3, 3)`` (body segment orientation deltas).

    ``roll`` > 0 lowers the +Z (right) side; ``pitch`` > 0 tips the top back
    (so a forward lean or anterior tilt is a negative ``pitch``).
    """
    shape, (yaw, roll, pitch) = flat_rows(yaw, roll, pitch)
    out = np.empty((yaw.size, 3, 3))
    _yaw_roll_pitch_rows(yaw, roll, pitch, out)
    return out.reshape(*shape, 3, 3)


def axis_angle_matrix(axis: Array, angle: Array) -> Array:
    """Rodrigues rotations ``(..., 3, 3)`` about unit ``axis`` ``(..., 3)`` by ``angle`` ``(...)``."""
    axis = np.asarray(axis, dtype=np.float64)
    shape, (x, y, z, angle) = flat_rows(axis[..., 0], axis[..., 1], axis[..., 2], angle)
    out = np.empty((x.size, 3, 3))
    _axis_angle_rows(x, y, z, angle, out)
    return out.reshape(*shape, 3, 3)


def apply(rot: Array, v: Array) -> Array:
    """``rot @ v`` for ``(..., 3, 3)`` rotations and ``(..., 3)`` vectors."""
    rot, v = as_rows(rot), as_rows(v)
    shape = np.broadcast_shapes(rot.shape[:-2], v.shape[:-1])
    (rows, rot_row), (vectors, v_row) = shared_rows(rot, 2, shape), shared_rows(v, 1, shape)
    out = np.empty((math.prod(shape), 3))
    _apply_rows(rows, rot_row, vectors, v_row, out)
    return out.reshape(*shape, 3)


@jit
def _apply_rows(rot: Array, rot_row: Array, v: Array, v_row: Array, out: Array) -> None:
    for k in range(out.shape[0]):
        apply_into(rot[rot_row[k] if rot_row.size else k], v[v_row[k] if v_row.size else k], out[k])


def cross(a: Array, b: Array) -> Array:
    """Cross products along the last axis (``(..., 3)``), without ``np.cross``'s overhead."""
    if a.shape != b.shape:
        a, b = np.broadcast_arrays(a, b)
    out = np.empty(a.shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def unit(v: Array) -> Array:
    """Unit vectors along the last axis (zero stays zero)."""
    n = np.sqrt(np.add.reduce(v * v, axis=-1, keepdims=True))
    return v / np.maximum(n, 1e-12)


def walker_to_world_xz(origin: Array, heading: Array, x: Array, z: Array) -> tuple[Array, Array]:
    """World ``x`` and ``z`` (the broadcast shape of ``x``, ``z``: ``(W, ...)``) of walker-frame ``x``,
    ``z`` of walkers with frame origins ``origin`` ``(W, 3)`` and headings ``heading`` ``(W,)``: each
    walker's frame turned by ``Ry(heading)`` and moved to its origin (the height needs neither)."""
    shape, (x, z) = flat_rows(x, z)
    walkers = heading.shape[0]
    wx, wz = np.empty(x.size), np.empty(x.size)
    per = x.size // max(walkers, 1)
    _walker_to_world(as_rows(origin), as_rows(heading), x.reshape(walkers, per), z.reshape(walkers, per),
                     wx.reshape(walkers, per), wz.reshape(walkers, per))
    return wx.reshape(shape), wz.reshape(shape)


@jit
def _walker_to_world(origin: Array, heading: Array, x: Array, z: Array, wx: Array, wz: Array) -> None:
    for w in range(x.shape[0]):
        c, s = math.cos(heading[w]), math.sin(heading[w])
        for k in range(x.shape[1]):
            wx[w, k] = origin[w, 0] + c * x[w, k] + s * z[w, k]
            wz[w, k] = origin[w, 2] - s * x[w, k] + c * z[w, k]


def bone_frame(d: Array, n: Array) -> Array:
    """Orthonormal frames ``(..., 3, 3)`` with columns: the bone direction ``d`` (unit), the hinge ``n``
    made perpendicular to it, and their cross product."""
    return frame_delta(np.eye(3), d, n)


def frame_delta(rest_frame: Array, dir1: Array, axis1: Array) -> Array:
    """Rotation ``(..., 3, 3)`` taking a bone's rest frame (:func:`bone_frame` of its rest direction
    and hinge: a rig constant, made once per walker) to the frame of bone ``dir1``, hinge ``axis1``.

    Both hinges are perpendicular to their bones, so the bone direction maps exactly and the twist
    about it follows the hinge.
    """
    rest_frame, dir1, axis1 = (np.asarray(a, dtype=np.float64) for a in (rest_frame, dir1, axis1))
    shape = np.broadcast_shapes(rest_frame.shape[:-2], dir1.shape[:-1], axis1.shape[:-1])
    rest, d, n = (np.ascontiguousarray(np.broadcast_to(a, (*shape, *a.shape[-k:]))).reshape(-1, *a.shape[-k:])
                  for a, k in ((rest_frame, 2), (dir1, 1), (axis1, 1)))
    out = np.empty((d.shape[0], 3, 3))
    _frame_delta_rows(rest, d, n, out)
    return out.reshape(*shape, 3, 3)
