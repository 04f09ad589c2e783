"""1-D terrain profiles: heights, slopes, normals, builders and their validation."""

from __future__ import annotations

import numpy as np
import pytest

from engine.terrain import (
    Terrain,
    flat_profile,
    foot_terrain_angle,
    midpoint_displacement_profile,
    profile_from_samples,
    stair_flights_profile,
    stairs_profile,
)


def test_piecewise_linear_heights_slopes_and_normals() -> None:
    prof = profile_from_samples([0.0, 1.0, 3.0], [0.0, 1.0, 0.0])
    assert isinstance(prof, Terrain)
    x = np.array([-1.0, 0.5, 2.0, 5.0])
    assert np.allclose(prof.height(x, np.zeros(4)), [0.0, 0.5, 0.5, 0.0])
    assert np.allclose(prof.slope(x), [0.0, 1.0, -0.5, 0.0])
    n = prof.normal(x, np.full(4, 7.0))
    assert n.shape == (4, 3)
    assert np.allclose(np.linalg.norm(n, axis=-1), 1.0)
    assert np.allclose(n[1], np.array([-1.0, 1.0, 0.0]) / np.sqrt(2))
    # Constant along z; batched over any shape.
    grid = prof.height(np.full((2, 3), 0.5), np.arange(6.0).reshape(2, 3))
    assert grid.shape == (2, 3) and np.allclose(grid, 0.5)


@pytest.mark.parametrize(("x", "h", "match"), [
    ([0.0, 1.0], [0.0], "2 samples but|1 samples"),
    ([0.0], [0.0], "at least 2"),
    ([0.0, 0.0], [0.0, 1.0], r"strictly increasing.*x\[1\]"),
    ([0.0, np.nan], [0.0, 1.0], r"x\[1\]"),
    ([0.0, 1.0], [0.0, np.inf], r"heights\[1\]"),
    ([[0.0, 1.0]], [[0.0, 1.0]], "1-D"),
])
def test_bad_samples_are_refused_by_name(x, h, match) -> None:
    with pytest.raises(ValueError, match=match):
        profile_from_samples(x, h)


def test_flat_and_stairs() -> None:
    assert np.allclose(flat_profile(0.3).height(np.linspace(-50, 50, 7), np.zeros(7)), 0.3)
    st = stairs_profile(0.15, 0.3, start=1.0, count=4)
    assert np.isclose(st.height(np.array([0.5]), None)[0], 0.0)
    assert np.isclose(st.height(np.array([1.2]), None)[0], 0.15)
    assert np.isclose(st.height(np.array([1.9]), None)[0], 0.45)
    assert np.isclose(st.height(np.array([10.0]), None)[0], 0.6)
    assert st.slope(np.array([1.2]))[0] == 0.0
    with pytest.raises(ValueError, match="step_depth"):
        stairs_profile(0.15, 0.005)
    with pytest.raises(ValueError, match="count"):
        stairs_profile(0.15, 0.3, count=0)


def test_stair_flights_go_up_a_landing_and_down_again() -> None:
    st = stair_flights_profile(0.17, 0.28, flight=3, landing=1.0, length=10.0, start=1.0)
    x = np.array([0.5, 1.1, 1.4, 1.7, 1.9, 2.7, 2.95, 3.2, 3.5, 4.0])
    assert np.allclose(st.height(x, None), [0.0, 0.17, 0.34, 0.51, 0.51, 0.51, 0.34, 0.17, 0.0, 0.0])
    for bad, match in (({"landing": 0.0}, "landing"), ({"riser_run": 0.3}, "riser_run"),
                       ({"step_height": np.nan}, "step_height"), ({"flight": 0}, "flight")):
        with pytest.raises(ValueError, match=match):
            stair_flights_profile(**{"step_height": 0.17, "step_depth": 0.28, **bad})


def test_midpoint_displacement_is_seeded_and_roughness_shrinks_detail() -> None:
    a = midpoint_displacement_profile(0.3, seed=1)
    b = midpoint_displacement_profile(0.3, seed=1)
    c = midpoint_displacement_profile(0.3, seed=2)
    assert np.array_equal(a.heights, b.heights)
    assert not np.array_equal(a.heights, c.heights)
    assert a.heights[0] == 0.0
    assert np.max(np.diff(a.x)) <= 0.5 + 1e-12

    def detail(h: float) -> float:
        return float(np.mean([np.std(np.diff(midpoint_displacement_profile(h, seed=s).heights))
                              for s in range(8)]))

    assert detail(0.1) > 1.5 * detail(0.9)
    with pytest.raises(ValueError, match="roughness_h"):
        midpoint_displacement_profile(1.5, seed=0)
    with pytest.raises(ValueError, match="amplitude"):
        midpoint_displacement_profile(0.5, seed=0, amplitude=-1.0)


def test_foot_terrain_angle_on_a_slope() -> None:
    ramp = profile_from_samples([-10.0, 10.0], [-1.0, 1.0])  # slope 0.1
    heel = np.array([[0.0, 0.0, 0.0]])
    toe = np.array([[0.2, 0.02, 0.0]])  # parallel to the ramp
    assert np.allclose(foot_terrain_angle(ramp, heel, toe), 0.0, atol=1e-12)
    flat_toe = np.array([[0.2, 0.0, 0.0]])
    assert foot_terrain_angle(ramp, heel, flat_toe)[0] < 0  # cuts into the uphill
