"""The compiled rotation helpers of gait_systems.kernels.frames against engine.maths.transforms (an
independent numpy implementation), with broadcasting and 0-d inputs."""

from __future__ import annotations

import numpy as np

from engine.maths.transforms import rotation_axis_angle, rotation_x, rotation_y, rotation_z
from gait_systems.kernels import frames

RNG = np.random.default_rng(11)


def _linear(m: np.ndarray) -> np.ndarray:
    return m[..., :3, :3]


def test_yaw_pitch_and_yaw_roll_pitch_are_the_rotation_products() -> None:
    yaw, roll, pitch = RNG.uniform(-3.0, 3.0, (3, 40, 2))
    want = _linear(rotation_y(yaw) @ rotation_z(pitch))
    assert np.allclose(frames.yaw_pitch_matrix(yaw, pitch), want, atol=1e-12)
    want = _linear(rotation_y(yaw) @ rotation_x(roll) @ rotation_z(pitch))
    assert np.allclose(frames.yaw_roll_pitch_matrix(yaw, roll, pitch), want, atol=1e-12)


def test_rotation_helpers_broadcast_like_numpy() -> None:
    yaw = RNG.uniform(-3.0, 3.0, (5, 1))
    pitch = RNG.uniform(-1.0, 1.0, 4)
    m = frames.yaw_pitch_matrix(yaw, pitch)
    assert m.shape == (5, 4, 3, 3)
    assert np.allclose(m[3, 2], frames.yaw_pitch_matrix(yaw[3, 0], pitch[2]), atol=0.0)
    assert frames.yaw_pitch_matrix(0.3, 0.1).shape == (3, 3)
    assert frames.yaw_roll_pitch_matrix(np.zeros((2, 1)), np.zeros(3), 0.0).shape == (2, 3, 3, 3)


def test_axis_angle_matrix_is_rodrigues() -> None:
    axis = frames.unit(RNG.normal(size=(30, 3)))
    angle = RNG.uniform(-3.0, 3.0, 30)
    assert np.allclose(frames.axis_angle_matrix(axis, angle), _linear(rotation_axis_angle(axis, angle)),
                       atol=1e-12)
    assert frames.axis_angle_matrix(axis[0], 0.5).shape == (3, 3)


def test_apply_broadcasts_rotations_and_vectors() -> None:
    rot = frames.yaw_roll_pitch_matrix(*RNG.uniform(-1.0, 1.0, (3, 6, 1)))
    v = RNG.normal(size=(6, 4, 3))
    want = np.einsum("wkij,wkj->wki", np.broadcast_to(rot, (6, 4, 3, 3)), v)
    assert np.allclose(frames.apply(rot, v), want, atol=1e-14)
    assert np.allclose(frames.apply(rot[:, 0], v[:, 0]), np.einsum("wij,wj->wi", rot[:, 0], v[:, 0]))
    assert frames.apply(rot[0, 0], v[0, 0]).shape == (3,)


def test_frame_delta_turns_the_rest_bone_onto_the_new_one() -> None:
    d0, n0, d1, n1 = RNG.normal(size=(4, 50, 3))
    rest = frames.bone_frame(d0, n0)
    delta = frames.frame_delta(rest, d1, n1)
    assert np.allclose(delta @ np.swapaxes(delta, -1, -2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(delta), 1.0, atol=1e-12)
    assert np.allclose(frames.apply(delta, frames.unit(d0)), frames.unit(d1), atol=1e-12)
    assert np.allclose(delta @ rest, frames.bone_frame(d1, n1), atol=1e-12)
    # the hinge follows: the rest hinge (made perpendicular) maps into the plane of d1 and n1
    hinge = frames.apply(delta, rest[..., :, 1])
    normal = np.cross(d1, n1)
    assert np.allclose(np.sum(hinge * normal, axis=-1), 0.0, atol=1e-12)
