"""4x4 homogeneous transforms, batched over leading axes.

All functions take and return numpy arrays of shape ``(..., 4, 4)`` (column
vectors, ``M @ p``). Angles are radians.
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray


def identity(shape: tuple[int, ...] = ()) -> Array:
    """Identity matrices of shape ``shape + (4, 4)``."""
    return np.broadcast_to(np.eye(4), (*shape, 4, 4)).copy()


def translation(t: Array) -> Array:
    """Translation matrices from offsets ``t`` of shape ``(..., 3)``."""
    t = np.asarray(t, dtype=float)
    m = identity(t.shape[:-1])
    m[..., :3, 3] = t
    return m


def scaling(s: Array | float) -> Array:
    """Scale matrices from factors ``s`` (scalar, ``(...)`` uniform or ``(..., 3)``)."""
    s = np.asarray(s, dtype=float)
    if s.ndim == 0 or s.shape[-1] != 3:
        s = np.stack([s, s, s], axis=-1)
    m = identity(s.shape[:-1])
    m[..., 0, 0], m[..., 1, 1], m[..., 2, 2] = s[..., 0], s[..., 1], s[..., 2]
    return m


def rotation_axis_angle(axis: Array, angle: Array | float) -> Array:
    """Rotation matrices (Rodrigues) about unit ``axis`` ``(..., 3)`` by ``angle`` ``(...)``."""
    axis = np.asarray(axis, dtype=float)
    angle = np.asarray(angle, dtype=float)
    shape = np.broadcast_shapes(axis.shape[:-1], angle.shape)
    axis = np.broadcast_to(axis, (*shape, 3))
    norm = np.linalg.norm(axis, axis=-1, keepdims=True)
    axis = axis / np.where(norm > 0, norm, 1.0)
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    c, s = np.cos(angle), np.sin(angle)
    c, s = np.broadcast_to(c, shape), np.broadcast_to(s, shape)
    k = 1.0 - c
    m = identity(shape)
    m[..., 0, 0] = c + x * x * k
    m[..., 0, 1] = x * y * k - z * s
    m[..., 0, 2] = x * z * k + y * s
    m[..., 1, 0] = y * x * k + z * s
    m[..., 1, 1] = c + y * y * k
    m[..., 1, 2] = y * z * k - x * s
    m[..., 2, 0] = z * x * k - y * s
    m[..., 2, 1] = z * y * k + x * s
    m[..., 2, 2] = c + z * z * k
    return m


def rotation_x(angle: Array | float) -> Array:
    """Rotation about +X by ``angle`` (radians)."""
    return rotation_axis_angle((1.0, 0.0, 0.0), angle)


def rotation_y(angle: Array | float) -> Array:
    """Rotation about +Y by ``angle`` (radians); a heading of ``angle`` maps +X to it."""
    return rotation_axis_angle((0.0, 1.0, 0.0), angle)


def rotation_z(angle: Array | float) -> Array:
    """Rotation about +Z by ``angle`` (radians)."""
    return rotation_axis_angle((0.0, 0.0, 1.0), angle)


def heading_vector(heading: Array | float) -> Array:
    """Horizontal unit forward vector ``(..., 3)`` for a heading about +Y (0 -> +X)."""
    h = np.asarray(heading, dtype=float)
    return np.stack([np.cos(h), np.zeros_like(h), -np.sin(h)], axis=-1)


def rotation_between(a: Array, b: Array) -> Array:
    """Smallest rotation matrices ``(..., 4, 4)`` turning direction ``a`` onto ``b``.

    Antiparallel inputs rotate by pi about any axis perpendicular to ``a``.
    """
    a = normalize(np.asarray(a, dtype=float))
    b = normalize(np.asarray(b, dtype=float))
    a, b = np.broadcast_arrays(a, b)
    axis = np.cross(a, b)
    sin = np.linalg.norm(axis, axis=-1)
    cos = np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)
    # Fallback axis for parallel / antiparallel pairs: any perpendicular of a.
    helper = np.where(np.abs(a[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    perp = np.cross(a, helper)
    axis = np.where((sin > 1e-12)[..., None], axis, perp)
    return rotation_axis_angle(axis, np.arctan2(sin, cos))


def normalize(v: Array, eps: float = 1e-12) -> Array:
    """Unit vectors along the last axis; zero vectors stay zero."""
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(n, eps)


def compose_trs(t: Array, r: Array, s: Array) -> Array:
    """``T @ R @ S`` from translation ``(..., 3)``, rotation matrix ``(..., 4, 4)`` and scale."""
    return translation(t) @ r @ scaling(s)


def invert_rigid(m: Array) -> Array:
    """Inverse of rigid transforms (rotation + translation) without a general inverse."""
    m = np.asarray(m, dtype=float)
    out = identity(m.shape[:-2])
    rt = np.swapaxes(m[..., :3, :3], -1, -2)
    out[..., :3, :3] = rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", rt, m[..., :3, 3])
    return out


def transform_points(m: Array, p: Array) -> Array:
    """Apply ``(..., 4, 4)`` transforms to points ``(..., 3)`` (broadcasting)."""
    m = np.asarray(m, dtype=float)
    p = np.asarray(p, dtype=float)
    return np.einsum("...ij,...j->...i", m[..., :3, :3], p) + m[..., :3, 3]


def transform_vectors(m: Array, v: Array) -> Array:
    """Apply the linear part of ``(..., 4, 4)`` transforms to vectors ``(..., 3)``."""
    m = np.asarray(m, dtype=float)
    return np.einsum("...ij,...j->...i", m[..., :3, :3], np.asarray(v, dtype=float))


def decompose_trs(m: Array) -> tuple[Array, Array, Array]:
    """Split affine transforms into translation ``(...,3)``, rotation ``(...,3,3)``, scale ``(...,3)``.

    Assumes no shear; a negative determinant is put into the X scale.
    """
    m = np.asarray(m, dtype=float)
    t = m[..., :3, 3].copy()
    basis = m[..., :3, :3]
    s = np.linalg.norm(basis, axis=-2)
    det = np.linalg.det(basis)
    s[..., 0] = np.where(det < 0, -s[..., 0], s[..., 0])
    r = basis / np.where(s == 0, 1.0, s)[..., None, :]
    return t, r, s
