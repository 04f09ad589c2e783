"""Unit quaternions ``(..., 4)`` laid out ``(x, y, z, w)``, batched over leading axes."""

from __future__ import annotations

import numpy as np

Array = np.ndarray


def quat_identity(shape: tuple[int, ...] = ()) -> Array:
    """Identity quaternions of shape ``shape + (4,)``."""
    q = np.zeros((*shape, 4))
    q[..., 3] = 1.0
    return q


def quat_from_axis_angle(axis: Array, angle: Array | float) -> Array:
    """Quaternions rotating by ``angle`` about unit ``axis`` ``(..., 3)``."""
    axis = np.asarray(axis, dtype=float)
    half = 0.5 * np.asarray(angle, dtype=float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    axis = axis / np.where(n > 0, n, 1.0)
    s = np.sin(half)[..., None]
    xyz = axis * s
    w = np.broadcast_to(np.cos(half), xyz.shape[:-1])
    return np.concatenate([xyz, w[..., None]], axis=-1)


def quat_mul(a: Array, b: Array) -> Array:
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    ax, ay, az, aw = (a[..., i] for i in range(4))
    bx, by, bz, bw = (b[..., i] for i in range(4))
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def quat_conjugate(q: Array) -> Array:
    """Conjugate (the inverse of a unit quaternion)."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([-q[..., :3], q[..., 3:]], axis=-1)


def quat_normalize(q: Array) -> Array:
    """Unit quaternions along the last axis."""
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def quat_rotate(q: Array, v: Array) -> Array:
    """Rotate vectors ``v`` ``(..., 3)`` by unit quaternions ``q``."""
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    u, w = q[..., :3], q[..., 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def quat_to_matrix(q: Array) -> Array:
    """Rotation matrices ``(..., 3, 3)`` from unit quaternions."""
    q = np.asarray(q, dtype=float)
    x, y, z, w = (q[..., i] for i in range(4))
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def quat_from_matrix(m: Array) -> Array:
    """Unit quaternions (``w >= 0``) from rotation matrices ``(..., 3, 3)`` or ``(..., 4, 4)``.

    Uses the numerically stable branch on the largest diagonal term.
    """
    m = np.asarray(m, dtype=float)[..., :3, :3]
    shape = m.shape[:-2]
    m = m.reshape(-1, 3, 3)
    q = np.empty((m.shape[0], 4))
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    diag = np.stack([m[:, 0, 0], m[:, 1, 1], m[:, 2, 2], tr], axis=-1)
    best = np.argmax(diag, axis=-1)
    for case in range(4):
        sel = best == case
        if not np.any(sel):
            continue
        r = m[sel]
        if case == 3:
            s = np.sqrt(1.0 + tr[sel]) * 2
            q[sel] = np.stack(
                [(r[:, 2, 1] - r[:, 1, 2]) / s, (r[:, 0, 2] - r[:, 2, 0]) / s,
                 (r[:, 1, 0] - r[:, 0, 1]) / s, 0.25 * s], -1)
        else:
            i, j, k = case, (case + 1) % 3, (case + 2) % 3
            s = np.sqrt(1.0 + r[:, i, i] - r[:, j, j] - r[:, k, k]) * 2
            out = np.empty((r.shape[0], 4))
            out[:, i] = 0.25 * s
            out[:, j] = (r[:, j, i] + r[:, i, j]) / s
            out[:, k] = (r[:, k, i] + r[:, i, k]) / s
            out[:, 3] = (r[:, k, j] - r[:, j, k]) / s
            q[sel] = out
    q *= np.where(q[:, 3:] < 0, -1.0, 1.0)
    return quat_normalize(q).reshape(*shape, 4)


def quat_slerp(a: Array, b: Array, t: Array | float) -> Array:
    """Spherical interpolation from ``a`` to ``b`` by ``t`` in [0, 1] (shortest arc)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    t = np.asarray(t, dtype=float)[..., None]
    dot = np.sum(a * b, axis=-1, keepdims=True)
    b = np.where(dot < 0, -b, b)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    sin = np.sin(theta)
    small = sin < 1e-6
    wa = np.where(small, 1.0 - t, np.sin((1.0 - t) * theta) / np.where(small, 1.0, sin))
    wb = np.where(small, t, np.sin(t * theta) / np.where(small, 1.0, sin))
    return quat_normalize(wa * a + wb * b)
