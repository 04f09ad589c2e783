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
turned round before the turning swing's bulge; at other moments of the stride a mid-swing pass still comes
3.8 cm close (3.3 before a turning swing kept ``travel.TURN_CLEAR`` from the stance foot) (``python -m
benchmarks.facing_pivot --turns 90 -90 60 -60 45 -45 --asks 180 200 220``)."""

PIVOT_GAP = 0.05
"""The issue's least distance (m) between the feet through a pivot step (turns past 90 degrees): 7.1 cm at
the least now, 2.2 cm before it, in the wide arc."""

OVERSHOOT = 1.1
"""Furthest (m) the pelvis of a walker taking a pivot step goes on along its old heading after the ask:
0.98 at the most now (it brakes into a closing step), 1.15-1.43 m before, in the wide arc."""


def sharp(turns: tuple[float, ...]) -> np.ndarray:
    """Which of ``turns`` (degrees) are past 90 degrees: a pivot step's."""
    return np.abs(np.asarray(turns)) > 90.0


def record_turns(character, preset: str, asks: tuple[int, ...], turns: tuple[float | None, ...],
                 seconds: float):
    """Walkers of ``preset`` walking ahead at their own speed, 8 m apart, each asked at its frame of ``asks``
    to turn by its ``turns`` (degrees; None: to stop, speed 0), recorded to ``seconds`` after the last ask."""
    esper.switch_world("gait-facing-walking-turns")
    gs.install_gait_systems(flat_profile())
    intents = []
    for k in range(len(asks)):
        e = gs.spawn_walker(character, gs.presets[preset], position=(0.0, 8.0 * k), heading=0.0)
        intents.append(gs.WalkIntent(heading=0.0))
        esper.add_component(e, intents[-1])

    def frame(i: int) -> None:
        for intent, ask, turn in zip(intents, asks, turns, strict=True):
            if i == ask and turn is None:
                intent.speed = 0.0
            elif i == ask:
                intent.heading = math.radians(turn)

    rec = record_walk(max(asks) + int(seconds * 60), on_frame=frame)
    esper.switch_world("default")
    esper.delete_world("gait-facing-walking-turns")
    return rec


@pytest.fixture(scope="module")
def turned(adult_character):
    """The walkers' recording from the ask on, 7 s."""
    return record_turns(adult_character, "normal", (ASK_FRAME,) * len(TURNS), TURNS, 7.0)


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


BRISK_ASKS = tuple(range(170, 206, 3))
"""Frames (over a stride of brisk's) at which its walkers, walking ahead, are asked to turn round or by 135
degrees right, alternately: the moment of the stride decides which foot closes and how far."""


def test_brisk_pivots_keep_the_joints_smooth_at_every_moment_of_the_stride(adult_character) -> None:
    """Braking brisk's 1.75 m/s into a pivot step at 5 m/s^2, its trailing heel rose for the shrunken step
    share and straightened the knee to 5 degrees, which then bent 13.1 deg in one frame at toe off
    (``travel.heel_off_step``); turned a quarter a step at brisk's quick cadence, the swinging thigh
    turned 10.2 deg a frame (``travel.standing_turn``). 9.3 at the most now."""
    turns = tuple(180.0 if k % 2 == 0 else -135.0 for k in range(len(BRISK_ASKS)))
    rec = record_turns(adult_character, "brisk", BRISK_ASKS, turns, 5.0)
    worst = np.degrees(metrics.joint_angle_steps(rec)).max(axis=(0, 2))
    assert np.all(worst < np.degrees(JUMP_MAX)), dict(zip(BRISK_ASKS, np.round(worst, 1), strict=True))
    assert metrics.planted_slip(rec).max() < SLIP_MAX
    assert np.all(metrics.swing_foot_gap(rec)[BRISK_ASKS[0]:].min(axis=0) >= PIVOT_GAP)



def test_brisk_stops_keep_the_joints_smooth_at_every_moment_of_the_stride(adult_character) -> None:
    """Asked to stop (its WalkIntent's speed 0) at :data:`BRISK_ASKS`, brisk brakes into a closing step and
    stands: its trailing heel rising for the shrunken step share, two of twelve stops turned a joint 10.6
    deg in a frame (``travel.heel_off_step`` has it rise for the feet's spread: 8.4-9.0 now, 10.2 without)."""
    rec = record_turns(adult_character, "brisk", BRISK_ASKS, (None,) * len(BRISK_ASKS), 4.0)
    worst = np.degrees(metrics.joint_angle_steps(rec)[BRISK_ASKS[0]:]).max(axis=(0, 2))
    assert np.all(worst < np.degrees(JUMP_MAX)), dict(zip(BRISK_ASKS, np.round(worst, 1), strict=True))
    assert metrics.planted_slip(rec).max() < SLIP_MAX
    moved = np.hypot(*(rec.joints_ws[-1, :, 0, ::2] - rec.joints_ws[-60, :, 0, ::2]).T)
    assert np.all(moved < 0.01), dict(zip(BRISK_ASKS, np.round(moved, 3), strict=True))  # it stands


CORNERS = (100.0, 135.0, 180.0, -135.0)
"""Corners (degrees, positive to the left) of PathFollowers' paths: 4 m ahead, then 5 m on."""

CORNER_PAST = 0.5
"""Furthest (m) past a sharp corner of its path a walker's pelvis goes along the way it came: 0.04-0.29
now (a pivot step), -0.30-0.21 in the arc, which cut the corner inside."""


def test_path_followers_pivot_at_sharp_corners(adult_character) -> None:
    """Past 90 degrees a PathFollower's walker pivots at the corner as a WalkIntent's does
    (``travel.path_corner``); in the arc the swing passed 0.5-3.4 cm from the stance foot (7.5 now)."""
    esper.switch_world("gait-facing-path-corners")
    gs.install_gait_systems(flat_profile())
    ends = []
    for k, turn in enumerate(CORNERS):
        h, z = math.radians(turn), 8.0 * k
        ends.append((4.0 + 5.0 * math.cos(h), z - 5.0 * math.sin(h)))
        e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, z), heading=0.0)
        esper.add_component(e, gs.PathFollower(waypoints=[(4.0, z), ends[-1]]))
    rec = record_walk(12 * 60)
    esper.switch_world("default")
    esper.delete_world("gait-facing-path-corners")
    gap = metrics.swing_foot_gap(rec).min(axis=0)
    assert np.all(gap >= PIVOT_GAP), dict(zip(CORNERS, np.round(gap * 100, 1), strict=True))
    past = rec.joints_ws[:, :, 0, 0].max(axis=0) - 4.0
    assert np.all(past < CORNER_PAST), dict(zip(CORNERS, np.round(past, 2), strict=True))
    off = np.hypot(*(rec.joints_ws[-1, :, 0, ::2] - np.array(ends)).T)
    assert np.all(off < 0.3), dict(zip(CORNERS, np.round(off, 2), strict=True))  # it walked out to the end
    assert np.degrees(metrics.joint_angle_steps(rec)).max() < np.degrees(JUMP_MAX)
    assert metrics.planted_slip(rec).max() < SLIP_MAX
