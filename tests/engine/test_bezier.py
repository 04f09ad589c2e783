"""Piecewise cubic Bézier curves and the y(x) solver (GAIT_SPEC §6)."""

import numpy as np
import pytest

from engine.maths.bezier import (
    apply_change_from_next_segment,
    bezier_cubic_derivative,
    evaluate,
    segment_count,
    y_at_x,
)

RNG = np.random.default_rng(7)


def monotone_curve(segments: int, rng: np.random.Generator) -> np.ndarray:
    """A random curve with increasing x control points (so x(t) is monotone), C1 at joins."""
    ends_x = np.linspace(0.0, 1.0, segments + 1)
    ends_y = rng.normal(size=segments + 1)
    slopes = rng.normal(size=segments + 1) * 3
    pts = []
    for k in range(segments):
        width = ends_x[k + 1] - ends_x[k]
        a, b = rng.uniform(0.05, 0.6, 2) * width  # uneven handles: x(t) is not linear
        pts.append([ends_x[k], ends_y[k]])
        pts.append([ends_x[k] + a, ends_y[k] + slopes[k] * a])
        pts.append([ends_x[k + 1] - b, ends_y[k + 1] - slopes[k + 1] * b])
    pts.append([ends_x[-1], ends_y[-1]])
    return np.array(pts)


def test_segment_count_checks_shape():
    assert segment_count(np.zeros((7, 2))) == 2
    with pytest.raises(ValueError, match="3n\\+1"):
        segment_count(np.zeros((6, 2)))


def test_curve_passes_through_segment_end_points():
    pts = monotone_curve(3, RNG)
    for k in range(4):
        np.testing.assert_allclose(evaluate(pts, float(k)), pts[3 * k], atol=1e-12)


def test_joins_are_c1_where_handles_are_collinear():
    pts = monotone_curve(3, RNG)
    for k in (1, 2):
        d_left = bezier_cubic_derivative(*pts[3 * k - 3: 3 * k + 1], 1.0)
        d_right = bezier_cubic_derivative(*pts[3 * k: 3 * k + 4], 0.0)
        cross = d_left[0] * d_right[1] - d_left[1] * d_right[0]
        assert abs(cross) < 1e-9 * np.linalg.norm(d_left) * np.linalg.norm(d_right)
        assert np.dot(d_left, d_right) > 0


@pytest.mark.parametrize("seed", range(5))
def test_y_of_x_inverts_x_of_t_within_8_iterations(seed):
    pts = monotone_curve(3, np.random.default_rng(seed))
    u = np.linspace(0, 3, 301)
    on_curve = evaluate(pts, u)
    y, iterations = y_at_x(pts, on_curve[:, 0], tol=1e-9, max_iter=8, return_iterations=True)
    assert iterations <= 8
    np.testing.assert_allclose(y, on_curve[:, 1], atol=1e-6)


def test_batched_y_of_x_equals_a_loop_of_single_calls():
    curves = np.stack([monotone_curve(2, np.random.default_rng(s)) for s in range(6)])
    x = np.random.default_rng(1).uniform(0, 1, (6, 5))
    batched = y_at_x(curves[:, None], x)
    looped = np.array([[y_at_x(curves[i], x[i, j]) for j in range(5)] for i in range(6)])
    np.testing.assert_allclose(batched, looped, atol=1e-12)


def test_x_outside_the_span_is_clamped_to_the_ends():
    pts = monotone_curve(2, RNG)
    assert y_at_x(pts, -1.0) == pytest.approx(pts[0, 1])
    assert y_at_x(pts, 2.0) == pytest.approx(pts[-1, 1])


def test_parameter_change_keeps_current_segment_and_next_tangent():
    current = monotone_curve(3, RNG)
    changed = current.copy()
    changed[:, 1] += 5.0
    blended = apply_change_from_next_segment(current, changed, segment=0)
    np.testing.assert_array_equal(blended[:5], current[:5])  # segment 0 and next P0, P1
    np.testing.assert_array_equal(blended[5:], changed[5:])
    # The curve is unchanged over the segment in progress and continuous after it.
    u = np.linspace(0, 1, 11)
    np.testing.assert_allclose(evaluate(blended, u), evaluate(current, u))
    d_left = bezier_cubic_derivative(*blended[0:4], 1.0)
    d_right = bezier_cubic_derivative(*blended[3:7], 0.0)
    assert np.dot(d_left, d_right) > 0


def test_parameter_change_is_batched_per_curve_segment():
    current = np.zeros((2, 7, 2))
    changed = np.ones((2, 7, 2))
    out = apply_change_from_next_segment(current, changed, segment=np.array([0, 1]))
    assert out[0, 5, 0] == 1 and out[0, 4, 0] == 0
    assert out[1, 6, 0] == 0  # segment 1 in progress: next segment would start at 6+2
