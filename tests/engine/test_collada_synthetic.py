"""COLLADA features on small hand-built documents whose right answer is known exactly.

The base document is a two-joint strip (Z up, metres): joint J0 at the origin,
J1 one metre up, six vertices in two quads, and a small static triangle
hanging under J1. Each test changes one thing.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

from engine.assets import Model, load_model
from engine.assets.collada import unique_rows
from engine.assets.collada_scene import lookat_matrix, skew_matrix
from engine.skinning import skin_vertices

IDENTITY = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"

DEFAULTS = {
    "unit": '<unit meter="1" name="meter"/>',
    "up": "Z_UP",
    "effect": "<lambert><diffuse><color>0.2 0.4 0.6 1</color></diffuse></lambert>",
    "positions": "0 0 0 1 0 0 0 0 1 1 0 1 0 0 2 1 0 2",
    "positions_count": "18",
    "vertex_count": "6",
    "primitive": '<polylist material="mat" count="2">'
                 '<input semantic="VERTEX" source="#strip-vertices" offset="0"/>'
                 '<input semantic="TEXCOORD" source="#strip-uv" offset="1" set="0"/>'
                 "<vcount>4 4</vcount><p>0 0 1 1 3 3 2 2 2 2 3 3 5 5 4 4</p></polylist>",
    "bind_shape": IDENTITY,
    "joint_array": '<Name_array id="skin-joints-array" count="2">J0 J1</Name_array>',
    "ibm": f"{IDENTITY} 1 0 0 0 0 1 0 0 0 0 1 -1 0 0 0 1",
    "weights": "1 0.5",
    "weights_count": "2",
    "vcount": "1 1 2 2 1 1",
    "v": "0 0 0 0 0 1 1 1 0 1 1 1 1 0 1 0",
    "armature": "<translate>0 0 0</translate>",
    "j1": "<translate>0 0 1</translate>",
    "static_node": "",
    "library_nodes": "",
    "skeleton_root": '<node id="J0" name="J0" sid="J0" type="JOINT"><matrix>' + IDENTITY + "</matrix>"
                     '<node id="J1" name="J1" sid="J1" type="JOINT">{j1}'
                     '<instance_geometry url="#tri"/></node></node>',
    "extra_scene": "",
}

TEMPLATE = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><contributor><authoring_tool>hand</authoring_tool></contributor>{unit}<up_axis>{up}</up_axis></asset>
  <library_effects><effect id="Mat-fx"><profile_COMMON><technique sid="common">{effect}</technique>
  </profile_COMMON></effect></library_effects>
  <library_materials><material id="Mat" name="Mat"><instance_effect url="#Mat-fx"/></material>
  </library_materials>
  <library_geometries>
    <geometry id="strip" name="strip"><mesh>
      <source id="strip-positions">
        <float_array id="strip-positions-array" count="{positions_count}">{positions}</float_array>
        <technique_common><accessor source="#strip-positions-array" count="{vertex_count}" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <source id="strip-uv">
        <float_array id="strip-uv-array" count="12">0 0 1 0 0 0.5 1 0.5 0 1 1 1</float_array>
        <technique_common><accessor source="#strip-uv-array" count="6" stride="2">
          <param name="S" type="float"/><param name="T" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="strip-vertices"><input semantic="POSITION" source="#strip-positions"/></vertices>
      {primitive}
    </mesh></geometry>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-positions">
        <float_array id="tri-positions-array" count="9">0 0 0 0.1 0 0 0 0 0.1</float_array>
        <technique_common><accessor source="#tri-positions-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="tri-vertices"><input semantic="POSITION" source="#tri-positions"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vertices" offset="0"/>
        <p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_controllers><controller id="skin"><skin source="#strip">
    <bind_shape_matrix>{bind_shape}</bind_shape_matrix>
    <source id="skin-joints">{joint_array}
      <technique_common><accessor source="#skin-joints-array" count="2" stride="1">
        <param name="JOINT" type="name"/></accessor></technique_common></source>
    <source id="skin-ibm"><float_array id="skin-ibm-array" count="32">{ibm}</float_array>
      <technique_common><accessor source="#skin-ibm-array" count="2" stride="16">
        <param name="TRANSFORM" type="float4x4"/></accessor></technique_common></source>
    <source id="skin-weights">
      <float_array id="skin-weights-array" count="{weights_count}">{weights}</float_array>
      <technique_common><accessor source="#skin-weights-array" count="{weights_count}" stride="1">
        <param name="WEIGHT" type="float"/></accessor></technique_common></source>
    <joints><input semantic="JOINT" source="#skin-joints"/>
      <input semantic="INV_BIND_MATRIX" source="#skin-ibm"/></joints>
    <vertex_weights count="6"><input semantic="JOINT" source="#skin-joints" offset="0"/>
      <input semantic="WEIGHT" source="#skin-weights" offset="1"/>
      <vcount>{vcount}</vcount><v>{v}</v></vertex_weights>
  </skin></controller></library_controllers>
  {library_nodes}
  <library_visual_scenes><visual_scene id="scene">
    <node id="Armature" name="Armature" type="NODE">{armature}{skeleton_root}</node>
    <node id="Body" name="Body" type="NODE">
      <instance_controller url="#skin"><skeleton>#J0</skeleton>
        <bind_material><technique_common><instance_material symbol="mat" target="#Mat"/></technique_common>
        </bind_material></instance_controller>
    </node>
    {static_node}{extra_scene}
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


def collada_text(**changes: str) -> str:
    """The base document with some template fields replaced."""
    fields = {**DEFAULTS, **changes}
    fields["skeleton_root"] = fields["skeleton_root"].replace("{j1}", fields["j1"])
    return TEMPLATE.format(**fields)


def write_collada(directory: Path, name: str = "model.dae", **changes: str) -> Path:
    """Write the (changed) base document to ``directory / name``."""
    path = directory / name
    path.write_text(collada_text(**changes), encoding="utf-8")
    return path


def image_texture_text(uri: str) -> str:
    """The base document whose material's diffuse texture names an ``<image>`` at ``uri`` directly."""
    return collada_text(effect='<lambert><diffuse><texture texture="tex"/></diffuse></lambert>').replace(
        "<library_effects>", f'<library_images><image id="tex"><init_from>{uri}</init_from></image>'
        "</library_images><library_effects>")


def _load(tmp_path: Path, **changes: str) -> Model:
    return load_model(write_collada(tmp_path, **changes))


def _strip(model: Model):
    return next(m for m in model.meshes if m.name.startswith("strip"))


def _assert_rest_skin_reproduces(model: Model) -> None:
    skel = model.skeleton
    palette = skel.forward_kinematics(skel.rest_local) @ skel.inverse_bind
    for mesh in model.meshes:
        out = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette)
        np.testing.assert_allclose(out, mesh.positions, atol=1e-6)


def test_base_document_loads_in_engine_convention(tmp_path: Path) -> None:
    model = _load(tmp_path)
    skel = model.skeleton
    assert skel.names == ("J0", "J1") and list(skel.parents) == [-1, 0]
    np.testing.assert_allclose(skel.rest_global()[1, :3, 3], [0, 1, 0], atol=1e-12)  # Z up -> Y up
    strip = _strip(model)
    assert strip.vertex_count == 6 and strip.triangle_count == 4
    top = np.argmax(strip.positions[:, 1])
    assert strip.positions[top, 1] == pytest.approx(2.0)
    np.testing.assert_allclose(strip.normals, np.tile([0, 0, 1], (6, 1)), atol=1e-6)  # computed, smooth
    faces = strip.positions[strip.indices]
    face_n = np.cross(faces[:, 1] - faces[:, 0], faces[:, 2] - faces[:, 0])
    assert np.all(face_n[:, 2] > 0)  # counter-clockwise seen from the normal side
    assert model.materials[strip.material].diffuse_color == pytest.approx((0.2, 0.4, 0.6, 1.0))
    assert model.metadata["up_axis"] == "Z_UP" and model.metadata["authoring_tool"] == "hand"
    _assert_rest_skin_reproduces(model)


def test_uv_v_stays_as_in_the_file(tmp_path: Path) -> None:
    strip = _strip(_load(tmp_path))
    np.testing.assert_allclose(strip.uvs[:, 1], strip.positions[:, 1] / 2.0, atol=1e-6)  # v = height / 2


def test_static_mesh_under_a_joint_hangs_rigidly_on_it(tmp_path: Path) -> None:
    model = _load(tmp_path)
    tri = next(m for m in model.meshes if m.name.startswith("tri"))
    j1 = model.skeleton.index("J1")
    assert np.all(tri.joints == j1) and np.all(tri.weights[:, 0] == 1.0)
    np.testing.assert_allclose(np.sort(tri.positions[:, 0]), [0, 0, 0.1], atol=1e-7)
    np.testing.assert_allclose(tri.positions[:, 1].max(), 1.1, atol=1e-6)
    local = model.skeleton.rest_local.copy()
    local[j1, :3, 3] += [0.0, 0.5, 0.0]
    palette = model.skeleton.forward_kinematics(local) @ model.skeleton.inverse_bind
    moved = skin_vertices(tri.positions, tri.joints, tri.weights, palette)
    np.testing.assert_allclose(moved - tri.positions, np.tile([0, 0.5, 0], (3, 1)), atol=1e-6)


@pytest.mark.parametrize(("up", "meter", "expected"), [
    ("Z_UP", "0.5", [0, 0.5, 0]), ("Y_UP", "0.01", [0, 0, 0.01]), ("X_UP", "2", [0, 0, 2])])
def test_unit_and_up_axis_conversion(tmp_path: Path, up: str, meter: str, expected: list[float]) -> None:
    model = _load(tmp_path, up=up, unit=f'<unit meter="{meter}" name="u"/>')
    np.testing.assert_allclose(model.skeleton.rest_global()[1, :3, 3], expected, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(model.skeleton.rest_global()[:, :3, :3]), 1.0)
    _assert_rest_skin_reproduces(model)


def test_bind_shape_matrix_is_applied_to_positions(tmp_path: Path) -> None:
    model = _load(tmp_path, bind_shape="1 0 0 0 0 1 0 0 0 0 1 0.25 0 0 0 1")
    np.testing.assert_allclose(_strip(model).positions[:, 1].min(), 0.25, atol=1e-6)
    _assert_rest_skin_reproduces(model)


def test_more_than_four_influences_keep_the_four_largest_renormalised(tmp_path: Path) -> None:
    weights = "1 0.3 0.25 0.2 0.15 0.07 0.03"
    # vertex 2: six influences; the others one.
    v = "0 0 0 0 0 1 1 2 0 3 1 4 0 5 1 6 0 0 1 0 1 0"
    model = _load(tmp_path, weights=weights, weights_count="7", vcount="1 1 6 1 1 1", v=v)
    strip = _strip(model)
    row = np.argmin(np.linalg.norm(strip.positions - [0, 1, 0], axis=1))
    np.testing.assert_allclose(strip.weights[row], np.array([0.3, 0.25, 0.2, 0.15]) / 0.9, rtol=1e-6)
    assert list(strip.joints[row]) == [0, 1, 0, 1]
    assert model.metadata["max_influences_in_file"] == 6


def test_weights_not_summing_to_one_are_renormalised(tmp_path: Path) -> None:
    strip = _strip(_load(tmp_path, weights="0.4 0.2"))
    np.testing.assert_allclose(strip.weights.sum(axis=1), 1.0, atol=1e-6)
    mixed = np.isclose(strip.weights[:, 0], 0.5)
    assert mixed.sum() == 2 and np.allclose(strip.weights[mixed, 1], 0.5)


def test_vertices_without_weights_and_bind_shape_references_bind_rigidly(tmp_path: Path) -> None:
    # vertex 5 has no influence; vertex 4 references the bind shape (joint -1).
    model = _load(tmp_path, vcount="1 1 2 2 1 0", v="0 0 0 0 0 1 1 1 0 1 1 1 -1 0")
    strip = _strip(model)
    top = strip.positions[:, 1] > 1.5
    assert np.all(strip.joints[top, 0] == 0) and np.all(strip.weights[top, 0] == 1.0)
    assert model.metadata["unweighted_vertices"] == 1
    _assert_rest_skin_reproduces(model)


def test_idref_joint_array_names_joints_by_node_id(tmp_path: Path) -> None:
    root = DEFAULTS["skeleton_root"].replace('id="J0"', 'id="node_J0"').replace('id="J1"', 'id="node_J1"')
    text = collada_text(skeleton_root=root, joint_array='<IDREF_array id="skin-joints-array" count="2">'
                                                        "node_J0 node_J1</IDREF_array>")
    path = tmp_path / "idref.dae"
    text = text.replace("<skeleton>#J0</skeleton>", "<skeleton>#node_J0</skeleton>")
    path.write_text(text, encoding="utf-8")
    model = load_model(path)
    assert model.skeleton.names == ("node_J0", "node_J1")
    _assert_rest_skin_reproduces(model)


def test_joints_in_library_nodes_are_reached_through_instance_node(tmp_path: Path) -> None:
    library = f"<library_nodes>{DEFAULTS['skeleton_root'].replace('{j1}', DEFAULTS['j1'])}</library_nodes>"
    model = _load(tmp_path, library_nodes=library, skeleton_root='<instance_node url="#J0"/>')
    assert model.skeleton.names == ("J0", "J1")
    np.testing.assert_allclose(model.skeleton.rest_global()[1, :3, 3], [0, 1, 0], atol=1e-12)
    _assert_rest_skin_reproduces(model)


def test_scene_pose_off_the_bind_pose_uses_the_bind_pose_and_records_the_offset(tmp_path: Path) -> None:
    model = _load(tmp_path, j1="<translate>0 0 1.5</translate>")
    np.testing.assert_allclose(model.skeleton.rest_global()[1, :3, 3], [0, 1, 0], atol=1e-12)
    assert model.metadata["scene_pose_offset_m"] == pytest.approx(0.5)
    _assert_rest_skin_reproduces(model)


def test_armature_placement_is_recorded_and_the_scene_still_matches_the_bind_pose(tmp_path: Path) -> None:
    model = _load(tmp_path, armature="<translate>5 0 0</translate>")
    assert model.metadata["scene_pose_offset_m"] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(model.metadata["scene_placement"][:3, 3], [5, 0, 0], atol=1e-12)
    _assert_rest_skin_reproduces(model)


def test_mirrored_static_mesh_keeps_its_outward_winding(tmp_path: Path) -> None:
    nodes = ('<node id="plain"><instance_geometry url="#tri"/></node>'
             '<node id="mirror"><scale>-1 1 1</scale><instance_geometry url="#tri"/></node>')
    model = _load(tmp_path, static_node=nodes)
    tris = [m for m in model.meshes if m.name.startswith("tri")]
    assert len(tris) == 3
    for mesh in tris:
        p = mesh.positions[mesh.indices[0]]
        face = np.cross(p[1] - p[0], p[2] - p[0])
        assert face[2] > 0  # the reflection x -> -x leaves this triangle's +Z normal as it is
        assert np.all(mesh.normals @ face > 0)


def test_strips_and_fans(tmp_path: Path) -> None:
    fan = ('<trifans count="1"><input semantic="VERTEX" source="#strip-vertices" offset="0"/>'
           "<p>0 1 3 5 4</p></trifans>")
    strip = ('<tristrips count="1"><input semantic="VERTEX" source="#strip-vertices" offset="0"/>'
             "<p>0 1 2 3 4 5</p></tristrips>")
    for primitive, count in ((fan, 3), (strip, 4)):
        mesh = _strip(_load(tmp_path, primitive=primitive))
        assert mesh.triangle_count == count
        p = mesh.positions[mesh.indices]
        face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        assert np.all(np.abs(face[:, 2]) > 0) and (np.all(face[:, 2] > 0) or np.all(face[:, 2] < 0))


def test_lookat_places_the_node_at_the_eye_looking_down_minus_z() -> None:
    np.testing.assert_allclose(lookat_matrix([0, 0, 400], [0, 0, 0], [0, 1, 0]),
                               [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 400], [0, 0, 0, 1]], atol=1e-12)
    m = lookat_matrix([3, 0, 0], [0, 0, 0], [0, 1, 0])
    np.testing.assert_allclose(m[:3, :3] @ [0, 0, -1], [-1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(m[:3, 1], [0, 1, 0], atol=1e-12)


def test_texture_falls_back_to_material_d_png_next_to_the_model(tmp_path: Path) -> None:
    (tmp_path / "Mat_D.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    model = _load(tmp_path)
    assert model.materials[_strip(model).material].texture_path == str(tmp_path / "Mat_D.png")


def test_texture_from_the_effect_image_reference(tmp_path: Path) -> None:
    (tmp_path / "skin tex.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    effect = ('<lambert><diffuse><texture texture="tex-sampler" texcoord="UV"/></diffuse></lambert>')
    text = collada_text(effect=effect).replace(
        '<profile_COMMON><technique sid="common">',
        '<profile_COMMON><newparam sid="tex-surface"><surface type="2D"><init_from>tex</init_from>'
        '</surface></newparam><newparam sid="tex-sampler"><sampler2D><source>tex-surface</source>'
        "</sampler2D></newparam>"
        '<technique sid="common">').replace(
        "<library_effects>", '<library_images><image id="tex"><init_from>./skin%20tex.png</init_from></image>'
        "</library_images><library_effects>")
    path = tmp_path / "textured.dae"
    path.write_text(text, encoding="utf-8")
    model = load_model(path)
    assert model.materials[_strip(model).material].texture_path == str(tmp_path / "skin tex.png")


def test_zae_with_manifest_reads_its_document_and_texture_bytes(tmp_path: Path) -> None:
    text = image_texture_text("images/t.png")
    path = tmp_path / "packed.zae"
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("manifest.xml", "<dae_root>./scene/model.dae</dae_root>")
        zf.writestr("scene/model.dae", text)
        zf.writestr("scene/images/t.png", b"\x89PNG\r\n\x1a\nDATA")
        zf.writestr("decoy.dae", "<not-collada/>")
    model = load_model(path)
    assert model.metadata["source_document"] == "scene/model.dae"
    material = model.materials[_strip(model).material]
    assert material.texture_bytes == b"\x89PNG\r\n\x1a\nDATA" and material.texture_path is None
    _assert_rest_skin_reproduces(model)


def test_unskinned_document_gets_a_single_root_joint_with_baked_transforms(tmp_path: Path) -> None:
    text = collada_text(static_node='<node id="placed"><translate>0 3 0</translate>'
                                    '<instance_geometry url="#tri"/></node>')
    start, end = text.index("<library_controllers>"), text.index("</library_controllers>")
    text = text[:start] + text[end + len("</library_controllers>"):]
    text = text.replace('<node id="Body" name="Body" type="NODE">', '<node id="Body">')
    skin_start, skin_end = text.index("<instance_controller"), text.index("</instance_controller>")
    text = text[:skin_start] + text[skin_end + len("</instance_controller>"):]
    text = text.replace('type="JOINT"', 'type="NODE"')
    path = tmp_path / "static.dae"
    path.write_text(text, encoding="utf-8")
    model = load_model(path)
    assert model.skeleton.names == ("root",)
    placed = [m for m in model.meshes if m.name.startswith("tri")]
    lows = sorted(float(m.positions[:, 2].min()) for m in placed)
    assert lows == pytest.approx([-3.0, 0.0])  # file +Y is engine -Z
    assert all(np.all(m.joints == 0) for m in placed)


def test_polygon_with_holes_is_filled_around_them(tmp_path: Path) -> None:
    # The static triangle becomes a 4 x 4 square with a 2 x 2 square hole (file XZ plane, facing -Y).
    square = "0 0 0 4 0 0 4 0 4 0 0 4 1 0 1 1 0 3 3 0 3 3 0 1"
    accessor = '<accessor source="#tri-positions-array" count="{}"'
    text = collada_text().replace('count="9">0 0 0 0.1 0 0 0 0 0.1<', f'count="24">{square}<').replace(
        accessor.format(3), accessor.format(8))
    text = text.replace('<triangles count="1"><input semantic="VERTEX" source="#tri-vertices" offset="0"/>\n'
                        "        <p>0 1 2</p></triangles>",
                        '<polygons count="1"><input semantic="VERTEX" source="#tri-vertices" offset="0"/>'
                        "<ph><p>0 1 2 3</p><h>4 5 6 7</h></ph></polygons>")
    path = tmp_path / "holed.dae"
    path.write_text(text, encoding="utf-8")
    holed = next(m for m in load_model(path).meshes if m.name.startswith("tri"))
    tri = holed.positions[holed.indices].astype(float)
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert np.all(cross[:, 2] > 0)  # file -Y is engine +Z
    assert 0.5 * np.linalg.norm(cross, axis=1).sum() == pytest.approx(16.0 - 4.0)
    assert holed.triangle_count == 8


def test_two_skins_on_one_skeleton_with_different_bind_spaces(tmp_path: Path) -> None:
    text = collada_text()
    start, end = text.index('<controller id="skin">'), text.index("</controller>") + len("</controller>")
    second = text[start:end].replace('id="skin', 'id="other').replace('"#skin-', '"#other-')
    # The second mesh was bound half a metre lower: its inverse binds carry that offset.
    lower = "1 0 0 0 0 1 0 0 0 0 1 -0.5 0 0 0 1 1 0 0 0 0 1 0 0 0 0 1 -1.5 0 0 0 1"
    second = second.replace(DEFAULTS["ibm"], lower)
    text = text[:end] + second + text[end:]
    text = text.replace(
        "</visual_scene>", '<node id="Other"><instance_controller url="#other"><skeleton>#J0</skeleton>'
        "</instance_controller></node></visual_scene>")
    path = tmp_path / "two_skins.dae"
    path.write_text(text, encoding="utf-8")
    model = load_model(path)
    assert model.skeleton.names == ("J0", "J1")
    strips = [m for m in model.meshes if m.name.startswith("strip")]
    assert len(strips) == 2
    np.testing.assert_allclose(strips[1].positions, strips[0].positions - [0, 0.5, 0], atol=1e-6)
    _assert_rest_skin_reproduces(model)


def test_unique_rows_equals_numpy_unique() -> None:
    rng = np.random.default_rng(1)
    for rows in (rng.integers(0, 4, (500, 3)), rng.integers(0, 3, (200, 2)).astype(float) / 3,
                 np.zeros((0, 3), dtype=np.int64)):
        mine, inverse = unique_rows(rows)
        expected, expected_inverse = np.unique(rows, axis=0, return_inverse=True)
        np.testing.assert_array_equal(mine, expected)
        np.testing.assert_array_equal(inverse, expected_inverse.reshape(-1))


def test_skew_shears_along_the_translation_axis_by_the_rotation_axis_component(tmp_path: Path) -> None:
    m = skew_matrix(45.0, [0, 2, 0], [3, 0, 0])
    np.testing.assert_allclose(m[:3, :3] @ [0.0, 1.0, 0.0], [1, 1, 0], atol=1e-12)
    np.testing.assert_allclose(m[:3, :3] @ [1.0, 0.0, 5.0], [1, 0, 5], atol=1e-12)
    model = _load(tmp_path, static_node='<node id="sheared"><skew>45 0 0 1 1 0 0</skew>'
                                        '<instance_geometry url="#tri"/></node>')
    sheared = [m for m in model.meshes if m.name.startswith("tri")][-1]
    top = sheared.positions[np.argmax(sheared.positions[:, 1])]
    np.testing.assert_allclose(top, [0.1, 0.1, 0.0], atol=1e-6)  # file z -> engine y, moved along x
