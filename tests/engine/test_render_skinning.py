"""The GPU skinning shader (LBS and DQS) against the CPU reference in :mod:`engine.skinning`."""

from __future__ import annotations

import numpy as np
import pytest

from assets import character_path
from engine.assets import load_model
from engine.maths.quaternions import quat_from_axis_angle, quat_to_matrix
from engine.maths.transforms import scaling
from engine.render.palette import pack_palettes, palette_texels
from engine.skinning import skin_vertices, skin_vertices_dual_quaternion, skinning_palette
from tests.conftest import box_chain_model
from tests.shared_models import SHARED_MODELS, needs_shared_models

POSITION_TOL = 1e-4  # metres; float32 shader arithmetic against float64 numpy
NORMAL_TOL = 1e-3


def random_pose(skeleton, walkers: int, seed: int) -> np.ndarray:
    """World joint globals ``(W, J, 4, 4)``: rest locals with random rotations and a random root placement."""
    rng = np.random.default_rng(seed)
    local = np.broadcast_to(skeleton.rest_local, (walkers, *skeleton.rest_local.shape)).copy()
    axes = rng.normal(size=(walkers, skeleton.joint_count, 3))
    angles = rng.uniform(-0.8, 0.8, size=(walkers, skeleton.joint_count))
    rot = np.tile(np.eye(4), (walkers, skeleton.joint_count, 1, 1))
    rot[..., :3, :3] = quat_to_matrix(quat_from_axis_angle(axes, angles))
    local = local @ rot
    root = np.tile(np.eye(4), (walkers, 1, 1))
    root[:, :3, 3] = rng.uniform(-5, 5, size=(walkers, 3))
    return skeleton.forward_kinematics(local, root)


def shared_model(relative: str):
    return load_model(SHARED_MODELS / relative)


def test_lbs_texels_are_matrix_columns():
    model = box_chain_model()
    joint_ws = random_pose(model.skeleton, 2, seed=1)
    texels = palette_texels(joint_ws, model.skeleton.inverse_bind, "lbs").reshape(2, 3, 4, 4)
    palette = skinning_palette(joint_ws, model.skeleton.inverse_bind)
    np.testing.assert_allclose(texels[1, 2, 3, :3], palette[1, 2, :3, 3], atol=1e-6)  # column 3 = translation
    np.testing.assert_allclose(texels, np.swapaxes(palette, -1, -2), atol=1e-5)


def test_packed_offsets_count_joints_of_earlier_batches():
    a, b = box_chain_model(3), box_chain_model(5)
    texels, offsets = pack_palettes([(random_pose(a.skeleton, 4, 2), a.skeleton.inverse_bind),
                                     (random_pose(b.skeleton, 2, 3), b.skeleton.inverse_bind)], "dqs")
    assert offsets == [0, 12]
    assert texels.shape == ((12 + 10) * 3, 4)  # real and dual quaternion, scale


def test_unknown_skinning_mode_is_named():
    model = box_chain_model()
    with pytest.raises(ValueError, match="skinning mode.*'cubic'"):
        palette_texels(random_pose(model.skeleton, 1, 0), model.skeleton.inverse_bind, "cubic")


def _models():
    cesium = "glb_cesiumman_collada2gltf/CesiumMan.glb"
    robot = "glb_robot_expressive/RobotExpressive.glb"
    return [pytest.param(lambda: box_chain_model(), id="box_chain"),
            pytest.param(lambda: load_model(character_path("adult")), id="adult_character"),
            pytest.param(lambda: shared_model("dae_cesiumman_blender/CesiumMan.dae"), id="cesiumman_dae",
                         marks=needs_shared_models),
            pytest.param(lambda: shared_model(cesium), id="cesiumman_glb", marks=needs_shared_models),
            pytest.param(lambda: shared_model(robot), id="robot_glb", marks=needs_shared_models)]


@pytest.mark.gl
@pytest.mark.parametrize("make_model", _models())
def test_gpu_skinning_matches_cpu_reference(gl_window, make_model):
    from engine.render.readback import SkinningReadback

    model = make_model()
    readback = SkinningReadback()
    joint_ws = random_pose(model.skeleton, walkers=3, seed=7)
    palette = skinning_palette(joint_ws, model.skeleton.inverse_bind)
    mesh = max(model.meshes, key=lambda m: int(np.sum(m.weights[:, 1] > 0.1)))  # the most blended one
    gpu_p = readback.skin(mesh, joint_ws, model.skeleton.inverse_bind, "lbs", "position")
    gpu_n = readback.skin(mesh, joint_ws, model.skeleton.inverse_bind, "lbs", "normal")
    cpu_p, cpu_n = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette, mesh.normals)
    scale = max(1.0, float(np.abs(cpu_p).max()))
    np.testing.assert_allclose(gpu_p, cpu_p, atol=POSITION_TOL * scale)
    np.testing.assert_allclose(gpu_n, cpu_n, atol=NORMAL_TOL)
    gpu_dq = readback.skin(mesh, joint_ws, model.skeleton.inverse_bind, "dqs", "position")
    cpu_dq = skin_vertices_dual_quaternion(mesh.positions, mesh.joints, mesh.weights, palette)
    np.testing.assert_allclose(gpu_dq, cpu_dq, atol=POSITION_TOL * scale)
    assert not np.allclose(cpu_dq, cpu_p, atol=1e-3), "the pose must bend enough for LBS and DQS to differ"


@needs_shared_models
def test_dual_quaternions_keep_a_joints_uniform_scale():
    """Dual quaternions carry rotation and translation only: RobotExpressive's hand joints, which skin
    with 100 times scale at rest, were drawn as long spikes. The joints' scale is applied first."""
    chain = box_chain_model()
    motion = random_pose(chain.skeleton, 1, seed=4)[0, 0] @ scaling(np.full(3, 2.0))  # the whole body, scaled
    palette = skinning_palette(motion @ chain.skeleton.bind_global(), chain.skeleton.inverse_bind)
    m = chain.meshes[0]
    np.testing.assert_allclose(skin_vertices_dual_quaternion(m.positions, m.joints, m.weights, palette),
                               skin_vertices(m.positions, m.joints, m.weights, palette), atol=1e-9)
    robot = shared_model("glb_robot_expressive/RobotExpressive.glb")
    palette = skinning_palette(robot.skeleton.rest_global(), robot.skeleton.inverse_bind)
    assert np.max(np.linalg.norm(palette[:, :3, :3], axis=-2)) > 10.0, "some joints scale"
    for mesh in robot.meshes:
        lbs = skin_vertices(mesh.positions, mesh.joints, mesh.weights, palette)
        dqs = skin_vertices_dual_quaternion(mesh.positions, mesh.joints, mesh.weights, palette)
        assert np.max(np.linalg.norm(dqs - lbs, axis=-1)) < 0.05, mesh.name  # 4.5 m tall; LBS and DQS blend
