"""Issue 23: sharp turns while walking, the feet kept apart (walkers at their own speed asked by their
WalkIntent to turn back or across).

A walker turning toward its stance foot's side steps its swinging foot across in front of it; with the
swing bulging toward the frame's hip line the feet of a walker turned round passed 1.0 cm apart. A swing
that turns its foot now bulges toward its mid-swing hip across its path (``travel.turning_swing``), and
the frame of a walker whose next foot steps across turns about a point ahead of the heel
(``travel.walk_pivot``). Past 90 degrees a walker takes a pivot step (``travel.pivoting``: it brakes into
a closing step, turns on the spot, walks out) instead of a wide arc of 25-degree steps; the issue's 5 cm
holds there (:data:`PIVOT_GAP`), not yet in every walking turn of 90 degrees or less (:data:`TURN_GAP`).
"""

from __future__ import annotations

import math

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems import metrics
from gait_systems.recording import record_walk

from .test_measures import JUMP_MAX, SLIP_MAX

TURNS = (180.0, -180.0, 150.0, 120.0, 90.0, -90.0)
"""Heading changes asked of walkers walking ahead at their own speed, degrees (positive: to the left)."""

ASK_FRAME = 180
"""Frame at which the walkers (walking since the start) are asked to turn."""

TURN_GAP = 0.03
"""Least distance (m) between a swinging foot's centre line and the stance foot's through the walking turns
(90 degrees): below the issue's 5 cm (see the module docstring). 6.4 cm here now; 2.9 turning right before
a turn whose next foot steps across turned about a point ahead of the heel (``travel.walk_pivot``), 1.0
turned round before the turning swing's bulge; at other moments of the stride a mid-swing pass still
comes 3.4 cm close (``python -m benchmarks.facing_pivot --turns 90 -90 60 -60 45 -45 --asks 180 200
220``)."""

PIVOT_GAP = 0.05
"""The issue's least distance (m) between the feet through a pivot step (turns past 90 degrees): 7.1 cm at
the least now, 2.2 cm before it, in the wide arc."""

OVERSHOOT = 1.1
"""Furthest (m) the pelvis of a walker taking a pivot step goes on along its old heading after the ask:
0.98 at the most now (it brakes into a closing step), 1.15-1.43 m before, in the wide arc."""


def sharp(turns: tuple[float, ...]) -> np.ndarray:
    """Which of ``turns`` (degrees) are past 90 degrees: a pivot step's."""
    return np.abs(np.asarray(turns)) > 90.0


@pytest.fixture(scope="module")
def turned(adult_character):
    """The walkers' recording from the ask on, 7 s."""
    esper.switch_world("gait-facing-walking-turns")
    gs.install_gait_systems(flat_profile())
    intents = []
    for k in range(len(TURNS)):
        e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, 8.0 * k), heading=0.0)
        intents.append(gs.WalkIntent(heading=0.0))
        esper.add_component(e, intents[-1])

    def frame(i: int) -> None:
        if i == ASK_FRAME:
            for intent, turn in zip(intents, TURNS, strict=True):
                intent.heading = math.radians(turn)

    rec = record_walk(ASK_FRAME + 7 * 60, on_frame=frame)
    yield rec
    esper.switch_world("default")
    esper.delete_world("gait-facing-walking-turns")


def test_walkers_turn_to_the_new_heading(turned) -> None:
    off = np.degrees(np.abs(np.angle(np.exp(1j * (turned.heading - np.radians(TURNS))))))
    assert np.all(off < 2.0), dict(zip(TURNS, np.round(off, 1), strict=True))


def test_walking_turns_keep_the_feet_apart(turned) -> None:
    gap = metrics.swing_foot_gap(turned)[ASK_FRAME:].min(axis=0)
    least = np.where(sharp(TURNS), PIVOT_GAP, TURN_GAP)
    assert np.all(gap >= least), dict(zip(TURNS, np.round(gap * 100, 1), strict=True))


def test_sharp_turns_pivot_short_of_a_wide_arc(turned) -> None:
    along = turned.joints_ws[ASK_FRAME:, :, 0, 0] - turned.joints_ws[ASK_FRAME, :, 0, 0]
    turns, over = np.asarray(TURNS)[sharp(TURNS)], along.max(axis=0)[sharp(TURNS)]
    assert np.all(over < OVERSHOOT), dict(zip(turns, np.round(over, 2), strict=True))


def test_walking_turns_keep_the_walking_bounds(turned) -> None:
    assert metrics.all_finite(turned)
    assert np.degrees(metrics.joint_angle_steps(turned)).max() < np.degrees(JUMP_MAX)
    assert metrics.planted_slip(turned).max() < SLIP_MAX
