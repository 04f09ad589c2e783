"""Skeleton display geometry (no GL): one octahedral bone shape and its placement per joint.

GAIT_SPEC §4: the skeleton is drawn with one bone model per joint, scaled by
the bone's display length (:meth:`engine.skeleton.Skeleton.bone_lengths`) so
that bones meet at the joints.
"""

from __future__ import annotations

import numpy as np

from engine.maths.transforms import normalize, rotation_between, scaling
from engine.skeleton import Skeleton

Array = np.ndarray

_WIDTH = 0.1
_WAIST = 0.2


def octahedron_bone() -> tuple[Array, Array, Array]:
    """A unit bone from the origin to ``(0, 1, 0)``, flat shaded.

    Returns:
        ``positions (24, 3)``, ``normals (24, 3)`` float32 and ``indices (8, 3)`` uint32,
        counter-clockwise seen from outside.
    """
    tip, base = np.array([0.0, 1.0, 0.0]), np.zeros(3)
    ring = np.array([[_WIDTH, _WAIST, 0.0], [0.0, _WAIST, -_WIDTH], [-_WIDTH, _WAIST, 0.0],
                     [0.0, _WAIST, _WIDTH]])
    tris = []
    for i in range(4):
        a, b = ring[i], ring[(i + 1) % 4]
        tris.append((tip, a, b))
        tris.append((base, b, a))
    positions = np.array(tris).reshape(-1, 3)
    faces = positions.reshape(-1, 3, 3)
    face_normals = normalize(np.cross(faces[:, 1] - faces[:, 0], faces[:, 2] - faces[:, 0]))
    normals = np.repeat(face_normals, 3, axis=0)
    indices = np.arange(24, dtype=np.uint32).reshape(8, 3)
    return positions.astype(np.float32), normals.astype(np.float32), indices


def bone_offsets(skeleton: Skeleton) -> Array:
    """Per-joint placement of the unit bone in the joint's own frame, ``(J, 4, 4)``.

    The bone points from the joint to its farthest child (a leaf continues its
    parent's direction) and is scaled to ``bone_lengths()``, so
    ``joint_ws @ bone_offsets`` draws the bones of a posed skeleton.
    """
    rest = skeleton.rest_global()
    lengths = skeleton.bone_lengths()
    positions = rest[:, :3, 3]
    direction_ms = np.tile([0.0, 1.0, 0.0], (skeleton.joint_count, 1))
    for j in range(skeleton.joint_count):
        kids = skeleton.children(j)
        if kids:
            far = max(kids, key=lambda k: np.linalg.norm(positions[k] - positions[j]))
            direction_ms[j] = positions[far] - positions[j]
        elif skeleton.parents[j] >= 0:
            direction_ms[j] = positions[j] - positions[skeleton.parents[j]]
        if np.linalg.norm(direction_ms[j]) < 1e-9:
            direction_ms[j] = (0.0, 1.0, 0.0)
    direction_ms = normalize(direction_ms) * lengths[:, None]
    inv_rest = np.linalg.inv(rest)
    local = np.einsum("jab,jb->ja", inv_rest[:, :3, :3], direction_ms)
    length_local = np.maximum(np.linalg.norm(local, axis=-1), 1e-9)
    return rotation_between(np.array([0.0, 1.0, 0.0]), local) @ scaling(length_local)
