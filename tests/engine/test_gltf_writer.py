"""glTF writer round trips through our loader and clip reader; the shared models' walk clips sample sanely."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from assets import character_path
from engine.assets import ModelLoadError, load_model
from engine.assets.gltf_animation import read_gltf_clips, sample_clip
from engine.assets.gltf_writer import write_gltf
from engine.maths.transforms import rotation_axis_angle, rotation_z, translation
from tests.shared_models import SHARED_MODELS as MODELS
from tests.shared_models import needs_shared_models

SOURCES = [
    *(pytest.param(MODELS / rel, marks=needs_shared_models, id=Path(rel).name) for rel in (
        "glb_cesiumman_collada2gltf/CesiumMan.glb",
        "glb_robot_expressive/RobotExpressive.glb",
        "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf",
        "gltf_kaykit_rig_medium_mannequin/Med_MovementBasic.glb")),
    pytest.param(Path(character_path("adult")), id=Path(character_path("adult")).name),
]


@pytest.mark.parametrize("source", SOURCES)
@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_model_round_trip(tmp_path, source, ext):
    model = load_model(source)
    out = tmp_path / f"copy{ext}"
    write_gltf(model, out)
    back = load_model(out)
    assert back.skeleton.names == model.skeleton.names
    np.testing.assert_array_equal(back.skeleton.parents, model.skeleton.parents)
    np.testing.assert_allclose(back.skeleton.rest_local, model.skeleton.rest_local, atol=1e-6)
    assert back.metadata["rest_is_bind_pose"] == model.metadata.get("rest_is_bind_pose", True)
    assert len(back.meshes) == len(model.meshes)
    for a, b in zip(model.meshes, back.meshes, strict=True):
        np.testing.assert_allclose(b.positions, a.positions, atol=1e-5)
        np.testing.assert_allclose(b.uvs, a.uvs, atol=1e-6)
        np.testing.assert_array_equal(b.indices, a.indices)
        used = a.weights > 0
        np.testing.assert_array_equal(b.joints[used], a.joints[used])
        np.testing.assert_allclose(b.weights, a.weights, atol=1e-6)
        colour = model.materials[a.material].diffuse_color
        assert back.materials[b.material].diffuse_color == pytest.approx(colour)
    textured = [m for m in model.materials if m.texture_bytes or m.texture_path]
    if textured:
        raw = textured[0].texture_bytes or Path(textured[0].texture_path).read_bytes()
        assert any(m.texture_bytes == raw for m in back.materials)


def _random_locals(model, frames: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    j = model.skeleton.joint_count
    axes = rng.normal(size=(frames, j, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    turn = rotation_axis_angle(axes, rng.uniform(-1.0, 1.0, (frames, j)))
    move = translation(rng.uniform(-0.05, 0.05, (frames, j, 3)))
    return model.skeleton.rest_local @ move @ turn


def test_clip_round_trip_at_keys_and_between(tmp_path):
    model = load_model(character_path("adult"))
    times = np.array([0.0, 0.5, 1.0, 1.5])
    local = _random_locals(model, times.size, seed=3)
    knee = model.skeleton.index("shin.L")
    local[0, knee] = model.skeleton.rest_local[knee]
    local[1, knee] = model.skeleton.rest_local[knee] @ rotation_z(math.pi / 2)
    out = tmp_path / "clip.glb"
    write_gltf(model, out, times=times, local_ls=local, animation_name="test")
    clip = read_gltf_clips(out)["test"]
    assert clip.duration == pytest.approx(1.5)
    for k, t in enumerate(times):
        np.testing.assert_allclose(sample_clip(clip, model.skeleton, t), local[k], atol=1e-6)
    halfway = sample_clip(clip, model.skeleton, 0.25)[knee]  # slerp: 45 degrees
    np.testing.assert_allclose(halfway, model.skeleton.rest_local[knee] @ rotation_z(math.pi / 4), atol=1e-6)
    np.testing.assert_allclose(sample_clip(clip, model.skeleton, 9.0), local[-1], atol=1e-6)  # holds the last


@pytest.mark.parametrize("times, local_shape, problem", [
    ([0.0, 0.0], (2, 21, 4, 4), "strictly increasing"),
    ([0.0, 1.0], (2, 20, 4, 4), "local_ls"),
    ([0.0, np.nan], (2, 21, 4, 4), "finite"),
])
def test_bad_clips_refused(tmp_path, times, local_shape, problem):
    model = load_model(character_path("adult"))
    local = np.broadcast_to(np.eye(4), local_shape)
    with pytest.raises(ValueError, match=problem):
        write_gltf(model, tmp_path / "x.glb", times=np.array(times), local_ls=local)
    with pytest.raises(ValueError, match="extension"):
        write_gltf(model, tmp_path / "x.fbx")
    assert not list(tmp_path.iterdir())  # nothing half-written


@pytest.mark.parametrize("rel, clip_name, feet, loop_m", [
    ("gltf_kaykit_rig_medium_mannequin/Med_MovementBasic.glb", "Rig_Medium|Walking_A",
     ("foot.l", "foot.r"), 1e-3),
    # CesiumMan's last key is close to, not at, its first (about 5 cm off)
    ("glb_cesiumman_collada2gltf/CesiumMan.glb", "animation0", ("leg_joint_L_3", "leg_joint_R_3"), 0.06),
])
@needs_shared_models
def test_shared_walk_clips_loop_and_alternate_the_feet(rel, clip_name, feet, loop_m):
    model = load_model(MODELS / rel)
    skel = model.skeleton
    clip = read_gltf_clips(MODELS / rel)[clip_name]
    poses = np.stack([skel.forward_kinematics(sample_clip(clip, skel, t))
                      for t in np.linspace(0.0, clip.duration, 9)])
    assert np.all(np.isfinite(poses))
    np.testing.assert_allclose(poses[0], poses[-1], atol=loop_m)  # a walk cycle loops
    left, right = (poses[:, skel.index(name), :3, 3] for name in feet)
    stride = left - right  # one foot ahead, then the other: the difference changes sign along the walk
    axis = np.argmax(np.ptp(stride, axis=0)[[0, 2]]) * 2
    assert stride[:, axis].max() > 0.05 and stride[:, axis].min() < -0.05


def test_malformed_animation_named(tmp_path):
    model = load_model(character_path("adult"))
    out = tmp_path / "clip.gltf"
    write_gltf(model, out, times=np.array([0.0, 1.0]), local_ls=_random_locals(model, 2, 1))
    doc = json.loads(out.read_text())
    doc["animations"][0]["samplers"][0]["interpolation"] = "BOUNCY"
    out.write_text(json.dumps(doc))
    with pytest.raises(ModelLoadError, match=r"animations\[0\]\.samplers\[0\]\.interpolation"):
        read_gltf_clips(out)
