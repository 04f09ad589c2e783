"""Issue 23 item 1: a walker's travel blends through every direction from its facing without a stop.

Walkers keep facing +X while their WalkIntent's heading turns steadily round a full circle (strafing in a
circle: ahead, a forward slant, sideways, a backward slant, backward and round again), either way, on the
flat, on random H = 0.3 ground and on a 10-degree ramp (the circle's up, across and down it). They keep
moving, keep facing where told, and keep the walking bounds and the issue's 5 cm between the feet in every
direction they pass through (``tests/gait/test_facing.py`` holds five directions walked straight):
least speed over a second 0.39-0.42 m/s, joints 7.3-8.1 degrees a frame, the feet 8.2 cm apart at the least
(6.1 before every swing along a travel kept ``travel.TURN_CLEAR`` from the stance foot).

Not on the stairs yet: circling there from the stairs' foot a walker turns a foot 11.2 degrees a frame at a
forward slant of about 50 degrees (the trailing foot at toe off, as walked straight at slants of 55-80
degrees: ``python -m benchmarks.facing_posture --travel``) and nearly stops for a second (0.03 m/s) on
the treads; its swings keep 8.4 cm (a closing step that the stairs' edge shift had moved 6 cm across the
other foot had been passed 0.6 cm off).
"""

from __future__ import annotations

import dataclasses
import math

import esper
import numpy as np
import pytest

import gait_systems as gs
from gait_systems import metrics
from gait_systems.recording import record_walk

from .test_facing import FEET_GAP, LANES, WalkerLanes
from .test_measures import JUMP_MAX, PENETRATION_MAX, SLIP_MAX

SPEED = 0.6
"""m/s asked (the cap at a forward slant; sideways and backward allow more)."""

PERIOD_S = 16.0
"""Seconds for the heading to turn a full circle (22.5 degrees a second)."""

SECONDS = 20.0

CIRCLE_LANES = ("flat", "H0.3", "up10")

START_X = 1.8
"""Where the walkers start along +X: the ramp lane rises from x = 2 m, so half of a circle of about 1.5 m
radius lies on the slope, up, across and down it (a walker spawned standing on the slope turns its foot
11 degrees in its first frames, walking ahead, the start pose's)."""

MOVING = 0.25
"""Least speed (m/s) of the pelvis over any second from 2 s on (0.6 asked): it never stops."""


@dataclasses.dataclass
class Circles:
    rec: object
    terrain: WalkerLanes
    labels: list[tuple[str, int]]  # (lane, turning sign) per walker
    headings: np.ndarray  # (F, W) frame headings


@pytest.fixture(scope="module")
def circles(adult_character):
    esper.switch_world("gait-facing-circles")
    terrain = WalkerLanes([LANES[n] for n in CIRCLE_LANES])
    gs.install_gait_systems(terrain)
    intents, labels, walkers = [], [], []
    for k, lane in enumerate(CIRCLE_LANES):
        for j, sign in enumerate((1, -1)):
            z = terrain.width * k + 4.0 + 5.0 * j
            e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(START_X, z), heading=0.0)
            intents.append((sign, gs.WalkIntent(speed=SPEED, heading=0.0, facing=0.0)))
            esper.add_component(e, intents[-1][1])
            labels.append((lane, sign))
            walkers.append(e)
    headings = []

    def frame(i: int) -> None:
        if i:
            headings.append([gs.probe(e).heading for e in walkers])
        for sign, intent in intents:
            intent.heading = sign * 2.0 * math.pi * i / (PERIOD_S * 60)

    rec = record_walk(int(SECONDS * 60), on_frame=frame)
    headings.append([gs.probe(e).heading for e in walkers])
    yield Circles(rec, terrain, labels, np.array(headings))
    esper.switch_world("default")
    esper.delete_world("gait-facing-circles")


def test_circling_walkers_keep_moving_and_facing(circles) -> None:
    hips = circles.rec.joints_ws[:, :, 0, ::2]
    speed = np.linalg.norm(hips[60:] - hips[:-60], axis=-1)[120:].min(axis=0)  # over each second
    assert np.all(speed > MOVING), dict(zip(circles.labels, np.round(speed, 2), strict=True))
    off = np.degrees(np.abs(circles.headings[120:])).max(axis=0)
    assert np.all(off < 1.0), dict(zip(circles.labels, np.round(off, 2), strict=True))


def test_circling_walkers_keep_the_walking_bounds(circles) -> None:
    rec = circles.rec
    assert metrics.all_finite(rec)
    assert metrics.planted_slip(rec).max() < SLIP_MAX
    height, _ = metrics.clearance(rec, circles.terrain)
    assert height.min() > -PENETRATION_MAX
    assert metrics.knee_bend_side(rec, circles.headings).min() > -1e-6
    worst = np.degrees(metrics.joint_angle_steps(rec)).max(axis=(0, 2))
    assert np.all(worst < np.degrees(JUMP_MAX)), dict(zip(circles.labels, np.round(worst, 1), strict=True))


def test_circling_walkers_keep_5_cm_between_the_feet(circles) -> None:
    gap = metrics.swing_foot_gap(circles.rec).min(axis=0)
    assert np.all(gap >= FEET_GAP), dict(zip(circles.labels, np.round(gap * 100, 1), strict=True))
