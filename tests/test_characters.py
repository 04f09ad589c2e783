"""The shipped characters: loading, skeleton, bind pose, proportions, skinning quality, regeneration."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import collada
import numpy as np
import pytest
from collada import schema
from lxml import etree

from assets import CHARACTER_NAMES, character_path
from assets.character_spec import ADULT, CHARACTERS, CHILD, TALL, CharacterSpec
from assets.envelope_weights import Envelope, envelope_weights, smootherstep_falloff
from assets.generate_characters import body_parts, build_character
from assets.generate_characters import main as generate_main
from assets.skinning_quality import bend, deformation, segment_distance
from engine.assets import load_model
from engine.assets.model import Model
from engine.maths.transforms import rotation_x, rotation_z
from engine.skinning import skin_vertices, skinning_palette
from gait_systems.canonical import CANONICAL_JOINTS, CANONICAL_PARENTS

DRILLIS_CONTINI = {  # fractions of standing height H
    "hip_height": 0.530, "knee_height": 0.285, "ankle_height": 0.039, "shoulder_height": 0.818,
    "upper_arm": 0.186, "forearm": 0.146, "hand": 0.108, "foot_length": 0.152,
    "hip_width": 0.191, "shoulder_width": 0.259,
}
PROPORTION_TOLERANCE = 0.02
"""Measured proportions agree with the stated ratios within 2 % (relative)."""

BIND_TOLERANCE = 1e-4
"""Bind-pose skinning reproduces the mesh within this fraction of the height."""

PULL_BOUND = 0.01
"""Bending a knee or elbow 90 degrees moves no vertex more than 1 % H further from its nearest bone."""

AREA_RANGE = (0.25, 4.0)
"""...and every triangle keeps between a quarter and four times its rest area (no collapse, no tearing)."""

INFLUENCE_REACH = 0.125
"""A vertex's influences (weight > 1 %) have bones within 12.5 % H of it..."""

INFLUENCE_SPREAD = 2
"""...and lie within 2 edges of each other in the joint tree (e.g. hips-spine-chest)."""


@pytest.fixture(scope="module", params=CHARACTER_NAMES)
def character(request) -> tuple[CharacterSpec, Model]:
    return CHARACTERS[request.param], load_model(character_path(request.param))


def _dominant(model: Model) -> np.ndarray:
    mesh = model.meshes[0]
    return mesh.joints[np.arange(mesh.vertex_count), np.argmax(mesh.weights, axis=1)]


def test_every_name_has_a_spec_and_a_file():
    assert sorted(CHARACTERS) == sorted(CHARACTER_NAMES)
    for name in CHARACTER_NAMES:
        assert Path(character_path(name)).is_file()
        assert Path(character_path(name)).with_name(f"{name}_D.png").is_file()
    with pytest.raises(KeyError, match="adult"):
        character_path("giant")


def test_loads_with_the_canonical_skeleton(character):
    spec, model = character
    skel = model.skeleton
    assert skel.names == CANONICAL_JOINTS
    assert [skel.names[p] if p >= 0 else None for p in skel.parents] == list(CANONICAL_PARENTS.values())
    np.testing.assert_allclose(skel.rest_local[:, :3, :3], np.broadcast_to(np.eye(3), (21, 3, 3)), atol=1e-6)
    assert len(model.meshes) == 1 and len(model.materials) == 1
    assert Path(model.materials[0].texture_path).name == f"{spec.name}_D.png"


def test_the_file_holds_exactly_the_generated_model(character):
    """Write-then-read: the loaded file equals :func:`build_character` within the writer's 7 significant
    digits (1e-6 absolute on metre-scale values, weights and UVs)."""
    spec, model = character
    built = build_character(spec)
    for name in ("rest_local", "inverse_bind"):
        np.testing.assert_allclose(getattr(model.skeleton, name), getattr(built.skeleton, name), atol=1e-6)
    got, want = model.meshes[0], built.meshes[0]
    for name in ("positions", "normals", "uvs", "weights"):
        np.testing.assert_allclose(getattr(got, name), getattr(want, name), atol=1e-6, err_msg=name)
    np.testing.assert_array_equal(got.indices, want.indices)
    used = want.weights > 0  # unused slots may name any joint
    np.testing.assert_array_equal(got.joints[used], want.joints[used])


def test_other_readers_accept_the_file(character):
    """pycollada (an independent reader) sees the skin, and the file is valid COLLADA 1.4.1."""
    spec, model = character
    path = character_path(spec.name)
    doc = collada.Collada(path, ignore=[])
    (skin,) = doc.controllers
    assert [str(n) for n in skin.weight_joints.data.ravel()] == list(CANONICAL_JOINTS)
    assert len(skin.vcounts) == model.vertex_count and skin.vcounts.max() <= 4
    assert len(list(doc.scene.objects("controller"))) == 1
    assert doc.images[0].path == f"{spec.name}_D.png"
    validator = schema.ColladaValidator()
    assert validator.validate(etree.parse(path)), validator.COLLADA_SCHEMA_1_4_1_INSTANCE.error_log


def test_bind_pose_skinning_reproduces_the_mesh(character):
    spec, model = character
    skel, mesh = model.skeleton, model.meshes[0]
    palette = skinning_palette(skel.forward_kinematics(skel.rest_local), skel.inverse_bind)
    skinned = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette)
    assert np.abs(skinned - mesh.positions).max() <= BIND_TOLERANCE * spec.height


def test_size_orientation_and_ground(character):
    spec, model = character
    lo, hi = model.bounds()
    assert hi[1] == pytest.approx(spec.height, rel=1e-3)
    assert lo[1] == pytest.approx(0.0, abs=1e-4)
    skel = model.skeleton
    g = skel.rest_global()[:, :3, 3]
    for side, sign in (("L", -1.0), ("R", 1.0)):
        assert sign * g[skel.index(f"hand.{side}"), 2] > 0.1 * spec.height  # left is -Z
        assert g[skel.index(f"toe.{side}"), 0] > g[skel.index(f"foot.{side}"), 0] + 0.05 * spec.height  # +X
    head = model.meshes[0].positions[model.meshes[0].positions[:, 1] > 0.9 * spec.height]
    assert head[:, 0].max() > -head[:, 0].min() + 0.01 * spec.height  # the nose points toward +X


def test_mesh_budget_and_weights(character):
    _, model = character
    mesh = model.meshes[0]
    assert 3000 <= model.triangle_count <= 10000
    assert mesh.weights.shape[1] == 4
    assert np.all(mesh.weights >= 0)
    np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-5)
    assert np.all(np.isfinite(mesh.normals))
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-5)
    assert mesh.uvs.min() >= 0.0 and mesh.uvs.max() <= 1.0


def _measure(spec: CharacterSpec, model: Model) -> dict[str, float]:
    """The proportions, measured on the loaded model, as fractions of its height."""
    skel, mesh = model.skeleton, model.meshes[0]
    h = mesh.positions[:, 1].max()
    g = skel.rest_global()[:, :3, 3]
    pos = mesh.positions.astype(float)
    at = {n: g[skel.index(n)] for n in skel.names}
    dominant = np.array(skel.names)[_dominant(model)]
    arm = np.array([d.startswith(("shoulder", "upper_arm", "forearm", "hand")) for d in dominant])
    hand = pos[dominant == "hand.L"]
    down = (at["hand.L"] - at["forearm.L"]) / np.linalg.norm(at["hand.L"] - at["forearm.L"])
    foot = pos[np.isin(dominant, ["foot.L", "toe.L"])]
    hip_slice = pos[(np.abs(pos[:, 1] - at["thigh.L"][1]) < 0.01 * h) & ~arm]
    shoulder_slice = pos[np.abs(pos[:, 1] - at["upper_arm.L"][1]) < 0.01 * h]
    return {
        "hip_height": at["thigh.L"][1] / h, "knee_height": at["shin.L"][1] / h,
        "ankle_height": at["foot.L"][1] / h, "shoulder_height": at["upper_arm.L"][1] / h,
        "upper_arm": np.linalg.norm(at["forearm.L"] - at["upper_arm.L"]) / h,
        "forearm": np.linalg.norm(at["hand.L"] - at["forearm.L"]) / h,
        "hand": ((hand - at["hand.L"]) @ down).max() / h,
        "foot_length": np.ptp(foot[:, 0]) / h,
        "hip_width": np.ptp(hip_slice[:, 2]) / h,
        "shoulder_width": np.ptp(shoulder_slice[:, 2]) / h,
    }


@pytest.mark.parametrize(("spec", "ratios"), [
    (ADULT, DRILLIS_CONTINI),
    (CHILD, {k: getattr(CHILD, k) for k in DRILLIS_CONTINI}),
    (TALL, {k: getattr(TALL, k) for k in DRILLIS_CONTINI}),
])
def test_proportions_match_the_stated_ratios(spec, ratios):
    measured = _measure(spec, load_model(character_path(spec.name)))
    for key, want in ratios.items():
        assert measured[key] == pytest.approx(want, rel=PROPORTION_TOLERANCE), key


def test_the_bodies_are_clearly_proportioned_differently():
    adult = _measure(ADULT, load_model(character_path("adult")))
    child = _measure(CHILD, load_model(character_path("child")))
    tall = _measure(TALL, load_model(character_path("tall")))
    assert child["hip_height"] < adult["hip_height"] - 0.03 < tall["hip_height"] - 0.04  # leg length / H
    assert CHILD.head_height > ADULT.head_height + 0.02
    assert CHILD.height < 0.75 * ADULT.height
    assert tall["hip_width"] < adult["hip_width"] - 0.015 and tall["shoulder_width"] < adult["shoulder_width"]


def _tree_distances() -> np.ndarray:
    names = list(CANONICAL_JOINTS)
    adj = {n: set() for n in names}
    for n, p in CANONICAL_PARENTS.items():
        if p:
            adj[n].add(p)
            adj[p].add(n)
    out = np.zeros((len(names), len(names)), int)
    for s, start in enumerate(names):
        seen, queue = {start: 0}, deque([start])
        while queue:
            u = queue.popleft()
            for v in adj[u] - seen.keys():
                seen[v] = seen[u] + 1
                queue.append(v)
        out[s] = [seen[n] for n in names]
    return out


def test_no_vertex_is_pulled_by_a_far_joint(character):
    spec, model = character
    skel, mesh = model.skeleton, model.meshes[0]
    g = skel.rest_global()[:, :3, 3]
    pos = mesh.positions.astype(float)
    used = mesh.weights > 0.01
    bone = np.full((mesh.vertex_count, skel.joint_count), np.inf)
    for j in range(skel.joint_count):  # a joint's bone: to each child; a leaf continues its parent's line
        ends = [g[k] for k in skel.children(j)] or [2.0 * g[j] - g[skel.parents[j]]]
        bone[:, j] = np.min([segment_distance(pos, g[j], e) for e in ends], axis=0)
    reach = np.where(used, np.take_along_axis(bone, mesh.joints.astype(int), axis=1), 0.0)
    assert reach.max() <= INFLUENCE_REACH * spec.height
    tree = _tree_distances()
    spread = max(np.where(used[:, a] & used[:, b], tree[mesh.joints[:, a], mesh.joints[:, b]], 0).max()
                 for a in range(4) for b in range(4))
    assert spread <= INFLUENCE_SPREAD


def _assert_no_flips_or_collapse(model: Model, rest: np.ndarray, bent: np.ndarray, palette: np.ndarray
                                 ) -> dict[str, float]:
    """No triangle turns 90 degrees or more from its rest normal carried by its dominant bone (the flip
    criterion of :mod:`assets.skinning_quality`), and none leaves :data:`AREA_RANGE` times its rest area."""
    figures = deformation(model, rest, bent, palette)
    assert figures["worst_turn_deg"] < 90.0, "triangle flipped"
    assert AREA_RANGE[0] <= figures["area_min"] and figures["area_max"] <= AREA_RANGE[1], figures
    return figures


@pytest.mark.parametrize(("joint", "angle"), [
    ("shin.L", -np.pi / 2), ("shin.R", -np.pi / 2), ("forearm.L", np.pi / 2), ("forearm.R", np.pi / 2),
    ("foot.L", 0.5), ("foot.R", -0.6), ("toe.L", 0.6)])
def test_bending_a_knee_elbow_ankle_or_toe_deforms_cleanly(character, joint, angle):
    """Knees bend back (-Z rotation) and elbows forward 90 degrees; ankles 30 / -35 degrees, the toe 35."""
    spec, model = character
    skel, mesh = model.skeleton, model.meshes[0]
    rest, bent, palette = bend(model, joint, rotation_z(angle))
    head = mesh.joints[:, 0] == skel.index("head")
    assert np.abs(bent[head] - rest[head]).max() < 1e-6 * spec.height  # the bend is local
    figures = _assert_no_flips_or_collapse(model, rest, bent, palette)
    assert figures["pull_m"] <= PULL_BOUND * spec.height
    assert np.abs(bent - rest).max() > 0.01 * spec.height  # the part really moved


@pytest.mark.parametrize(("joint", "rotation"), [
    ("thigh.L", rotation_z(1.2)), ("thigh.R", rotation_z(-0.6)), ("thigh.L", rotation_x(0.6)),
    ("upper_arm.L", rotation_z(1.2)), ("upper_arm.R", rotation_z(-0.8)), ("spine", rotation_z(0.5)),
    ("neck", rotation_x(0.5))], ids=["hip-flex", "hip-extend", "hip-abduct", "shoulder-flex",
                                     "shoulder-extend", "spine-bend", "neck-tilt"])
def test_hips_shoulders_and_spine_bend_without_flips(character, joint, rotation):
    """The same criteria at the ball joints (there the nearest bone changes as the limb swings past the
    trunk, so the distance-to-bone bound does not apply)."""
    _, model = character
    _assert_no_flips_or_collapse(model, *bend(model, joint, rotation))


def test_regenerating_gives_the_committed_files_byte_for_byte(tmp_path):
    assert generate_main(["--out", str(tmp_path)]) == 0
    for name in CHARACTER_NAMES:
        shipped = Path(character_path(name))
        for file in (shipped, shipped.with_name(f"{name}_D.png")):
            assert (tmp_path / file.name).read_bytes() == file.read_bytes(), file.name


def _envelope(x: float, radius: float = 0.1) -> Envelope:
    return Envelope(np.array([x, 0.0, 0.0]), np.array([x, 1.0, 0.0]), radius, radius, 1.0)


def test_envelope_fall_off_is_smooth_and_compact():
    x = np.linspace(-0.5, 1.5, 2001)
    s = smootherstep_falloff(x)
    assert s[x <= 0].min() == 1.0 and s[x >= 1].max() == 0.0
    assert np.all(np.diff(s) <= 0)
    slope = np.gradient(s, x)
    assert abs(slope[np.searchsorted(x, 0.0)]) < 1e-3 and abs(slope[np.searchsorted(x, 1.0)]) < 1e-3


def test_envelope_weights_keep_four_renormalised_and_respect_the_allowed_joints():
    envelopes = [_envelope(0.02 * k) for k in range(6)]  # six overlapping bones side by side
    points = np.array([[0.05, 0.5, 0.0], [0.05, 0.5, 0.0], [5.0, 0.5, 0.0], [0.0, 0.5, 0.195]])
    allowed = np.ones((4, 6), bool)
    allowed[1, :5] = False  # only the sixth bone may weight the second point
    allowed[2, [3, 5]] = False
    joints, weights = envelope_weights(points, envelopes, allowed)
    np.testing.assert_allclose(weights.sum(axis=1), 1.0, atol=1e-6)
    assert np.all(np.diff(weights, axis=1) <= 0)  # strongest first
    assert np.count_nonzero(weights[0]) == 4
    assert joints[1, 0] == 5 and weights[1, 0] == pytest.approx(1.0)
    assert joints[2, 0] == 4 and weights[2, 0] == pytest.approx(1.0)  # outside all: nearest allowed
    assert 0.0 < weights[3, 1] < weights[3, 0]  # only the three bones whose fall-off band reaches it
    assert set(joints[3][weights[3] > 0].tolist()) == {0, 1, 2}


def test_envelope_weights_reject_bad_input():
    envelopes = [_envelope(0.0), _envelope(1.0)]
    with pytest.raises(ValueError, match=r"allowed must be \(1, 2\)"):
        envelope_weights(np.zeros((1, 3)), envelopes, np.ones((1, 3), bool))
    with pytest.raises(ValueError, match="may use no joint"):
        envelope_weights(np.zeros((1, 3)), envelopes, np.zeros((1, 2), bool))


@pytest.mark.parametrize("name", CHARACTER_NAMES)
def test_every_body_part_is_closed_and_faces_outward(name):
    for part in body_parts(CHARACTERS[name]):
        _, weld = np.unique(np.round(part.positions, 9), axis=0, return_inverse=True)
        tri = weld.reshape(-1)[part.indices]
        edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
        _, uses = np.unique(edges, axis=0, return_counts=True)
        assert np.all(uses == 2), f"{part.name}: open or non-manifold edges"
        corners = part.positions[part.indices]
        face = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        volume = np.einsum("ij,ij->i", corners[:, 0], np.cross(corners[:, 1], corners[:, 2])).sum() / 6.0
        assert volume > 0, f"{part.name}: inside out"
        agree = np.einsum("tij,tj->ti", part.normals[part.indices], face)
        assert np.all(agree > 0), f"{part.name}: vertex normals disagree with their faces"


@pytest.mark.parametrize(("field", "value", "message"), [
    ("height", 0.0, "height must be > 0"),
    ("girth", float("nan"), "girth must be > 0"),
    ("hip_joint_spacing", 1.2, r"hip_joint_spacing must be in \(0, 1\)"),
    ("arm_abduction", -0.1, "arm_abduction must be in"),
    ("colours", (("skin", (1, 2, 3)),), "colours lack the regions .*'belt'"),
    ("knee_height", 0.6, "ankle < knee < hip"),
    ("head_height", 0.3, "shoulder < chin"),
])
def test_bad_character_specs_are_rejected_by_name(field, value, message):
    with pytest.raises(ValueError, match=f"CharacterSpec 'bad': .*{message}"):
        CharacterSpec(**{"name": "bad", "height": 1.7, field: value})


def test_generator_rejects_an_unknown_character_by_name(tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        generate_main(["adult", "giant", "--out", str(tmp_path)])
    assert stop.value.code != 0
    assert "unknown character 'giant'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
