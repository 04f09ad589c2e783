"""CPU reference skinning: the oracle the GPU shaders are tested against.

Linear blend skinning (GAIT_SPEC §2): ``v' = sum_i w_i T_{j_i} v`` with the
skinning matrices ``T = joint_global @ inverse_bind``; normals use the
inverse-transpose of the blended matrix. Dual quaternion skinning blends the
rigid parts of the same matrices as dual quaternions, which keeps volume at
twisting joints.
"""

from __future__ import annotations

import numpy as np

from engine.maths.quaternions import quat_from_matrix, quat_mul, quat_rotate

Array = np.ndarray


def skinning_palette(joint_globals: Array, inverse_bind: Array) -> Array:
    """Skinning matrices ``(..., J, 4, 4)`` = joint globals @ inverse bind matrices."""
    return np.asarray(joint_globals, dtype=float) @ np.asarray(inverse_bind, dtype=float)


def skin_vertices(
    positions: Array,
    joints: Array,
    weights: Array,
    palette: Array,
    normals: Array | None = None,
) -> Array | tuple[Array, Array]:
    """Linear blend skinning of one mesh by one or many palettes.

    Args:
        positions: bind-pose vertex positions ``(N, 3)``.
        joints: joint indices ``(N, 4)`` into the palette.
        weights: weights ``(N, 4)`` summing to 1.
        palette: skinning matrices ``(J, 4, 4)`` or ``(W, J, 4, 4)``.
        normals: optional bind-pose normals ``(N, 3)``.

    Returns:
        Skinned positions ``(..., N, 3)``, and skinned unit normals if given.
    """
    positions = np.asarray(positions, dtype=float)
    weights = np.asarray(weights, dtype=float)
    joints = np.asarray(joints, dtype=np.intp)
    palette = np.asarray(palette, dtype=float)
    blended = np.einsum("nk,...nkij->...nij", weights, palette[..., joints, :, :])
    out = np.einsum("...nij,nj->...ni", blended[..., :3, :3], positions) + blended[..., :3, 3]
    if normals is None:
        return out
    inv_t = np.swapaxes(np.linalg.inv(blended[..., :3, :3]), -1, -2)
    n = np.einsum("...nij,nj->...ni", inv_t, np.asarray(normals, dtype=float))
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
    return out, n


def palette_scales(palette: Array) -> Array:
    """Uniform scale ``(..., J)`` of each skinning matrix (the mean length of its linear part's columns).

    Dual quaternions carry rotation and translation only; a joint that also scales (RobotExpressive's
    hands, bound at 100 times their rest scale) is skinned as ``DQ(s p)``: the blended scale applied to
    the bind-pose point first, then the blended rigid motion (exact where a vertex's joints share one
    scale)."""
    return np.mean(np.linalg.norm(np.asarray(palette, dtype=float)[..., :3, :3], axis=-2), axis=-1)


def palette_to_dual_quaternions(palette: Array) -> tuple[Array, Array]:
    """Real and dual parts ``(..., J, 4)`` (x, y, z, w) of skinning matrices' rigid motion.

    Scale in the matrices is left out here (see :func:`palette_scales`).
    """
    palette = np.asarray(palette, dtype=float)
    basis = palette[..., :3, :3]
    basis = basis / np.linalg.norm(basis, axis=-2, keepdims=True)
    real = quat_from_matrix(basis)
    t = palette[..., :3, 3]
    t_quat = np.concatenate([t, np.zeros((*t.shape[:-1], 1))], axis=-1)
    dual = 0.5 * quat_mul(t_quat, real)
    return real, dual


def skin_vertices_dual_quaternion(
    positions: Array, joints: Array, weights: Array, palette: Array
) -> Array:
    """Dual quaternion skinning of ``(N, 3)`` positions by ``(..., J, 4, 4)`` palettes of rigid motions
    with uniform scale (the blended scale first, see :func:`palette_scales`)."""
    joints = np.asarray(joints, dtype=np.intp)
    weights = np.asarray(weights, dtype=float)
    scale = np.sum(weights * palette_scales(palette)[..., joints], axis=-1)
    positions = np.asarray(positions, dtype=float) * scale[..., None]
    real, dual = palette_to_dual_quaternions(palette)
    r = real[..., joints, :]  # (..., N, 4, 4q)
    d = dual[..., joints, :]
    # Hemisphere alignment against the first influence.
    sign = np.where(np.sum(r * r[..., :1, :], axis=-1, keepdims=True) < 0, -1.0, 1.0)
    w = weights[..., None] * sign
    br = np.sum(w * r, axis=-2)
    bd = np.sum(w * d, axis=-2)
    norm = np.linalg.norm(br, axis=-1, keepdims=True)
    br, bd = br / norm, bd / norm
    rotated = quat_rotate(br, positions)
    # translation = 2 * dual * conj(real)
    conj = np.concatenate([-br[..., :3], br[..., 3:]], axis=-1)
    trans = 2.0 * quat_mul(bd, conj)[..., :3]
    return rotated + trans
