"""2-D height fields: interpolation, normals, clamping, validation, generators and the course combinator."""

import math

import numpy as np
import pytest

from engine.terrain.base import Terrain
from engine.terrain.heightfield import heightfield_from_grid
from engine.terrain.heightfield_generators import (
    MAX_RAMP_ANGLE,
    TerrainCourse,
    TerrainFeature,
    diamond_square,
    flat_heightfield,
    hills_heightfield,
    ramp_heightfield,
    stairs_heightfield,
    terrain_height_and_gradient,
)

RNG = np.random.default_rng(2026)
MODES = ("cubic", "linear")
EPS = 1e-6  # finite-difference step, metres
FD_TOL = 1e-6  # agreement of analytic and finite-difference slopes
ORIGIN = (-1.5, 2.25)
CELL = 0.4


def random_field(mode: str, shape: tuple[int, int] = (6, 9)):
    return heightfield_from_grid(RNG.normal(size=shape), CELL, ORIGIN, interpolation=mode)


def interior_points(field, n: int = 200) -> tuple[np.ndarray, np.ndarray]:
    x_min, z_min, x_max, z_max = field.extent
    return RNG.uniform(x_min, x_max, n), RNG.uniform(z_min, z_max, n)


def finite_difference_slopes(terrain, x, z):
    gx = (terrain.height(x + EPS, z) - terrain.height(x - EPS, z)) / (2 * EPS)
    gz = (terrain.height(x, z + EPS) - terrain.height(x, z - EPS)) / (2 * EPS)
    return gx, gz


@pytest.mark.parametrize("mode", MODES)
def test_interpolation_hits_node_values(mode):
    field = random_field(mode)
    xs, zs = field.node_coordinates()
    x, z = np.meshgrid(xs, zs)
    np.testing.assert_allclose(field.height(x, z), field.heights, atol=1e-12)


@pytest.mark.parametrize("mode", MODES)
def test_height_is_continuous_across_cell_edges(mode):
    field = random_field(mode)
    xs, zs = field.node_coordinates()
    z = RNG.uniform(zs[0], zs[-1], xs.size - 2)
    left, right = field.height(xs[1:-1] - 1e-9, z), field.height(xs[1:-1] + 1e-9, z)
    np.testing.assert_allclose(left, right, atol=1e-7)
    x = RNG.uniform(xs[0], xs[-1], zs.size - 2)
    np.testing.assert_allclose(field.height(x, zs[1:-1] - 1e-9), field.height(x, zs[1:-1] + 1e-9), atol=1e-7)


def slope_jump_across_column_edges(field) -> float:
    """Largest change of dh/dx across the interior column lines of the grid."""
    xs, zs = field.node_coordinates()
    z = RNG.uniform(zs[0], zs[-1], xs.size - 2)
    _, before, _ = field.height_and_gradient(xs[1:-1] - 1e-9, z)
    _, after, _ = field.height_and_gradient(xs[1:-1] + 1e-9, z)
    return float(np.max(np.abs(after - before)))


def test_cubic_is_c1_and_linear_is_not():
    assert slope_jump_across_column_edges(random_field("cubic")) < 1e-6
    # The same check sees the kinks of the bilinear surface: it can fail.
    assert slope_jump_across_column_edges(random_field("linear")) > 1e-2


@pytest.mark.parametrize("mode", MODES)
def test_normals_are_unit_and_match_finite_differences(mode):
    field = random_field(mode)
    x, z = interior_points(field)
    n = field.normal(x, z)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-12)
    assert np.all(n[:, 1] > 0)
    gx, gz = finite_difference_slopes(field, x, z)
    np.testing.assert_allclose(-n[:, 0] / n[:, 1], gx, atol=FD_TOL)
    np.testing.assert_allclose(-n[:, 2] / n[:, 1], gz, atol=FD_TOL)


@pytest.mark.parametrize("mode", MODES)
def test_batched_queries_equal_one_by_one_queries(mode):
    field = random_field(mode)
    x, z = interior_points(field, 12)
    x, z = x.reshape(3, 4), z.reshape(3, 4)
    heights, normals = field.height(x, z), field.normal(x, z)
    assert heights.shape == (3, 4) and normals.shape == (3, 4, 3)
    for idx in np.ndindex(3, 4):
        assert heights[idx] == field.height(x[idx], z[idx])
        np.testing.assert_array_equal(normals[idx], field.normal(x[idx], z[idx]))
    grid = field.height(x[0][:, None], z[1][None, :])  # broadcasting (4, 1) with (1, 4)
    assert grid[2, 3] == field.height(x[0, 2], z[1, 3])


def test_cubic_reproduces_a_plane_exactly_up_to_the_edges():
    xs = ORIGIN[0] + CELL * np.arange(7)
    zs = ORIGIN[1] + CELL * np.arange(5)
    plane = 0.3 * xs[None, :] - 0.2 * zs[:, None] + 1.0
    field = heightfield_from_grid(plane, CELL, ORIGIN)
    x, z = interior_points(field)
    np.testing.assert_allclose(field.height(x, z), 0.3 * x - 0.2 * z + 1.0, atol=1e-12)
    expected = np.array([-0.3, 1.0, 0.2]) / math.sqrt(0.3**2 + 1 + 0.2**2)
    np.testing.assert_allclose(field.normal(x, z), np.broadcast_to(expected, (x.size, 3)), atol=1e-12)


@pytest.mark.parametrize("mode", MODES)
def test_outside_the_grid_clamps_to_the_edge(mode):
    field = random_field(mode)
    x_min, z_min, x_max, z_max = field.extent
    z = RNG.uniform(z_min, z_max, 20)
    for far, edge in ((x_min - 3.0, x_min), (x_max + 0.7, x_max), (-np.inf, x_min), (np.inf, x_max)):
        np.testing.assert_allclose(field.height(np.full(20, far), z), field.height(np.full(20, edge), z))
        _, gx, gz = field.height_and_gradient(np.full(20, far), z)
        np.testing.assert_array_equal(gx, 0.0)  # flat across the edge, still sloped along it
        np.testing.assert_allclose(gz, field.height_and_gradient(np.full(20, edge), z)[2])
    corner = field.height(x_max + 5, z_min - 5)
    assert corner == field.heights[0, -1]
    np.testing.assert_allclose(field.normal(x_max + 5, z_min - 5), [0.0, 1.0, 0.0])


def test_nan_queries_give_nan_without_raising():
    field = random_field("cubic")
    h = field.height(np.array([np.nan, 0.0]), np.array([3.0, np.nan]))
    assert np.isnan(h).all()
    assert np.isnan(field.normal(np.nan, 3.0)).all()


def test_public_entry_point_takes_heights_cell_size_and_origin():
    import engine.terrain

    heights = np.array([[0.0, 1.0, 2.0], [0.0, 1.0, 2.0]])  # rows along z, columns along x
    field = engine.terrain.heightfield_from_grid(heights, 0.5, origin=(10.0, -3.0))
    assert field.height(10.5, -3.0) == pytest.approx(1.0)
    assert field.height(11.0, -2.5) == pytest.approx(2.0)
    assert field.extent == (10.0, -3.0, 11.0, -2.5)


def test_heightfield_is_a_terrain():
    assert isinstance(random_field("cubic"), Terrain)
    assert isinstance(TerrainCourse(random_field("linear")), Terrain)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"heights": np.zeros(5)}, "heights: need a 2-D array"),
        ({"heights": np.zeros((2, 2, 2))}, "heights: need a 2-D array"),
        ({"heights": np.zeros((1, 5))}, "heights: need at least 2 x 2"),
        ({"heights": np.zeros((5, 1))}, "heights: need at least 2 x 2"),
        ({"heights": [[0.0, 1.0], [np.nan, 0.0]]}, "heights: 1 non-finite value.*row 1, column 0"),
        ({"heights": [[0.0, np.inf], [0.0, 0.0]]}, "heights: 1 non-finite"),
        ({"heights": [["a", "b"], ["c", "d"]]}, "heights: not an array of numbers"),
        ({"heights": [[0.0, 1.0], [0.0]]}, "heights: not an array of numbers"),
        ({"cell_size": 0.0}, "cell_size: need a value > 0"),
        ({"cell_size": -1.0}, "cell_size: need a value > 0"),
        ({"cell_size": float("nan")}, "cell_size: need a finite number"),
        ({"cell_size": "1"}, "cell_size: need a finite number"),
        ({"origin": (0.0,)}, "origin: need two numbers"),
        ({"origin": (0.0, float("inf"))}, "origin\\[1\\]: need a finite number"),
        ({"interpolation": "nearest"}, "interpolation: expected one of"),
    ],
)
def test_heightfield_from_grid_rejects_bad_input(kwargs, message):
    args = {"heights": np.zeros((3, 3)), "cell_size": 1.0, "origin": (0.0, 0.0), **kwargs}
    with pytest.raises(ValueError, match=message):
        heightfield_from_grid(**args)


def test_flat_is_level_with_upward_normals():
    field = flat_heightfield((5.0, 3.0), 0.5, origin=(-2.0, 1.0), height=0.25)
    assert field.extent == (-2.0, 1.0, 3.0, 4.0)
    x, z = interior_points(field, 50)
    np.testing.assert_array_equal(field.height(x, z), 0.25)
    np.testing.assert_array_equal(field.normal(x, z), np.broadcast_to([0.0, 1.0, 0.0], (50, 3)))


STAIRS = {"step_height": 0.17, "step_depth": 0.3, "steps": 6, "flights": 2, "landing_length": 1.1}


def stairs_and_profile(heading: float, cell: float = 0.02):
    """A stair course and its heights along a line through ``start`` in the rising direction."""
    start = (6.0, 6.0)
    field = stairs_heightfield((12.0, 12.0), cell, start=start, heading=heading, **STAIRS)
    s = np.arange(-1.0, 4.5, 0.002)
    x = start[0] + s * math.cos(heading)
    z = start[1] - s * math.sin(heading)
    return field, s, field.height(x, z), (x, z)


@pytest.mark.parametrize("heading", [0.0, 0.6, math.pi / 2, -2.3])
def test_stairs_have_the_stated_rise_run_and_flat_landings(heading):
    cell = 0.02
    field, s, h, _ = stairs_and_profile(heading, cell)
    blur = cell * (abs(math.cos(heading)) + abs(math.sin(heading)))  # bilinear riser width
    n = STAIRS["steps"] * STAIRS["flights"]
    levels = STAIRS["step_height"] * np.arange(n + 1)
    # Each level is crossed once, going up; riser k sits where the profile crosses level k - 1/2.
    risers = np.array([s[np.argmax(h > (k - 0.5) * STAIRS["step_height"])] for k in range(1, n + 1)])
    gaps = np.diff(risers)
    in_flight = np.ones(n - 1, dtype=bool)
    in_flight[STAIRS["steps"] - 1] = False
    np.testing.assert_allclose(gaps[in_flight], STAIRS["step_depth"], atol=blur + 0.002)
    np.testing.assert_allclose(gaps[~in_flight], STAIRS["landing_length"], atol=blur + 0.002)
    # Every tread and the landing are flat at an exact multiple of the step height.
    edges = np.concatenate([[s[0]], risers, [s[-1]]])
    for k in range(n + 1):
        flat = (s > edges[k] + blur) & (s < edges[k + 1] - blur)
        np.testing.assert_allclose(h[flat], levels[k], atol=1e-12)


def test_stair_landing_normals_point_straight_up():
    heading = 0.6
    field, s, _, (x, z) = stairs_and_profile(heading)
    first_landing = STAIRS["steps"] * STAIRS["step_depth"] - STAIRS["step_depth"]
    on_landing = (s > first_landing + 0.1) & (s < first_landing + STAIRS["landing_length"] - 0.1)
    np.testing.assert_allclose(field.normal(x[on_landing], z[on_landing]),
                               np.broadcast_to([0.0, 1.0, 0.0], (on_landing.sum(), 3)), atol=1e-12)


@pytest.mark.parametrize("heading", [0.0, 2.2])
def test_stairs_with_a_top_landing_lead_down_again(heading):
    start, depth, rise, steps, top = (6.0, 6.0), 0.3, 0.17, 5, 1.2
    field = stairs_heightfield((12.0, 12.0), 0.02, start=start, heading=heading, step_height=rise,
                               step_depth=depth, steps=steps, top_length=top, base_height=0.5)
    middle = (steps - 1) * depth + top / 2
    s = np.linspace(-0.5, 2 * middle + 0.5, 400)
    x, z = start[0] + s * math.cos(heading), start[1] - s * math.sin(heading)
    up = field.height(x, z)
    mirrored = field.height(start[0] + (2 * middle - s) * math.cos(heading),
                            start[1] - (2 * middle - s) * math.sin(heading))
    blur = 0.02 * (abs(math.cos(heading)) + abs(math.sin(heading)))
    away_from_risers = np.abs(((s + blur) % depth) - blur) > 2 * blur
    np.testing.assert_allclose(up[away_from_risers], mirrored[away_from_risers], atol=1e-12)
    top_landing = field.height(start[0] + middle * math.cos(heading), start[1] - middle * math.sin(heading))
    assert top_landing == pytest.approx(0.5 + steps * rise)
    assert up[0] == pytest.approx(0.5) and up[-1] == pytest.approx(0.5)  # back down to the base
    treads = np.unique(np.round(up[away_from_risers], 9))
    np.testing.assert_allclose(treads, 0.5 + rise * np.arange(steps + 1), atol=1e-9)


def test_stairs_with_a_width_fall_back_to_the_base_beside_them():
    field = stairs_heightfield((6.0, 6.0), 0.05, start=(1.0, 3.0), heading=0.0, step_height=0.2,
                               step_depth=0.3, steps=4, width=2.0, base_height=-0.5)
    assert field.height(3.0, 3.0) == pytest.approx(-0.5 + 4 * 0.2)
    assert field.height(3.0, 3.95) == pytest.approx(-0.5 + 4 * 0.2)
    assert field.height(3.0, 4.2) == pytest.approx(-0.5)
    assert field.height(0.5, 3.0) == pytest.approx(-0.5)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"step_height": 0.0}, "step_height: need a value > 0"),
        ({"step_depth": -0.3}, "step_depth: need a value > 0"),
        ({"step_depth": 0.1}, "step_depth: need at least 3 x cell_size"),
        ({"steps": 0}, "steps: need an integer >= 1"),
        ({"steps": 2.5}, "steps: need an integer >= 1"),
        ({"flights": True}, "flights: need an integer >= 1"),
        ({"landing_length": 0.2}, "landing_length: need at least step_depth"),
        ({"top_length": 0.2}, "top_length: need at least step_depth"),
        ({"top_length": -1.0}, "top_length: need a value > 0"),
        ({"width": 0.0}, "width: need a value > 0"),
        ({"heading": float("nan")}, "heading: need a finite number"),
        ({"start": (1.0, 2.0, 3.0)}, "start: need world"),
        ({"size": (4.0, -1.0)}, "size\\[1\\]: need a value > 0"),
        ({"cell_size": 1e-4}, "cell_size: .* more than"),
    ],
)
def test_stairs_reject_bad_input(kwargs, message):
    args = {"size": (4.0, 4.0), "cell_size": 0.05, "start": (1.0, 1.0), "heading": 0.0, "step_height": 0.17,
            "step_depth": 0.3, "steps": 3, **kwargs}
    with pytest.raises(ValueError, match=message):
        stairs_heightfield(**args)


@pytest.mark.parametrize("heading", [0.0, 0.9, -2.0])
@pytest.mark.parametrize("degrees", [5.0, 12.0, 20.0, -15.0])
def test_ramp_slope_equals_the_requested_angle(heading, degrees):
    angle = math.radians(degrees)
    start, length = (3.0, 3.0), 4.0
    field = ramp_heightfield((10.0, 10.0), 0.25, start=start, heading=heading, angle=angle, length=length,
                             base_height=0.5)
    s = np.linspace(1.0, length - 1.0, 20)  # away from the ends, which cubic smooths over 2 cells
    x, z = start[0] + s * math.cos(heading), start[1] - s * math.sin(heading)
    np.testing.assert_allclose(field.height(x, z), 0.5 + s * math.tan(angle), atol=1e-12)
    n = field.normal(x, z)
    np.testing.assert_allclose(np.arccos(n[:, 1]), abs(angle), atol=1e-9)
    uphill = -n[:, [0, 2]] * np.sign(angle)  # horizontal part of the normal points downhill
    np.testing.assert_allclose(uphill / np.linalg.norm(uphill, axis=1, keepdims=True),
                               np.broadcast_to([math.cos(heading), -math.sin(heading)], (20, 2)), atol=1e-9)
    top = field.height(start[0] + 6 * math.cos(heading), start[1] - 6 * math.sin(heading))
    assert top == pytest.approx(0.5 + length * math.tan(angle), abs=1e-9)


@pytest.mark.parametrize("degrees", [20.5, -25.0, 45.0])
def test_ramps_steeper_than_20_degrees_are_refused(degrees):
    with pytest.raises(ValueError, match="angle: ramps are limited to 20 degrees"):
        ramp_heightfield((4.0, 4.0), 0.5, start=(0.0, 0.0), heading=0.0, angle=math.radians(degrees),
                         length=2.0)
    ramp_heightfield((4.0, 4.0), 0.5, start=(0.0, 0.0), heading=0.0, angle=MAX_RAMP_ANGLE, length=2.0)


def test_ramp_rejects_bad_length():
    with pytest.raises(ValueError, match="length: need a value > 0"):
        ramp_heightfield((4.0, 4.0), 0.5, start=(0.0, 0.0), heading=0.0, angle=0.1, length=0.0)


def mean_abs_second_difference(grid: np.ndarray) -> float:
    """Roughness of a grid independent of its scale: mean |second difference| / standard deviation."""
    d2 = np.concatenate([np.diff(grid, 2, axis=0).ravel(), np.diff(grid, 2, axis=1).ravel()])
    return float(np.abs(d2).mean() / grid.std())


def test_diamond_square_is_deterministic_per_seed():
    a = hills_heightfield((20.0, 12.0), 0.5, roughness=0.5, seed=11)
    b = hills_heightfield((20.0, 12.0), 0.5, roughness=0.5, seed=11)
    c = hills_heightfield((20.0, 12.0), 0.5, roughness=0.5, seed=12)
    np.testing.assert_array_equal(a.heights, b.heights)
    assert a.heights.shape == (25, 41)
    assert np.abs(a.heights - c.heights).max() > 0.1


def test_diamond_square_is_rougher_for_small_h():
    for seed in range(3):
        rough = [mean_abs_second_difference(diamond_square(6, h, np.random.default_rng(seed), 1.0))
                 for h in (0.1, 0.5, 0.9)]
        assert rough[0] > rough[1] > rough[2]


def test_diamond_square_shrinks_the_range_by_two_to_the_minus_h_per_level():
    # With H = 1 every level's offsets are at most amplitude * 2^-level: the field stays within
    # amplitude * (1 + sum 2^-k) < 2 * amplitude, and the finest level's offsets are tiny.
    grid = diamond_square(5, 1.0, np.random.default_rng(0), 1.0)
    assert grid.shape == (33, 33)
    assert np.abs(grid).max() < 2.0
    finest = grid[1::2, 1::2] - 0.25 * (grid[:-1:2, :-1:2] + grid[:-1:2, 2::2] + grid[2::2, :-1:2]
                                        + grid[2::2, 2::2])
    assert np.abs(finest).max() <= 2.0**-5 + 1e-12
    assert np.abs(finest).max() > 2.0**-5 / 4  # and they are really there


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"roughness": -0.1}, "roughness: need H in \\[0, 1\\]"),
        ({"roughness": 1.5}, "roughness: need H in \\[0, 1\\]"),
        ({"seed": -1}, "seed: need a non-negative integer"),
        ({"seed": 1.5}, "seed: need a non-negative integer"),
        ({"amplitude": -1.0}, "amplitude: need a value >= 0"),
        ({"cell_size": 0.0}, "cell_size: need a value > 0"),
    ],
)
def test_hills_reject_bad_input(kwargs, message):
    args = {"size": (4.0, 4.0), "cell_size": 0.5, "roughness": 0.5, "seed": 1, **kwargs}
    with pytest.raises(ValueError, match=message):
        hills_heightfield(**args)


class ProtocolOnlyTerrain:
    """A game-supplied terrain: only the two protocol methods (a tilted plane)."""

    def height(self, x, z):
        return 0.1 * np.asarray(x) + 0.05 * np.asarray(z)

    def normal(self, x, z):
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        n = np.stack([np.full(x.shape, -0.1), np.ones(x.shape), np.full(x.shape, -0.05)], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


def test_gradient_of_a_protocol_only_terrain_comes_from_its_normal():
    h, gx, gz = terrain_height_and_gradient(ProtocolOnlyTerrain(), np.array([1.0, 2.0]), np.array([0.0, 4.0]))
    np.testing.assert_allclose(h, [0.1, 0.4])
    np.testing.assert_allclose(gx, 0.1)
    np.testing.assert_allclose(gz, 0.05)


class WallTerrain(ProtocolOnlyTerrain):
    """A game terrain whose normal is horizontal (a vertical wall face) everywhere."""

    def normal(self, x, z):
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        return np.stack([np.ones(x.shape), np.zeros(x.shape), np.zeros(x.shape)], axis=-1)


def test_a_pasted_wall_gives_finite_slopes_and_normals():
    wall = TerrainFeature(WallTerrain(), (1.0, 1.0, 2.0, 2.0))
    course = TerrainCourse(flat_heightfield((4.0, 4.0), 0.5), [wall])
    _, gx, _ = course.height_and_gradient(np.array([1.5]), np.array([1.5]))
    n = course.normal(np.array([1.5, 3.0]), np.array([1.5, 3.0]))
    assert np.isfinite(gx).all() and np.isfinite(n).all()
    np.testing.assert_allclose(n, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], atol=1e-8)  # the wall's own normal


def course():
    """Hills with a stair block (max), a dip (add), a ramp (replace) and an up-and-down flight (min)."""
    hills = hills_heightfield((40.0, 40.0), 0.5, roughness=0.7, seed=5, amplitude=0.3)
    stairs = stairs_heightfield((6.0, 4.0), 0.05, start=(11.0, 11.0), heading=0.0, step_height=0.15,
                                step_depth=0.3, steps=5, origin=(10.0, 9.0), base_height=-5.0)
    dip = heightfield_from_grid(-0.2 * np.ones((3, 3)), 1.0, origin=(20.0, 20.0))
    ramp = ramp_heightfield((8.0, 4.0), 0.25, start=(26.0, 30.0), heading=0.0, angle=math.radians(10),
                            length=4.0, origin=(25.0, 28.0))
    return TerrainCourse(hills, [
        TerrainFeature(stairs, mode="max"),
        TerrainFeature(dip, footprint=(20.0, 20.0, 22.0, 22.0), mode="add"),
        TerrainFeature(ramp, mode="replace", offset=0.1),
        TerrainFeature(ProtocolOnlyTerrain(), footprint=(30.0, 2.0, 38.0, 8.0), mode="min"),
    ]), hills, stairs, ramp


def test_course_combines_each_feature_inside_its_footprint_only():
    terrain, hills, stairs, ramp = course()
    x, z = RNG.uniform(0.0, 40.0, 4000), RNG.uniform(0.0, 40.0, 4000)
    h = terrain.height(x, z)
    in_stairs = (x >= 10) & (x <= 16) & (z >= 9) & (z <= 13)
    in_dip = (x >= 20) & (x <= 22) & (z >= 20) & (z <= 22)
    in_ramp = (x >= 25) & (x <= 33) & (z >= 28) & (z <= 32)
    in_min = (x >= 30) & (x <= 38) & (z >= 2) & (z <= 8)
    elsewhere = ~(in_stairs | in_dip | in_ramp | in_min)
    np.testing.assert_array_equal(h[elsewhere], hills.height(x[elsewhere], z[elsewhere]))
    highest = np.maximum(hills.height(x, z), stairs.height(x, z))
    np.testing.assert_array_equal(h[in_stairs], highest[in_stairs])
    np.testing.assert_allclose(h[in_dip], hills.height(x[in_dip], z[in_dip]) - 0.2)
    np.testing.assert_allclose(h[in_ramp], ramp.height(x[in_ramp], z[in_ramp]) + 0.1)
    np.testing.assert_allclose(
        h[in_min], np.minimum(hills.height(x, z), ProtocolOnlyTerrain().height(x, z))[in_min])
    assert in_stairs.sum() > 20 and in_ramp.sum() > 20 and in_min.sum() > 20


def test_course_normals_are_unit_and_match_finite_differences():
    terrain = course()[0]
    x, z = RNG.uniform(0.5, 39.5, 3000), RNG.uniform(0.5, 39.5, 3000)
    # Keep away from footprint edges and stair risers, where the surface is not differentiable.
    h0 = terrain.height(x, z)
    gx, gz = finite_difference_slopes(terrain, x, z)
    smooth = np.ones(x.shape, dtype=bool)
    for dx, dz in ((1e-3, 0.0), (-1e-3, 0.0), (0.0, 1e-3), (0.0, -1e-3)):
        smooth &= np.abs(terrain.height(x + dx, z + dz) - h0) < 0.01
    n = terrain.normal(x, z)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose((-n[:, 0] / n[:, 1])[smooth], gx[smooth], atol=1e-5)
    np.testing.assert_allclose((-n[:, 2] / n[:, 1])[smooth], gz[smooth], atol=1e-5)
    assert smooth.mean() > 0.9


@pytest.mark.parametrize(
    ("feature", "message"),
    [
        ("not a feature", "features\\[0\\]: need a TerrainFeature"),
        (TerrainFeature(terrain=object()), "features\\[0\\].terrain: need a Terrain"),
        (TerrainFeature(ProtocolOnlyTerrain()), "features\\[0\\].footprint: needed unless"),
        (TerrainFeature(ProtocolOnlyTerrain(), (0.0, 0.0, 1.0)), "features\\[0\\].footprint: need \\(x_min"),
        (TerrainFeature(ProtocolOnlyTerrain(), (2.0, 0.0, 1.0, 1.0)), "need x_min < x_max"),
        (TerrainFeature(ProtocolOnlyTerrain(), (0.0, 0.0, 1.0, np.nan)), "footprint\\[3\\]: need a finite"),
        (TerrainFeature(ProtocolOnlyTerrain(), (0.0, 0.0, 1.0, 1.0), mode="sum"), "mode: expected one of"),
        (TerrainFeature(ProtocolOnlyTerrain(), (0.0, 0.0, 1.0, 1.0), offset=np.inf), "offset: need a finite"),
    ],
)
def test_course_rejects_bad_features(feature, message):
    with pytest.raises(ValueError, match=message):
        TerrainCourse(flat_heightfield((2.0, 2.0), 0.5), [feature])


def test_course_rejects_a_bad_base():
    with pytest.raises(ValueError, match="base: need a Terrain"):
        TerrainCourse(np.zeros((3, 3)))
