"""A building's stairs (issue 16 item 4): flights of 17 x 28 and 18 x 25 cm, ten risers up, a 2 m landing,
ten down, steeper than the measured lanes' 12 x 35 cm stairs. Every walker gets up and down the first
flights a tread a step, its planted feet still and its heel, ball and toes' tips out of the ground.

Before the fix brisk and normal marked time on the 17 x 28 flights with their feet side by side (every
quarter of a long step put the toes over a riser) and every walker stopped at the foot of the 18 x 25 cm
flight (its riser above ``safety.MAX_EDGE_UP``); then the elderly's short steps hung its toes over the
first riser and it marked time there. ``python -m benchmarks.building_stairs`` gives the
figures for every preset.
"""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from benchmarks.building_stairs import LANE, Lanes, largest_step_rise
from engine.terrain import stair_flights_profile
from gait_systems import metrics
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.recording import record_walk

STAIRS = ((0.17, 0.28), (0.18, 0.25))
"""Riser x tread (m) of each lane."""

PRESETS = ("normal", "brisk", "confident", "stroll", "elderly")

SECONDS = 30.0

FLIGHT = 10
"""Risers a flight (``stair_flights_profile``'s default), starting at x = 2 m after a 2 m landing."""

SLIP_MAX = 0.003
PENETRATION_MAX = 0.005


@dataclasses.dataclass
class Walk:
    terrain: Lanes
    rec: object
    labels: list[tuple[tuple[float, float], str]]


@pytest.fixture(scope="module")
def walk(adult_character):
    esper.switch_world("building-stairs-test")
    terrain = Lanes([stair_flights_profile(rise, tread, length=40.0) for rise, tread in STAIRS])
    gs.install_gait_systems(terrain)
    labels = []
    for k, stairs in enumerate(STAIRS):
        for j, name in enumerate(PRESETS):
            gs.spawn_walker(adult_character, gs.presets[name], position=(0.0, k * LANE + 0.4 * j + 0.3))
            labels.append((stairs, name))
    rec = record_walk(int(SECONDS * 60))
    yield Walk(terrain, rec, labels)
    esper.switch_world("default")
    esper.delete_world("building-stairs-test")


def test_no_nan_or_infinity(walk) -> None:
    assert metrics.all_finite(walk.rec)


def test_every_walker_climbs_the_flight_and_descends_the_next(walk) -> None:
    hips_x = walk.rec.joints_ws[-1, :, CJ["hips"], 0]
    short = {f"{rise * 100:.0f}x{tread * 100:.0f} {name}": round(float(x), 2)
             for ((rise, tread), name), x in zip(walk.labels, hips_x, strict=True)
             if x < 2.0 + 2 * FLIGHT * tread + 2.0 + 0.3}
    assert not short, f"walkers short of the foot of the flight down (hips x, m): {short}"


def test_planted_feet_do_not_slide(walk) -> None:
    slip = metrics.planted_slip(walk.rec)
    assert slip.size > len(walk.labels) * 20
    assert slip.max() < SLIP_MAX, f"worst planted slip {slip.max() * 1000:.2f} mm"


@pytest.mark.parametrize("point", ["heel_ws", "toe_ws"])
def test_feet_never_more_than_5_mm_below_the_stairs(walk, point) -> None:
    pts = getattr(walk.rec, point)
    depth = walk.terrain.height(pts[..., 0], pts[..., 2]) - pts[..., 1]
    worst = np.unravel_index(np.argmax(depth), depth.shape)
    assert depth.max() < PENETRATION_MAX, (
        f"{point} {depth.max() * 1000:.1f} mm inside the stairs ({walk.labels[worst[1]]}, "
        f"frame {worst[0]}, x = {pts[worst][0]:.2f})")


def test_stairs_are_taken_a_tread_a_step(walk) -> None:
    """No step between two heel strikes rises or falls more than a riser (and a heel landing near a nose)."""
    steep = {f"{rise * 100:.0f}x{tread * 100:.0f} {name}": round(largest_step_rise(walk.rec, w) * 100, 1)
             for w, ((rise, tread), name) in enumerate(walk.labels)
             if largest_step_rise(walk.rec, w) > rise + 0.03}
    assert not steep, f"steps of more than a riser (cm): {steep}"
