"""Parameters: ranges, validation, speed derivation, presets, and changes while walking."""

from __future__ import annotations

import dataclasses
import json

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems import metrics
from gait_systems.params import MIDSTANCE_HEIGHT, WALK_RATIO, load_presets
from gait_systems.recording import record_walk

MOTION_DIFF_MAX = 0.02


def test_ranges_cover_every_field_and_defaults_are_inside() -> None:
    ranges = gs.param_ranges()
    names = [f.name for f in dataclasses.fields(gs.GaitParams)]
    assert sorted(ranges) == sorted(names)
    defaults = gs.GaitParams()
    for name, (low, high) in ranges.items():
        assert low < high
        assert low <= getattr(defaults, name) <= high, name


@pytest.mark.parametrize("field", ["speed", "step_length", "knee_lift", "weight_ankle"])
def test_out_of_range_values_name_the_field_and_range(field) -> None:
    low, high = gs.param_ranges()[field]
    with pytest.raises(ValueError, match=rf"'{field}'.*\[{low}, {high}\]"):
        dataclasses.replace(gs.GaitParams(), **{field: high + 1.0}).validate()
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(gs.GaitParams(), **{field: float("nan")}).validate()


def test_speed_drives_the_other_fields() -> None:
    slow, fast = gs.GaitParams.for_speed(0.8), gs.GaitParams.for_speed(1.6)
    for p in (slow, fast):
        assert np.isclose(2 * p.step_length / p.cycle_duration, p.speed)
        cadence = 120.0 / p.cycle_duration
        assert np.isclose(p.step_length / cadence, WALK_RATIO)
    assert fast.step_length > slow.step_length and fast.cycle_duration < slow.cycle_duration
    assert fast.pelvis_vertical > slow.pelvis_vertical and fast.pelvis_lateral < slow.pelvis_lateral
    assert fast.step_width > slow.step_width
    assert fast.pelvis_midstance_offset > slow.pelvis_midstance_offset  # the hips further ahead of the heel
    # the mid-stance hip height is people's at every speed (99.7-99.9 % of standing): the heel-off leg
    # raises its heel as far as a long stride needs instead of the pelvis coming down for it
    for p in (slow, fast, gs.GaitParams.for_speed(1.3)):
        assert p.max_pelvis_height == MIDSTANCE_HEIGHT and 0.997 <= p.max_pelvis_height <= 0.999
    assert gs.GaitParams.for_speed(1.0, trunk_lean=12.0).trunk_lean == 12.0
    with pytest.raises(ValueError, match="unknown"):
        gs.GaitParams.for_speed(1.0, wings=2.0)


def test_at_least_six_presets_that_differ(tmp_path) -> None:
    presets = gs.presets
    assert {"normal", "stroll", "brisk", "elderly", "confident", "weary"} <= set(presets)
    keys = ("speed", "step_length", "trunk_lean", "shoulder_swing", "step_width")
    looks = {name: tuple(round(getattr(p, k), 3) for k in keys) for name, p in presets.items()}
    assert len(set(looks.values())) == len(looks)
    assert gs.preset_for_speed("elderly", 1.0).trunk_lean == presets["elderly"].trunk_lean
    (tmp_path / "broken.json").write_text(json.dumps({"speed": 9.0, "overrides": {}}))
    with pytest.raises(ValueError, match="broken.json"):
        load_presets(tmp_path)


@pytest.fixture
def world():
    esper.switch_world("test-params-change")
    gs.install_gait_systems(flat_profile())
    yield
    esper.switch_world("default")
    esper.delete_world("test-params-change")


def test_fast_parameters_take_the_fast_table_and_back_smoothly(world, adult_character) -> None:
    """Parameters across the fast walk's speed (``params.FAST_WALK_SPEED``) change the walker's gait table
    (kernels/gait_switch.py, as walk and run do: at a moment both tables have the feet doing the same), the
    joints under 10 deg a 60 Hz frame and the planted feet still, both ways."""
    entity = gs.spawn_walker(adult_character, gs.presets["normal"])
    gaits, recs = [], []
    for params in (gs.presets["brisk"], gs.presets["normal"]):
        record_walk(60)  # a second on
        gs.set_params(entity, params)
        recs.append(record_walk(150))  # two and a half seconds: whole stances of both feet
        gaits.append((gs.probe(entity).gait, gs.probe(entity).gait_table))
    assert gaits == [("walk", "walk_fast"), ("walk", "walk")]  # (a walk to a game either way)
    for rec in recs:
        assert np.degrees(metrics.joint_angle_steps(rec).max()) < 10.0
        assert metrics.planted_slip(rec).max() < 0.003


@pytest.mark.parametrize("new", ["brisk", "elderly", "confident"])
def test_a_change_mid_step_makes_nothing_jump(world, adult_character, new) -> None:
    """Two identical walkers; one gets new parameters mid-step. Every joint's frame-to-frame
    motion stays within 2 cm of the unchanged walker's over the next 10 frames (1/6 s; later the
    new walk is simply a different walk, e.g. brisk arms swing wider)."""
    a = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, 0.0))
    b = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, 3.0))
    for _ in range(100):
        esper.process(1 / 60)
    assert gs.probe(b).phase[0][0] != gs.probe(b).phase[1][0]
    gs.set_params(b, gs.presets[new])
    names = list(gs.probe(a).joints_ws)
    prev = [np.array([gs.probe(e).joint_ws(n) for n in names]) for e in (a, b)]
    worst = 0.0
    for _ in range(10):
        esper.process(1 / 60)
        cur = [np.array([gs.probe(e).joint_ws(n) for n in names]) for e in (a, b)]
        motion_a, motion_b = cur[0] - prev[0], cur[1] - prev[1]
        worst = max(worst, float(np.max(np.linalg.norm(motion_b - motion_a, axis=1))))
        prev = cur
    assert worst < MOTION_DIFF_MAX, f"motion differs by {worst * 100:.1f} cm"
    assert esper.component_for_entity(b, gs.components.GaitParamsComponent).params == gs.presets[new]
