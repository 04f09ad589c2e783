"""Camera maths, pick rays, ray vs terrain and ray vs walker capsules (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

from engine.maths.transforms import translation
from engine.render.bone_shapes import bone_offsets, octahedron_bone
from engine.render.camera import OrbitCamera
from engine.render.picking import ray_capsules, ray_terrain, walker_capsules
from engine.render.terrain_mesh import terrain_grid
from engine.terrain.profile import profile_from_samples, stairs_profile
from tests.conftest import box_chain_model

SIZE = (640, 480)


@pytest.mark.parametrize("yaw, pitch, shift", [(0.0, 0.2, (0.0, 0.0)), (1.3, 0.6, (0.4, 0.0)),
                                               (-2.5, -0.3, (-0.2, 0.1))])
def test_ray_through_projected_point_passes_through_it(yaw, pitch, shift):
    cam = OrbitCamera(target=np.array([1.0, 0.5, -2.0]), yaw=yaw, pitch=pitch, distance=7.0, lens_shift=shift)
    point = np.array([1.7, 0.9, -1.4])
    px = cam.project(point, *SIZE)
    origin, direction = cam.ray(px[0], px[1], *SIZE)
    to_point = point - origin
    miss = np.linalg.norm(to_point - (to_point @ direction) * direction)
    assert miss < 1e-6
    assert np.isclose(np.linalg.norm(direction), 1.0)


def test_target_projects_to_the_viewport_centre_plus_the_lens_shift():
    cam = OrbitCamera(target=np.array([3.0, 1.0, 2.0]), yaw=0.4, pitch=0.5, distance=4.0)
    np.testing.assert_allclose(cam.project(cam.target, *SIZE), np.array(SIZE) / 2, atol=1e-6)
    cam.lens_shift = (0.5, -0.25)
    np.testing.assert_allclose(cam.project(cam.target, *SIZE), np.array(SIZE) * [0.75, 0.375], atol=1e-6)


def test_ray_hits_stairs_on_the_tread():
    stairs = stairs_profile(0.2, 0.4, start=0.0, count=5)
    origin = np.array([0.5, 3.0, 0.0])
    direction = np.array([0.0, -1.0, 0.0])
    hit = ray_terrain(stairs, origin, direction)
    assert hit is not None
    assert np.isclose(hit[1], stairs.height(np.array(0.5)), atol=1e-6)


def test_slanted_ray_hit_lies_on_the_ground():
    hills = profile_from_samples(np.array([-10.0, 0.0, 3.0, 10.0]), np.array([0.0, 1.0, -0.5, 0.2]))
    origin = np.array([-6.0, 4.0, 1.0])
    direction = np.array([0.8, -0.5, 0.1]) / np.linalg.norm([0.8, -0.5, 0.1])
    hit = ray_terrain(hills, origin, direction)
    assert abs(hit[1] - hills.height(np.array(hit[0]))) < 1e-6


def test_ray_above_the_ground_misses():
    flat = profile_from_samples(np.array([-10.0, 10.0]), np.array([0.0, 0.0]))
    assert ray_terrain(flat, np.array([0.0, 1.0, 0.0]), np.array([0.0, 1.0, 0.0])) is None


def test_ray_selects_the_nearest_capsule_it_passes_through():
    model = box_chain_model()
    rest = model.skeleton.rest_global()
    joint_ws = np.stack([translation([x, 0.0, 0.0]) @ rest for x in (0.0, 2.0, 4.0)])
    bottom, top, radius = walker_capsules(joint_ws, radius=0.3)
    assert np.allclose(top[:, 1] - bottom[:, 1], 1.0)
    along_x = ray_capsules(np.array([-5.0, 0.5, 0.0]), np.array([1.0, 0.0, 0.0]), bottom, top, radius)
    assert along_x == 0
    down = ray_capsules(np.array([4.1, 5.0, 0.0]), np.array([0.0, -1.0, 0.0]), bottom, top, radius)
    assert down == 2
    assert ray_capsules(np.array([1.0, 5.0, 0.0]), np.array([0.0, -1.0, 0.0]), bottom, top, radius) is None


def test_terrain_grid_follows_the_terrain_and_keeps_stair_edges():
    stairs = stairs_profile(0.2, 0.5, start=0.0, count=3)
    positions, normals, indices = terrain_grid(stairs, (-1.0, 3.0), (-1.0, 1.0), (0.25, 0.5),
                                               x_extra=stairs.x)
    np.testing.assert_allclose(positions[:, 1], stairs.height(positions[:, 0]), atol=1e-6)
    gap = np.abs(stairs.x[1:-1, None] - positions[None, :, 0]).min(axis=1)
    assert np.all(gap < 1e-6), "every stair edge is a grid line"
    assert indices.max() < len(positions)
    tri = positions[indices]
    up = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 1]
    assert np.all(up >= -1e-9), "triangles face up (counter-clockwise seen from above)"
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)


def test_terrain_grid_rejects_empty_range():
    with pytest.raises(ValueError, match="empty range"):
        terrain_grid(stairs_profile(0.2, 0.5), (1.0, 1.0), (0.0, 1.0))


def test_bones_reach_from_joint_to_child():
    model = box_chain_model()
    rest = model.skeleton.rest_global()
    joints, offsets = bone_offsets(model)
    assert joints.tolist() == [0, 1, 2]
    bones = rest[joints] @ offsets
    tip = bones[0] @ np.array([0.0, 1.0, 0.0, 1.0])
    np.testing.assert_allclose(tip[:3], rest[1, :3, 3], atol=1e-9)
    positions, normals, _ = octahedron_bone()
    centre = positions.reshape(8, 3, 3).mean(axis=1)
    assert np.all(np.sum((centre - [0.0, 0.3, 0.0]) * normals[::3], axis=1) > 0), "normals face outward"
