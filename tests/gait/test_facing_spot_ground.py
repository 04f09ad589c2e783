"""Issue 23 items 3 and 4: turning on the spot to a facing on the issue's grounds, not only the flat.

Walkers walk to a spot on random H = 0.3 ground, up a 10-degree ramp, down one and on the stairs, stop
there, and are asked to face 90 degrees either way, 135 and 180 degrees away. Each turns with at most 2
steps per 90 degrees and stands, facing where told, the feet 5 cm apart and the walking bounds kept:
``tests/gait/test_facing.py`` holds the same on the flat. Figures when written: 2 steps a quarter turn and
3 for 135 and 180 degrees everywhere, the feet 8.1 cm apart at the least, joints 9.1 degrees a frame at
worst (the half turn down the ramp). The joints are checked from the ask on: walking ahead down the ramp to
its spot, the walker's stop turned a joint 9.95 degrees in a frame (the walk's own, not the turn's).
"""

from __future__ import annotations

import math

import esper
import numpy as np
import pytest

import gait_systems as gs
from gait_systems import metrics
from gait_systems.kernels import steering
from gait_systems.recording import record_walk
from gait_systems.world import gait_world

from .test_facing import FEET_GAP, LANES, SPACING, WalkerLanes, most_steps
from .test_measures import JUMP_MAX, PENETRATION_MAX, SLIP_MAX

SPOT_TURNS = (90.0, -90.0, 180.0, 135.0)
"""Turns asked of each lane's standing walkers, degrees (positive: to the left)."""

SPOTS = {"H0.3": 3.0, "up10": 4.0, "down10": 4.0, "stairs": 2.5}
"""Where along +X each lane's walkers stop (on the ramps 2 m up or down the slope), walking there from
2.5 m before it (a walker spawned standing on a slope turns its foot 11 degrees in its first frames)."""

ASK_FRAME = 360
"""Frame at which the walkers, stopped at their spots, are asked to face away."""


@pytest.fixture(scope="module")
def spot_turns(adult_character):
    """The recording, the heel strikes after the ask per walker, the frames' headings frame by frame, the
    stance holds at the end and the walkers' (lane, turn)."""
    esper.switch_world("gait-facing-spot-ground")
    terrain = WalkerLanes([LANES[n] for n in SPOTS], len(SPOT_TURNS))
    gs.install_gait_systems(terrain)
    intents, labels = [], []
    for k, (lane, x) in enumerate(SPOTS.items()):
        for j, turn in enumerate(SPOT_TURNS):
            z = SPACING * (len(SPOT_TURNS) * k + j + 0.5)
            e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(x - 2.5, z), heading=0.0)
            intents.append(gs.WalkIntent(heading=0.0, target=(x, z)))
            esper.add_component(e, intents[-1])
            labels.append((lane, turn))
    queue = gs.footstep_queue()
    pool = gait_world().pool
    rows = [int(e) for e in pool.view("entity")]
    strikes: list[list[float]] = [[] for _ in intents]
    headings = []

    def frame(i: int) -> None:
        if i == ASK_FRAME:
            queue.read()
            for intent, (_, turn) in zip(intents, labels, strict=True):
                intent.target, intent.speed, intent.facing = None, 0.0, math.radians(turn)
        if i > ASK_FRAME:
            for event in queue.read():
                if event.kind == "heel_strike":
                    strikes[rows.index(event.entity)].append(i)
        headings.append(pool.view("heading").copy())

    rec = record_walk(ASK_FRAME + 7 * 60, on_frame=frame)
    headings = np.roll(np.array(headings), -1, axis=0)  # (each frame's heading after its process)
    headings[-1] = pool.view("heading")
    yield rec, terrain, strikes, headings, pool.view("steer_hold").copy(), labels
    esper.switch_world("default")
    esper.delete_world("gait-facing-spot-ground")


def test_walkers_turn_on_the_spot_on_every_ground_in_few_steps(spot_turns) -> None:
    rec, _, strikes, headings, hold, labels = spot_turns
    for k, (lane, turn) in enumerate(labels):
        off = math.degrees(steering.wrap_angle(headings[-1][k] - math.radians(turn)))
        assert abs(off) < 1.0, (lane, turn, off)
        assert hold[k], f"{lane}, turn {turn}: not standing at the end"
        assert len(strikes[k]) <= most_steps(turn), (lane, turn, strikes[k])


def test_turning_on_the_spot_on_every_ground_keeps_the_walking_bounds(spot_turns) -> None:
    rec, terrain, _, headings, _, labels = spot_turns
    gap = metrics.swing_foot_gap(rec)[ASK_FRAME:].min(axis=0)
    assert np.all(gap >= FEET_GAP), dict(zip(labels, np.round(gap * 100, 1), strict=True))
    worst = np.degrees(metrics.joint_angle_steps(rec)[ASK_FRAME:]).max(axis=(0, 2))
    assert np.all(worst < np.degrees(JUMP_MAX)), dict(zip(labels, np.round(worst, 1), strict=True))
    height, _ = metrics.clearance(rec, terrain)
    assert height.min() > -PENETRATION_MAX
    assert metrics.knee_bend_side(rec, headings).min() > -1e-6
    assert metrics.planted_slip(rec).max() < SLIP_MAX
    assert metrics.all_finite(rec)
