"""How a COLLADA skin's joints are found among the scene's nodes (engine/assets/collada_joints.py).

Each case changes the two-joint strip of ``test_collada_synthetic`` the way some exporter does:
``<skeleton>`` missing, dangling (MakeHuman's ``#HipsSkeleton``), naming a non-node or a node that
holds only some joints, several ``<skeleton>`` elements, joints named by sid, id or name, one
controller instanced on two skeletons.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.assets import Model, ModelLoadError, load_model
from engine.skinning import skin_vertices
from tests.engine.test_collada_synthetic import DEFAULTS, collada_text

SKELETON = "<skeleton>#J0</skeleton>"


def _load_text(tmp_path: Path, text: str) -> Model:
    path = tmp_path / "model.dae"
    path.write_text(text, encoding="utf-8")
    return load_model(path)


def _skeleton(tmp_path: Path, replacement: str, **changes: str) -> Model:
    text = collada_text(**changes)
    assert text.count(SKELETON) == 1
    return _load_text(tmp_path, text.replace(SKELETON, replacement))


def _assert_binds_like_the_base(model: Model) -> None:
    """Joints J0 (origin) and J1 (1 m up) bound, and the rest pose reproduces the mesh."""
    skel = model.skeleton
    assert skel.names[:2] == ("J0", "J1") and list(skel.parents[:2]) == [-1, 0]
    np.testing.assert_allclose(skel.rest_global()[:2, :3, 3], [[0, 0, 0], [0, 1, 0]], atol=1e-12)
    palette = skel.forward_kinematics(skel.rest_local) @ skel.inverse_bind
    for mesh in model.meshes:
        np.testing.assert_allclose(skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette),
                                   mesh.positions, atol=1e-6)
    strip = next(m for m in model.meshes if m.name.startswith("strip"))
    top = np.argmax(strip.positions[:, 1])
    assert strip.joints[top, 0] == 1 and strip.weights[top, 0] == pytest.approx(1.0)


def test_the_base_document_has_no_skeleton_notes(tmp_path: Path) -> None:
    model = _skeleton(tmp_path, SKELETON)
    _assert_binds_like_the_base(model)
    assert "skeleton_notes" not in model.metadata


def test_no_skeleton_element_searches_the_whole_scene(tmp_path: Path) -> None:
    model = _skeleton(tmp_path, "")
    _assert_binds_like_the_base(model)
    assert "skeleton_notes" not in model.metadata


def test_a_skeleton_naming_no_element_is_noted_and_the_scene_searched(tmp_path: Path) -> None:
    model = _skeleton(tmp_path, "<skeleton>#HipsSkeleton</skeleton>")
    _assert_binds_like_the_base(model)
    (note,) = model.metadata["skeleton_notes"]
    assert "'#HipsSkeleton' names no element" in note and "whole scene" in note and "line" in note


@pytest.mark.parametrize(("reference", "says"), [
    ("#Mat", "not a <node>"),
    ("other.dae#J0", "another document"),
    ("", "is empty"),
])
def test_a_skeleton_naming_a_non_node_is_noted(tmp_path: Path, reference: str, says: str) -> None:
    model = _skeleton(tmp_path, f"<skeleton>{reference}</skeleton>")
    _assert_binds_like_the_base(model)
    assert says in model.metadata["skeleton_notes"][0]


def test_a_skeleton_kept_only_in_library_nodes_is_instanced_as_the_skeleton(tmp_path: Path) -> None:
    # COLLADA-CTS instance_node_of_controller: the joints live in <library_nodes>, named by <skeleton> only.
    library = f"<library_nodes>{DEFAULTS['skeleton_root'].replace('{j1}', DEFAULTS['j1'])}</library_nodes>"
    model = _skeleton(tmp_path, SKELETON, library_nodes=library, skeleton_root="")
    _assert_binds_like_the_base(model)
    assert "skeleton_notes" not in model.metadata


def test_a_root_holding_only_some_joints_finds_the_rest_in_the_scene(tmp_path: Path) -> None:
    model = _skeleton(tmp_path, "<skeleton>#J1</skeleton>")  # J0 is J1's parent, outside the root
    _assert_binds_like_the_base(model)
    assert "skeleton_notes" not in model.metadata


def test_joints_are_found_by_id_where_nodes_have_no_sid(tmp_path: Path) -> None:
    root = DEFAULTS["skeleton_root"].replace(' sid="J0"', "").replace(' sid="J1"', "")
    _assert_binds_like_the_base(_skeleton(tmp_path, SKELETON, skeleton_root=root))


def test_joints_are_found_by_name_where_neither_sid_nor_id_matches(tmp_path: Path) -> None:
    root = (DEFAULTS["skeleton_root"].replace(' sid="J0"', "").replace(' sid="J1"', "")
            .replace('id="J0"', 'id="n0"').replace('id="J1"', 'id="n1"'))
    _assert_binds_like_the_base(_skeleton(tmp_path, "<skeleton>#n0</skeleton>", skeleton_root=root))


def test_a_sid_wins_over_an_earlier_node_of_that_name_or_id(tmp_path: Path) -> None:
    # A decoy before the armature is named J1 and has the id J1; the real J1 answers by sid only.
    root = DEFAULTS["skeleton_root"].replace('id="J1" name="J1"', 'id="bone_1" name="bone_1"')
    decoy = '<node id="J1" name="J1"><translate>5 5 5</translate></node>'
    text = collada_text(skeleton_root=root).replace('<node id="Armature"', decoy + '<node id="Armature"')
    _assert_binds_like_the_base(_load_text(tmp_path, text.replace(SKELETON, "")))


def _bound_nodes(model: Model) -> list[list[str]]:
    """Per strip mesh, the scene nodes (sorted) of the joints its vertices are weighted to."""
    names = model.metadata["joint_node_names"]
    return [sorted(names[j] for j in np.unique(m.joints[m.weights > 0]))
            for m in model.meshes if m.name.startswith("strip")]


def _second_armature(text: str, prefix: str, offset: str) -> str:
    """``text`` with a copy of the armature (sids J0 / J1, ids ``prefix``J0 / ``prefix``J1) at ``offset``."""
    start = text.index('<node id="Armature"')
    end = text.index('<node id="Body"')
    copy = (text[start:end].replace('id="Armature" name="Armature"', f'id="{prefix}Armature"')
            .replace('id="J0" name="J0"', f'id="{prefix}J0" name="{prefix}J0"')
            .replace('id="J1" name="J1"', f'id="{prefix}J1" name="{prefix}J1"')
            .replace("<translate>0 0 0</translate>", f"<translate>{offset}</translate>", 1)
            .replace('<instance_geometry url="#tri"/>', ""))
    return text[:start] + copy + text[start:]


def test_several_skeletons_are_searched_in_their_order(tmp_path: Path) -> None:
    # The copy comes first in the document; with <skeleton>#J0 first the original wins all the same.
    text = _second_armature(collada_text(), "B_", "0 0 0")
    first_a = text.replace(SKELETON, "<skeleton>#J0</skeleton><skeleton>#B_J0</skeleton>")
    assert _bound_nodes(_load_text(tmp_path, first_a)) == [["J0", "J1"]]
    first_b = text.replace(SKELETON, "<skeleton>#B_J0</skeleton><skeleton>#J0</skeleton>")
    assert _bound_nodes(_load_text(tmp_path, first_b)) == [["B_J0", "B_J1"]]


def test_one_controller_instanced_on_two_skeletons_binds_each_to_its_own(tmp_path: Path) -> None:
    text = _second_armature(collada_text(), "B_", "3 0 0")
    text = text.replace("</visual_scene>", '<node id="BodyB"><instance_controller url="#skin">'
                        "<skeleton>#B_J0</skeleton></instance_controller></node></visual_scene>")
    model = _load_text(tmp_path, text)
    assert _bound_nodes(model) == [["J0", "J1"], ["B_J0", "B_J1"]]
    strips = [m for m in model.meshes if m.name.startswith("strip")]
    # Both share the controller's inverse binds; the second body stands where its skeleton is, 3 m on.
    np.testing.assert_allclose(strips[1].positions, strips[0].positions + [3.0, 0.0, 0.0], atol=1e-6)
    b_j0 = model.metadata["joint_node_names"].index("B_J0")
    np.testing.assert_allclose(model.skeleton.rest_global()[b_j0, :3, 3], [3.0, 0.0, 0.0], atol=1e-9)
    # Bending the second skeleton's J1 moves the second body only.
    skel = model.skeleton
    local = skel.rest_local.copy()
    b_j1 = model.metadata["joint_node_names"].index("B_J1")
    local[b_j1, :3, 3] += [0.0, 0.0, 0.5]
    palette = skel.forward_kinematics(local) @ skel.inverse_bind
    moved = [np.abs(skin_vertices(s.positions, s.joints, s.weights, palette) - s.positions).max()
             for s in strips]
    assert moved[0] < 1e-9 and moved[1] > 0.1


def test_a_joint_no_node_answers_to_is_refused_naming_it(tmp_path: Path) -> None:
    text = collada_text(joint_array='<Name_array id="skin-joints-array" count="2">J0 Knee</Name_array>')
    with pytest.raises(ModelLoadError, match=r"joint 'Knee' is not a node of the visual scene \(searched by"):
        _load_text(tmp_path, text)
