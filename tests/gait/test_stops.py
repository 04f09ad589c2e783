"""Walkers stopping short of a sheer wall at every planning offset (issues 16 and 17).

A walker's planning offset (``plan_offset``, from its entity number) sets when in its heel-off its steps
are planned, so whether a stop is decided before or after the trailing leg's heel-off began differs from
walker to walker. ``tests/gait/test_measures.py``'s wall and ledge lanes hold one walker per preset, each
at one offset: with the level walk of issue 16 a stop decided after the plan walked the level heel-off and
straightened the trailing knee 11-12 deg in a frame at two of twenty offsets (brisk and stroll). Here
every preset stops at twelve offsets spread over the cycle's planning window.
"""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from gait_systems import metrics
from gait_systems.recording import record_walk

from .test_measures import JUMP_MAX, sheer_side

COPIES = 12
"""Walkers of each preset (consecutive entities: their offsets, ``entity * 0.618 mod 1``, spread over the
window)."""
SECONDS = 12.0


@pytest.fixture(scope="module")
def stopped(adult_character):
    esper.switch_world("gait-stops")
    gait = gs.install_gait_systems(sheer_side(0.75))
    labels, offsets = [], []
    for c in range(COPIES):
        for j, name in enumerate(gs.presets):
            z = 0.35 * (c * len(gs.presets) + j)
            gs.spawn_walker(adult_character, gs.presets[name], position=(0.0, z))
            labels.append(name)
            offsets.append(float(gait.pool.view("plan_offset")[-1]))
    rec = record_walk(int(SECONDS * 60))
    yield rec, labels, np.array(offsets)
    esper.switch_world("default")
    esper.delete_world("gait-stops")


def test_offsets_cover_the_planning_window(stopped) -> None:
    _, labels, offsets = stopped
    for name in set(labels):
        own = np.sort(offsets[[i for i, n in enumerate(labels) if n == name]])
        assert own[0] < 0.15 and own[-1] > 0.85 and np.diff(own).max() < 0.2, own


def test_every_walker_stops_short_of_the_wall(stopped) -> None:
    rec, labels, _ = stopped
    toes = rec.toe_ws[..., 0]
    assert toes.max() < 8.0, f"a foot at x = {toes.max():.2f}, past the face at 8 m"
    assert toes[-1].min() > 7.0, f"a walker stopped {8.0 - toes[-1].min():.2f} m short"


def test_no_joint_turns_10_degrees_in_a_frame_at_any_offset(stopped) -> None:
    rec, labels, offsets = stopped
    worst = metrics.joint_angle_steps(rec).max(axis=(0, 2))
    bad = {(labels[i], round(float(offsets[i]), 3)): round(float(np.degrees(w)), 1)
           for i, w in enumerate(worst) if w >= JUMP_MAX}
    assert not bad, f"joints turning over 10 deg in a frame (preset, planning offset): {bad}"
