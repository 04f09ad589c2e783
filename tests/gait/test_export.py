"""Motion export: a walker's baked walk, written as glTF, reads back to the same poses within 1 mm."""

from __future__ import annotations

import math
import os

import esper
import numpy as np
import pytest

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from engine.assets.bvh_writer import bvh_joint_names
from engine.assets.gltf_animation import read_gltf_clips, sample_clip
from engine.terrain import flat_profile
from gait_systems.components import WalkerModel
from gait_systems.export import local_from_global
from tests.gait.bvh_reader import read_bvh
from tests.shared_models import SHARED_MODELS, needs_shared_models

POSE_TOLERANCE_M = 1e-3


ROBOT = SHARED_MODELS / "glb_robot_expressive" / "RobotExpressive.glb"


@pytest.fixture(params=["adult", pytest.param("RobotExpressive", marks=needs_shared_models)])
def walker(request: pytest.FixtureRequest):
    """A fresh esper world on flat ground with one walker: the shipped adult, or the glTF robot
    (4 merged skins, rigid parts, rest pose off the hands' bind pose, facing +Z, no hand or toe
    joints) mapped automatically by spawn_walker."""
    name = f"test-{request.node.name}"
    esper.switch_world(name)
    gs.install_gait_systems(flat_profile())
    model = load_model(character_path("adult") if request.param == "adult" else ROBOT)
    yield gs.spawn_walker(model, heading=0.3)
    esper.switch_world("default")
    esper.delete_world(name)


@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_exported_walk_reads_back_to_the_same_poses(tmp_path, walker, ext):
    out = tmp_path / f"walk{ext}"
    motion = gs.export_motion(walker, out, seconds=1.0, fps=30)
    assert motion.times.shape == (31,) and motion.joint_ws.shape[0] == 31
    assert (tmp_path / "walk.bin").exists() == (ext == ".gltf")
    model = load_model(out)
    clip = read_gltf_clips(out)["walk"]
    assert clip.duration == pytest.approx(1.0)
    for k in (0, 7, 15, 30):
        posed = model.skeleton.forward_kinematics(sample_clip(clip, model.skeleton, motion.times[k]))
        np.testing.assert_allclose(posed[:, :3, 3], motion.joint_ws[k, :, :3, 3], atol=POSE_TOLERANCE_M)
        scale = max(1.0, float(np.abs(motion.joint_ws[k, :, :3, :3]).max()))  # the robot's bones carry x100
        np.testing.assert_allclose(posed[:, :3, :3], motion.joint_ws[k, :, :3, :3], atol=1e-4 * scale)
    travelled = np.mean(motion.joint_ws[-1, :, :3, 3] - motion.joint_ws[0, :, :3, 3], axis=0)
    assert np.linalg.norm(travelled[[0, 2]]) > 0.5  # it walked
    assert math.atan2(-travelled[2], travelled[0]) == pytest.approx(0.3, abs=0.15)  # along its heading


def test_export_starts_from_now_and_leaves_the_walker_where_it_is(tmp_path, walker):
    before = gs.probe(walker).joint_ws("forearm.L").copy()  # a model joint (the robot has no hand joint)
    motion = gs.export_motion(walker, tmp_path / "a.glb", seconds=0.5, fps=20)
    assert motion.times.size == 11
    assert np.min(np.linalg.norm(motion.joint_ws[0, :, :3, 3] - before, axis=1)) < 1e-5  # first key = now
    assert np.array_equal(gs.probe(walker).joint_ws("forearm.L"), before)  # baked in a scratch copy
    assert np.min(np.linalg.norm(motion.joint_ws[-1, :, :3, 3] - before, axis=1)) > 0.1  # the clip walks


def test_local_from_global_inverts_forward_kinematics(walker):
    model = esper.component_for_entity(walker, WalkerModel).model
    world = np.asarray(gs.walker_poses()[0].joint_ws[0], dtype=float)
    local = local_from_global(model.skeleton, world)
    np.testing.assert_allclose(model.skeleton.forward_kinematics(local), world, atol=1e-6)


@pytest.mark.parametrize("kwargs, problem", [
    ({"seconds": 0.0}, "seconds"), ({"seconds": -1.0}, "seconds"), ({"seconds": math.nan}, "seconds"),
    ({"seconds": 1.0, "fps": 0.0}, "fps"), ({"seconds": 1e9}, "frames"),
])
def test_bad_arguments(tmp_path, walker, kwargs, problem):
    with pytest.raises(ValueError, match=problem):
        gs.export_motion(walker, tmp_path / "x.glb", **kwargs)
    assert not list(tmp_path.iterdir())


def test_not_a_walker_or_bad_extension(tmp_path, walker):
    other = esper.create_entity()
    with pytest.raises(ValueError, match="not a walker"):
        gs.export_motion(other, tmp_path / "x.glb", seconds=1.0)
    for name in ("x.fbx", "x"):
        with pytest.raises(ValueError, match=r"unknown extension '(\.fbx|\(none\))'.*\.glb, \.gltf, \.bvh"):
            gs.export_motion(walker, tmp_path / name, seconds=1.0)
    assert not list(tmp_path.iterdir())


def test_exported_bvh_reads_back_to_the_same_joint_positions(tmp_path, walker):
    """The skeleton's joints in hierarchy order, rest offsets, ZXY Euler motion: read back by the
    test's own reader, every joint's world position within 1 mm and rotation (scale removed) at
    every frame; the robot's nodes carry x100 scales, which BVH cannot hold."""
    out = tmp_path / "walk.bvh"
    motion = gs.export_motion(walker, out, seconds=1.0, fps=30)
    model = esper.component_for_entity(walker, WalkerModel).model
    clip = read_bvh(out)
    assert clip.frame_time == pytest.approx(1 / 30) and clip.motion.shape[0] == 31
    assert sorted(clip.names) == sorted(bvh_joint_names(model.skeleton.names))
    order = [bvh_joint_names(model.skeleton.names).index(n) for n in clip.names]
    assert [clip.parents[i] < 0 for i in range(len(order))] == [model.skeleton.parents[j] < 0 for j in order]
    assert all(c[-3:] == ["Zrotation", "Xrotation", "Yrotation"] for c in clip.channels)
    assert all(len(clip.channels[i]) == 6 for i, j in enumerate(order) if model.skeleton.parents[j] < 0)
    world = clip.world_matrices()
    expected = motion.joint_ws[:, order]
    np.testing.assert_allclose(world[..., :3, 3], expected[..., :3, 3], atol=POSE_TOLERANCE_M)
    scale = np.linalg.norm(expected[..., :3, :3], axis=-2, keepdims=True)  # column norms
    np.testing.assert_allclose(world[..., :3, :3], expected[..., :3, :3] / scale, atol=1e-4)
    rest = model.skeleton.rest_global()[:, :3, 3]
    for i, j in enumerate(order):  # OFFSET: the rest distance to the parent
        p = model.skeleton.parents[j]
        if p >= 0:
            length = np.linalg.norm(rest[j] - rest[p])
            assert np.linalg.norm(clip.offsets[i]) == pytest.approx(length, abs=1e-5)


def test_bvh_write_failure_leaves_the_old_file(tmp_path, walker, monkeypatch):
    out = tmp_path / "walk.bvh"
    out.write_text("old")

    def fail(*_args):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        gs.export_motion(walker, out, seconds=0.2, fps=10)
    assert out.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["walk.bvh"]
