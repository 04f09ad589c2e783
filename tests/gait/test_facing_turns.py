"""Issue 23: sharp turns while walking, the feet kept apart (walkers at their own speed asked by their
WalkIntent to turn back or across).

A walker turning toward its stance foot's side steps its swinging foot across in front of it; with the
swing bulging toward the frame's hip line the feet of a walker turned round passed 1.0 cm apart. A swing
that turns its foot now bulges toward its mid-swing hip across its path (``travel.turning_swing``), and
the frame of a walker whose next foot steps across turns about a point ahead of the heel
(``travel.walk_pivot``). Past 90 degrees a walker takes a pivot step (``travel.pivoting``: it brakes into
a closing step, turns on the spot, walks out) instead of a wide arc of 25-degree steps. The issue's 5 cm
(:data:`FEET_GAP`) holds through both, and round a path's corners.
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

FEET_GAP = 0.05
"""The issue's least distance (m) between a swinging foot's centre line and the stance foot's, through
pivot steps (turns past 90 degrees; 2.2 cm in the old wide arc) and walking turns (90 degrees or less:
3.8 cm at the least before a turning swing's bulge counted its tip, ``travel.clear_of_stance``)."""

OVERSHOOT = 1.1
"""Furthest (m) the pelvis of a walker taking a pivot step goes on along its old heading after the ask:
0.98 at the most now (it brakes into a closing step), 1.15-1.43 m before, in the wide arc."""


def sharp(turns: tuple[float, ...]) -> np.ndarray:
    """Which of ``turns`` (degrees) are past 90 degrees: a pivot step's."""
    return np.abs(np.asarray(turns)) > 90.0


def record_turns(character, preset: str, asks: tuple[int, ...], turns: tuple[float | None, ...],
                 seconds: float, speeds: tuple[float | None, ...] | None = None, spacing: float = 8.0):
    """Walkers of ``preset`` walking ahead at their ``speeds`` (m/s; None, the default: their own),
    ``spacing`` m apart, each asked at its frame of ``asks`` to turn by its ``turns`` (degrees; None: to
    stop, speed 0), recorded to ``seconds`` after the last ask."""
    esper.switch_world("gait-facing-walking-turns")
    gs.install_gait_systems(flat_profile())
    intents = []
    for k, speed in enumerate(speeds or (None,) * len(asks)):
        e = gs.spawn_walker(character, gs.presets[preset], position=(0.0, spacing * k), heading=0.0)
        intents.append(gs.WalkIntent(heading=0.0, speed=speed))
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
    assert np.all(gap >= FEET_GAP), dict(zip(TURNS, np.round(gap * 100, 1), strict=True))


def test_sharp_turns_pivot_short_of_a_wide_arc(turned) -> None:
    along = turned.joints_ws[ASK_FRAME:, :, 0, 0] - turned.joints_ws[ASK_FRAME, :, 0, 0]
    turns, over = np.asarray(TURNS)[sharp(TURNS)], along.max(axis=0)[sharp(TURNS)]
    assert np.all(over < OVERSHOOT), dict(zip(turns, np.round(over, 2), strict=True))


WALK_OUT = 4.0
"""Most seconds from the ask of a sharp turn until the pelvis moves at 90 % of the walker's speed or more
within 10 degrees of the new heading (the middle of the first second it does): 3.7-3.9 s now, 4.3-4.4
before a pivot step's walker walked out at ``steering.WALK_OUT_ACCEL`` rather than setting off at
``steering.ACCEL``."""


def test_sharp_turns_walk_out_briskly(turned) -> None:
    hips = turned.joints_ws[ASK_FRAME:, :, 0, ::2]
    vel = (hips[60:] - hips[:-60]) / (60 * turned.dt)  # over 1 s
    own = gs.presets["normal"].speed
    for k in np.nonzero(sharp(TURNS))[0]:
        h = math.radians(TURNS[k])
        along = vel[:, k] @ np.array([math.cos(h), -math.sin(h)])
        off = np.abs(np.angle(np.exp(1j * (np.arctan2(-vel[:, k, 1], vel[:, k, 0]) - h))))
        out = np.nonzero((along >= 0.9 * own) & (off < math.radians(10.0)))[0]
        assert out.size and (out[0] + 30) * turned.dt < WALK_OUT, (TURNS[k], out[:1])


def test_walking_turns_keep_the_walking_bounds(turned) -> None:
    assert metrics.all_finite(turned)
    assert np.degrees(metrics.joint_angle_steps(turned)).max() < np.degrees(JUMP_MAX)
    assert metrics.planted_slip(turned).max() < SLIP_MAX


ARC_TURNS = tuple((speed, turn, ask) for ask in (180, 200, 220) for speed in (1.0, 1.33)
                  for turn in (90.0, -90.0, 60.0, -60.0, 45.0, -45.0))
"""Walking turns of 90 degrees or less (walked in an arc of 25-degree steps): (speed m/s, turn degrees,
frame of the ask), three moments of the stride."""


def test_walking_turns_keep_5_cm_at_every_moment_of_the_stride(adult_character) -> None:
    """The issue's 5 cm through every walking turn of :data:`ARC_TURNS`: a turning swing, bulged 8 cm at
    the heel from the stance foot, swung its tip (turned toward the stance foot across its path) past the
    stance heel 3.8 cm off (``travel.clear_of_stance`` bulges it further by the tip's offset now)."""
    speeds, turns, asks = zip(*ARC_TURNS, strict=True)
    rec = record_turns(adult_character, "normal", asks, turns, 4.0, speeds, spacing=20.0)  # (none meet)
    gap = np.array([metrics.swing_foot_gap(rec)[a:, k].min() for k, a in enumerate(asks)])
    assert np.all(gap >= FEET_GAP), {c: round(float(g) * 100, 1) for c, g in zip(ARC_TURNS, gap, strict=True)
                                      if g < FEET_GAP}
    assert np.degrees(metrics.joint_angle_steps(rec)).max() < np.degrees(JUMP_MAX)
    assert metrics.planted_slip(rec).max() < SLIP_MAX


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
    assert np.all(metrics.swing_foot_gap(rec)[BRISK_ASKS[0]:].min(axis=0) >= FEET_GAP)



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


def record_corners(character, corners: tuple[float, ...], spacing: float) -> tuple[object, np.ndarray]:
    """PathFollowers' walkers, ``spacing`` m apart, each walking 4 m ahead and 5 m on past a corner of its
    ``corners`` (degrees, positive to the left), 12 s: the recording and each path's end ``(N, 2)``."""
    esper.switch_world("gait-facing-path-corners")
    gs.install_gait_systems(flat_profile())
    ends = []
    for k, turn in enumerate(corners):
        h, z = math.radians(turn), spacing * k
        ends.append((4.0 + 5.0 * math.cos(h), z - 5.0 * math.sin(h)))
        e = gs.spawn_walker(character, gs.presets["normal"], position=(0.0, z), heading=0.0)
        esper.add_component(e, gs.PathFollower(waypoints=[(4.0, z), ends[-1]]))
    rec = record_walk(12 * 60)
    esper.switch_world("default")
    esper.delete_world("gait-facing-path-corners")
    return rec, np.array(ends)


def test_path_followers_pivot_at_sharp_corners(adult_character) -> None:
    """Past 90 degrees a PathFollower's walker pivots at the corner as a WalkIntent's does
    (``travel.path_corner``); in the arc the swing passed 0.5-3.4 cm from the stance foot (7.5 now)."""
    rec, ends = record_corners(adult_character, CORNERS, 8.0)
    gap = metrics.swing_foot_gap(rec).min(axis=0)
    assert np.all(gap >= FEET_GAP), dict(zip(CORNERS, np.round(gap * 100, 1), strict=True))
    past = rec.joints_ws[:, :, 0, 0].max(axis=0) - 4.0
    assert np.all(past < CORNER_PAST), dict(zip(CORNERS, np.round(past, 2), strict=True))
    off = np.hypot(*(rec.joints_ws[-1, :, 0, ::2] - ends).T)
    assert np.all(off < 0.3), dict(zip(CORNERS, np.round(off, 2), strict=True))  # it walked out to the end
    assert np.degrees(metrics.joint_angle_steps(rec)).max() < np.degrees(JUMP_MAX)
    assert metrics.planted_slip(rec).max() < SLIP_MAX


ARC_CORNERS = (90.0, -90.0, 60.0, -60.0, 45.0, -45.0)
"""Corners of 90 degrees or less (degrees, positive to the left), which a path's walker passes in an arc."""


def test_path_followers_keep_5_cm_round_the_corners_they_arc(adult_character) -> None:
    """The issue's 5 cm round :data:`ARC_CORNERS`: turned about the heel at a landing, a 90-degree corner
    brought the planted foot's toes 3.2 cm from the landing foot (-60: 3.4), as a WalkIntent's turn did
    before ``travel.walk_pivot``, which a path's walker now turns about too."""
    rec, ends = record_corners(adult_character, ARC_CORNERS, 20.0)
    gap = metrics.swing_foot_gap(rec).min(axis=0)
    assert np.all(gap >= FEET_GAP), dict(zip(ARC_CORNERS, np.round(gap * 100, 1), strict=True))
    off = np.hypot(*(rec.joints_ws[-1, :, 0, ::2] - ends).T)
    assert np.all(off < 0.3), dict(zip(ARC_CORNERS, np.round(off, 2), strict=True))
    assert np.degrees(metrics.joint_angle_steps(rec)).max() < np.degrees(JUMP_MAX)
    assert metrics.planted_slip(rec).max() < SLIP_MAX
