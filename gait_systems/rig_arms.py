"""The arms of a gait rig, measured from the rest pose: the wrist of a rig without a hand joint, each
elbow's own hinge axis, and the arms hung by IK (GAIT_SPEC §11).

The gait poses a bone as a rotation taking its rest direction and rest hinge to the posed ones
(:func:`gait_systems.kernels.frames.frame_delta_into`), so both must be the mesh's own: a forearm
read the wrong way, or an elbow bent about the wrong axis, turns the forearm mesh away from where the
gait means it to be. RobotExpressive's forearms hang from a horizontal upper arm at rest (an L, its
wrist below the elbow); read as continuing the upper arm they were turned forward to the horizontal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.model import Model
from engine.maths.transforms import normalize

Array = np.ndarray

WRIST_SHARE = 0.6
"""A rig without a wrist joint: the wrist lies this share of the forearm-and-hand mesh's reach from
the elbow (the human forearm is 0.146 and the hand 0.108 of body height: the wrist at 0.57)."""

CHILD_REACH = 0.25
"""Children of a forearm joint mark its wrist when their mean lies at least this share of the upper
arm's length from the elbow (RobotExpressive's palm joints); nearer, they are twist or helper joints."""

BENT_REST = np.radians(25.0)
"""An elbow bent more than this at rest flexes about the normal of the plane its bones span; a straighter
one (T-pose, A-pose) about the axis a hanging arm would flex about, carried to its rest direction."""


def virtual_wrist(model: Model, vertices: list[Array], forearm: int, elbow: Array, shoulder: Array,
                  facing: Array) -> Array:
    """Rest wrist ``(3,)`` (gait model space) of a rig whose forearm joint has no hand joint below it.

    The mean of the forearm joint's children where they lie away from the elbow; else
    :data:`WRIST_SHARE` of the way along the mesh the forearm and its children move (elbow to its
    centroid, as far as it reaches that way: the Godot robot's forearm, claws included); else, with
    no such mesh, 0.85 of the upper arm's length on along the upper arm.

    Args:
        model: the model; ``vertices`` its meshes skinned to the rest pose (model space as loaded).
        forearm: skeleton index of the forearm (elbow) joint.
        elbow, shoulder: ``(3,)`` rest elbow and shoulder joints, gait model space (facing +X).
        facing: ``(3, 3)`` yaw from the model as loaded to the gait's model space.
    """
    skel = model.skeleton
    upper = float(np.linalg.norm(elbow - shoulder))
    rest = skel.rest_global()[:, :3, 3] @ facing.T
    kids = skel.children(forearm)
    if kids and np.linalg.norm(rest[kids].mean(axis=0) - elbow) > CHILD_REACH * upper:
        return rest[kids].mean(axis=0)
    below = _subtree(skel, forearm)
    pts = [v[np.isin(np.asarray(m.joints)[np.arange(m.vertex_count), np.argmax(m.weights, axis=1)], below)]
           for m, v in zip(model.meshes, vertices, strict=True)]
    pts = np.concatenate(pts) @ facing.T if pts else np.zeros((0, 3))
    if len(pts) >= 4 and np.linalg.norm(pts.mean(axis=0) - elbow) > 0.1 * upper:
        along = normalize(pts.mean(axis=0) - elbow)
        return elbow + WRIST_SHARE * float(np.max((pts - elbow) @ along)) * along
    return elbow + 0.85 * (elbow - shoulder)


def elbow_axes(upper_ms: Array, fore_ms: Array, straight_axes: Array) -> Array:
    """Rest elbow hinge axes ``(2, 3)`` (flexion a positive turn about them).

    Args:
        upper_ms, fore_ms: ``(2, 3)`` rest upper-arm and forearm bones.
        straight_axes: ``(2, 3)`` the axes for arms straight at rest (see :data:`BENT_REST`).
    """
    bend = np.arccos(np.clip(np.sum(normalize(upper_ms) * normalize(fore_ms), axis=-1), -1.0, 1.0))
    bent = normalize(np.cross(upper_ms, fore_ms))
    return np.where((bend > BENT_REST)[:, None], bent, straight_axes)


HANG_REACH = 0.97
"""Wrist target of a hung arm from the shoulder, over the arm's reach: the elbow a little bent."""

HANG_FORWARD = 0.15
"""Forward share of the hung wrist target's distance from the shoulder."""

FINGERTIP_FLOOR = 0.25
"""Hung fingertips stay at least this share of the hip height above the sole (a person's hang at 0.72
of it; RobotExpressive's forearm and hand, 1.74 m under a 0.66 m upper arm, reached the ground)."""

THIGH_CONTACT = 0.7
"""Share of the forearm's thickness that stays outside the body beside the hung arm (the hand brushes
the thigh; RobotExpressive's forearms hung through its legs, RiggedFigure's into its hips)."""


@dataclass(frozen=True)
class ArmMeshes:
    """What the meshes say about hanging the arms (gait model space).

    Attributes:
        body: ``(N, 3)`` rest vertices of the trunk and legs (not arms, neck or head).
        tip_reach: ``(2,)`` elbow to fingertip along the rest forearm.
        radius: ``(2,)`` forearm and hand thickness about that line (95th percentile).
    """

    body: Array
    tip_reach: Array
    radius: Array


def arm_meshes(model: Model, vertices: list[Array], index: Array, rest_ms: Array, facing: Array) -> ArmMeshes:
    """:class:`ArmMeshes` of ``model`` (``vertices`` skinned to the rest pose, as loaded; ``index``
    canonical -> skeleton joint, -1 virtual; ``rest_ms`` ``(21, 3)`` canonical rest positions)."""
    from gait_systems.canonical import CANONICAL_INDEX as CJ

    skel = model.skeleton
    owner = np.concatenate([np.asarray(m.joints)[np.arange(m.vertex_count), np.argmax(m.weights, axis=1)]
                            for m in model.meshes]) if model.meshes else np.zeros(0, dtype=int)
    pts = np.concatenate(vertices) @ facing.T if model.meshes else np.zeros((0, 3))
    excluded = np.zeros(len(pts), dtype=bool)
    reach, radius = [], []
    for s in "LR":
        elbow, wrist = rest_ms[CJ[f"forearm.{s}"]], rest_ms[CJ[f"hand.{s}"]]
        along = normalize(wrist - elbow)
        arm = np.isin(owner, _subtree(skel, index[CJ[f"upper_arm.{s}"]]))
        fore = np.isin(owner, _subtree(skel, index[CJ[f"forearm.{s}"]]))
        excluded |= arm
        rel = pts[fore] - elbow
        far = float(np.linalg.norm(wrist - elbow))
        reach.append(max(far, float(np.max(rel @ along))) if len(rel) else far)
        side = rel - np.outer(rel @ along, along)
        radius.append(float(np.percentile(np.linalg.norm(side, axis=1), 95)) if len(rel) else 0.0)
    neck = index[CJ["neck"]] if index[CJ["neck"]] >= 0 else index[CJ["head"]]
    excluded |= np.isin(owner, _subtree(skel, neck))
    return ArmMeshes(pts[~excluded], np.array(reach), np.array(radius))


def _subtree(skel, joint: int) -> list[int]:
    """``joint`` and every joint below it."""
    below = [joint]
    for j in range(joint + 1, skel.joint_count):  # parents come before their children
        if skel.parents[j] in below:
            below.append(j)
    return below


def hang_arms(shoulder: Array, upper: Array, fore: Array, meshes: ArmMeshes, floor_y: float
              ) -> tuple[Array, Array]:
    """Upper-arm and forearm directions ``(2, 2, 3)`` and hinges ``(2, 3)`` of arms hung by IK.

    The wrist target lies below the shoulder joint ``shoulder`` ``(2, 3)`` at :data:`HANG_REACH` of the
    arm's reach (``upper``, ``fore`` ``(2,)`` lengths), :data:`HANG_FORWARD` of it forward, so the elbow
    rests a little bent (spec §11); out to the side as far as the forearm needs to pass beside the
    body (:data:`THIGH_CONTACT`), and higher, the elbow bending more, where the fingertips would hang
    below ``floor_y`` (:data:`FINGERTIP_FLOOR`).
    """
    from gait_systems.kernels.ik import solve_two_bone_ik

    side = np.sign(shoulder[:, 2]) + (shoulder[:, 2] == 0) * np.array([-1.0, 1.0])
    lateral = np.abs(shoulder[:, 2])
    share = np.full(2, HANG_REACH)
    for _ in range(2):  # the hung arm's height span decides the clearance, which moves it a little
        elbow, hand, hinge = _hang(shoulder, upper, fore, share, side * lateral, solve_two_bone_ik)
        tip = hand + (meshes.tip_reach - fore)[:, None] * normalize(hand - elbow)
        for k in range(2):
            body = meshes.body[(meshes.body[:, 2] * side[k] > 0) & (meshes.body[:, 1] >= tip[k, 1])
                               & (meshes.body[:, 1] <= elbow[k, 1])]
            if len(body):
                lateral[k] = max(lateral[k], float(np.max(np.abs(body[:, 2])))
                                 + THIGH_CONTACT * meshes.radius[k])
        for k in range(2):
            for candidate in np.arange(HANG_REACH, 0.5, -0.01):
                e, h, _ = _hang(shoulder[k:k + 1], upper[k:k + 1], fore[k:k + 1], np.array([candidate]),
                                side[k:k + 1] * lateral[k:k + 1], solve_two_bone_ik)
                share[k] = candidate
                if (h + (meshes.tip_reach[k] - fore[k]) * normalize(h - e))[0, 1] >= floor_y:
                    break
    elbow, hand, hinge = _hang(shoulder, upper, fore, share, side * lateral, solve_two_bone_ik)
    return np.stack([normalize(elbow - shoulder), normalize(hand - elbow)], axis=1), hinge


def _hang(shoulder: Array, upper: Array, fore: Array, share: Array, target_z: Array, solve
          ) -> tuple[Array, Array, Array]:
    """Elbow, wrist and hinge of arms reaching ``share`` of their reach from ``shoulder``, the wrist
    :data:`HANG_FORWARD` of that ahead and at ``target_z`` across (as far as the reach allows)."""
    reach = share * (upper + fore)
    forward = HANG_FORWARD * reach
    across = np.clip(target_z - shoulder[:, 2], -0.9 * reach, 0.9 * reach)
    down = np.sqrt(np.maximum(reach**2 - forward**2 - across**2, 1e-12))
    target = shoulder + np.column_stack([forward, -down, across])
    return solve(shoulder, target, upper, fore, np.tile([-1.0, 0.0, 0.0], (len(upper), 1)))


def posed_arm_directions(model: Model, upper_arm: int, forearm: int, joint_ws: Array) -> tuple[Array, Array]:
    """Unit upper-arm (shoulder -> elbow joint) and forearm (elbow -> centroid of the mesh the forearm
    and all below it move) directions ``(F, 3)`` of ``model`` posed by ``joint_ws`` ``(F, J, 4, 4)``
    (skeleton indices ``upper_arm``, ``forearm``): the arm as it shows, whatever the rig's joints say.
    Without such a mesh the forearm points to its first child joint, or on along the upper arm."""
    from engine.skinning import skin_vertices, skinning_palette

    below = _subtree(model.skeleton, forearm)
    parts = []
    for mesh in model.meshes:
        owner = np.asarray(mesh.joints)[np.arange(mesh.vertex_count), np.argmax(mesh.weights, axis=1)]
        keep = np.isin(owner, below)
        if keep.any():
            parts.append((mesh.positions[keep], mesh.joints[keep], mesh.weights[keep]))
    joint_ws = np.asarray(joint_ws, dtype=float)
    elbow = joint_ws[:, forearm, :3, 3]
    upper = normalize(elbow - joint_ws[:, upper_arm, :3, 3])
    if parts:
        palette = skinning_palette(joint_ws, model.skeleton.inverse_bind)
        skinned = [skin_vertices(p, j, w, palette) for p, j, w in parts]
        centroid = np.concatenate(skinned, axis=-2).mean(axis=-2)
        return upper, normalize(centroid - elbow)
    if len(below) > 1:
        return upper, normalize(joint_ws[:, below[1], :3, 3] - elbow)
    return upper, upper
