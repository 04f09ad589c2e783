"""The playing area: reachable ground, the fence at the drawn ground's edge, spawns with room (issue 17)."""

from __future__ import annotations

import math

import esper
import numpy as np
import pytest

import gait_systems
from game_demo import game as rules
from game_demo import state as actions
from game_demo.arena import FENCE_MARGIN, SPAWN_SPACING
from game_demo.terrains import COURSE, COURSE_X, COURSE_Z, TERRAIN_KINDS


@pytest.fixture
def course():
    return actions.new_state("adult", "course", walkers=1)


def test_the_stair_hill_top_is_reached_by_its_stairs_not_up_its_sides(course):
    arena = course.arena
    top = COURSE.stairs_top()
    assert arena.standable(*top), "the beacon on the stair hill's top"
    assert arena.standable(*COURSE.ramp_top_point()), "the ramp's top"
    x0, z0, x1, z1 = COURSE.stairs_rect()
    side_foot = arena.node(top[0], z1 + 0.1)
    side_top = arena.node(top[0], z1 - 0.3)
    assert arena.reachable[side_foot] and arena.reachable[side_top]
    assert not arena.standable(top[0], z1 + 0.1), "not at the foot of a sheer side (no room to stand)"
    assert arena.reachable.mean() > 0.9, "nearly all the course is walkable"


@pytest.mark.parametrize("kind", TERRAIN_KINDS)
def test_beacons_and_waypoints_lie_on_reachable_drawn_ground(kind):
    state = actions.new_state("adult", kind, walkers=1)
    spots = rules.CourseSpots(state.arena, np.random.default_rng(3), state.layout)
    beacons = spots.beacons()
    places = [next(beacons) for _ in range(12)] + spots.wander_path((0.0, 0.0), 6)
    (x0, x1), (z0, z1) = (COURSE.x_range, COURSE.z_range) if kind == "course" else (COURSE_X, COURSE_Z)
    for x, z in places:
        assert x0 + FENCE_MARGIN <= x <= x1 - FENCE_MARGIN and z0 + FENCE_MARGIN <= z <= z1 - FENCE_MARGIN, \
            f"{kind}: {x:.1f}, {z:.1f} off the drawn ground"
        assert state.arena.standable(x, z), f"{kind}: {x:.1f}, {z:.1f} cannot be walked to"


def test_the_fence_turns_a_walk_along_the_edge_and_stops_one_straight_out(course):
    arena = course.arena
    x_edge = arena.x_range[1] - FENCE_MARGIN
    assert arena.fence(0.0, 0.0, 0.0) == (0.0, 1.0), "well inside: as wished"
    heading, share = arena.fence(x_edge - 0.2, 0.0, 0.0)
    assert heading == 0.0 and share < 0.2, "facing straight out near the edge: slowly up to it"
    assert arena.fence(x_edge, 0.0, 0.0)[1] == 0.0, "at it: stand"
    heading, share = arena.fence(x_edge - 0.2, 0.0, math.radians(-45.0))
    assert math.radians(-90.0) <= heading < math.radians(-70.0) and 0.3 < share < 0.8, "at a slant: along it"
    heading, share = arena.fence(x_edge + 0.5, 0.0, math.pi)
    assert share > 0.9 and heading == pytest.approx(math.pi), "from outside back in"


def test_the_player_cannot_walk_off_the_ground():
    state = actions.new_state("adult", "flat", walkers=1)
    from game_demo import play

    state.game = game = play.start_game(state.walkers, state.arena, 1)
    game.steering.heading = -math.pi / 2  # toward +z, the strip is 16 m across
    game.keys.forward = True
    for _ in range(int(14.0 * 60)):
        esper.process(1 / 60)
        play.game_step(game, state.walkers, 1 / 60)
        game.run.time_left = 60.0
    x, z = play.player_xz(game)
    assert z < COURSE_Z[1] - 0.5 * FENCE_MARGIN, f"walked out to z = {z:.2f}"
    assert z > COURSE_Z[1] - 2.5, f"stopped at z = {z:.2f}, short of the edge"


def test_spawn_spam_at_one_spot_gives_walkers_apart_on_walkable_ground(course):
    state = course
    for _ in range(20):
        actions.spawn_near(state, 0.0, 0.0)
    roots = actions.walker_ground_points(state)[:, ::2]
    gaps = np.hypot(*(roots[:, None] - roots[None]).transpose(2, 0, 1)) + np.eye(len(roots)) * 99
    # (spawned a spacing apart; the hips start a few centimetres off the spawn point)
    assert len(state.walkers) == 21 and gaps.min() >= SPAWN_SPACING - 0.1, "never inside each other"
    assert all(state.arena.standable(x, z) for x, z in roots)
    assert actions.spawn_near(state, 200.0, 0.0) is None and "no room" in state.message, "not over the void"
    top = COURSE.stairs_rect()
    near_wall = actions.spawn_near(state, 0.5 * (top[0] + top[2]), top[3] + 0.05)
    x, _, z = gait_systems.probe(near_wall).root_ws
    assert state.arena.standable(x, z), "moved off the wall's foot"
