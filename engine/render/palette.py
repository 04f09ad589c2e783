"""Skinning palettes of all walkers packed into one flat texel array per frame (no GL).

The GPU reads joint ``j`` of instance ``i`` of a batch starting at joint
offset ``o`` from texel ``(o + i * J + j) * texels_per_joint`` (``skinning.glsl``).
Linear blend skinning stores each matrix as its 4 columns (GL's column-major
order, i.e. the numpy matrix transposed); dual quaternion skinning stores the
real and the dual quaternion ``(x, y, z, w)`` and the joint's uniform scale
``(s, 0, 0, 0)`` (:func:`engine.skinning.palette_scales`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from engine.skinning import palette_scales, palette_to_dual_quaternions, skinning_palette

Array = np.ndarray

SKINNING_MODES = ("lbs", "dqs")
"""Linear blend skinning and dual quaternion skinning."""

TEXELS_PER_JOINT = {"lbs": 4, "dqs": 3}
"""How many ``vec4`` texels one joint takes in each skinning mode."""


def check_skinning_mode(skinning: str) -> str:
    """Return ``skinning`` if it is a known mode, else raise ``ValueError`` naming the choices."""
    if skinning not in TEXELS_PER_JOINT:
        raise ValueError(f"skinning mode must be one of {SKINNING_MODES}, got {skinning!r}")
    return skinning


def palette_texels(joint_ws: Array, inverse_bind: Array, skinning: str = "lbs") -> Array:
    """Texels ``(W * J * texels_per_joint, 4)`` float32 for W poses of one skeleton.

    Args:
        joint_ws: joint globals ``(W, J, 4, 4)``, world space.
        inverse_bind: inverse bind matrices ``(J, 4, 4)``, model space -> joint space.
        skinning: ``"lbs"`` (matrix columns) or ``"dqs"`` (real, dual quaternions, scale).
    """
    palette = skinning_palette(joint_ws, inverse_bind)
    if check_skinning_mode(skinning) == "lbs":
        texels = np.swapaxes(palette, -1, -2)
    else:
        real, dual = palette_to_dual_quaternions(palette)
        scale = np.zeros_like(real)
        scale[..., 0] = palette_scales(palette)
        texels = np.stack([real, dual, scale], axis=-2)
    return np.ascontiguousarray(texels, dtype=np.float32).reshape(-1, 4)


def pack_palettes(
    poses: Sequence[tuple[Array, Array]], skinning: str = "lbs"
) -> tuple[Array, list[int]]:
    """Concatenate the palettes of several batches into one upload.

    Args:
        poses: per batch ``(joint_ws (W, J, 4, 4), inverse_bind (J, 4, 4))``.
        skinning: palette layout, see :func:`palette_texels`.

    Returns:
        ``(texels (K, 4) float32, joint_offsets)``: batch ``b`` starts at joint
        ``joint_offsets[b]`` of the packed array.
    """
    chunks, offsets, joints = [], [], 0
    for joint_ws, inverse_bind in poses:
        offsets.append(joints)
        chunks.append(palette_texels(joint_ws, inverse_bind, skinning))
        joints += int(np.prod(np.shape(joint_ws)[:-2]))
    if not chunks:
        return np.zeros((0, 4), dtype=np.float32), offsets
    return np.concatenate(chunks), offsets
