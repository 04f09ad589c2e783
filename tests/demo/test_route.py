"""The way the HUD's arrow shows (issue 17): round the stair hill's sheer sides to its stairs, and kept
to one way where two are about as long."""

from __future__ import annotations

import math

import numpy as np
import pytest

from game_demo import play
from game_demo import state as actions
from game_demo.route import Guide, plan_way, point_along, wall_costs


@pytest.fixture(scope="module")
def course():
    state = actions.new_state("adult", "course", walkers=1)
    state.game = play.start_game(state.walkers, state.arena, 1, state.layout)
    return state


def test_the_way_from_a_sheer_side_goes_round_over_ground_a_walker_steps(course):
    arena, (x0, _, x1, z1) = course.arena, course.layout.stairs_rect()
    here, goal = (0.5 * (x0 + x1), z1 + 1.0), course.game.run.beacon
    way = plan_way(arena, here, goal, wall_costs(arena.clear))
    nodes = [arena.node(*p) for p in way]
    assert all(arena.passable(a, b) for a, b in zip(nodes, nodes[1:], strict=False)), "no step up a wall"
    assert sum(math.dist(a, b) for a, b in zip([here, *way], way, strict=False)) > 2.0 * math.dist(here, goal)


def test_a_walker_pacing_where_two_ways_are_as_long_keeps_to_one(course):
    arena, (x0, _, x1, z1) = course.arena, course.layout.stairs_rect()
    goal = course.game.run.beacon
    costs = wall_costs(arena.clear)
    sides = []
    for x in np.linspace(x0, x1, 41):  # find where the way round the west end turns to the east end
        here = (float(x), z1 + 1.0)
        sides.append(point_along(here, plan_way(arena, here, goal, costs), 1.0)[0] > x)
    assert any(sides) and not all(sides), "the north side has points from which either end is nearer"
    tie = x0 + (x1 - x0) * sides.index(True) / 40
    guide, headed = Guide(), []
    for k in range(12):  # paces 0.3 m either side of it, the way planned again each time
        here = (tie + (0.3 if k % 2 else -0.3), z1 + 1.0)
        guide.update(arena, here, goal, 1.5)
        headed.append(point_along(here, guide.way, 1.0)[0] > here[0])
    assert len(set(headed)) == 1, f"the arrow flipped between the two ways: {headed}"


def test_points_a_walker_cut_past_are_dropped_not_walked_back_to(course):
    guide = Guide(way=[(0.25 * k, 0.0) for k in range(20)])
    guide._goal, guide._age = guide.way[-1], 0.0  # followed now, not due to be planned again
    guide.update(course.arena, (1.5, 0.9), guide.way[-1], 0.01)  # 0.9 m beside the way, 1.5 m along it
    assert guide.way[0] == (1.5, 0.0), "the way goes on from its point nearest the walker"
