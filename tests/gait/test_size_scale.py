"""Distances between walkers scale with the model's size (issue 24 item 6): RobotExpressive, authored
4.5 m tall, keeps 2.5 times a person's distance from its neighbours, and the demo spawns it as far apart."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from engine.terrain import flat_heightfield
from gait_systems.kernels import avoid_query, steering
from gait_systems.recording import record_walk
from gait_systems.rig import build_gait_rig
from game_demo.state import crowd_position, model_spacing
from tests.shared_models import SHARED_MODELS, needs_shared_models

pytestmark = needs_shared_models

ROBOT = SHARED_MODELS / "glb_robot_expressive" / "RobotExpressive.glb"


@pytest.fixture(scope="module")
def robot():
    return load_model(ROBOT)


def test_the_body_scale_is_the_models_height_over_a_persons(robot) -> None:
    assert build_gait_rig(robot).body_scale == pytest.approx(4.46 / 1.75, rel=0.02)
    assert build_gait_rig(load_model(character_path("adult"))).body_scale == pytest.approx(1.0, abs=0.03)


def test_a_pair_keeps_the_mean_of_its_clearances() -> None:
    pos = np.array([[0.0, 0.0], [6.0, 1.6]])  # passing 1.6 m apart, head on
    heading, speed, steered = np.array([0.0, np.pi]), np.array([1.2, 1.2]), np.array([True, True])
    for radius, pushed in ((1.0, False), (np.array([1.0, 4.0]), True), (np.array([2.5, 2.5]), True)):
        h, _ = avoid_query.avoid_neighbours(pos, heading, speed, steered, radius)
        assert (abs(steering.wrap_angle(h[0] - heading[0])) > 1e-3) == pushed, radius


def test_big_walkers_crossing_paths_keep_their_bodies_apart(robot) -> None:
    """Sent to cross at right angles, two robots pass 1.8 m apart, hips to hips (1.2 m, arms and heads
    through each other, while they kept a person's clearance)."""
    esper.switch_world("test-size-scale")
    try:
        gs.install_gait_systems(flat_heightfield((80.0, 40.0), 1.0, origin=(-40.0, -20.0)))
        a = gs.spawn_walker(robot, position=(-9.0, 0.0), heading=0.0)
        b = gs.spawn_walker(robot, position=(0.0, -9.0), heading=-0.5 * np.pi)
        esper.add_component(a, gs.WalkIntent(speed=1.8, target=(9.0, 0.0)))
        esper.add_component(b, gs.WalkIntent(speed=1.8, target=(0.0, 9.0)))
        rec = record_walk(900)
        rows = [int(np.nonzero(rec.entities == e)[0][0]) for e in (a, b)]
        gap = np.linalg.norm(rec.joints_ws[:, rows[0], 0, ::2] - rec.joints_ws[:, rows[1], 0, ::2], axis=-1)
        assert gap.min() > 1.6, f"2.7 m wide robots came {gap.min():.2f} m apart, hips to hips"
    finally:
        esper.switch_world("default")
        esper.delete_world("test-size-scale")


def test_the_demo_spawns_big_models_further_apart(robot) -> None:
    adult = load_model(character_path("adult"))
    assert model_spacing(adult) == pytest.approx(1.0)
    spacing = model_spacing(robot)
    assert spacing == pytest.approx(4.46 / 1.75, rel=0.02)
    for count in (2, 8, 10):
        points = np.array([crowd_position(i, count, spacing) for i in range(count)])
        gaps = np.linalg.norm(points[:, None] - points[None], axis=-1)[np.triu_indices(count, 1)]
        assert gaps.min() > 3.0 and np.abs(points[:, 1]).max() <= 7.0, "apart, within the course"
