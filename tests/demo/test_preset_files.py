"""Preset files saved from the demo: atomic JSON with a format version, clear errors."""

from __future__ import annotations

import json

import pytest

import gait_systems
from game_demo import state as actions
from game_demo.preset_files import FORMAT_VERSION, PresetFileError, load_preset, save_preset


def test_round_trip_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "walk.json"
    save_preset(path, gait_systems.presets["weary"])
    assert load_preset(path) == gait_systems.presets["weary"]
    assert [p.name for p in tmp_path.iterdir()] == ["walk.json"]
    assert json.loads(path.read_text())["format_version"] == FORMAT_VERSION


def test_saving_over_a_file_replaces_it_whole(tmp_path):
    path = tmp_path / "walk.json"
    path.write_text("old content that is longer than nothing" * 100)
    save_preset(path, gait_systems.presets["brisk"])
    assert load_preset(path) == gait_systems.presets["brisk"]


@pytest.mark.parametrize("content, fragment", [
    ("{not json", "not JSON"),
    ('{"format_version": 7, "speed": 1.0}', "format_version 7"),
    ('{"overrides": {}}', '"speed"'),
    ('{"speed": 1.0, "overrides": {"knee_lift": 9.0}}', "knee_lift"),
    ('{"speed": 1.0, "overrides": {"wings": 2.0}}', "wings"),
    ("[1, 2]", "JSON object"),
])
def test_bad_files_are_named_with_the_problem(tmp_path, content, fragment):
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(PresetFileError, match="bad.json") as info:
        load_preset(path)
    assert fragment in str(info.value)


def test_unwritable_folder_is_reported(tmp_path):
    with pytest.raises(PresetFileError, match="cannot write"):
        save_preset(tmp_path / "no" / "such" / "dir.json", gait_systems.GaitParams())


def test_panel_actions_save_and_load(tmp_path):
    world = actions.new_state("adult", walkers=2)
    actions.apply_slider(world, "trunk_lean", 12.0)
    path = str(tmp_path / "lean.json")
    assert actions.save_preset_file(world, path)
    world.edit_all = True
    assert actions.load_preset_file(world, path)
    assert all(world.params[e].trunk_lean == pytest.approx(12.0) for e in world.walkers)
    assert not actions.load_preset_file(world, str(tmp_path / "missing.json"))
    assert "missing.json" in world.message
