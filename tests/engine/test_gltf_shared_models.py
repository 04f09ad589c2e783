"""Every glTF / GLB test model in ../shared/models loads, and skins as its own file says it should.

Expected joint, vertex and triangle counts are the facts listed in each
folder's SOURCE.txt. The skinning check compares our Model (skeleton, bind
vertices, palette = FK(local) @ inverse_bind) under random poses with the glTF
semantics computed straight from the file's matrices (node hierarchy, the
skins' own inverse bind matrices, raw vertices), so the loader's rebinding of
rest to bind and its rigid parts are checked against the file, not themselves.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.assets import load_model
from engine.assets.gltf_accessors import GltfDocument
from engine.assets.gltf_container import read_gltf_file
from engine.assets.gltf_nodes import read_node_tree
from engine.maths.quaternions import quat_from_axis_angle, quat_to_matrix
from engine.skinning import skin_vertices
from tests.shared_models import SHARED_MODELS as MODELS
from tests.shared_models import needs_shared_models

pytestmark = needs_shared_models

RELATIVE_TOLERANCE = 1e-4
"""Skinned positions must agree within this fraction of the model's size."""

# file, joints, vertices, triangles, meshes (primitives), rigid parts, rest pose is the bind pose
CASES = [
    ("glb_cesiumman_collada2gltf/CesiumMan.glb", 19, 3273, 4672, 1, 0, True),
    ("glb_godot_platformer_robot/player.glb", 27, 1396, 1911, 2, 0, True),
    ("glb_robot_expressive/RobotExpressive.glb", 43, 7214, 3237, 19, 15, False),
    ("gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf", 21, 6578, 6756, 8, 0, True),
    ("gltf_kaykit_rig_medium_mannequin/Med_MovementBasic.glb", 23, 0, 0, 0, 0, True),
    ("gltf_simple_skin_minimal/simple_skin.gltf", 2, 10, 8, 1, 0, True),
]
IDS = [c[0].split("/")[-1] for c in CASES]

SOURCE_JOINT_NAMES = {
    "CesiumMan.glb": "Skeleton_torso_joint_1, Skeleton_torso_joint_2, torso_joint_3, Skeleton_neck_joint_1, "
    "Skeleton_neck_joint_2, Skeleton_arm_joint_L__4_, Skeleton_arm_joint_R, Skeleton_arm_joint_L__3_, "
    "Skeleton_arm_joint_R__2_, Skeleton_arm_joint_L__2_, Skeleton_arm_joint_R__3_, leg_joint_L_1, "
    "leg_joint_R_1, leg_joint_L_2, leg_joint_R_2, leg_joint_L_3, leg_joint_R_3, leg_joint_L_5, leg_joint_R_5",
    "player.glb": "MASTER, hip, waist, chest, neck, headtracker, head, vent, r-arm, r-forearm, l-arm, "
    "l-forearm, r-thigh, r-leg, r-foot, l-thigh, l-leg, l-foot, HEAD, r-LEGCONTROL, l-LEGCONTROL, "
    "r-LEGORIENT, l-LEGORIENT, r-ARMCONTROL, l-ARMCONTROL, r-ARMORIENT, l-ARMORIENT",
    "manny_med_mod.gltf": "root, hips, spine, chest, upperarm.l, lowerarm.l, wrist.l, hand.l, upperarm.r, "
    "lowerarm.r, wrist.r, hand.r, head, upperleg.l, lowerleg.l, foot.l, toes.l, upperleg.r, lowerleg.r, "
    "foot.r, toes.r",
    "simple_skin.gltf": "node1, node2",
}


def _load(rel: str):
    return load_model(MODELS / rel)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_counts_match_source(case):
    rel, joints, vertices, triangles, meshes, rigid, rest_is_bind = case
    model = _load(rel)
    assert model.skeleton.joint_count == joints
    assert model.vertex_count == vertices
    assert model.triangle_count == triangles
    assert len(model.meshes) == meshes
    assert len(model.metadata["rigid_parts"]) == rigid
    assert model.metadata["rest_is_bind_pose"] is rest_is_bind
    assert model.metadata["forward_axis"] == "+Z"
    name = rel.split("/")[-1]
    if name in SOURCE_JOINT_NAMES:
        assert set(model.skeleton.names) == set(SOURCE_JOINT_NAMES[name].split(", "))


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_mesh_data_is_well_formed(case):
    model = _load(case[0])
    for mesh in model.meshes:
        n = mesh.vertex_count
        assert mesh.positions.shape == (n, 3) and mesh.positions.dtype == np.float32
        assert mesh.normals.shape == (n, 3) and mesh.uvs.shape == (n, 2)
        assert mesh.joints.shape == (n, 4) and mesh.joints.dtype == np.uint16
        assert mesh.indices.dtype == np.uint32 and mesh.indices.max() < n
        assert int(mesh.joints.max()) < model.skeleton.joint_count
        np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-6)
        assert np.all(mesh.weights >= 0)
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-4)
        assert 0 <= mesh.material < len(model.materials)


BIND_AT_REST = [c for c in CASES if c[6] and c[2]]
WITH_MESH = [c for c in CASES if c[2]]


@pytest.mark.parametrize("case", BIND_AT_REST, ids=[c[0].split("/")[-1] for c in BIND_AT_REST])
def test_rest_pose_skins_to_the_bind_mesh(case):
    model = _load(case[0])
    palette = model.skeleton.rest_global() @ model.skeleton.inverse_bind
    size = np.ptp(np.concatenate([m.positions for m in model.meshes]), axis=0).max()
    for mesh in model.meshes:
        skinned = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette)
        assert np.abs(skinned - mesh.positions).max() <= RELATIVE_TOLERANCE * size


def _random_local_rotations(count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(count, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    r = np.tile(np.eye(4), (count, 1, 1))
    r[:, :3, :3] = quat_to_matrix(quat_from_axis_angle(axes, rng.uniform(-0.6, 0.6, count)))
    return r


def _file_semantics(path: Path, delta_of_node: dict[int, np.ndarray]) -> list[np.ndarray]:
    """Posed vertices per primitive, from the file's own matrices (glTF 2.0 §3.7.3)."""
    d = GltfDocument(read_gltf_file(str(path)))
    tree = read_node_tree(d)
    nodes = d.array("nodes")
    local = tree.local.copy()
    for n, delta in delta_of_node.items():
        local[n] = local[n] @ delta
    posed = local.copy()
    for n in tree.scene_nodes:
        if tree.parents[n] >= 0:
            posed[n] = posed[tree.parents[n]] @ local[n]
    out = []
    for n in tree.scene_nodes:
        if "mesh" not in nodes[n]:
            continue
        for prim in d.array("meshes")[nodes[n]["mesh"]]["primitives"]:
            pos = d.accessor(prim["attributes"]["POSITION"])
            if "skin" in nodes[n]:
                skin = d.array("skins")[nodes[n]["skin"]]
                ibm = d.accessor(skin["inverseBindMatrices"])
                palette = posed[skin["joints"]] @ ibm
                out.append(skin_vertices(pos, d.accessor(prim["attributes"]["JOINTS_0"]),
                                         d.accessor(prim["attributes"]["WEIGHTS_0"]), palette))
            else:
                out.append(pos @ posed[n][:3, :3].T + posed[n][:3, 3])
    return out


@pytest.mark.parametrize("case", WITH_MESH, ids=[c[0].split("/")[-1] for c in WITH_MESH])
def test_random_pose_skins_like_the_file(case):
    """Our palette on our bind vertices == the file's palette on the file's vertices, in any pose."""
    path = MODELS / case[0]
    model = load_model(path)
    skel = model.skeleton
    delta = _random_local_rotations(skel.joint_count, seed=7)
    d = GltfDocument(read_gltf_file(str(path)))
    tree = read_node_tree(d)
    node_of_name = {name: i for i, name in enumerate(tree.names)}
    expected = _file_semantics(path, {node_of_name[name]: delta[j] for j, name in enumerate(skel.names)})
    palette = skel.forward_kinematics(skel.rest_local @ delta) @ skel.inverse_bind
    size = np.ptp(np.concatenate(expected), axis=0).max()
    assert len(expected) == len(model.meshes)
    for mesh, want in zip(model.meshes, expected, strict=True):
        got = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette)
        assert np.abs(got - want).max() <= RELATIVE_TOLERANCE * size, mesh.name


def test_characters_stand_upright_on_the_floor():
    """glTF is Y-up: the standing humanoids' rest meshes reach from y ~ 0 to their height."""
    for rel, height in (("glb_cesiumman_collada2gltf/CesiumMan.glb", 1.5),
                        ("gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf", 2.2),
                        ("glb_godot_platformer_robot/player.glb", 2.1)):
        model = _load(rel)
        lo, hi = model.bounds()
        assert abs(lo[1]) < 0.02 and abs(hi[1] - height) < 0.05, rel


def test_textures_file_and_embedded():
    kaykit = _load("gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf")
    assert kaykit.materials[0].texture_path == str((MODELS / "gltf_kaykit_rig_medium_mannequin"
                                                    / "mannequin_texture.png").resolve())
    assert kaykit.materials[0].texture_bytes is None
    cesium = _load("glb_cesiumman_collada2gltf/CesiumMan.glb")
    assert cesium.materials[0].texture_path is None
    assert cesium.materials[0].texture_bytes[:8] == b"\x89PNG\r\n\x1a\n"
    robot = _load("glb_robot_expressive/RobotExpressive.glb")
    assert robot.materials[0].diffuse_color == pytest.approx((0.373757988, 0.371300429, 0.334965020, 1.0))


def test_robot_expressive_legs_are_rigid_parts_of_their_joints():
    robot = _load("glb_robot_expressive/RobotExpressive.glb")
    parts = dict(robot.metadata["rigid_parts"])
    assert parts["LegL"] == "UpperLegL" and parts["LowerLegL_1"] == "LowerLegL"
    assert parts["FootR_1"] == "FootR" and parts["Head_2"] == "Head"
    foot = next(m for m in robot.meshes if m.name.startswith("FootR_1/"))
    assert np.all(foot.joints[:, 0] == robot.skeleton.index("FootR")) and np.all(foot.weights[:, 0] == 1)


def test_cesiumman_glb_and_dae_agree():
    """The same character through both loaders: joint names and standing height."""
    glb = _load("glb_cesiumman_collada2gltf/CesiumMan.glb")
    dae = load_model(MODELS / "dae_cesiumman_blender" / "CesiumMan.dae")
    assert glb.skeleton.joint_count == dae.skeleton.joint_count == 19
    assert set(glb.skeleton.names) == set(dae.skeleton.names)
    heights = [m.bounds()[1][1] - m.bounds()[0][1] for m in (glb, dae)]
    assert heights[0] == pytest.approx(heights[1], rel=0.01)
    legs = [np.linalg.norm(np.diff(m.skeleton.rest_global()[[m.skeleton.index(f"leg_joint_L_{k}")
                                                                for k in (1, 2, 3)], :3, 3], axis=0), axis=1)
            for m in (glb, dae)]
    np.testing.assert_allclose(legs[0], legs[1], rtol=0.01)  # thigh and shin lengths
