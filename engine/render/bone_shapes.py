"""Skeleton display geometry (no GL): one octahedral bone shape and its placement per joint.

GAIT_SPEC §4: the skeleton is drawn with one bone model per joint, scaled by
the bone's display length so that bones meet at the joints (:func:`bone_offsets`).
"""

from __future__ import annotations

import numpy as np

from engine.assets.model import Model
from engine.maths.transforms import normalize, rotation_between, scaling
from engine.skinning import skin_vertices, skinning_palette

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


def shown_joints(model: Model) -> Array:
    """``(K,)`` joints whose bones the skeleton view draws: those that move vertices and their ancestors.

    Rig helpers that skin nothing and carry nothing that does (IK and pole targets, control and orient
    bones: the Godot robot's ``HEAD``, ``*-LEGCONTROL`` ...) have no bone; they drew a fan of spikes
    around the body. A model without meshes shows every joint.
    """
    skel = model.skeleton
    if not model.meshes:
        return np.arange(skel.joint_count)
    weight = np.zeros(skel.joint_count)
    for mesh in model.meshes:
        np.add.at(weight, np.asarray(mesh.joints, dtype=np.intp).ravel(), np.asarray(mesh.weights).ravel())
    shown = weight > 0.0
    for j in range(skel.joint_count - 1, 0, -1):  # parents come before their children
        if shown[j] and skel.parents[j] >= 0:
            shown[skel.parents[j]] = True
    return np.nonzero(shown)[0]


LEAF_SHARE = 0.5
"""A leaf bone's length over its parent's (it has no child to reach)."""

INSIDE_SHARE = 0.9
"""Share of the way to the rest mesh's bounds a leaf bone may reach, so its tip stays inside the skin."""


def bone_offsets(model: Model) -> tuple[Array, Array]:
    """The bones of :func:`shown_joints` and the unit bone's placement in each joint's own frame.

    A bone points from its joint to its farthest shown child (any child where none is shown: a toe tip
    marker) and reaches it. A leaf points along the vertices it moves (joint to their centroid) and
    reaches :data:`INSIDE_SHARE` of their farthest extent that way (RobotExpressive's feet and
    fingers, the Godot robot's forearms); a leaf moving no vertices continues its parent's direction
    at :data:`LEAF_SHARE` of its length, no further than :data:`INSIDE_SHARE` of the way to the
    rest-posed mesh's bounds (the COLLADA-CTS boy's head bone stuck out of the skull).
    ``joint_ws[..., joints, :, :] @ offsets`` draws the bones of a posed skeleton.

    Returns:
        ``(joints (K,) int, offsets (K, 4, 4))``.
    """
    skeleton = model.skeleton
    joints = shown_joints(model)
    shown = np.zeros(skeleton.joint_count, dtype=bool)
    shown[joints] = True
    rest = skeleton.rest_global()
    positions = rest[:, :3, 3]
    vertices, owner = _rest_vertices(model, rest)
    low, high = (vertices.min(axis=0), vertices.max(axis=0)) if len(vertices) else \
        (np.full(3, -np.inf), np.full(3, np.inf))
    vectors = np.zeros((skeleton.joint_count, 3))
    for j in range(skeleton.joint_count):  # parents first: a leaf may read its parent's bone
        kids = skeleton.children(j)
        targets = [k for k in kids if shown[k]] or kids
        parent = skeleton.parents[j]
        own = vertices[owner == j] - positions[j]
        if targets:
            vectors[j] = max((positions[k] - positions[j] for k in targets), key=np.linalg.norm)
        elif len(own) and np.linalg.norm(own.mean(axis=0)) > 1e-6:
            along = _unit(own.mean(axis=0))
            vectors[j] = INSIDE_SHARE * float(np.max(own @ along)) * along
        else:
            along = _unit(positions[j] - positions[parent]) if parent >= 0 else np.array([0.0, 1.0, 0.0])
            vectors[j] = LEAF_SHARE * (np.linalg.norm(vectors[parent]) if parent >= 0 else 0.2) * along
            vectors[j] *= min(1.0, INSIDE_SHARE * _reach_inside(positions[j], vectors[j], low, high))
        if np.linalg.norm(vectors[j]) < 1e-9:
            vectors[j] = (0.0, 1e-3, 0.0)
    inv_rest = np.linalg.inv(rest)
    local = np.einsum("jab,jb->ja", inv_rest[:, :3, :3], vectors)
    length_local = np.maximum(np.linalg.norm(local, axis=-1), 1e-9)
    offsets = rotation_between(np.array([0.0, 1.0, 0.0]), local) @ scaling(length_local)
    return joints, offsets[joints]


def _unit(v: Array) -> Array:
    n = np.linalg.norm(v)
    return v / n if n > 1e-12 else np.array([0.0, 1.0, 0.0])


def _rest_vertices(model: Model, rest: Array) -> tuple[Array, Array]:
    """Every mesh vertex skinned to the rest pose ``(N, 3)`` and the joint weighing most on it ``(N,)``."""
    if not model.meshes:
        return np.zeros((0, 3)), np.zeros(0, dtype=int)
    palette = skinning_palette(rest, model.skeleton.inverse_bind)
    pts = np.concatenate([skin_vertices(m.positions, m.joints, m.weights, palette) for m in model.meshes])
    owner = np.concatenate([np.asarray(m.joints)[np.arange(m.vertex_count), np.argmax(m.weights, axis=1)]
                            for m in model.meshes])
    return pts, owner


def _reach_inside(start: Array, vector: Array, low: Array, high: Array) -> float:
    """How many times ``vector`` fits from ``start`` to the box ``low``..``high`` (inf: never leaves it)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        wall = np.where(vector > 0, high, low)
        limits = np.where(vector != 0, (wall - start) / vector, np.inf)
    return float(max(np.min(limits), 0.0))
