"""The room a new foothold keeps from the stance foot (``gait_systems.kernels.stance_room``), hand-built."""

from __future__ import annotations

import numpy as np
import pytest

from gait_systems.kernels.stance_room import (
    ROOM_SHIFTS,
    STANCE_ROOM,
    feet_gap,
    room_from_stance,
    turned_since,
)

FOOT = 0.25
"""Heel to toe tip (m)."""


def _one(*values: float) -> list[np.ndarray]:
    return [np.array([v]) for v in values]


def test_feet_gap_of_parallel_feet_is_their_distance_across() -> None:
    gap = feet_gap(np.array([[0.1, 0.10]]), *_one(0.0, FOOT), np.array([[0.0, -0.02]]), *_one(0.0, FOOT))
    assert gap[0] == pytest.approx(0.12)


def test_feet_gap_of_crossing_feet_is_next_to_nothing() -> None:
    # a foot turned 90 degrees with its heel beside the other foot's middle, its toes across it (nine
    # points along each line, as metrics.swing_foot_gap measures)
    gap = feet_gap(np.array([[0.12, 0.1]]), *_one(np.pi / 2, FOOT), np.array([[0.0, 0.0]]), *_one(0.0, FOOT))
    assert gap[0] < 0.01


def test_feet_gap_of_feet_in_line_is_the_room_between_heel_and_tip() -> None:
    gap = feet_gap(np.array([[0.35, 0.0]]), *_one(0.0, FOOT), np.array([[0.0, 0.0]]), *_one(0.0, FOOT))
    assert gap[0] == pytest.approx(0.10)


def _room(new_z: float, new_yaw: float, *, stance_z: float = -0.05, stance_yaw: float = 0.0,
          side: float = 1.0, along: float = 1.0, width: float = 0.10, new_x: float = 0.1,
          turned: bool = True) -> float:
    z = room_from_stance(*_one(new_x, new_z, new_yaw, FOOT), np.array([[0.0, 0.0, stance_z]]),
                         *_one(stance_yaw, FOOT, side, along, width), np.array([turned]))
    return float(z[0])


def test_a_walk_straight_ahead_keeps_its_footholds() -> None:
    assert _room(0.05, 0.0) == 0.05


def test_a_foothold_turned_onto_the_stance_foot_moves_out_to_its_side() -> None:
    # the right foot (side +1, +z) planned 3 cm beside a left foot whose frame turned 25 degrees since
    z = _room(-0.02, -0.2, stance_yaw=0.25)
    assert z > -0.02
    gap = feet_gap(np.array([[0.1, z]]), *_one(-0.2, FOOT), np.array([[0.0, -0.05]]), *_one(0.25, FOOT))
    assert gap[0] >= STANCE_ROOM - 1e-9
    # the least shift that keeps the room: the one before it would not
    i = int(np.argmin(np.abs(ROOM_SHIFTS - (z + 0.02))))
    assert ROOM_SHIFTS[i] == pytest.approx(z + 0.02) and i > 0
    before = -0.02 + ROOM_SHIFTS[i - 1]
    gap_before = feet_gap(np.array([[0.1, before]]), *_one(-0.2, FOOT), np.array([[0.0, -0.05]]),
                          *_one(0.25, FOOT))
    assert gap_before[0] < STANCE_ROOM


def test_a_left_foot_moves_to_minus_z() -> None:
    assert _room(0.02, 0.0, stance_z=0.05, side=-1.0) < 0.02


def test_a_narrow_walk_keeps_its_narrow_room() -> None:
    # 5 cm between the heels' lines: kept (the room asks 0.8 of it, not STANCE_ROOM)
    assert _room(0.0, 0.0, width=0.05) == 0.0


def test_a_body_that_has_not_turned_keeps_its_footholds() -> None:
    assert _room(-0.02, -0.2, stance_yaw=0.25, turned=False) == -0.02


def test_turned_since_reads_the_body_from_the_feet_toed_out_and_turned_round() -> None:
    fpa = np.radians(7.0)
    # walking straight: the right foot toes out to -fpa, the left stance foot to +fpa
    assert not turned_since(*_one(-fpa, fpa, 1.0, fpa, 0.0, 0.0))[0]
    assert turned_since(*_one(-fpa + 0.2, fpa, 1.0, fpa, 0.0, 0.0))[0]
    # a foot turned round (a backward step) stands pi off the body it walks for
    assert not turned_since(*_one(-fpa + np.pi, fpa, 1.0, fpa, 1.0, 0.0))[0]


def test_side_steps_are_left_to_the_side_step_width() -> None:
    assert _room(-0.04, 0.0, along=0.2) == -0.04
