"""Transforms, quaternions and root finding."""

import numpy as np
import pytest

from engine.maths.quaternions import (
    quat_from_axis_angle,
    quat_from_matrix,
    quat_mul,
    quat_rotate,
    quat_slerp,
    quat_to_matrix,
)
from engine.maths.roots import regula_falsi
from engine.maths.transforms import (
    decompose_trs,
    heading_vector,
    invert_rigid,
    rotation_axis_angle,
    rotation_between,
    rotation_y,
    transform_points,
    translation,
)

RNG = np.random.default_rng(3)


def random_rotations(n):
    axes = RNG.normal(size=(n, 3))
    return rotation_axis_angle(axes, RNG.uniform(-np.pi, np.pi, n))


def test_heading_zero_is_plus_x_and_positive_turns_left():
    np.testing.assert_allclose(heading_vector(0.0), [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(heading_vector(np.pi / 2), [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(transform_points(rotation_y(0.3), [1, 0, 0]), heading_vector(0.3))


def test_rotations_are_orthonormal_and_right_handed():
    r = random_rotations(20)[:, :3, :3]
    np.testing.assert_allclose(r @ np.swapaxes(r, 1, 2), np.broadcast_to(np.eye(3), r.shape),
                               atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(r), 1.0)


def test_invert_rigid_matches_general_inverse():
    m = translation(RNG.normal(size=(10, 3))) @ random_rotations(10)
    np.testing.assert_allclose(invert_rigid(m), np.linalg.inv(m), atol=1e-12)


def test_rotation_between_maps_a_onto_b_including_antiparallel():
    a = RNG.normal(size=(50, 3))
    b = RNG.normal(size=(50, 3))
    b[0] = -a[0]
    b[1] = a[1] * 2
    r = rotation_between(a, b)
    out = transform_points(r, a / np.linalg.norm(a, axis=1, keepdims=True))
    np.testing.assert_allclose(out, b / np.linalg.norm(b, axis=1, keepdims=True), atol=1e-9)


def test_quaternion_matrix_round_trip_and_composition():
    q = quat_from_axis_angle(RNG.normal(size=(30, 3)), RNG.uniform(-3, 3, 30))
    m = quat_to_matrix(q)
    q2 = quat_from_matrix(m)
    assert np.all(np.abs(np.abs(np.sum(q * q2, axis=1)) - 1) < 1e-9)
    v = RNG.normal(size=(30, 3))
    np.testing.assert_allclose(quat_rotate(q, v), np.einsum("nij,nj->ni", m, v), atol=1e-12)
    p = quat_mul(q[:-1], q[1:])
    np.testing.assert_allclose(quat_to_matrix(p), m[:-1] @ m[1:], atol=1e-12)


def test_slerp_end_points():
    a = quat_from_axis_angle([0, 1, 0], 0.1)
    b = quat_from_axis_angle([0, 1, 0], 1.1)
    np.testing.assert_allclose(quat_slerp(a, b, 0.0), a, atol=1e-12)
    np.testing.assert_allclose(quat_slerp(a, b, 0.5), quat_from_axis_angle([0, 1, 0], 0.6),
                               atol=1e-12)


def test_decompose_trs():
    m = translation([1, 2, 3]) @ rotation_y(0.4) @ np.diag([2.0, 3.0, 4.0, 1.0])
    t, r, s = decompose_trs(m)
    np.testing.assert_allclose(t, [1, 2, 3])
    np.testing.assert_allclose(s, [2, 3, 4])
    np.testing.assert_allclose(r, rotation_y(0.4)[:3, :3], atol=1e-12)


def test_regula_falsi_batched_cubic_roots():
    target = np.linspace(-0.9, 0.9, 25)
    roots, it = regula_falsi(lambda x: x**3 + x - target, -1.0, 1.0, tol=1e-12, max_iter=40)
    np.testing.assert_allclose(roots**3 + roots, target, atol=1e-10)
    assert it < 40


def test_regula_falsi_without_sign_change_returns_best_end():
    roots, _ = regula_falsi(lambda x: x * 0 + np.array([1.0, 2.0]) + x, 0.0, 1.0)
    np.testing.assert_allclose(roots, [0.0, 0.0])


def test_regula_falsi_gives_each_element_what_it_gets_alone():
    """An element's root does not depend on what it is solved with: it stops at its own tolerance
    even while slower elements of the batch iterate on."""
    target = np.array([0.3, -0.7, 0.05, 0.9, 0.5])
    k = np.array([1.0, 40.0, 0.2, 8.0, 3.0])  # different curvatures: different iteration counts

    def f(x, t=target, k=k):
        return np.tanh(k * x) / k + x - t

    batched, _ = regula_falsi(f, -2.0, 2.0, tol=1e-7, max_iter=30)
    for i in range(target.size):
        alone, _ = regula_falsi(lambda x, i=i: f(x, target[i:i + 1], k[i:i + 1]), -2.0, 2.0, tol=1e-7,
                                max_iter=30)
        assert batched[i] == alone[0]
    np.testing.assert_allclose(f(batched), 0.0, atol=1e-6)


@pytest.mark.parametrize("angle", [0.0, 1e-9, np.pi])
def test_rotation_axis_angle_edge_angles(angle):
    r = rotation_axis_angle([0, 0, 1], angle)
    assert np.all(np.isfinite(r))


def test_regula_falsi_at_gives_the_batched_root_of_each_element():
    """The compiled one-bracket Regula Falsi (for kernels) takes the batched version's steps."""
    import math

    from engine.maths.compiled import jit
    from engine.maths.roots import regula_falsi_at

    target = np.array([0.3, -0.7, 0.05, 0.9, 0.5, 3.0])  # the last has no root in the bracket
    k = np.array([1.0, 40.0, 0.2, 8.0, 3.0, 1.0])

    @jit
    def f(x, p):
        return math.tanh(p[1] * x) / p[1] + x - p[0]

    @jit
    def roots(target, k, out):
        for i in range(target.size):
            out[i] = regula_falsi_at(f, (target[i], k[i]), -2.0, 2.0, 1e-7, 30)

    compiled_roots = np.empty(target.size)
    roots(target, k, compiled_roots)
    batched, _ = regula_falsi(lambda x: np.tanh(k * x) / k + x - target, -2.0, 2.0, tol=1e-7, max_iter=30)
    np.testing.assert_allclose(compiled_roots, batched, rtol=0, atol=1e-15)
    assert compiled_roots[-1] == 2.0  # no sign change: the end nearer a root
