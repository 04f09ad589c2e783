"""Every COLLADA model under ../shared/models loads, and loads right.

Expected joint names and counts come from each folder's SOURCE.txt (its
machine-written "--- analysis of <file> ---" sections), not from this file.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from engine.assets import Model, load_model
from engine.skinning import skin_vertices
from tests.shared_models import SHARED_MODELS as MODELS
from tests.shared_models import needs_shared_models

COLLADA_FILES = sorted([*MODELS.glob("*/*.dae"), *MODELS.glob("*/*.zae")])

pytestmark = needs_shared_models


def _analysis(path: Path) -> dict[str, str]:
    """The SOURCE.txt analysis section of one model file as ``field -> text``."""
    text = (path.parent / "SOURCE.txt").read_text(encoding="utf-8")
    section = rf"--- analysis of {re.escape(path.name)} ---\n(.*?)(?=\n--- analysis of |\Z)"
    match = re.search(section, text, re.S)
    assert match, f"no analysis of {path.name} in {path.parent / 'SOURCE.txt'}"
    fields = {}
    for line in match.group(1).splitlines():
        key, sep, value = line.partition(": ")
        if sep and not line.startswith(" "):
            fields[key.strip()] = value.strip()
    return fields


def _skin_joint_names(fields: dict[str, str]) -> list[str]:
    key = next((k for k in fields if re.fullmatch(r"skin\[0\] joint names \(\d+\)", k)), None)
    return [] if key is None else [n.strip() for n in fields[key].split(",")]


@cache
def _load(path: Path) -> Model:
    return load_model(path)


def _model(name: str) -> Model:
    return _load(next(p for p in COLLADA_FILES if p.name == name))


def _size(model: Model) -> float:
    lo, hi = model.bounds()
    return float(np.linalg.norm(hi - lo))


@pytest.mark.parametrize("path", COLLADA_FILES, ids=lambda p: p.name)
def test_every_shared_collada_model_loads_with_the_joints_its_source_lists(path: Path) -> None:
    fields = _analysis(path)
    model = _load(path)
    expected = int(fields.get("joint_nodes_in_scene", 0)) + int(fields.get("joint_nodes_in_library_nodes", 0))
    names = model.skeleton.names
    if expected == 0:
        assert names == ("root",)
    else:
        assert len(names) == expected
        skin_names = _skin_joint_names(fields)
        assert skin_names, "a rigged model's SOURCE.txt lists its skin joints"
        assert set(skin_names) <= set(names)
    assert model.meshes and model.triangle_count > 0
    # The summary counts a <polygons> primitive's polygons, not its triangles.
    if "polygons" not in fields.get("primitive_elements", ""):
        assert model.triangle_count == int(fields["triangles_after_fan_triangulation"])


@pytest.mark.parametrize("path", COLLADA_FILES, ids=lambda p: p.name)
def test_meshes_honour_the_model_contract(path: Path) -> None:
    model = _load(path)
    for mesh in model.meshes:
        n = mesh.vertex_count
        assert mesh.positions.shape == (n, 3) and mesh.positions.dtype == np.float32
        assert mesh.normals.shape == (n, 3) and mesh.uvs.shape == (n, 2)
        assert mesh.indices.dtype == np.uint32 and int(mesh.indices.max()) < n
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-4)
        assert mesh.joints.shape == (n, 4) and int(mesh.joints.max()) < model.skeleton.joint_count
        assert np.all(mesh.weights >= 0)
        np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-5)
        assert 0 <= mesh.material < len(model.materials)
        assert np.all(np.isfinite(mesh.positions))


SKINNED = [p for p in COLLADA_FILES if _skin_joint_names(_analysis(p))]


@pytest.mark.parametrize("path", SKINNED, ids=lambda p: p.name)
def test_skinning_the_rest_pose_reproduces_the_mesh(path: Path) -> None:
    model = _load(path)
    skeleton = model.skeleton
    palette = skeleton.forward_kinematics(skeleton.rest_local) @ skeleton.inverse_bind
    for mesh in model.meshes:
        skinned = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette)
        assert np.abs(skinned - mesh.positions).max() <= 1e-4 * _size(model)


@pytest.mark.parametrize("path", SKINNED, ids=lambda p: p.name)
def test_skinning_follows_the_joints_that_carry_the_weights(path: Path) -> None:
    """Shifting one joint moves each vertex by the weight its subtree carries.

    This proves the joint order, the remapping into skeleton order and the weights.
    """
    model = _load(path)
    skeleton = model.skeleton
    mesh = max(model.meshes, key=lambda m: m.vertex_count)
    used = np.unique(mesh.joints[mesh.weights > 0.5])
    joint = int(used[len(used) // 2])
    step = np.array([0.0, 0.1 * _size(model), 0.0])
    local = skeleton.rest_local.copy()
    local[joint, :3, 3] += step  # in the parent's frame, which may carry the armature's scale
    parent = skeleton.parents[joint]
    frame = skeleton.rest_global()[parent, :3, :3] if parent >= 0 else np.eye(3)
    shift = float(np.linalg.norm(frame @ step))
    palette = skeleton.forward_kinematics(local) @ skeleton.inverse_bind
    moved = np.linalg.norm(skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette) - mesh.positions,
                           axis=1)
    subtree = {joint}
    for j in range(skeleton.joint_count):
        if skeleton.parents[j] in subtree:
            subtree.add(j)
    carried = np.sum(mesh.weights * np.isin(mesh.joints, sorted(subtree)), axis=1)
    assert carried.max() > 0.5
    np.testing.assert_allclose(moved, carried * shift, atol=1e-5 * _size(model))


def test_x_up_and_z_up_give_identical_geometry() -> None:
    x_up, z_up = _model("x_up.dae"), _model("z_up.dae")
    assert x_up.metadata["up_axis"] == "X_UP" and z_up.metadata["up_axis"] == "Z_UP"
    for a, b in zip(x_up.meshes, z_up.meshes, strict=True):
        np.testing.assert_allclose(a.positions, b.positions, atol=1e-6)
        np.testing.assert_array_equal(a.indices, b.indices)
        np.testing.assert_allclose(a.normals, b.normals, atol=1e-6)
    lo, hi = x_up.bounds()
    assert hi[1] - lo[1] == pytest.approx(225 * 0.0254, rel=1e-6)  # the cone's axis (150 + 75 inch) is up


def _file_polygon(path: Path) -> np.ndarray:
    """The concave polygon's corners, in file order and file units, read straight from the XML."""
    root = etree.parse(str(path)).getroot()
    ns = {"c": root.nsmap[None]}
    values = np.array(root.find(".//c:float_array", ns).text.split(), dtype=float).reshape(-1, 3)
    order = np.array(root.find(".//c:polygons/c:p", ns).text.split(), dtype=int)
    return values[order]


def test_concave_polygon_triangles_keep_orientation_and_cover_the_polygon_once() -> None:
    path = next(p for p in COLLADA_FILES if p.name == "concave_polygons.dae")
    model = _load(path)
    (mesh,) = model.meshes
    tri = mesh.positions[mesh.indices].astype(float)
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    polygon = _file_polygon(path)
    normal_file = np.sum(np.cross(polygon, np.roll(polygon, -1, axis=0)), axis=0)
    area_file = 0.5 * np.linalg.norm(normal_file)
    lo, hi = model.bounds()
    scale = np.linalg.norm(hi - lo) / np.linalg.norm(polygon.max(axis=0) - polygon.min(axis=0))
    areas = 0.5 * np.linalg.norm(cross, axis=1)
    assert np.all(areas > 0)
    direction = cross / np.linalg.norm(cross, axis=1, keepdims=True)
    assert np.all(direction @ direction[0] > 0.999)  # no flipped triangle
    assert areas.sum() == pytest.approx(area_file * scale**2, rel=1e-6)  # no overlap, no gap
    # The case is real: a fan from corner 0 would flip or overlap triangles here.
    fan = np.stack([np.repeat(polygon[:1], 6, 0), polygon[1:7], polygon[2:8]], axis=1)
    fan_cross = np.cross(fan[:, 1] - fan[:, 0], fan[:, 2] - fan[:, 0]) @ normal_file
    assert np.any(fan_cross < -1e-9)


def test_polygons_polylist_and_triangles_in_one_file() -> None:
    model = _model("polygons_polylist_triangles.dae")
    assert sorted(m.triangle_count for m in model.meshes) == [1, 2, 4]  # triangle, quad, hexagon


def test_zipped_collada_loads_with_its_texture_from_the_archive() -> None:
    model = _model("human.zae")
    assert model.metadata["source_document"] == "human.dae"
    assert model.skeleton.names == ("root",) and len(model.meshes) == 2
    eye = next(m for m in model.materials if m.name == "Eye_brown")
    assert eye.texture_path is None and eye.texture_bytes[:8] == b"\x89PNG\r\n\x1a\n"
    lo, hi = model.bounds()
    assert 1.4 < hi[1] - lo[1] < 2.0 and abs(lo[1]) < 0.05


def test_textures_come_from_the_effect_image_reference() -> None:
    cesium = _model("CesiumMan.dae")
    (material,) = cesium.materials
    assert material.texture_path is not None and Path(material.texture_path).name == "CesiumMan.jpg"
    assert Path(material.texture_path).is_file()
    boy = _model("JointsInLN.dae")
    textured = [m for m in boy.materials if m.texture_path]
    assert textured and all(Path(m.texture_path).name == "boy_10.png" for m in textured)
    untextured = [m for m in boy.materials if not m.texture_path]
    assert all(m.diffuse_color != (0.8, 0.8, 0.8, 1.0) for m in untextured)


def test_humanoids_have_plausible_heights_in_metres_standing_on_the_ground() -> None:
    cesium = _model("CesiumMan.dae")
    lo, hi = cesium.bounds()
    assert 1.4 < hi[1] - lo[1] < 1.6 and abs(lo[1]) < 0.02
    boy = _model("JointsInLN.dae")
    assert boy.metadata["unit_meter"] == 0.01
    lo, hi = boy.bounds()
    assert 1.0 < hi[1] - lo[1] < 2.5 and abs(lo[1]) < 0.05
    assert hi[1] - lo[1] > 3.0 * (hi[2] - lo[2])  # upright (a T-pose: the arms span about the height)
    figure = _model("RiggedFigure.dae")
    lo, hi = figure.bounds()
    assert 1.3 < hi[1] - lo[1] < 1.6


def test_scene_pose_that_is_not_the_bind_pose_is_recorded() -> None:
    for name in ("CesiumMan.dae", "RiggedFigure.dae", "leg-with-control-bones.dae"):
        meta = _model(name).metadata
        assert meta["scene_pose_offset_m"] < 1e-5 and meta["scene_pose_is_bind_pose"]
    for name, at_least in (("JointsInLN.dae", 0.01), ("skin_4_influence.dae", 0.1)):
        meta = _model(name).metadata
        assert meta["scene_pose_offset_m"] > at_least and not meta["scene_pose_is_bind_pose"]
    assert _model("JointsInLN.dae").metadata["scene_scale"] == pytest.approx(18.9133, rel=1e-4)
    assert _model("CesiumMan.dae").metadata["animations"]  # 19 baked joint channels, recorded by id


def test_influences_are_truncated_renormalised_and_unweighted_vertices_bound() -> None:
    assert _model("CesiumMan.dae").metadata["max_influences_in_file"] == 8
    male = _model("collada-demo-animated-male.dae")
    fields = _analysis(next(p for p in COLLADA_FILES if p.name == "collada-demo-animated-male.dae"))
    expected = int(re.search(r'"vertices_with_no_weights": (\d+)', fields["skin[0]"]).group(1))
    assert male.metadata["unweighted_vertices"] == expected
    soft = _model("skin_4_influence.dae")
    (mesh,) = soft.meshes
    np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-6)  # file sums are 0.54 .. 0.999


def test_control_bones_keep_their_hierarchy() -> None:
    leg = _model("leg-with-control-bones.dae").skeleton
    assert leg.names[leg.parents[leg.index("Foot_L")]] == "Leg_Control_L"
    assert leg.names[leg.parents[leg.index("Lower_Leg_L")]] == "Upper_Leg_L"


def test_joint_frames_carry_no_unit_scale() -> None:
    for name in ("JointsInLN.dae", "CesiumMan.dae", "skin_4_influence.dae"):
        rest = _model(name).skeleton.rest_global()[:, :3, :3]
        np.testing.assert_allclose(np.abs(np.linalg.det(rest)), 1.0, atol=1e-3)


_UP_TO_Y = {"Y_UP": lambda p: p, "Z_UP": lambda p: p[..., [0, 2, 1]] * [1, 1, -1],
            "X_UP": lambda p: p[..., [1, 0, 2]] * [-1, 1, 1]}
"""COLLADA's up axes (spec 1.4.1, <up_axis>) turned to Y up, written out independently of the loader."""

STATIC = [p for p in COLLADA_FILES
          if not _skin_joint_names(_analysis(p)) and p.name != "concave_polygons.dae"]


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # pycollada uses numpy.matrix
@pytest.mark.parametrize("path", STATIC, ids=lambda p: p.name)
def test_static_geometry_matches_pycollada(path: Path) -> None:
    """pycollada (an independent reader; it fans polygons, so the concave file is left out) agrees."""
    collada = pytest.importorskip("collada")
    doc = collada.Collada(str(path))
    convert = _UP_TO_Y[doc.assetInfo.upaxis]
    theirs = []
    for geometry in doc.scene.objects("geometry"):
        for prim in geometry.primitives():
            triangles = prim.triangleset() if hasattr(prim, "triangleset") else prim
            theirs.append(convert(triangles.vertex[triangles.vertex_index]) * doc.assetInfo.unitmeter)
    model = _load(path)
    ours = np.concatenate([m.positions[m.indices] for m in model.meshes]).astype(float)
    theirs_all = np.concatenate(theirs)
    assert ours.shape == theirs_all.shape
    scale = _size(model)

    def canonical(tris: np.ndarray) -> np.ndarray:
        keys = np.round(tris.reshape(len(tris), -1) / (1e-4 * scale)).astype(np.int64)
        return tris[np.lexsort(keys.T[::-1])]

    np.testing.assert_allclose(canonical(ours), canonical(theirs_all), atol=1e-5 * scale)


BIND_POSED = [p for p in SKINNED if "Blender" in _analysis(p).get("authoring_tool", "")]


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # pycollada uses numpy.matrix
@pytest.mark.parametrize("path", BIND_POSED, ids=lambda p: p.name)
def test_joints_stand_where_pycollada_places_the_scene_nodes(path: Path) -> None:
    """Blender exports its scene in the bind pose, so our rest pose must be pycollada's scene pose."""
    collada = pytest.importorskip("collada")
    doc = collada.Collada(str(path))
    world: dict[str, np.ndarray] = {}

    def walk(node, parent: np.ndarray) -> None:
        if isinstance(node, collada.scene.Node):
            here = parent @ np.asarray(node.matrix)
            world[node.xmlnode.get("sid") or node.id] = here
            for child in node.children:
                walk(child, here)

    for node in doc.scene.nodes:
        walk(node, np.eye(4))
    model = _load(path)
    convert = _UP_TO_Y[doc.assetInfo.upaxis]
    ours = model.skeleton.rest_global()[:, :3, 3]
    unit = doc.assetInfo.unitmeter
    theirs = np.array([convert(world[name][:3, 3]) * unit for name in model.skeleton.names])
    np.testing.assert_allclose(ours, theirs, atol=1e-5 * _size(model))
