"""Gait curve shapes and the smooth raise of the swing heel curve."""

from __future__ import annotations

import numpy as np

from engine.maths.bezier import apply_change_from_next_segment, find_segment, y_at_x
from gait_systems.kernels import curves
from gait_systems.kernels.pelvis import blend_parameter_change, build_periodic_curves


def test_uniform_segment_matches_regula_falsi() -> None:
    ys = np.array([0.0, 0.3, 0.8, 1.0])
    pts = np.stack([np.array([0.0, 1 / 3, 2 / 3, 1.0]), ys], axis=-1)
    u = np.linspace(0, 1, 21)
    assert np.allclose(curves.uniform_segment_y(ys, u), y_at_x(pts, u), atol=1e-9)


def test_thirds_evaluation_matches_regula_falsi_on_every_gait_curve() -> None:
    rng = np.random.default_rng(4)
    amp = rng.uniform(0.01, 0.2, 5)
    shapes = [
        curves.heel_height_curve(rng.uniform(0.05, 0.2, 5)),
        curves.raise_curve_at(curves.heel_height_curve(np.full(5, 0.1)), rng.uniform(0, 1, 5), amp),
        curves.swing_rotation_curve(-amp * 5, amp),
        curves.pelvic_list_curve(amp), curves.pelvic_rotation_curve(amp), curves.pelvic_tilt_curve(amp),
        curves.periodic_cosine(amp, 0.3 * amp),
    ]
    x = rng.uniform(-0.1, 1.1, (40, 5))
    for pts in shapes:
        assert np.allclose(curves.thirds_y_at_x(pts, x), y_at_x(pts, x), atol=1e-9)


def test_raise_keeps_ends_joins_collinear_and_lifts_at_x() -> None:
    base = curves.heel_height_curve(np.array([0.1, 0.1, 0.1]))
    x = np.array([0.15, 0.45, 0.8])
    raised = curves.raise_curve_at(base, x, np.full(3, 0.04))
    assert np.allclose(raised[:, [0, 9]], base[:, [0, 9]])
    gain = y_at_x(raised, x) - y_at_x(base, x)
    assert np.all(gain > 0.02) and np.all(gain < 0.08)
    for j in (3, 6):  # handle - join - handle stay on one line
        a, b, c = raised[:, j - 1], raised[:, j], raised[:, j + 1]
        cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - b[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - b[:, 0])
        assert np.allclose(cross, 0.0, atol=1e-12)
    grid = np.linspace(0, 1, 50)[:, None]
    assert np.all(y_at_x(raised, grid) >= y_at_x(base, grid) - 1e-12)


def test_parameter_change_keeps_the_segment_in_progress() -> None:
    old = build_periodic_curves(*(np.array([0.05])[None].T[:, 0] for _ in range(5)))
    new = build_periodic_curves(*(np.array([0.12])[None].T[:, 0] for _ in range(5)))
    x_now = np.full((1, 7), 0.3)
    blended = blend_parameter_change(old, new, x_now)
    assert np.allclose(blended, apply_change_from_next_segment(old, new, find_segment(old, x_now)))
    assert np.allclose(y_at_x(blended, x_now), y_at_x(old, x_now))
    assert np.allclose(blended[..., 8:, :], new[..., 8:, :])  # x = 0.3 lies in segment 1 of each curve
