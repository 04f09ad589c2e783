"""Write a skeleton's baked motion as Biovision Hierarchy (BVH) text, for tools that take no glTF.

The HIERARCHY is the model's skeleton: one ``ROOT`` block per root joint (most
files have one), each joint's ``OFFSET`` from its parent in the rest pose, and
an ``End Site`` on every leaf. The MOTION holds one line per frame: for each
joint in hierarchy order its rotation as ``Zrotation Xrotation Yrotation``
Euler degrees (the matrix ``Rz @ Rx @ Ry`` of the joint relative to its
parent), with ``Xposition Yposition Zposition`` in front for roots and for any
joint whose offset from its parent moves during the clip. Units are the
model's (metres for glTF). BVH has no scale: world linear parts are split into
rotation and scale (polar decomposition) and the offsets are measured in the
parent's rotated frame, so the joints' world positions and rotations come back
exactly, whatever scale a rig's nodes carry. Written to a temporary file and
renamed, so a failed write leaves no half file.
"""

from __future__ import annotations

import os

import numpy as np

from engine.assets.png import write_bytes_atomically
from engine.skeleton import Skeleton

Array = np.ndarray

ROTATION_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")

MOVING_OFFSET_M = 1e-5
"""A joint whose offset from its parent strays further than this from its rest offset gets position
channels (metres; float32 poses wobble by about a micrometre)."""


def write_bvh(skeleton: Skeleton, path: str | os.PathLike[str], joint_ws: Array, frame_time: float) -> None:
    """Write ``joint_ws`` ``(F, J, 4, 4)`` (world matrices per frame, skeleton order) to ``path``.

    Args:
        skeleton: the joints (names, parents, rest pose) the motion is for.
        path: the ``.bvh`` file, replaced atomically.
        joint_ws: world matrices of every joint at each frame.
        frame_time: seconds between frames, > 0.

    Raises:
        ValueError: ``joint_ws`` of the wrong shape or not finite, or a bad ``frame_time``.
    """
    joint_ws = np.asarray(joint_ws, dtype=float)
    count = skeleton.joint_count
    if joint_ws.ndim != 4 or joint_ws.shape[1:] != (count, 4, 4) or joint_ws.shape[0] < 1:
        raise ValueError(f"write_bvh {path}: joint_ws must be (F, {count}, 4, 4), got {joint_ws.shape}")
    if not np.all(np.isfinite(joint_ws)):
        raise ValueError(f"write_bvh {path}: joint_ws holds NaN or infinity")
    if not (np.isfinite(frame_time) and frame_time > 0):
        raise ValueError(f"write_bvh {path}: frame_time must be positive, got {frame_time}")
    rest_rot, rest_off = relative_rotations_offsets(skeleton.parents, skeleton.rest_global()[None])
    rot, off = relative_rotations_offsets(skeleton.parents, joint_ws)
    moving = (skeleton.parents < 0) | np.any(np.abs(off - rest_off) > MOVING_OFFSET_M, axis=(0, 2))
    order = _hierarchy_order(skeleton.parents)
    euler = np.degrees(np.unwrap(euler_zxy(rot), axis=0))  # (F, J, 3), no 360-degree flips between frames
    columns = [off[:, j] if moving[j] else np.zeros((off.shape[0], 0)) for j in order]
    motion = np.concatenate([np.concatenate([c, euler[:, j]], axis=1) for c, j in zip(columns, order,
                                                                                     strict=True)], axis=1)
    lines = ["HIERARCHY"]
    lines += _hierarchy_lines(skeleton, rest_off[0], moving)
    lines += ["MOTION", f"Frames: {joint_ws.shape[0]}", f"Frame Time: {frame_time:.9g}"]
    lines += [" ".join(f"{v:.6f}" for v in row) for row in motion]
    write_bytes_atomically(path, ("\n".join(lines) + "\n").encode("ascii"))


def relative_rotations_offsets(parents: Array, joint_ws: Array) -> tuple[Array, Array]:
    """Each joint's rotation ``(F, J, 3, 3)`` and offset ``(F, J, 3)`` relative to its parent's rotation.

    Rotations are the orthonormal polar factors of the world linear parts (any
    scale dropped); an offset is the joint's world position minus its parent's,
    in the parent's rotated frame (roots: world rotation and position).
    """
    u, _, vt = np.linalg.svd(joint_ws[..., :3, :3])
    flip = np.where(np.linalg.det(u @ vt) < 0, -1.0, 1.0)  # a mirrored linear part: keep a proper rotation
    u[..., :, 2] *= flip[..., None]
    world_rot = u @ vt
    pos = joint_ws[..., :3, 3]
    rot, off = world_rot.copy(), pos.copy()
    child = np.nonzero(parents >= 0)[0]
    parent_rot_t = np.swapaxes(world_rot[:, parents[child]], -1, -2)
    rot[:, child] = parent_rot_t @ world_rot[:, child]
    off[:, child] = np.einsum("fjab,fjb->fja", parent_rot_t, pos[:, child] - pos[:, parents[child]])
    return rot, off


def euler_zxy(rot: Array) -> Array:
    """Angles ``(..., 3)`` (z, x, y), radians, of rotations ``rot`` ``(..., 3, 3)`` = ``Rz @ Rx @ Ry``."""
    x = np.arctan2(rot[..., 2, 1], np.hypot(rot[..., 2, 0], rot[..., 2, 2]))
    z = np.arctan2(-rot[..., 0, 1], rot[..., 1, 1])
    y = np.arctan2(-rot[..., 2, 0], rot[..., 2, 2])
    return np.stack([z, x, y], axis=-1)


def _hierarchy_order(parents: Array) -> list[int]:
    """Joint indices depth first, children in skeleton order: the order BVH lists them in."""
    out: list[int] = []

    def visit(j: int) -> None:
        out.append(j)
        for c in np.nonzero(parents == j)[0]:
            visit(int(c))

    for root in np.nonzero(parents < 0)[0]:
        visit(int(root))
    return out


def _hierarchy_lines(skeleton: Skeleton, offsets: Array, moving: Array) -> list[str]:
    """The HIERARCHY blocks (without the keyword) of every root."""
    parents = skeleton.parents
    names = bvh_joint_names(skeleton.names)
    lines: list[str] = []

    def block(j: int, depth: int) -> None:
        pad = "\t" * depth
        kind = "ROOT" if parents[j] < 0 else "JOINT"
        channels = (POSITION_CHANNELS if moving[j] else ()) + ROTATION_CHANNELS
        lines.extend([f"{pad}{kind} {names[j]}", f"{pad}{{", f"{pad}\tOFFSET {_vec(offsets[j])}",
                      f"{pad}\tCHANNELS {len(channels)} {' '.join(channels)}"])
        children = np.nonzero(parents == j)[0]
        for c in children:
            block(int(c), depth + 1)
        if children.size == 0:  # a tail on the line of the bone, half its length (BVH needs an end)
            tail = 0.5 * offsets[j] if np.linalg.norm(offsets[j]) > 1e-9 else np.array([0.0, 0.01, 0.0])
            lines.extend([f"{pad}\tEnd Site", f"{pad}\t{{", f"{pad}\t\tOFFSET {_vec(tail)}", f"{pad}\t}}"])
        lines.append(f"{pad}}}")

    for root in np.nonzero(parents < 0)[0]:
        block(int(root), 0)
    return lines


def bvh_joint_names(names: tuple[str, ...] | list[str]) -> list[str]:
    """Joint names as BVH can hold them: whitespace becomes ``_``; a clash gets ``_<index>`` appended."""
    out: list[str] = []
    for i, name in enumerate(names):
        clean = "_".join(str(name).split()) or f"joint_{i}"
        out.append(clean if clean not in out else f"{clean}_{i}")
    return out


def _vec(v: Array) -> str:
    return " ".join(f"{x:.6f}" for x in v)
