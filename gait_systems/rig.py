"""The gait rig: what the walking needs to know about one model's skeleton, built once.

:func:`build_gait_rig` finds the canonical joints (:mod:`gait_systems.canonical`)
in a model's skeleton, by exact name or through a ``joint_map``
(canonical name -> model joint name, e.g. from :mod:`gait_systems.rig_mapping`),
and measures the rest pose: limb lengths, hip width, knee and elbow hinge axes,
and the heel and toe points of each foot (GAIT_SPEC §8, fig. 6.4: the heel has
the ankle's x and the toe the ball's x, both on the sole plane; the sole is the
lowest vertex skinned to the foot when the model has a mesh, else y = 0).

Rest joint orientations are never assumed to be identity: the gait poses each
canonical bone as a *delta* rotation applied to its rest global rotation, and
:func:`retarget_globals` writes every model joint from those (unmapped joints
follow their parent with their rest local transform).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.model import Model
from engine.maths.transforms import normalize, rotation_between
from engine.skinning import skin_vertices, skinning_palette
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.canonical import CANONICAL_JOINTS
from gait_systems.rig_arms import FINGERTIP_FLOOR, arm_meshes, elbow_axes, hang_arms, virtual_wrist
from gait_systems.rig_mapping import joint_map_for

Array = np.ndarray

LEG_JOINTS = np.array([[CJ[f"{n}.{s}"] for n in ("thigh", "shin", "foot", "toe")] for s in "LR"])
"""``(2, 4)`` canonical indices of thigh, shin, foot, toe for the left and right leg."""

ARM_JOINTS = np.array([[CJ[f"{n}.{s}"] for n in ("shoulder", "upper_arm", "forearm", "hand")]
                       for s in "LR"])
"""``(2, 4)`` canonical indices of shoulder, upper arm, forearm, hand per side."""

DOWN = np.array([0.0, -1.0, 0.0])

REACH_SHARE = (0.530 - 0.039) / 0.530
"""Thigh + shin over the standing hip-joint height in the reference body (Drillis & Contini: hip
joint at 0.530, ankle at 0.039 of body height). A rig's gait scale is its thigh + shin over this, so
short-shinned, big-footed characters step for the legs they have, not for their hip height."""

HIP_WIDTH_SHARE = 0.195
"""Hip-joint spacing over thigh + shin in the shipped adult (0.167 m on 0.859 m), the body the step
width is written for. Rigs with wider hips (KayKit 0.91, RobotExpressive 0.83) step wider by the
excess (:attr:`GaitRig.extra_step_width`): the feet under the hips, as the adult's are, not tucked
toward the middle line by legs leaning 20 degrees inwards, which lowered the pelvis and folded the knees."""

REFERENCE_BODY_HEIGHT = 1.75
"""Height of the body the walking's distances between walkers are written for (the shipped adult)."""

HEEL_BACK_SHARE = 0.3
"""The heel point lies this share of the ankle-to-ball distance behind the ankle (the adult's: 3.9 cm;
people's heel strikes behind the ankle and the foot rolls down over it, the heel rocker). The spec puts
it under the ankle, which lengthens the landing leg's reach by as much and bends its knee."""

TOE_SHARE = 0.58
"""The toes' length over the ankle-to-ball run of a rig without a foot mesh (the shipped adult's: 7.5 cm
on 13 cm)."""

OPTIONAL_JOINTS = ("neck", "shoulder", "hand", "toe")
"""Canonical joints a rig may lack; the gait places virtual ones (see :func:`build_gait_rig`)."""


@dataclass(frozen=True, eq=False)
class GaitRig:
    """Per-model constants of the walking (model space, metres; left then right on axis 0 of pairs).

    Attributes:
        model: the model.
        joint_index: ``(21,)`` model skeleton index of each canonical joint (-1 for a virtual
            one: :data:`OPTIONAL_JOINTS` the rig lacks are placed from their neighbours).
        rest_pos_ms: ``(21, 3)`` rest positions of the canonical joints.
        rest_rot_ms: ``(21, 3, 3)`` rest global linear parts (rotation, and any scale the
            rig carries) of the canonical joints.
        sole_y: height of the sole plane in model space.
        leg_length: the gait's length scale: the rest hip-joint height above the sole, or
            mean thigh + shin over :data:`REACH_SHARE` (the hip height of a reference-proportioned
            body with these legs) where that is less: steps must suit the legs the rig has.
        standing_hips_height: hips joint above the sole with both legs straight (ankle
            height + thigh + shin + the hips joint's rest offset above the hip joints).
        thigh_len, shin_len: ``(2,)`` hip->knee and knee->ankle lengths.
        upper_arm_len, forearm_len: ``(2,)`` shoulder->elbow and elbow->wrist lengths.
        knee_axis_ms: ``(2, 3)`` rest knee hinge axis (flexion is a positive turn about it).
        elbow_axis_ms: ``(2, 3)`` rest elbow hinge axis.
        heel_fs, toe_fs: ``(2, 3)`` heel and toe points in foot-joint space (spec §8).
        heel_off_ms, toe_off_ms: ``(2, 3)`` heel and toe minus the ankle, rest model space.
        toe_len: ``(2,)`` the toes' length from the toe point (the ball) to the footprint's front, metres
            (:data:`TOE_SHARE` of the ankle-to-ball run without a foot mesh): the late heel-off rolls
            onto their tip.
        facing_ms: ``(3, 3)`` yaw that turns the model to face +X; every ``_ms`` array here is
            already turned by it (so "model space" below means the model facing +X).
        arm_hang_dirs_ms: ``(2, 2, 3)`` unit upper-arm and forearm directions of
            the arms hung by IK at initialisation (spec §11).
        arm_hang_hinge_ms: ``(2, 3)`` elbow hinge axes of the hung arms.
        arm_hang_flexion: ``(2,)`` elbow flexion of the hung arms, radians.
        rest_bone_dirs_ms: ``(2, 4, 3)`` unit rest directions of thigh, shin,
            upper arm, forearm per side.
        trunk_lengths: ``(3,)`` hips->spine, spine->chest, chest->neck lengths.
        retarget_source: ``(J,)`` canonical index each model joint copies, or -1
            for joints that follow their parent.
        extra_step_width: metres added to the scaled step width: the hip-joint spacing beyond
            :data:`HIP_WIDTH_SHARE` of thigh + shin (0 for human proportions).
        hip_height: rest hip-joint height above the sole, the pendulum the gait's durations
            scale with (Froude's leg length: hip to ground). ``leg_length`` scales lengths and is
            less where the legs are short for the hip height (KayKit: 0.41 m of lengths, 0.52 m
            of pendulum; timed by its lengths it stepped 13 % quicker, knees over 10 deg a frame).
        body_scale: the rest body's height (sole to the top of the mesh, or of the joints without
            one) over :data:`REFERENCE_BODY_HEIGHT`: how far walkers keep from each other
            (RobotExpressive, authored 4.5 m tall: 2.5).
    """

    model: Model
    joint_index: Array
    rest_pos_ms: Array
    rest_rot_ms: Array
    sole_y: float
    leg_length: float
    standing_hips_height: float
    thigh_len: Array
    shin_len: Array
    upper_arm_len: Array
    forearm_len: Array
    knee_axis_ms: Array
    elbow_axis_ms: Array
    heel_fs: Array
    toe_fs: Array
    heel_off_ms: Array
    toe_off_ms: Array
    toe_len: Array
    facing_ms: Array
    arm_hang_dirs_ms: Array
    arm_hang_hinge_ms: Array
    arm_hang_flexion: Array
    rest_bone_dirs_ms: Array
    trunk_lengths: Array
    retarget_source: Array
    extra_step_width: float
    hip_height: float
    body_scale: float


def build_gait_rig(model: Model, joint_map: dict[str, str] | None = None) -> GaitRig:
    """Measure a model's skeleton for walking.

    Args:
        model: any humanoid model: one with the canonical joint names, or any
            other rig (mapped automatically by :func:`gait_systems.rig_mapping.joint_map_for`
            when ``joint_map`` is None).
        joint_map: canonical name -> model joint name; canonical names not in it
            are looked up by their own name.

    Raises:
        ValueError: canonical joints missing from the skeleton (all named), a
            joint_map naming unknown canonical joints, or a degenerate rest pose
            (zero-length limbs, feet not below the hips).
    """
    skel = model.skeleton
    joint_map = dict((joint_map_for(model) if joint_map is None else joint_map) or {})
    unknown = sorted(set(joint_map) - set(CANONICAL_JOINTS))
    if unknown:
        raise ValueError(f"gait rig for {model.path}: joint_map names unknown canonical joints {unknown}")
    names = [joint_map.get(c, c) for c in CANONICAL_JOINTS]
    missing = [f"{c} (as {n!r})" if n != c else c for c, n in zip(CANONICAL_JOINTS, names, strict=True)
               if skel.find(n) is None and c.partition(".")[0] not in OPTIONAL_JOINTS]
    if missing:
        raise ValueError(f"gait rig for {model.path}: skeleton lacks canonical joints {missing}; "
                         f"its joints are {list(skel.names)}")
    index = np.array([-1 if skel.find(n) is None else skel.index(n) for n in names])
    rest_g = skel.rest_global()
    pos = np.where((index >= 0)[:, None], rest_g[index, :3, 3], 0.0)
    rot = np.where((index >= 0)[:, None, None], rest_g[index, :3, :3], np.eye(3))
    facing = _facing_rotation(model, index, pos)
    pos = pos @ facing.T
    rot = facing @ rot
    turn = _head_turn(model, index, rest_g)
    if turn != 0.0:  # about the vertical through the head joint: the head and all it carries look ahead
        rot[CJ["head"]] = _yaw_matrix(turn) @ rot[CJ["head"]]
    verts = _rest_vertices(model, rest_g)
    sole_y = _sole_height(model, verts, index)
    balls, tips = zip(*(_ball_x(model, verts, index[CJ[f"foot.{s}"]], index[CJ[f"toe.{s}"]],
                                pos[CJ[f"foot.{s}"], 1], pos[CJ[f"toe.{s}"], 0], sole_y, facing)
                           for s in "LR"),
                      strict=True)
    wrists = [virtual_wrist(model, verts, index[CJ[f"forearm.{s}"]], pos[CJ[f"forearm.{s}"]],
                            pos[CJ[f"upper_arm.{s}"]], facing) for s in "LR"]
    _place_virtual_joints(index, pos, rot, balls, wrists)

    def seg(a: str, b: str) -> Array:
        return np.array([np.linalg.norm(pos[CJ[f"{b}.{s}"]] - pos[CJ[f"{a}.{s}"]]) for s in "LR"])

    thigh, shin = seg("thigh", "shin"), seg("shin", "foot")
    upper, fore = seg("upper_arm", "forearm"), seg("forearm", "hand")
    for label, arr in (("thigh", thigh), ("shin", shin), ("upper_arm", upper), ("forearm", fore)):
        if np.any(arr < 1e-4):
            raise ValueError(f"gait rig for {model.path}: {label} bone has zero length in the rest pose")
    hip_y = pos[LEG_JOINTS[:, 0], 1]
    if np.any(hip_y - sole_y < 0.1):
        raise ValueError(f"gait rig for {model.path}: hip joints are not above the feet "
                         f"(hip y {hip_y}, sole y {sole_y:.3f}); is the model Y-up?")
    ankle = pos[LEG_JOINTS[:, 2]]
    ball = pos[LEG_JOINTS[:, 3]].copy()
    ball[:, 0] = [b if b is not None else x for b, x in zip(balls, ball[:, 0], strict=True)]
    heel_ms = np.column_stack([ankle[:, 0] - HEEL_BACK_SHARE * (ball[:, 0] - ankle[:, 0]), np.full(2, sole_y),
                               ankle[:, 2]])
    toe_ms = np.column_stack([ball[:, 0], np.full(2, sole_y), ball[:, 2]])
    toe_len = np.array([t - b if t is not None else TOE_SHARE * (b - a)
                        for t, b, a in zip(tips, ball[:, 0], ankle[:, 0], strict=True)]).clip(0.0)
    foot_g = rest_g[index[LEG_JOINTS[:, 2]]]
    inv_foot = np.linalg.inv(foot_g)
    heel_fs = np.einsum("kij,kj->ki", inv_foot[:, :3, :3], heel_ms @ facing) + inv_foot[:, :3, 3]
    toe_fs = np.einsum("kij,kj->ki", inv_foot[:, :3, :3], toe_ms @ facing) + inv_foot[:, :3, 3]
    knee_axis = _hinge_axis(pos[LEG_JOINTS[:, 1]] - pos[LEG_JOINTS[:, 0]], np.array([0.0, 0.0, -1.0]))
    upper_bones = pos[ARM_JOINTS[:, 2]] - pos[ARM_JOINTS[:, 1]]
    elbow_axis = elbow_axes(upper_bones, pos[ARM_JOINTS[:, 3]] - pos[ARM_JOINTS[:, 2]],
                            _hinge_axis(upper_bones, np.array([0.0, 0.0, 1.0])))
    trunk = np.array([np.linalg.norm(pos[CJ[b]] - pos[CJ[a]])
                      for a, b in (("hips", "spine"), ("spine", "chest"), ("chest", "neck"))])
    hip_height = float(np.mean(hip_y) - sole_y)
    hang_dirs, hang_hinge = hang_arms(pos[ARM_JOINTS[:, 1]], upper, fore,
                                      arm_meshes(model, verts, index, pos, facing),
                                      sole_y + FINGERTIP_FLOOR * hip_height)
    flexion = np.arccos(np.clip(np.sum(hang_dirs[:, 0] * hang_dirs[:, 1], axis=-1), -1.0, 1.0))
    legs, arms = pos[LEG_JOINTS], pos[ARM_JOINTS]
    bones = np.stack([legs[:, 1] - legs[:, 0], legs[:, 2] - legs[:, 1],
                      arms[:, 2] - arms[:, 1], arms[:, 3] - arms[:, 2]], axis=1)
    source = np.full(skel.joint_count, -1)
    real = index >= 0
    source[index[real]] = np.arange(len(CANONICAL_JOINTS))[real]
    legs_len = float(np.mean(thigh + shin))
    hip_width = float(np.linalg.norm(np.subtract(*pos[LEG_JOINTS[:, 0]])))
    rig = GaitRig(
        model=model, joint_index=index, rest_pos_ms=pos, rest_rot_ms=rot, sole_y=float(sole_y),
        leg_length=float(min(np.mean(hip_y) - sole_y, np.mean(thigh + shin) / REACH_SHARE)),
        thigh_len=thigh, shin_len=shin,
        standing_hips_height=float(np.mean(ankle[:, 1] + thigh + shin - hip_y) + pos[CJ["hips"], 1] - sole_y),
        upper_arm_len=upper, forearm_len=fore, knee_axis_ms=knee_axis, elbow_axis_ms=elbow_axis,
        heel_fs=heel_fs, toe_fs=toe_fs, heel_off_ms=heel_ms - ankle, toe_off_ms=toe_ms - ankle,
        toe_len=toe_len,
        facing_ms=facing, arm_hang_dirs_ms=hang_dirs, arm_hang_hinge_ms=hang_hinge, arm_hang_flexion=flexion,
        rest_bone_dirs_ms=normalize(bones), trunk_lengths=trunk, retarget_source=source,
        extra_step_width=max(0.0, hip_width - HIP_WIDTH_SHARE * legs_len),
        hip_height=hip_height,
        body_scale=_body_height(model, verts, sole_y) / REFERENCE_BODY_HEIGHT,
    )
    return rig


def _facing_rotation(model: Model, index: Array, pos: Array) -> Array:
    """Yaw ``(3, 3)`` turning the model to face +X (the gait's convention).

    The facing comes from the toes (ankle -> ball, snapped to the nearest
    horizontal axis) when the rig has them, else from the loader's
    ``metadata["forward_axis"]`` (glTF characters face +Z), else +X.
    """
    toes = [index[CJ[f"toe.{s}"]] >= 0 for s in "LR"]
    if all(toes):
        d = np.mean(pos[LEG_JOINTS[:, 3]] - pos[LEG_JOINTS[:, 2]], axis=0)
        axis = ("+X" if d[0] > 0 else "-X") if abs(d[0]) >= abs(d[2]) else ("+Z" if d[2] > 0 else "-Z")
    else:
        axis = str(model.metadata.get("forward_axis", "+X"))
    angle = {"+X": 0.0, "+Z": np.pi / 2, "-X": np.pi, "-Z": -np.pi / 2}.get(axis)
    if angle is None:
        raise ValueError(f"gait rig for {model.path}: metadata forward_axis {axis!r} is not one of "
                         "+X, -X, +Z, -Z")
    return _yaw_matrix(angle)


HEAD_TURN_LIMIT = np.pi / 2
"""A head held more than this (radians) about the vertical away from how the model's own clips hold it."""


def _head_turn(model: Model, index: Array, rest_g: Array) -> float:
    """Turn about the vertical (radians) that brings the head's rest orientation to its clips' one.

    The stored pose of a glTF file is just the pose it was saved in. For each of
    the file's clips at its first key, the head's turn about the vertical
    relative to the chest is compared with the rest pose's; when the median
    differs by more than :data:`HEAD_TURN_LIMIT`, the rest pose holds the head
    turned away from how the model's animations hold it (RobotExpressive's is
    turned 174 degrees: its face plate behind its head while its toes and all 14
    clips look +Z), and that median is the correction. 0 otherwise, and for
    models without clips or glTF files.
    """
    if not model.metadata.get("animations") or not str(model.path).lower().endswith((".glb", ".gltf")):
        return 0.0
    from engine.assets.gltf_animation import read_gltf_clips, sample_clip

    head, chest = index[CJ["head"]], index[CJ["chest"]]
    rest = _relative_yaw(rest_g[head, :3, :3], rest_g[chest, :3, :3])
    turns = []
    for clip in read_gltf_clips(model.path).values():
        posed = model.skeleton.forward_kinematics(sample_clip(clip, model.skeleton, 0.0))
        turns.append(_relative_yaw(posed[head, :3, :3], posed[chest, :3, :3]) - rest)
    turn = float(np.median(np.angle(np.exp(1j * np.array(turns))))) if turns else 0.0
    return turn if abs(turn) > HEAD_TURN_LIMIT else 0.0


def _relative_yaw(a: Array, b: Array) -> float:
    """Turn about +Y (radians) of linear part ``a`` relative to ``b`` (scale removed): how far the
    relative rotation swings a horizontal line, the larger of two perpendicular ones."""
    rel = (a / np.linalg.norm(a, axis=0)) @ (b / np.linalg.norm(b, axis=0)).T
    angles = [np.arctan2(-f[2], f[0]) - np.arctan2(-v[2], v[0])
              for v in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])) for f in [rel @ v]]
    wrapped = np.angle(np.exp(1j * np.array(angles)))
    return float(wrapped[np.argmax(np.abs(wrapped))])


def _yaw_matrix(angle: float) -> Array:
    """``(3, 3)`` turn by ``angle`` radians about +Y."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _place_virtual_joints(index: Array, pos: Array, rot: Array, balls: list[float | None],
                          wrists: list[Array]) -> None:
    """Rest positions (in place) of optional canonical joints the rig lacks (index -1).

    A missing clavicle sits at its upper arm, a missing neck halfway from chest
    to head, a missing hand at ``wrists`` (from the forearm's children or mesh, see
    :func:`gait_systems.rig_arms.virtual_wrist`), a missing toe at the ball of the
    foot ``balls`` (x from the foot's mesh, see :func:`_ball_x`; 0.11 of the leg
    length ahead of the ankle without a mesh), on the ankle's height. Virtual joints have the rest
    orientation of their canonical parent and are never written to the model.
    """
    from gait_systems.canonical import CANONICAL_PARENTS

    def place(name: str, where: Array) -> None:
        i = CJ[name]
        pos[i] = where
        rot[i] = rot[CJ[CANONICAL_PARENTS[name]]]

    if index[CJ["neck"]] < 0:
        place("neck", 0.5 * (pos[CJ["chest"]] + pos[CJ["head"]]))
    for k, s in enumerate("LR"):
        if index[CJ[f"shoulder.{s}"]] < 0:
            place(f"shoulder.{s}", pos[CJ[f"upper_arm.{s}"]])
        if index[CJ[f"hand.{s}"]] < 0:
            place(f"hand.{s}", wrists[k])
        if index[CJ[f"toe.{s}"]] < 0:
            ankle = pos[CJ[f"foot.{s}"]]
            ball = balls[k]
            if ball is None:
                ball = ankle[0] + 0.11 * (pos[CJ[f"thigh.{s}"]][1] - ankle[1])
            place(f"toe.{s}", np.array([ball, ankle[1], ankle[2]]))


BALL_SHARE = 0.73
"""The ball of the foot (metatarsal heads) lies at 0.73 of the foot's length from the back of the heel."""


def _rest_vertices(model: Model, rest_g: Array) -> list[Array]:
    """``(N, 3)`` vertices of each mesh skinned to the rest pose ``rest_g`` ``(J, 4, 4)``, model space.

    The rest pose is what the gait measures; glTF files may bind their meshes in another pose.
    """
    palette = skinning_palette(rest_g, model.skeleton.inverse_bind)
    return [skin_vertices(m.positions, m.joints, m.weights, palette) for m in model.meshes]


def _ball_x(model: Model, verts: list[Array], foot: int, toe: int, ankle_y: float, toe_x: float,
            sole_y: float, facing: Array) -> tuple[float | None, float | None]:
    """Forward (gait frame, facing +X) positions of the ball of the foot, where the sole bends, and of the
    footprint's front (the toes' tip).

    The footprint is the vertices mostly skinned to ``foot`` or joints below it
    that lie in the lowest third between sole and ankle. A rig toe joint
    ``toe`` (at forward position ``toe_x``) is the ball when the mesh bends
    there: it lies in the footprint's front half and carries the footprint's
    front (KayKit's toes bend at 0.57 of its boot; pinned further on, the bent
    toes hovered and the heel rose on a lever half again as long). Otherwise the
    ball is :data:`BALL_SHARE` of the way from the footprint's back to its
    front: CesiumMan's toe joint sits 3 cm ahead of the ankle and the
    COLLADA-CTS boy's at the tip, skinning nothing. ``(None, None)`` without such a mesh.
    """
    below = [foot]
    for j in range(foot + 1, model.skeleton.joint_count):  # parents come before their children
        if model.skeleton.parents[j] in below:
            below.append(j)
    xs, on_toe = [], []
    for mesh, rest in zip(model.meshes, verts, strict=True):
        share = np.sum(np.where(np.isin(mesh.joints, below), mesh.weights, 0.0), axis=1)
        toe_share = np.sum(np.where(mesh.joints == toe, mesh.weights, 0.0), axis=1)
        pts = rest[share > 0.5] @ facing.T
        low = pts[:, 1] <= sole_y + (ankle_y - sole_y) / 3.0
        xs.append(pts[low, 0])
        on_toe.append(toe >= 0 and (toe_share[share > 0.5][low] > 0.5))
    xs = np.concatenate(xs) if xs else np.zeros(0)
    if xs.size < 4 or np.ptp(xs) < 0.02:
        return None, None
    front = xs >= xs.min() + 0.9 * np.ptp(xs)
    toe_carries_front = toe >= 0 and np.mean(np.concatenate(on_toe)[front]) > 0.5
    if toe_carries_front and xs.min() + 0.5 * np.ptp(xs) <= toe_x < xs.max():
        return float(toe_x), float(xs.max())
    return float(xs.min() + BALL_SHARE * np.ptp(xs)), float(xs.max())


def _body_height(model: Model, verts: list[Array], sole_y: float) -> float:
    """Top of the rest mesh (of the joints without one) above the sole, in the model's up axis."""
    tops = [float(v[:, 1].max()) for v in verts if len(v)]
    top = max(tops) if tops else float(model.skeleton.rest_global()[:, 1, 3].max())
    return max(top - sole_y, 1e-3)


def _sole_height(model: Model, verts: list[Array], index: Array) -> float:
    """Lowest vertex mostly skinned to a foot or toe joint; 0 (the model's floor) without a mesh."""
    feet = index[LEG_JOINTS[:, 2:].ravel()]
    feet = feet[feet >= 0]
    lows = []
    for mesh, rest in zip(model.meshes, verts, strict=True):
        on_foot = np.isin(mesh.joints, feet)
        share = np.sum(np.where(on_foot, mesh.weights, 0.0), axis=1)
        sel = share > 0.5
        if np.any(sel):
            lows.append(float(rest[sel, 1].min()))
    return min(lows) if lows else 0.0


def _hinge_axis(bone_ms: Array, axis_when_hanging: Array) -> Array:
    """Hinge axes ``(2, 3)`` of limbs whose upper bone points along ``bone_ms`` ``(2, 3)`` at rest.

    The axis a limb hanging straight down would flex about (legs: -Z so the
    knee goes forward, arms: +Z), carried to the rest bone direction by the
    smallest rotation and made perpendicular to the bone (T-pose and A-pose arms
    get their own correct axes).
    """
    rot = rotation_between(np.broadcast_to(DOWN, bone_ms.shape), bone_ms)[:, :3, :3]
    axis = rot @ axis_when_hanging
    d = normalize(bone_ms)
    return normalize(axis - np.sum(axis * d, axis=-1, keepdims=True) * d)


def retarget_globals(rig: GaitRig, canonical_ws: Array, root_ws: Array) -> Array:
    """World matrices of every model joint from posed canonical joints.

    Args:
        rig: the model's gait rig.
        canonical_ws: ``(W, 21, 4, 4)`` posed world matrices of the canonical joints.
        root_ws: ``(W, 4, 4)`` walker frames; their linear part (the heading) turns unmapped roots.

    Returns:
        ``(W, J, 4, 4)`` float32 in ``rig.model.skeleton`` order: a canonical joint copies its posed
        matrix; any other joint is ``parent @ rest_local``, and an unmapped root (KayKit's ``root``,
        the Godot robot's ``MASTER``, RobotExpressive's ``Bone``) is placed by
        :func:`placement_matrices`: it walks with the walker instead of staying at the spawn point.
    """
    skel = rig.model.skeleton
    count = canonical_ws.shape[0]
    out = np.empty((count, skel.joint_count, 4, 4), dtype=np.float32)
    placement = None
    for j, (src, parent) in enumerate(zip(rig.retarget_source, skel.parents, strict=True)):
        if src >= 0:
            out[:, j] = canonical_ws[:, src]
        elif parent >= 0:
            out[:, j] = out[:, parent] @ skel.rest_local[j].astype(np.float32)
        else:
            if placement is None:
                placement = placement_matrices(rig, canonical_ws, root_ws[:, :3, :3])
            out[:, j] = placement @ skel.rest_local[j]
    return out


def placement_matrices(rig: GaitRig, canonical_ws: Array, heading_ws: Array) -> Array:
    """``(W, 4, 4)`` where each walker's model space lies now: the model's own placement.

    The model (as loaded, before :attr:`GaitRig.facing_ms`) turned to the walker's heading
    ``heading_ws`` ``(W, 3, 3)`` and moved so that its floor point under the rest hips lies under
    the posed hips, on the floor of the lower foot (its ankle less the ankle's rest height above the
    sole). A root joint placed by it keeps its rest offset from the hips horizontally and stands
    on the ground the walker stands on.
    """
    hips = canonical_ws[:, CJ["hips"], :3, 3]
    ankles = LEG_JOINTS[:, 2]
    ankle_rise = rig.rest_pos_ms[ankles, 1] - rig.sole_y
    floor = np.min(canonical_ws[:, ankles, 1, 3] - ankle_rise, axis=1)
    under_hips_ms = np.array([rig.rest_pos_ms[CJ["hips"], 0], rig.sole_y, rig.rest_pos_ms[CJ["hips"], 2]])
    out = np.zeros((canonical_ws.shape[0], 4, 4))
    out[:, :3, :3] = heading_ws @ rig.facing_ms
    out[:, :3, 3] = np.column_stack([hips[:, 0], floor, hips[:, 2]]) - heading_ws @ under_hips_ms
    out[:, 3, 3] = 1.0
    return out
