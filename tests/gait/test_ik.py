"""Two-bone IK: FK(IK(x)) = x, one-way knees, straight toward unreachable targets, no NaN."""

from __future__ import annotations

import numpy as np
import pytest

from gait_systems.kernels.ik import chain_angles, solve_two_bone_ik
from gait_systems.kernels.legs import solve_leg_ik

TOL = 1e-9


def _frames(rng: np.random.Generator) -> list[np.ndarray]:
    """Identity, translated, rotated and mirrored parent transforms (3x3 linear + offset)."""
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    rot = q if np.linalg.det(q) > 0 else -q
    return [np.eye(3), rot, np.diag([1.0, 1.0, -1.0]) @ rot]


@pytest.mark.parametrize("case", range(3))
def test_reachable_targets_are_reached_with_bone_lengths_kept(case) -> None:
    rng = np.random.default_rng(10 + case)
    frame = _frames(rng)[case]
    offset = rng.normal(size=3)
    n = 200
    l1, l2 = rng.uniform(0.2, 0.5, n), rng.uniform(0.2, 0.5, n)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    dist = rng.uniform(np.abs(l1 - l2) + 0.01, l1 + l2 - 0.01)
    root = rng.normal(size=(n, 3)) @ frame.T + offset
    target = root + (direction * dist[:, None]) @ frame.T
    pole = rng.normal(size=(n, 3)) @ frame.T
    mid, end, hinge = solve_two_bone_ik(root, target, l1, l2, pole)
    assert np.allclose(end, target, atol=TOL)
    assert np.allclose(np.linalg.norm(mid - root, axis=1), l1, atol=1e-9)
    assert np.allclose(np.linalg.norm(end - mid, axis=1), l2, atol=1e-9)
    # The knee bends toward the pole: it lies on the pole's side of the root-target axis.
    axis = (target - root) / dist[:, None]
    perp = pole - np.sum(pole * axis, 1, keepdims=True) * axis
    knee_off = (mid - root) - np.sum((mid - root) * axis, 1, keepdims=True) * axis
    assert np.all(np.sum(knee_off * perp, 1) >= -1e-12)
    assert np.allclose(np.linalg.norm(hinge, axis=1), 1.0)


def test_unreachable_targets_give_a_straight_limb_toward_them() -> None:
    root = np.zeros((3, 3))
    target = np.array([[0.0, -3.0, 0.0], [2.0, -2.0, 0.5], [0.0, 0.0, 5.0]])
    l = np.full(3, 0.45)
    mid, end, _ = solve_two_bone_ik(root, target, l, l, np.tile([1.0, 0.0, 0.0], (3, 1)))
    assert np.allclose(np.linalg.norm(end, axis=1), 0.9)
    assert np.allclose(chain_angles(root, mid, end), 0.0, atol=1e-6)
    unit = target / np.linalg.norm(target, axis=1, keepdims=True)
    assert np.allclose(end / 0.9, unit)


@pytest.mark.parametrize(("target", "pole"), [
    ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)),      # target at the root
    ((0.6, 0.0, 0.0), (1.0, 0.0, 0.0)),      # pole parallel to the axis
    ((0.0, -0.5, 0.0), (0.0, 0.0, 0.0)),     # zero pole
])
def test_degenerate_cases_stay_finite(target, pole) -> None:
    mid, end, hinge = solve_two_bone_ik(np.zeros((1, 3)), np.array([target]), np.array([0.4]),
                                        np.array([0.3]), np.array([pole]))
    assert np.all(np.isfinite(mid)) and np.all(np.isfinite(end)) and np.all(np.isfinite(hinge))
    assert np.isclose(np.linalg.norm(mid), 0.4)


def test_leg_reference_vector_turns_with_the_foot_yaw() -> None:
    hip = np.zeros((2, 3))
    target = np.array([[0.0, -0.8, 0.0]] * 2)
    yaw = np.array([0.0, 0.5])
    knee, _, _ = solve_leg_ik(hip, target, yaw, np.full(2, 0.45), np.full(2, 0.45))
    # Knees point along the walking direction turned by the toe-out angle (+yaw turns toward -Z).
    assert knee[0, 0] > 0 and abs(knee[0, 2]) < 1e-12
    assert np.isclose(np.arctan2(-knee[1, 2], knee[1, 0]), 0.5)
