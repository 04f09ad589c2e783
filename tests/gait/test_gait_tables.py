"""Gaits as data (issue 21 item 1): the tables validate what the kernels rely on, the walk is the first
table, and the clock and the pelvis read each row's own table."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import gait_systems as gs
from gait_systems.kernels import clock, gait_shape, pelvis
from gait_systems.kernels.gaits import (
    AIRBORNE,
    FLAT,
    GAIT_INDEX,
    GAITS,
    HEEL_PIVOT,
    HIGH,
    LOW,
    RUN_PLANNER,
    TABLES,
    TOE_PIVOT,
    WALK,
    WALK_PLANNER,
    GaitTableError,
    behaviour_start,
    key_spacing,
    nearest_key,
    stack,
)
from gait_systems.params import FAST_WALK_SPEED, walk_table


def _table(**changes) -> dict:
    return {f.name: getattr(WALK, f.name) for f in dataclasses.fields(WALK)} | changes


def test_the_walk_is_the_first_table_and_the_clock_reads_it() -> None:
    assert GAITS[0] is WALK
    assert np.array_equal(clock.PHASE_STARTS, TABLES.phase_starts[0])
    assert np.array_equal(clock.PHASE_ENDS, TABLES.phase_ends[0])
    assert np.array_equal(clock.LEG_OFFSETS, TABLES.leg_offsets[0])
    assert WALK.foot == (HEEL_PIVOT, FLAT, TOE_PIVOT, AIRBORNE)
    assert WALK.contact == (True, True, True, False)
    assert WALK.key_kinds == (LOW, HIGH, LOW, HIGH)  # double support low, mid-stance high


@pytest.mark.parametrize(("changes", "field"), [
    ({"phase_starts": (0.1, 0.2, 0.3, 0.6)}, "phase_starts"),
    ({"phase_starts": (0.0, 0.3, 0.2, 0.6)}, "phase_starts"),
    ({"phase_starts": (0.0, 0.2, 0.6, 1.0)}, "phase_starts"),
    ({"foot": (HEEL_PIVOT, FLAT, TOE_PIVOT)}, "foot"),
    ({"foot": (HEEL_PIVOT, FLAT, TOE_PIVOT, 7)}, "foot"),
    ({"foot": (FLAT, FLAT, FLAT, FLAT)}, "foot"),
    ({"leg_offsets": (0.0, 1.5)}, "leg_offsets"),
    ({"key_times": (0.0, 0.3, 0.5, 0.75)}, "key_times"),
    ({"key_kinds": (LOW, HIGH, LOW)}, "key_times"),
    ({"key_kinds": (LOW, 5, LOW, HIGH)}, "key_kinds"),
    ({"key_kinds": (HIGH, LOW, HIGH, LOW)}, "key_kinds"),  # the walk's planner: low keys even
    ({"planner": 5}, "planner"),
    ({"plan_window": (0.35, 0.65)}, "plan_window"),
])
def test_a_bad_table_is_refused_naming_the_gait_and_the_field(changes, field) -> None:
    with pytest.raises(GaitTableError, match=f"gait table 'walk': {field}"):
        type(WALK)(**_table(**changes))


def test_tables_of_different_shapes_are_not_stacked() -> None:
    short = type(WALK)(**_table(name="hop", phase_names=("stance", "flight"), phase_starts=(0.0, 0.4),
                                foot=(FLAT, AIRBORNE), plan_window=(0.2, 0.3)))
    with pytest.raises(GaitTableError, match="phase_starts counts differ"):
        stack((WALK, short))


def test_the_clock_reads_each_rows_own_table(monkeypatch) -> None:
    run = type(WALK)(**_table(name="run", phase_starts=(0.0, 0.1, 0.2, 0.36), leg_offsets=(0.0, 0.5),
                              plan_window=(0.22, 0.3), planner=RUN_PLANNER,
                              key_kinds=(HIGH, LOW, HIGH, LOW)))
    monkeypatch.setattr(clock, "TABLES", stack((WALK, run)))
    t = np.array([[0.3, 0.8], [0.4, 0.8]])
    gait = np.array([0, 1], dtype=np.int8)
    assert clock.phase_of(t, gait).tolist() == [[clock.HEEL_OFF, clock.SWING], [3, 3]]  # the run's in the air
    tau_new, _, _, phase, crossed = clock.advance_phase(np.array([0.35, 0.35]), np.full(2, 0.02), gait)
    assert phase.tolist() == [[clock.HEEL_OFF, clock.SWING], [3, 3]]
    assert crossed.tolist() == [[False, False], [True, False]]  # only the run's left leg took off at 0.36


def test_the_pelvis_reads_each_rows_key_times(monkeypatch) -> None:
    """A gait whose keys start 0.1 cycles later and come every 0.2 cycles puts the pelvis, between the same
    keys, where the walk's keys (from 0, every 0.25) put it at the matching time: the kernel reads each
    row's key times, not the walk's."""
    monkeypatch.setattr(pelvis, "_KEY_STARTS", np.array([0.0, 0.1, *pelvis._KEY_STARTS[2:]]))
    monkeypatch.setattr(pelvis, "_KEY_SPACINGS", np.array([0.25, 0.2, *pelvis._KEY_SPACINGS[2:]]))
    keys = np.random.default_rng(3).uniform(-1.0, 1.0, (pelvis.RING, 3))
    tau = np.linspace(0.13, 1.9, 40)
    other = pelvis.pelvis_position(tau, keys, shape=gait_shape.TABLE, gait=np.ones(tau.size, dtype=np.int64))
    walk = pelvis.pelvis_position(0.25 * (tau - 0.1) / 0.2, keys)
    np.testing.assert_allclose(other, walk, atol=1e-12)
    assert not np.allclose(pelvis.pelvis_position(tau, keys), walk)  # the walk's timing would not


def test_the_planners_read_each_gaits_keys_and_phases_from_its_table() -> None:
    """Issue 21: a gait's pelvis keys (the first time, the count a cycle) and where each foot behaviour
    begins come from its table; for the walk, four keys from 0, the double support nearest the landing."""
    for g, table in enumerate(GAITS):
        gait = np.full(len(table.key_times), g)
        assert np.all(key_spacing(gait) == 1.0 / len(table.key_times))
        np.testing.assert_array_equal(nearest_key(np.array(table.key_times) + 0.4 * key_spacing(gait), gait),
                                      np.arange(len(table.key_times)))
        assert nearest_key(np.array([table.key_times[0] + 1.0]), gait[:1])[0] == len(table.key_times)
        for behaviour in (HEEL_PIVOT, FLAT, TOE_PIVOT, AIRBORNE):
            start = table.phase_starts[table.foot.index(behaviour)]
            assert behaviour_start(np.array([g]), behaviour)[0] == start
    tau = np.linspace(-1.0, 3.0, 401)
    np.testing.assert_array_equal(nearest_key(tau, np.zeros(tau.size, dtype=int)), np.rint(4.0 * tau))


def test_each_walk_tables_shape_rows_count_its_heel_off_to_its_own_toe_off() -> None:
    """A walk's heel-off times are its own leg phase times, from its heel-off start to its toe off (issue
    16: the fast walk's toe off is earlier)."""
    for g, table in enumerate(GAITS):
        if table.planner != WALK_PLANNER:
            continue
        for rows in (gait_shape.SHAPES, gait_shape.ROUGH_SHAPES):
            assert rows[g, gait_shape.HEEL_OFF_END] == behaviour_start(np.array(g), AIRBORNE), table.name
            assert rows[g, gait_shape.HEEL_OFF_START] == behaviour_start(np.array(g), TOE_PIVOT), table.name


def test_fast_walks_take_the_fast_table_and_leave_the_ground_earlier() -> None:
    """As people's (Schwartz et al. 2008: toe off at 59 % of the cycle at free speed, 58 % fast)."""
    assert walk_table(gs.presets["normal"].speed) == walk_table(gs.GaitParams.for_speed(1.4).speed) == "walk"
    assert walk_table(gs.presets["brisk"].speed) == walk_table(FAST_WALK_SPEED) == "walk_fast"
    walk, fast = TABLES.behaviour_starts[[GAIT_INDEX["walk"], GAIT_INDEX["walk_fast"]], AIRBORNE]
    assert 0.57 <= fast < walk <= 0.60
