"""The terrain contract: the walk calls only height(x, z), and what a game's terrain returns is checked
(shape, numbers, finite) with an error naming the terrain's method and the first bad point."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import (
    CheckedGround,
    TerrainCourse,
    TerrainError,
    checked_heights,
    flat_heightfield,
    heightfield_from_grid,
)
from engine.terrain.heightfield_generators import TerrainFeature
from tests.gait.conftest import canonical_model


class Counting:
    """Gentle waves; counts calls of each method."""

    def __init__(self) -> None:
        self.calls = {"height": 0, "normal": 0}

    def height(self, x, z):
        self.calls["height"] += 1
        return 0.05 * np.sin(np.asarray(x, dtype=float)) + 0.0 * np.asarray(z)

    def normal(self, x, z):
        self.calls["normal"] += 1
        slope = 0.05 * np.cos(np.asarray(x, dtype=float)) + 0.0 * np.asarray(z)
        n = np.stack([-slope, np.ones_like(slope), np.zeros_like(slope)], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


class HeightOnly:
    def height(self, x, z):
        return np.zeros(np.broadcast_shapes(np.shape(x), np.shape(z)))


class Flattened(HeightOnly):
    """Returns one height per call: the wrong shape."""

    def height(self, x, z):
        return np.zeros(np.size(x))


class HoleAhead(HeightOnly):
    """NaN beyond x = 1.5 m."""

    def height(self, x, z):
        return np.where(np.asarray(x) > 1.5, np.nan, super().height(x, z))


class Words(HeightOnly):
    def height(self, x, z):
        return np.full(np.shape(x), "ground", dtype=object)


@pytest.fixture
def world(request: pytest.FixtureRequest):
    name = f"terrain-contract-{request.node.name}"
    esper.switch_world(name)
    yield
    esper.switch_world("default")
    esper.delete_world(name)


def test_the_walk_calls_only_height(world) -> None:
    terrain = Counting()
    gait = gs.install_gait_systems(terrain)
    assert gait.terrain is terrain
    gs.spawn_walker(canonical_model())
    for _ in range(300):
        esper.process(1 / 60)
    assert terrain.calls["height"] > 300 and terrain.calls["normal"] == 0


def test_a_terrain_with_height_alone_walks(world) -> None:
    gs.install_gait_systems(HeightOnly())
    walker = gs.spawn_walker(canonical_model())
    for _ in range(120):
        esper.process(1 / 60)
    assert gs.probe(walker).root_ws[0] > 1.0


@pytest.mark.parametrize("terrain, message", [
    (Flattened(), r"Flattened\.height\(x, z\) returned shape \(\d+,\) for points of shape \(1, 2\)"),
    (Words(), r"Words\.height\(x, z\) returned ndarray values that are not numbers"),
])
def test_a_wrong_result_is_refused_at_spawn_naming_the_method(world, terrain, message: str) -> None:
    gs.install_gait_systems(terrain)
    with pytest.raises(TerrainError, match=message):
        gs.spawn_walker(canonical_model())


def test_a_nan_height_is_refused_where_the_walker_meets_it(world) -> None:
    gs.install_gait_systems(HoleAhead())
    gs.spawn_walker(canonical_model())
    with pytest.raises(TerrainError, match=r"HoleAhead\.height\(x, z\) returned nan at x = 1\.5\d*.*finite"):
        for _ in range(300):
            esper.process(1 / 60)


def test_a_terrain_without_height_is_refused_at_install(world) -> None:
    with pytest.raises(TypeError, match=r"height\(x, z\)"):
        gs.install_gait_systems(object())


def test_nan_points_are_the_callers_and_pass_through() -> None:
    heights = checked_heights(HeightOnly(), np.array([0.0, np.nan]), np.zeros(2))
    assert heights.shape == (2,)
    assert CheckedGround(HeightOnly()).height(np.zeros((3, 4)), 0.0).shape == (3, 4)  # broadcast


class BadNormals(Counting):
    def __init__(self, normal) -> None:
        super().__init__()
        self.bad = normal

    def normal(self, x, z):
        return self.bad(np.asarray(x, dtype=float))


@pytest.mark.parametrize("normal, message", [
    (lambda x: np.zeros(x.shape), r"returned shape \(4,\) for points of shape \(4,\)"),
    (lambda x: np.full((*x.shape, 3), np.nan), "not finite"),
    (lambda x: np.tile([0.0, 2.0, 0.0], (*x.shape, 1)), "not of unit length"),
    (lambda x: np.tile([0.0, -1.0, 0.0], (*x.shape, 1)), r"pointing down"),
])
def test_a_course_checks_the_normals_of_its_base(normal, message: str) -> None:
    base = BadNormals(normal)
    bump = heightfield_from_grid(np.full((3, 3), 0.1), 0.5, origin=(10.0, 10.0))
    course = TerrainCourse(base, [TerrainFeature(bump)])
    with pytest.raises(TerrainError, match=rf"BadNormals\.normal\(x, z\).*{message}"):
        course.height_and_gradient(np.linspace(0.0, 1.0, 4), np.zeros(4))
    good = TerrainCourse(Counting(), [TerrainFeature(flat_heightfield((1.0, 1.0), 0.5, origin=(10.0, 10.0)))])
    h, gx, _ = good.height_and_gradient(np.linspace(0.0, 1.0, 4), np.zeros(4))
    assert np.allclose(gx, 0.05 * np.cos(np.linspace(0.0, 1.0, 4)), atol=1e-9)
