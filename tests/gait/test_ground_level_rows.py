"""A step reads its shape row by how even its ground is (issue 16): the level walk's fit on level, even
ground, the walk's rough row (today's heel-off and swing before the fit) on rough ground, stairs and
ramps, blended between (kernels/gait_shape.blend_rows, kernels/reach.ground_level)."""

from __future__ import annotations

import math
from dataclasses import replace

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile, midpoint_displacement_profile, profile_from_samples
from gait_systems.kernels import gait_shape
from gait_systems.kernels.reach import ground_level


def test_blended_rows_are_the_rough_row_at_0_and_the_gaits_at_1() -> None:
    gait = np.array([0, 0, 0, 1])
    rows = gait_shape.blend_rows(gait, np.array([0.0, 1.0, 0.5, 0.3]))
    assert np.allclose(rows[0], gait_shape.ROUGH_SHAPES[0])
    assert np.allclose(rows[1], gait_shape.SHAPES[0])
    assert np.allclose(rows[2], 0.5 * (gait_shape.ROUGH_SHAPES[0] + gait_shape.SHAPES[0]))
    assert np.allclose(rows[3], 0.7 * gait_shape.ROUGH_SHAPES[1] + 0.3 * gait_shape.SHAPES[1])  # the run too


@pytest.mark.parametrize("gait", range(len(gait_shape.SHAPES)))
def test_the_rough_row_differs_from_the_level_one_only_in_the_blended_fields(gait: int) -> None:
    differ = {name for name, a, b in zip(gait_shape.NAMES, gait_shape.SHAPES[gait],
                                         gait_shape.ROUGH_SHAPES[gait], strict=True) if a != b}
    assert differ <= set(gait_shape.BLENDED), differ - set(gait_shape.BLENDED)


def test_ground_level_is_1_on_even_ground_and_0_on_rough_or_steep() -> None:
    level = ground_level(np.array([0.0, 0.0, 1.0, 0.0, 0.2]), np.array([0.0, 0.12, 0.0, -0.01, 0.0]))
    assert level[0] == 1.0 and level[1] == 0.0 and level[2] == 0.0
    assert 0.0 < level[3] < 1.0 and 0.0 < level[4] < 1.0


def _levels(terrain, adult_character, seconds: float = 8.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    esper.switch_world("ground-level")
    try:
        gs.install_gait_systems(terrain)
        e = gs.spawn_walker(adult_character, gs.presets["normal"])
        slot = gs.gait_world().slot_of(e)
        ho, sw, feet = [], [], []
        for _ in range(int(seconds * 60)):
            esper.process(1 / 60)
            a = gs.gait_world().pool.a
            ho.append(a["ho_level"][slot].copy())
            sw.append(a["swing_level"][slot].copy())
            feet.append(gs.probe(e).heel_ws.copy())
        return np.array(ho[120:]), np.array(sw[120:]), np.array(feet)
    finally:
        esper.switch_world("default")
        esper.delete_world("ground-level")


def test_flat_ground_walks_the_level_rows_and_rough_ground_the_rough_ones(adult_character) -> None:
    ho, sw, _ = _levels(flat_profile(), adult_character)
    assert np.all(ho == 1.0) and np.all(sw == 1.0)
    ho, sw, _ = _levels(midpoint_displacement_profile(0.1, seed=1, length=40.0), adult_character)
    assert ho.min() == 0.0 and sw.min() == 0.0
    assert np.mean(sw < 0.5) > 0.5, np.mean(sw < 0.5)  # most steps of H = 0.1 ground are rough


def test_a_changed_level_row_moves_the_level_walk_and_a_ramp_walks_the_rough_row(adult_character) -> None:
    """The level row's heel-off and swing fields reach level ground: changed, they move a walker's feet
    on the flat; up a 10-degree ramp (every step rises 12 cm) every step reads the rough row."""
    changed = replace(gait_shape.WALK, floor_power=2.5, forward_2=0.89, swing_glide=0.5)
    feet = {}
    for name, shape in (("today", gait_shape.WALK), ("changed", changed)):
        gait_shape.use_shape(shape)
        try:
            feet[name] = _levels(flat_profile(), adult_character)[2]
        finally:
            gait_shape.use_shape(gait_shape.WALK)
    assert np.abs(feet["today"] - feet["changed"]).max() > 0.01
    x = np.array([-10.0, 60.0])
    ramp = profile_from_samples(x, x * math.tan(math.radians(10.0)))
    ho, sw, _ = _levels(ramp, adult_character)
    assert np.all(ho == 0.0) and np.all(sw == 0.0)
