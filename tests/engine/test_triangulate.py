"""Polygon triangulation: triangles keep the polygon's winding and cover it exactly once."""

from __future__ import annotations

import numpy as np
import pytest

from engine.maths.transforms import rotation_axis_angle
from engine.maths.triangulate import (
    MAX_EAR_CLIP_CORNERS,
    PolygonTooLarge,
    bridge_holes,
    ear_clip,
    newell_normal,
    triangulate_polygons,
)


def _star_polygon(rng: np.random.Generator, n: int) -> np.ndarray:
    """A random simple (star-shaped, usually concave) polygon ``(n, 2)``, counter-clockwise.

    One corner per angular sector keeps every gap below 180 degrees, so the origin sees the
    whole boundary and the polygon cannot cross itself.
    """
    angles = (np.arange(n) + rng.uniform(0, 0.8, n)) * 2 * np.pi / n
    radii = rng.uniform(0.2, 1.0, n)
    return np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=-1)


def _in_plane(points2d: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """The 2-D polygon placed on a random plane in 3-D."""
    axis = rng.normal(size=3)
    rot = rotation_axis_angle(axis, rng.uniform(0, np.pi))[:3, :3]
    return np.c_[points2d, np.zeros(len(points2d))] @ rot.T + rng.normal(size=3)


def _check_cover(points: np.ndarray, triangles: np.ndarray) -> None:
    """All triangles wind like the polygon, none is degenerate, and their areas sum to its area."""
    polygon_normal = newell_normal(points)
    tri = points[triangles]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    unit = polygon_normal / np.linalg.norm(polygon_normal)
    assert np.all(cross @ unit > 0)
    assert 0.5 * np.linalg.norm(cross, axis=1).sum() == pytest.approx(0.5 * np.linalg.norm(polygon_normal),
                                                                      rel=1e-9)


@pytest.mark.parametrize("seed", range(40))
def test_ear_clipping_covers_random_concave_polygons(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 16))
    points = _in_plane(_star_polygon(rng, n), rng)
    triangles = ear_clip(points)
    assert triangles.shape == (n - 2, 3)
    assert sorted(set(triangles.ravel())) == list(range(n))
    _check_cover(points, triangles)


def test_clockwise_polygons_give_clockwise_triangles() -> None:
    rng = np.random.default_rng(7)
    points = _star_polygon(rng, 9)[::-1]
    triangles = ear_clip(points)
    tri = points[triangles]
    cross = (tri[:, 1, 0] - tri[:, 0, 0]) * (tri[:, 2, 1] - tri[:, 0, 1]) - (
        tri[:, 1, 1] - tri[:, 0, 1]) * (tri[:, 2, 0] - tri[:, 0, 0])
    assert np.all(cross < 0)


def test_collinear_corners_of_the_cts_concave_polygon() -> None:
    # COLLADA-CTS concave_polygons.dae: a square with a notch in two opposite sides, midpoints on the others.
    points = np.array([[-10, -10, 0], [0, -10, 0], [10, -10, 0], [5, 0, 0],
                       [10, 10, 0], [0, 10, 0], [-10, 10, 0], [-5, 0, 0]], dtype=float)
    triangles = ear_clip(points)
    assert triangles.shape == (6, 3)
    _check_cover(points, triangles)


def test_slightly_non_planar_quad() -> None:
    points = np.array([[0, 0, 0], [1, 0, 0.01], [1, 1, 0], [0, 1, 0.01]], dtype=float)
    triangles = triangulate_polygons(points, np.array([4]))
    assert triangles.shape == (2, 3)
    tri = points[triangles]
    assert np.all(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2] > 0)


def test_batched_triangulation_keeps_polygon_order_and_matches_single_calls() -> None:
    rng = np.random.default_rng(3)
    polygons = [_in_plane(_star_polygon(rng, int(n)), rng) for n in rng.integers(3, 10, 30)]
    polygons.insert(5, np.array([[0.0, 0, 0], [1, 0, 0]]))  # fewer than 3 corners: no triangles
    counts = np.array([len(p) for p in polygons])
    corners = np.concatenate(polygons)
    triangles = triangulate_polygons(corners, counts)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    owner = np.searchsorted(starts, triangles[:, 0], side="right") - 1
    assert np.all(np.diff(owner) >= 0)  # polygon after polygon
    assert np.all(owner == np.searchsorted(starts, triangles, side="right")[:, 1:].T - 1)
    for k, poly in enumerate(polygons):
        mine = triangles[owner == k] - starts[k]
        assert mine.shape[0] == max(len(poly) - 2, 0)
        if len(poly) >= 3:
            _check_cover(poly, mine)


def test_convex_polygons_are_fanned_from_their_first_corner() -> None:
    angles = np.linspace(0, 2 * np.pi, 7)[:-1]
    hexagon = np.stack([np.cos(angles), np.sin(angles), np.zeros(6)], axis=-1)
    np.testing.assert_array_equal(triangulate_polygons(hexagon, np.array([6])),
                                  [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]])


def test_degenerate_polygon_does_not_fail() -> None:
    line = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    assert ear_clip(line).shape[1] == 3
    assert ear_clip(line[:2]).shape == (0, 3)


@pytest.mark.parametrize("scale", [1e-200, 1e-3, 1e3, 1e200])
def test_ear_clipping_does_not_depend_on_size_or_position(scale: float) -> None:
    rng = np.random.default_rng(11)
    points = _in_plane(_star_polygon(rng, 11), rng)
    np.testing.assert_array_equal(ear_clip(points * scale + 5 * scale), ear_clip(points))


def test_holes_are_bridged_and_left_empty() -> None:
    rng = np.random.default_rng(5)
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=float)
    holes = [np.array([[2, 2], [4, 2], [4, 4], [2, 4]], dtype=float),  # counter-clockwise: must be flipped
             np.array([[6, 7], [8, 5], [7, 8]], dtype=float)[::-1],
             np.array([[6, 2], [8, 2], [8, 3], [7, 2.5], [6, 3]], dtype=float)]  # a concave hole
    rot = rotation_axis_angle(rng.normal(size=3), 1.0)[:3, :3]
    lift = [np.c_[p, np.zeros(len(p))] @ rot.T for p in (square, *holes)]
    ring = bridge_holes(lift[0], lift[1:])
    everything = np.concatenate(lift)
    assert len(ring) == 4 + 4 + 3 + 5 + 2 * 3
    triangles = ring[ear_clip(everything[ring])]
    tri = everything[triangles]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    up = newell_normal(lift[0])
    assert np.all(cross @ up > 0)
    hole_area = sum(0.5 * np.linalg.norm(newell_normal(h)) for h in lift[1:])
    assert 0.5 * np.linalg.norm(cross, axis=1).sum() == pytest.approx(100.0 - hole_area, rel=1e-9)
    centroids = tri.mean(axis=1) @ rot  # back in the square's plane
    for hole in holes:
        lo, hi = hole.min(axis=0), hole.max(axis=0)
        inside = np.all((centroids[:, :2] > lo + 1e-9) & (centroids[:, :2] < hi - 1e-9), axis=1)
        if len(hole) == 4:
            assert not inside.any()  # nothing fills the square hole


def test_a_concave_polygon_of_thousands_of_corners_is_covered() -> None:
    rng = np.random.default_rng(3)
    n = MAX_EAR_CLIP_CORNERS - 96
    points = _in_plane(_star_polygon(rng, n), rng)
    triangles = ear_clip(points)
    assert triangles.shape == (n - 2, 3)
    _check_cover(points, triangles)


def test_a_polygon_over_the_corner_limit_is_refused_before_any_work() -> None:
    rng = np.random.default_rng(4)
    with pytest.raises(PolygonTooLarge, match=f"{MAX_EAR_CLIP_CORNERS + 1} corners"):
        ear_clip(_star_polygon(rng, MAX_EAR_CLIP_CORNERS + 1))
    square = np.array([[0, 0, 0], [100, 0, 0], [100, 100, 0], [0, 100, 0]], dtype=float)
    tiny = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0]])
    holes = [tiny + [x, y, 0] for x, y in rng.uniform(1, 99, (MAX_EAR_CLIP_CORNERS // 5, 2))]
    with pytest.raises(PolygonTooLarge, match=f"{len(holes)} holes"):
        bridge_holes(square, holes)
