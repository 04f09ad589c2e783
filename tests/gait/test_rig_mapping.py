"""Rig mapping: every humanoid shared model, and hand-built skeletons in each naming convention."""

from __future__ import annotations

import json

import numpy as np
import pytest

from assets import character_path
from engine.assets import Model, load_model
from engine.maths.transforms import translation
from engine.skeleton import Skeleton
from gait_systems.canonical import CANONICAL_JOINTS, CANONICAL_PARENTS, SIDES
from gait_systems.rig_mapping import (
    REQUIRED_JOINTS,
    find_humanoid_joints,
    joint_map_for,
    load_joint_map,
    map_humanoid_joints,
    read_joint_name,
)
from tests.shared_models import SHARED_MODELS as MODELS
from tests.shared_models import needs_shared_models

UP = np.array([0.0, 1.0, 0.0])

CESIUM_MAN = {  # the same skeleton in the GLB and the DAE
    "hips": "Skeleton_torso_joint_1", "spine": "Skeleton_torso_joint_2", "chest": "torso_joint_3",
    "neck": "Skeleton_neck_joint_1", "head": "Skeleton_neck_joint_2", "thigh.L": "leg_joint_L_1",
    "shin.L": "leg_joint_L_2", "foot.L": "leg_joint_L_3", "toe.L": "leg_joint_L_5",
    "upper_arm.L": "Skeleton_arm_joint_L__4_", "hand.L": "Skeleton_arm_joint_L__2_",
    "upper_arm.R": "Skeleton_arm_joint_R", "hand.R": "Skeleton_arm_joint_R__3_"}
KAYKIT = {
    "hips": "hips", "spine": "spine", "chest": "chest", "head": "head", "upper_arm.L": "upperarm.l",
    "forearm.L": "lowerarm.l", "hand.L": "wrist.l", "thigh.R": "upperleg.r", "shin.R": "lowerleg.r",
    "foot.R": "foot.r", "toe.R": "toes.r"}
# The joints each model's SOURCE.txt hierarchy says play each part.
SHARED = {
    "glb_cesiumman_collada2gltf/CesiumMan.glb": CESIUM_MAN,
    "dae_cesiumman_blender/CesiumMan.dae": CESIUM_MAN,
    "glb_godot_platformer_robot/player.glb": {
        "hips": "hip", "spine": "waist", "chest": "chest", "neck": "neck", "head": "head",
        "thigh.R": "l-thigh", "shin.R": "l-leg", "foot.R": "l-foot", "upper_arm.L": "r-arm",
        "forearm.L": "r-forearm"},
    "glb_robot_expressive/RobotExpressive.glb": {
        "hips": "Body", "spine": "Abdomen", "chest": "Torso_1", "neck": "Neck", "head": "Head",
        "shoulder.L": "ShoulderL", "upper_arm.L": "UpperArmL", "forearm.L": "LowerArmL",
        "thigh.R": "UpperLegR", "shin.R": "LowerLegR", "foot.R": "FootR"},
    "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf": KAYKIT,
    "gltf_kaykit_rig_medium_mannequin/Med_MovementBasic.glb": KAYKIT,  # clips only: no mesh, + handslots
    "dae_riggedfigure_blender/RiggedFigure.dae": {
        "hips": "torso_joint_1", "spine": "torso_joint_2", "chest": "torso_joint_3", "neck": "neck_joint_1",
        "head": "neck_joint_2", "thigh.L": "leg_joint_L_1", "shin.L": "leg_joint_L_2",
        "foot.L": "leg_joint_L_3", "toe.L": "leg_joint_L_5", "upper_arm.R": "arm_joint_R_1",
        "forearm.R": "arm_joint_R_2", "hand.R": "arm_joint_R_3"},
    "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae": {
        "hips": "root", "spine": "pelvis", "chest": "spine", "neck": "neck", "head": "null_head",
        "thigh.L": "l_hip", "shin.L": "l_knee", "foot.L": "l_ankle", "toe.L": "l_null_toe",
        "upper_arm.R": "r_humerus", "forearm.R": "r_ulna", "hand.R": "r_wrist"},
}
MISSING = {
    "dae_cesiumman_blender/CesiumMan.dae": ("shoulder.L", "shoulder.R"),
    "dae_riggedfigure_blender/RiggedFigure.dae": ("shoulder.L", "shoulder.R"),
    "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae": ("shoulder.L", "shoulder.R"),
    "glb_cesiumman_collada2gltf/CesiumMan.glb": ("shoulder.L", "shoulder.R"),
    "glb_godot_platformer_robot/player.glb": ("shoulder.L", "hand.L", "shoulder.R", "hand.R",
                                              "toe.L", "toe.R"),
    "glb_robot_expressive/RobotExpressive.glb": ("hand.L", "hand.R", "toe.L", "toe.R"),
    "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf": ("neck", "shoulder.L", "shoulder.R"),
    "gltf_kaykit_rig_medium_mannequin/Med_MovementBasic.glb": ("neck", "shoulder.L", "shoulder.R"),
}
MIRRORED_NAMES = {"glb_godot_platformer_robot/player.glb"}
"""l-* joints sit on the character's right: the feet point +Z (foot mesh check), l-thigh is at -X."""
FOOT_OUTSIDE_SHIN = {"glb_robot_expressive/RobotExpressive.glb"}
"""IK-style rig: FootL/FootR hang from the root bone, not from the lower legs (SOURCE.txt)."""


@needs_shared_models
@pytest.mark.parametrize("rel", sorted(SHARED), ids=lambda r: r.split("/")[-1])
def test_shared_humanoids_map_plausibly(rel):
    model = load_model(MODELS / rel)
    skel = model.skeleton
    result = find_humanoid_joints(skel, forward_axis=model.metadata.get("forward_axis"))
    for canonical, joint in SHARED[rel].items():
        assert result.joints[canonical] == joint
    assert result.missing_optional == MISSING[rel]
    assert result.sides_from == ("geometry (names mirrored)" if rel in MIRRORED_NAMES else "names")
    assert set(REQUIRED_JOINTS) <= set(result.joints)
    assert len(set(result.joints.values())) == len(result.joints)  # no model joint plays two parts
    pos = skel.rest_global()[:, :3, 3]

    def at(c: str) -> np.ndarray:
        return pos[skel.index(result.joints[c])]

    forward = np.asarray(result.forward_ms)
    left = np.cross(UP, forward)
    for s in SIDES:
        assert at(f"thigh.{s}")[1] > at(f"shin.{s}")[1] > at(f"foot.{s}")[1]
        assert skel.index(result.joints[f"thigh.{s}"]) in _ancestors(skel, result.joints[f"shin.{s}"])
        if rel not in FOOT_OUTSIDE_SHIN:
            assert skel.index(result.joints[f"shin.{s}"]) in _ancestors(skel, result.joints[f"foot.{s}"])
        if f"toe.{s}" in result.joints:  # the toes point the way the file's convention says it faces
            toe = at(f"toe.{s}") - at(f"foot.{s}")
            assert toe @ forward > 0.5 * np.linalg.norm(toe[[0, 2]])
    assert (at("thigh.L") - at("thigh.R")) @ left > 0  # left leg on the character's left
    for s in SIDES if model.meshes else ():  # the feet, as meshed, point the way the character faces
        foot = skel.index(result.joints[f"foot.{s}"])
        toe = skel.find(result.joints.get(f"toe.{s}", ""))
        verts = np.concatenate([m.positions[np.isin(m.joints[:, 0], [foot, toe]) & (m.weights[:, 0] > 0.5)]
                                for m in model.meshes])
        assert (verts.mean(axis=0) - at(f"foot.{s}")) @ forward > 0.02
    if "upper_arm.L" in result.joints:
        assert (at("upper_arm.L") - at("upper_arm.R")) @ left > 0
        assert at("chest")[1] > at("hips")[1]


def _ancestors(skel: Skeleton, name: str) -> set[int]:
    out, j = set(), int(skel.parents[skel.index(name)])
    while j >= 0:
        out.add(j)
        j = int(skel.parents[j])
    return out


# -- hand-built skeletons, one per naming convention ------------------------------------------------------

TEMPLATE = {  # canonical joint -> rest position, facing +X, left = -Z
    "hips": (0, 1.0, 0), "spine": (0, 1.1, 0), "chest": (0, 1.3, 0), "neck": (0, 1.5, 0), "head": (0, 1.6, 0),
    "shoulder": (0, 1.45, -0.05), "upper_arm": (0, 1.45, -0.18), "forearm": (0, 1.45, -0.45),
    "hand": (0, 1.45, -0.7), "thigh": (0, 0.95, -0.1), "shin": (0, 0.5, -0.1), "foot": (0, 0.08, -0.1),
    "toe": (0.12, 0.02, -0.1),
}


def _position(canonical: str) -> np.ndarray:
    base, _, side = canonical.partition(".")
    p = np.array(TEMPLATE[base], dtype=float)
    if side == "R":
        p[2] = -p[2]
    return p


def build(joints: list[tuple[str, str | None, str]]) -> Skeleton:
    """Skeleton from ``(name, parent name, canonical joint whose template position it takes)``."""
    names = [j[0] for j in joints]
    parents = [names.index(p) if p else -1 for _, p, _ in joints]
    pos = np.array([_position(c) for _, _, c in joints])
    local = np.stack([translation(pos[i] - (pos[p] if p >= 0 else 0)) for i, p in enumerate(parents)])
    return Skeleton.build(names, parents, local)[0]


def _renamed(name_of: dict[str, str]) -> list[tuple[str, str | None, str]]:
    """The canonical tree as ``(name, parent name, canonical)``, renamed by ``name_of``."""
    return [(name_of.get(c, c), name_of.get(p, p) if p else None, c) for c, p in CANONICAL_PARENTS.items()]


def from_names(name_of: dict[str, str], extra: list[tuple[str, str | None, str]] = ()) -> Skeleton:
    """A canonical-shaped skeleton renamed by ``name_of`` (canonical -> name), plus extra joints."""
    return build(_renamed(name_of) + list(extra))


def _sided(pattern: dict[str, str]) -> dict[str, str]:
    """Canonical -> name from per-role patterns with ``{s}``/``{l}``/``{side}`` placeholders."""
    out = {}
    for role, pat in pattern.items():
        if "{" not in pat:
            out[role] = pat
            continue
        for s, side in (("L", "Left"), ("R", "Right")):
            out[f"{role}.{s}"] = pat.format(s=s, l=s.lower(), side=side)
    return out


MIXAMO = _sided({"hips": "Hips", "spine": "Spine", "chest": "Spine2", "neck": "Neck", "head": "Head",
                 "shoulder": "{side}Shoulder", "upper_arm": "{side}Arm", "forearm": "{side}ForeArm",
                 "hand": "{side}Hand", "thigh": "{side}UpLeg", "shin": "{side}Leg", "foot": "{side}Foot",
                 "toe": "{side}ToeBase"})
UNREAL = _sided({"hips": "pelvis", "spine": "spine_01", "chest": "spine_03", "neck": "neck_01",
                 "head": "head", "shoulder": "clavicle_{l}", "upper_arm": "upperarm_{l}",
                 "forearm": "lowerarm_{l}", "hand": "hand_{l}", "thigh": "thigh_{l}", "shin": "calf_{l}",
                 "foot": "foot_{l}", "toe": "ball_{l}"})
RIGIFY = _sided({"hips": "DEF-spine", "spine": "DEF-spine.001", "chest": "DEF-spine.003",
                 "neck": "DEF-spine.004", "head": "DEF-spine.006", "shoulder": "DEF-shoulder.{s}",
                 "upper_arm": "DEF-upper_arm.{s}", "forearm": "DEF-forearm.{s}", "hand": "DEF-hand.{s}",
                 "thigh": "DEF-thigh.{s}", "shin": "DEF-shin.{s}", "foot": "DEF-foot.{s}",
                 "toe": "DEF-toe.{s}"})
METARIG = _sided({"hips": "spine", "spine": "spine.001", "chest": "spine.003", "neck": "spine.004",
                  "head": "spine.006", "shoulder": "shoulder.{s}", "upper_arm": "upper_arm.{s}",
                  "forearm": "forearm.{s}", "hand": "hand.{s}", "thigh": "thigh.{s}", "shin": "shin.{s}",
                  "foot": "foot.{s}", "toe": "toe.{s}"})
CTS_BOY = _sided({"hips": "root", "spine": "pelvis", "chest": "spine", "neck": "neck", "head": "null_head",
                  "shoulder": "{l}_clavicle", "upper_arm": "{l}_humerus", "forearm": "{l}_ulna",
                  "hand": "{l}_wrist", "thigh": "{l}_hip", "shin": "{l}_knee", "foot": "{l}_ankle",
                  "toe": "{l}_null_toe"})


@pytest.mark.parametrize("name_of, extra", [
    (MIXAMO, []),
    ({c: f"mixamorig:{n}" for c, n in MIXAMO.items()},
     [("mixamorig:LeftToe_End", "mixamorig:LeftToeBase", "toe.L"),
      ("mixamorig:HeadTop_End", "mixamorig:Head", "head"),
      ("mixamorig:LeftHandIndex1", "mixamorig:LeftHand", "hand.L")]),
    (UNREAL, [("thigh_twist_01_l", "thigh_l", "thigh.L"), ("calf_twist_01_r", "calf_r", "shin.R"),
              ("lowerarm_correctiveRoot_l", "upperarm_l", "upper_arm.L"),
              ("thigh_correctiveRoot_r", "pelvis", "hips"),
              ("ik_foot_root", "pelvis", "hips"), ("ik_foot_l", "ik_foot_root", "foot.L"),
              ("ik_hand_r", "ik_foot_root", "hand.R")]),
    (RIGIFY, [("ORG-thigh.L", "DEF-spine", "thigh.L"), ("MCH-thigh_ik.L", "DEF-spine", "thigh.L"),
              ("thigh_ik.L", "DEF-spine", "thigh.L"), ("DEF-thigh.L.001", "DEF-thigh.L", "shin.L"),
              ("foot_heel_ik.R", "DEF-spine", "foot.R"), ("ORG-shin.R", "DEF-thigh.R", "shin.R")]),
    (METARIG, [("heel.02.L", "shin.L", "foot.L"), ("pelvis.L", "spine", "thigh.L"),
               ("breast.R", "spine.003", "upper_arm.R")]),
    (CTS_BOY, []),
    ({c: c for c in CANONICAL_JOINTS}, []),
], ids=["mixamo", "mixamo-prefixed", "unreal", "rigify", "metarig", "cts-boy", "canonical"])
def test_naming_conventions(name_of, extra):
    skel = from_names(name_of, extra)
    result = find_humanoid_joints(skel)
    assert result.joints == {c: name_of[c] for c in CANONICAL_JOINTS}
    assert result.missing_optional == () and result.sides_from == "names"
    np.testing.assert_allclose(result.forward_ms, [1, 0, 0], atol=1e-9)  # from the toes


def test_cmu_hip_joint_bone_is_not_the_thigh():
    """CMU BVH rigs put a short LHipJoint above LeftUpLeg; the thigh is LeftUpLeg."""
    cmu = dict(MIXAMO, spine="LowerBack", chest="Spine1")
    rebuilt = []
    for name, parent, c in _renamed(cmu):
        if name in ("LeftUpLeg", "RightUpLeg"):
            hip = "LHipJoint" if name.startswith("Left") else "RHipJoint"
            rebuilt.append((hip, parent, "hips"))
            parent = hip
        rebuilt.append((name, parent, c))
    result = map_humanoid_joints(build(rebuilt))
    assert result["thigh.L"] == "LeftUpLeg" and result["thigh.R"] == "RightUpLeg"
    assert result["hips"] == "Hips" and result["spine"] == "LowerBack" and result["chest"] == "Spine1"


def test_numbered_chains_are_cut_by_order():
    """CesiumMan/RiggedFigure style: leg_joint_L_1..5, arm_joint_L_1..3, torso_joint_1..3."""
    name_of = {"hips": "torso_joint_1", "spine": "torso_joint_2", "chest": "torso_joint_3",
               "neck": "neck_joint_1", "head": "neck_joint_2"}
    for s in SIDES:
        name_of.update({f"upper_arm.{s}": f"arm_joint_{s}_1", f"forearm.{s}": f"arm_joint_{s}_2",
                        f"hand.{s}": f"arm_joint_{s}_3", f"thigh.{s}": f"leg_joint_{s}_1",
                        f"shin.{s}": f"leg_joint_{s}_2", f"foot.{s}": f"leg_joint_{s}_3",
                        f"toe.{s}": f"leg_joint_{s}_5"})
    joints = [(n, "torso_joint_3" if p and p.startswith("shoulder") else p, c)
              for n, p, c in _renamed(name_of) if not c.startswith("shoulder")]
    result = find_humanoid_joints(build(joints))
    assert result.joints == {c: n for c, n in name_of.items()}
    assert result.missing_optional == ("shoulder.L", "shoulder.R")


def test_sides_from_geometry_when_names_do_not_say():
    legs = [("pelvis", None, "hips")]
    for s, k in (("L", 1), ("R", 2)):
        legs += [(f"thigh{k}", "pelvis", f"thigh.{s}"), (f"shin{k}", f"thigh{k}", f"shin.{s}"),
                 (f"foot{k}", f"shin{k}", f"foot.{s}")]
    skel = build(legs)
    with pytest.raises(ValueError, match="thigh.L"):
        map_humanoid_joints(skel)  # no forward axis: left and right cannot be told apart
    result = find_humanoid_joints(skel, forward_axis="+X")
    assert result.sides_from == "geometry"
    assert result.joints["thigh.L"] == "thigh1" and result.joints["foot.R"] == "foot2"
    mirrored = find_humanoid_joints(skel, forward_axis="-X")
    assert mirrored.joints["thigh.L"] == "thigh2"


def test_names_contradicting_the_toes_are_swapped():
    """A rig named from the viewer's side: its 'left' leg is on the character's right."""
    swapped = {c: (c[:-1] + {"L": "R", "R": "L"}[c[-1]] if c[-2:] in (".L", ".R") else c)
               for c in CANONICAL_JOINTS}
    result = find_humanoid_joints(from_names(swapped))
    assert result.sides_from == "geometry (names mirrored)"
    assert result.joints["thigh.L"] == "thigh.R" and result.joints["hand.R"] == "hand.L"


def test_missing_required_joint_names_what_is_missing_and_the_joints():
    skel = from_names({c: c for c in CANONICAL_JOINTS if c not in ("foot.R", "toe.R")}
                      | {"foot.R": "hoof", "toe.R": "claw"})
    with pytest.raises(ValueError) as info:
        map_humanoid_joints(skel)
    message = str(info.value)
    assert "foot.R" in message and "'hoof'" in message and "joint map" in message


def test_explicit_map_file_fills_the_gap(tmp_path):
    skel = from_names({c: c for c in CANONICAL_JOINTS} | {"foot.R": "hoof", "toe.R": "claw"})
    path = tmp_path / "map.json"
    path.write_text(json.dumps({"foot.R": "hoof", "toe.R": "claw"}))
    assert load_joint_map(path) == {"foot.R": "hoof", "toe.R": "claw"}
    result = map_humanoid_joints(skel, path)
    assert result["foot.R"] == "hoof" and result["toe.R"] == "claw" and result["shin.R"] == "shin.R"


@pytest.mark.parametrize("content, problem", [
    ("[1, 2]", "JSON object"), ('{"foot.R": 3}', "JSON object"), ("{oops", "cannot be read"),
    ('{"paw.R": "hoof"}', "unknown canonical joints"),
])
def test_bad_joint_map_files(tmp_path, content, problem):
    path = tmp_path / "map.json"
    path.write_text(content)
    with pytest.raises(ValueError, match=problem):
        load_joint_map(path)


def test_joint_map_naming_an_absent_joint():
    skel = from_names({c: c for c in CANONICAL_JOINTS})
    with pytest.raises(ValueError, match="lacks"):
        map_humanoid_joints(skel, {"foot.R": "hoof"})


@pytest.mark.parametrize("name, side, role, helper", [
    ("mixamorig:LeftUpLeg", "L", "thigh", False), ("UpperLegL", "L", "thigh", False),
    ("l-thigh", "L", "thigh", False), ("r-leg", "R", "shin", False), ("calf_r", "R", "shin", False),
    ("Skeleton_arm_joint_L__4_", "L", "arm_chain", False), ("leg_joint_R_5", "R", "leg_chain", False),
    ("l-LEGCONTROL", "L", None, True), ("PoleTargetR", "R", None, True), ("thigh_ik.L", "L", "thigh", True),
    ("LeftToe_End", "L", "toe", True), ("handslot.l", "L", None, True), ("toes.l", "L", "toe", False),
    ("l_null_toe", "L", "toe", False), ("Spine1", None, "spine_like", False), ("HEAD", None, "head", False),
])
def test_read_joint_name(name, side, role, helper):
    parsed = read_joint_name(name)
    assert (parsed.side, parsed.helper) == (side, helper)
    if role is not None:
        assert parsed.role == role


# -- automatic mapping for the gait rig ---------------------------------------------------------------

@needs_shared_models
def test_joint_map_for_maps_other_rigs_and_leaves_canonical_ones():
    adult = load_model(character_path("adult"))
    assert joint_map_for(adult) is None
    robot = load_model(MODELS / "glb_godot_platformer_robot" / "player.glb")
    assert joint_map_for(robot)["thigh.R"] == "l-thigh"  # names mirrored, sides from the toes' mesh


def test_joint_map_for_names_the_file_and_what_is_missing():
    skel = from_names({c: c for c in CANONICAL_JOINTS if c not in ("foot.R", "toe.R")}
                      | {"foot.R": "hoof", "toe.R": "claw", "hips": "pelvis"})
    with pytest.raises(ValueError, match=r"hooved\.dae: .*foot\.R.*'hoof'"):
        joint_map_for(Model("hooved.dae", skel, [], []))
