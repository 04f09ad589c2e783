"""COLLADA writer: other readers accept the file, and our loader reads back the same data."""

from __future__ import annotations

import os
from pathlib import Path

import collada
import numpy as np
import pytest
from collada import schema
from lxml import etree

from engine.assets import load_model
from engine.assets.collada_writer import write_collada
from engine.assets.model import Material, MeshPrimitive, Model
from engine.maths.transforms import rotation_axis_angle, translation
from engine.skeleton import Skeleton
from tests.shared_models import SHARED_MODELS, needs_shared_models

NS = {"c": "http://www.collada.org/2005/11/COLLADASchema"}
"""Real rigged models made by others (read-only test data next to the repository)."""
FLOAT_TOLERANCE = 1e-6
"""Numbers are printed with 7 significant digits: read-back agrees to 5e-7 relative; 1e-6 leaves margin."""


def _primitive(name: str, offset: np.ndarray, joints: int, rng: np.random.Generator, material: int
               ) -> MeshPrimitive:
    """A closed octahedron (8 triangles) with 1 to 3 influences per vertex."""
    pos = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float) * 0.3
    pos = (pos + offset).astype(np.float32)
    tris = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]],
                    np.uint32)
    count = rng.integers(1, 4, size=6)
    jnt = np.zeros((6, 4), np.uint16)
    wgt = np.zeros((6, 4), np.float32)
    for v, c in enumerate(count):
        jnt[v, :c] = rng.choice(joints, size=c, replace=False)
        w = rng.random(c) + 0.1
        wgt[v, :c] = w / w.sum()
    normals = (pos - offset) / np.linalg.norm(pos - offset, axis=1, keepdims=True)
    uvs = rng.random((6, 2)).astype(np.float32)
    return MeshPrimitive(name, pos, normals.astype(np.float32), uvs, tris, jnt, wgt, material)


@pytest.fixture
def model(tmp_path) -> Model:
    """Three joints with rotated rest orientations, two primitives, a textured and a plain material."""
    rng = np.random.default_rng(3)
    local = np.stack([
        translation([0.1, 1.0, 0.0]) @ rotation_axis_angle([0.0, 1.0, 0.0], 0.4),
        translation([0.0, 0.5, -0.2]) @ rotation_axis_angle([1.0, 0.0, 1.0], -0.7),
        translation([0.3, 0.0, 0.25]) @ rotation_axis_angle([0.2, 1.0, 0.0], 1.1),
    ])
    skel, _ = Skeleton.build(["hips", "upper_arm.L", "hand.L"], [-1, 0, 1], local)
    (tmp_path / "tex").mkdir()
    texture = tmp_path / "tex" / "skin_D.png"
    texture.write_bytes(b"\x89PNG\r\n\x1a\nnot really")
    meshes = [_primitive("body", np.array([0.0, 1.0, 0.0]), 3, rng, 0),
              _primitive("hat", np.array([0.0, 1.8, 0.1]), 3, rng, 1)]
    materials = [Material("skin", (1.0, 1.0, 1.0, 1.0), str(texture)), Material("felt", (0.2, 0.4, 0.6, 1.0))]
    return Model(str(tmp_path / "in-memory"), skel, meshes, materials)


def _influences(mesh: MeshPrimitive) -> list[dict[int, float]]:
    return [{int(j): float(w) for j, w in zip(js, ws, strict=True) if w > 0}
            for js, ws in zip(mesh.joints, mesh.weights, strict=True)]


def test_pycollada_sees_skin_joints_and_bind_matrices(model, tmp_path):
    path = tmp_path / "m.dae"
    write_collada(model, path)
    doc = collada.Collada(str(path), ignore=[])
    assert len(doc.controllers) == 2
    for skin, mesh in zip(doc.controllers, model.meshes, strict=True):
        assert isinstance(skin, collada.controller.Skin)
        assert [str(n) for n in skin.weight_joints.data.ravel()] == list(model.skeleton.names)
        np.testing.assert_allclose(skin.joint_matrices["hand.L"],
                                   model.skeleton.inverse_bind[2], atol=FLOAT_TOLERANCE)
        np.testing.assert_array_equal(skin.vcounts, (mesh.weights > 0).sum(axis=1))
        np.testing.assert_allclose(skin.bind_shape_matrix, np.eye(4))
    bound = list(doc.scene.objects("controller"))
    assert len(bound) == 2
    assert doc.images[0].path == "tex/skin_D.png"
    joint_nodes = etree.parse(str(path)).findall(".//c:node[@type='JOINT']", NS)
    assert [n.get("sid") for n in joint_nodes] == list(model.skeleton.names)


def test_file_is_valid_against_the_collada_141_schema(model, tmp_path):
    path = tmp_path / "m.dae"
    write_collada(model, path)
    validator = schema.ColladaValidator()
    assert validator.validate(etree.parse(str(path))), validator.COLLADA_SCHEMA_1_4_1_INSTANCE.error_log


def test_models_without_materials_or_meshes_are_still_valid(model, tmp_path):
    validator = schema.ColladaValidator()
    bare = Model("bare", model.skeleton, [model.meshes[0]], [])
    bare.meshes[0].material = 0
    write_collada(bare, tmp_path / "bare.dae")
    assert validator.validate(etree.parse(str(tmp_path / "bare.dae")))
    back = load_model(tmp_path / "bare.dae")
    np.testing.assert_allclose(back.meshes[0].positions, model.meshes[0].positions, atol=FLOAT_TOLERANCE)
    write_collada(Model("joints only", model.skeleton, [], []), tmp_path / "joints.dae")
    assert validator.validate(etree.parse(str(tmp_path / "joints.dae")))


def test_matrices_are_row_major_in_the_file(model, tmp_path):
    path = tmp_path / "m.dae"
    write_collada(model, path)
    node = etree.parse(str(path)).find(".//c:node[@sid='upper_arm.L']/c:matrix", NS)
    values = np.array(node.text.split(), float).reshape(4, 4)
    np.testing.assert_allclose(values, model.skeleton.rest_local[1], atol=FLOAT_TOLERANCE)
    assert values[1, 3] == pytest.approx(0.5)  # translation in the last column, read row by row


def _assert_same_model(back: Model, model: Model) -> None:
    """Same joints, bind pose and meshes; the same rest pose where the original's rest pose is its bind
    pose (the COLLADA loader always rests a skin in its bind pose; the file keeps the node matrices)."""
    skel, ref = back.skeleton, model.skeleton
    assert skel.names == ref.names
    np.testing.assert_array_equal(skel.parents, ref.parents)
    np.testing.assert_allclose(skel.inverse_bind, ref.inverse_bind, atol=FLOAT_TOLERANCE)
    if np.allclose(ref.rest_global(), ref.bind_global(), atol=1e-5):
        np.testing.assert_allclose(skel.rest_local, ref.rest_local, atol=FLOAT_TOLERANCE)
    else:
        np.testing.assert_allclose(skel.rest_global(), ref.bind_global(), atol=1e-5)
    assert len(back.meshes) == len(model.meshes)
    for got, want in zip(back.meshes, model.meshes, strict=True):
        assert got.material == want.material
        for name in ("positions", "normals", "uvs"):
            np.testing.assert_allclose(getattr(got, name), getattr(want, name), atol=FLOAT_TOLERANCE,
                                       err_msg=name)
        np.testing.assert_array_equal(got.indices, want.indices)
        for g, w in zip(_influences(got), _influences(want), strict=True):
            assert g.keys() == w.keys()
            assert [g[j] for j in w] == pytest.approx(list(w.values()), abs=FLOAT_TOLERANCE)


@needs_shared_models
@pytest.mark.parametrize("relative", [
    "glb_cesiumman_collada2gltf/CesiumMan.glb", "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf",
    "dae_cesiumman_blender/CesiumMan.dae", "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae",
    "glb_robot_expressive/RobotExpressive.glb"])
def test_shared_models_survive_a_round_trip(relative, tmp_path):
    """Other people's rigs (several primitives and materials, embedded and external textures) written
    as COLLADA read back to the same data, with every texture next to the new file."""
    model = load_model(SHARED_MODELS / relative)
    write_collada(model, tmp_path / "copy.dae")
    back = load_model(tmp_path / "copy.dae")
    _assert_same_model(back, model)
    tree = etree.parse(str(tmp_path / "copy.dae"))
    validator = schema.ColladaValidator()
    assert validator.validate(tree), validator.COLLADA_SCHEMA_1_4_1_INSTANCE.error_log
    nodes = tree.findall(".//c:node[@type='JOINT']/c:matrix", NS)
    written = np.array([np.array(n.text.split(), float).reshape(4, 4) for n in nodes])
    order = [model.skeleton.index(n.getparent().get("name")) for n in nodes]
    np.testing.assert_allclose(written, model.skeleton.rest_local[order], rtol=1e-6, atol=1e-6)
    assert [m.name for m in back.materials] == [m.name for m in model.materials]
    for got, want in zip(back.materials, model.materials, strict=True):
        has_texture = want.texture_path is not None or want.texture_bytes is not None
        assert (got.texture_path is not None) == has_texture
        if has_texture:
            assert Path(got.texture_path).parent == tmp_path


def test_write_then_load_gives_the_same_data(model, tmp_path):
    path = tmp_path / "m.dae"
    write_collada(model, path)
    back = load_model(path)
    _assert_same_model(back, model)
    assert [m.name for m in back.materials] == ["skin", "felt"]
    assert back.materials[0].texture_path == os.path.abspath(tmp_path / "tex" / "skin_D.png")
    assert back.materials[1].texture_path is None
    assert back.materials[1].diffuse_color == pytest.approx((0.2, 0.4, 0.6, 1.0), abs=FLOAT_TOLERANCE)


def test_odd_names_become_valid_and_joint_ids_unique(model, tmp_path):
    odd = ["left hand", "Scene", "left_hand"]  # a space, a clash with the scene id, a clash after cleaning
    model.materials[0] = Material("my skin: 2", texture_path=model.materials[0].texture_path)
    model.meshes[1].name = "3 hat"
    skel = model.skeleton
    model.skeleton, _ = Skeleton.build(odd, skel.parents, skel.rest_local, skel.inverse_bind)
    path = tmp_path / "odd.dae"
    write_collada(model, path)
    validator = schema.ColladaValidator()
    assert validator.validate(etree.parse(str(path))), validator.COLLADA_SCHEMA_1_4_1_INSTANCE.error_log
    nodes = etree.parse(str(path)).findall(".//c:node[@type='JOINT']", NS)
    assert [n.get("name") for n in nodes] == ["left_hand", "Scene", "left_hand"]
    sids = [n.get("sid") for n in nodes]
    assert sids == ["left_hand", "Scene_2", "left_hand_2"]
    assert [n.get("id") for n in nodes] == sids
    assert load_model(path).skeleton.names == tuple(sids)  # skins name joints by sid


def test_same_model_same_bytes_wherever_it_is_written(model, tmp_path):
    write_collada(model, tmp_path / "a.dae")
    write_collada(model, tmp_path / "b.dae")
    assert (tmp_path / "a.dae").read_bytes() == (tmp_path / "b.dae").read_bytes()
    assert sorted(os.listdir(tmp_path)) == ["a.dae", "b.dae", "tex"]  # no temporary files left


def test_negative_zero_is_written_as_zero(model, tmp_path):
    model.meshes[0].positions[0] = (-0.0, 1.0, -0.0)
    write_collada(model, tmp_path / "m.dae")
    assert "-0 " not in (tmp_path / "m.dae").read_text()


def test_outside_and_embedded_textures_are_written_next_to_the_file(model, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    jpeg = b"\xff\xd8\xff\xe0 fake jpeg"
    model.materials[1] = Material("felt", texture_bytes=jpeg)
    write_collada(model, out / "m.dae")
    assert (out / "felt_D.jpg").read_bytes() == jpeg
    assert (out / "skin_D.png").read_bytes() == (tmp_path / "tex" / "skin_D.png").read_bytes()
    doc = collada.Collada(str(out / "m.dae"))
    assert sorted(im.path for im in doc.images) == ["felt_D.jpg", "skin_D.png"]
    back = load_model(out / "m.dae")
    assert [m.texture_path for m in back.materials] == [str(out / "skin_D.png"), str(out / "felt_D.jpg")]


@pytest.mark.parametrize(("mutate", "message"), [
    (lambda m: setattr(m.meshes[0], "normals", m.meshes[0].normals[:3]), "normals has 3 rows"),
    (lambda m: m.meshes[0].indices.__setitem__((0, 0), 99), "triangle index"),
    (lambda m: m.meshes[1].joints.__setitem__((0, 0), 7), "joint index 7"),
    (lambda m: setattr(m.meshes[1], "material", 5), "material 5"),
])
def test_inconsistent_models_are_rejected_by_mesh_name(model, tmp_path, mutate, message):
    mutate(model)
    with pytest.raises(ValueError, match=f"write_collada: mesh '(body|hat)': .*{message}"):
        write_collada(model, tmp_path / "bad.dae")
    assert not (tmp_path / "bad.dae").exists()
