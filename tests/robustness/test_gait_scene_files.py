"""Scene files (issue 9, saved data): round trip, a clear error naming the key for every kind of bad
content, atomic writes (a refused or failed save keeps the old file, leaves no temporary file)."""

from __future__ import annotations

import json
import os

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems.scene import (
    FORMAT_VERSION,
    MAX_WALKERS,
    Scene,
    SceneFileError,
    WalkerSpec,
    capture_scene,
    load_scene,
    save_scene,
    spawn_scene,
)
from tests.gait.conftest import canonical_model

GOOD = Scene({"kind": "hills", "seed": 3, "roughness": 0.5},
             (WalkerSpec("adult", (1.0, -2.0), 0.5, gs.presets["brisk"], "brisk"),
              WalkerSpec("child", (0.0, 3.0), -1.0, gs.GaitParams(step_width=0.2), None)))


def _good_json() -> dict:
    return {"format_version": FORMAT_VERSION, "terrain": {"kind": "flat"},
            "walkers": [{"model": "adult", "position": [0.0, 1.0], "heading": 0.0, "preset": None,
                         "params": {"step_length": 0.6}}]}


def test_round_trip(tmp_path) -> None:
    path = tmp_path / "scene.json"
    save_scene(path, GOOD)
    assert load_scene(path) == GOOD
    assert json.loads(path.read_text())["format_version"] == FORMAT_VERSION
    assert os.listdir(tmp_path) == ["scene.json"]


BAD = {
    "format_version": ({"format_version": 2}, "format_version"),
    "unknown top key": ({"cameras": []}, "unknown key"),
    "terrain not object": ({"terrain": [1]}, "terrain"),
    "terrain value": ({"terrain": {"seed": [1]}}, "terrain.seed"),
    "walkers not list": ({"walkers": {}}, "walkers"),
    "walker not object": ({"walkers": [3]}, "walkers[0]"),
    "missing model": ({"walkers": [{"position": [0, 0], "params": {}}]}, "walkers[0].model"),
    "empty model": ({"walkers": [{"model": "", "position": [0, 0], "params": {}}]}, "walkers[0].model"),
    "position shape": ({"walkers": [{"model": "a", "position": [0], "params": {}}]}, "walkers[0].position"),
    "position text": ({"walkers": [{"model": "a", "position": ["0", 1], "params": {}}]},
                      "walkers[0].position[0]"),
    "position bool": ({"walkers": [{"model": "a", "position": [True, 1], "params": {}}]},
                      "walkers[0].position[0]"),
    "heading text": ({"walkers": [{"model": "a", "position": [0, 1], "heading": "n", "params": {}}]},
                     "walkers[0].heading"),
    "preset number": ({"walkers": [{"model": "a", "position": [0, 1], "preset": 3, "params": {}}]},
                      "walkers[0].preset"),
    "unknown param": ({"walkers": [{"model": "a", "position": [0, 1], "params": {"wings": 1}}]},
                      "walkers[0].params"),
    "param out of range": ({"walkers": [{"model": "a", "position": [0, 1], "params": {"step_length": 5}}]},
                           "step_length"),
    "param text": ({"walkers": [{"model": "a", "position": [0, 1], "params": {"knee_lift": "x"}}]},
                   "walkers[0].params.knee_lift"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_content_is_refused_naming_the_key(case: str, tmp_path) -> None:
    change, key = BAD[case]
    data = {**_good_json(), **change}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(SceneFileError) as err:
        load_scene(path)
    assert "bad.json" in str(err.value) and key in str(err.value), str(err.value)


NAN_FILE = '{"format_version": 1, "walkers": [{"model": "a", "position": [NaN, 0], "params": {}}]}'


@pytest.mark.parametrize("text, why", [("", "not JSON"), ('{"walkers": [', "not JSON"), (NAN_FILE, "NaN"),
                                       ("[" * 100000, "nested"), ("\udcff", "UTF-8")])
def test_broken_files_are_refused(text: str, why: str, tmp_path) -> None:
    path = tmp_path / "broken.json"
    path.write_bytes(text.encode("utf-8", "surrogateescape"))
    with pytest.raises(SceneFileError, match=why):
        load_scene(path)
    with pytest.raises(SceneFileError, match="cannot read"):
        load_scene(tmp_path / "missing.json")


def test_too_many_walkers_refused_before_building(tmp_path) -> None:
    path = tmp_path / "huge.json"
    path.write_text(json.dumps({"format_version": 1, "walkers": [0] * (MAX_WALKERS + 1)}))
    with pytest.raises(SceneFileError, match="at most"):
        load_scene(path)


def test_refused_or_failed_save_keeps_the_good_file(tmp_path, monkeypatch) -> None:
    path = tmp_path / "scene.json"
    save_scene(path, GOOD)
    good_bytes = path.read_bytes()
    bad = Scene({"kind": float("nan")}, GOOD.walkers)
    with pytest.raises(SceneFileError, match="terrain.kind"):
        save_scene(path, bad)
    import engine.assets.png as png

    def failing_replace(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(png.os, "replace", failing_replace)
    with pytest.raises(SceneFileError, match="No space"):
        save_scene(path, Scene({}, ()))
    monkeypatch.undo()
    assert path.read_bytes() == good_bytes and os.listdir(tmp_path) == ["scene.json"]
    with pytest.raises(SceneFileError, match="cannot write"):
        save_scene(tmp_path / "no" / "such" / "folder.json", GOOD)


def test_capture_and_spawn_reproduce_the_walkers(tmp_path) -> None:
    models = {"adult": canonical_model(1.75), "child": canonical_model(1.1)}
    esper.switch_world("scene-files")
    try:
        gs.install_gait_systems(flat_profile())
        spawned = spawn_scene(GOOD, models.__getitem__)
        for _ in range(30):
            esper.process(1 / 60)
        names = {id(m): n for n, m in models.items()}
        scene = capture_scene(lambda m: names[id(m)], {"kind": "flat"}, {spawned[0]: "brisk"})
        save_scene(tmp_path / "s.json", scene)
        again = load_scene(tmp_path / "s.json")
        assert [w.model for w in again.walkers] == ["adult", "child"]
        assert again.walkers[0].params == GOOD.walkers[0].params and again.walkers[0].preset == "brisk"
        for spec, entity in zip(again.walkers, spawned, strict=True):
            assert np.allclose(spec.position, gs.probe(entity).root_ws[[0, 2]])
            assert spec.heading == pytest.approx(gs.probe(entity).heading)
        assert len(spawn_scene(again, models.__getitem__)) == 2 and gs.gait_world().pool.count == 4
    finally:
        esper.switch_world("default")
        esper.delete_world("scene-files")


def test_demo_saves_and_loads_its_scene_and_a_bad_file_changes_nothing(tmp_path) -> None:
    from game_demo import state as actions
    from game_demo.scene_files import load_scene_file, save_scene_file

    before = esper.current_world
    world = actions.new_state("adult", terrain_kind="hills", seed=4, roughness=0.6, walkers=3)
    try:
        actions.apply_slider(world, "trunk_lean", 12.0)
        for _ in range(20):
            esper.process(1 / 60)
        path = tmp_path / "demo_scene.json"
        assert save_scene_file(world, str(path)), world.message
        saved = load_scene(path)
        assert saved.terrain == {"kind": "hills", "seed": 4, "roughness": 0.6}
        assert [w.model for w in saved.walkers] == ["adult"] * 3
        actions.switch_terrain(world, "flat")
        actions.despawn(world, world.walkers[0])
        bad = tmp_path / "bad.json"
        data = json.loads(path.read_text())
        data["terrain"]["kind"] = "lava"
        bad.write_text(json.dumps(data))
        walkers_before = list(world.walkers)
        assert not load_scene_file(world, str(bad))
        assert "terrain.kind" in world.message and world.walkers == walkers_before
        assert world.terrain_kind == "flat"
        assert load_scene_file(world, str(path)), world.message
        assert (world.terrain_kind, world.seed, world.roughness) == ("hills", 4, 0.6)
        assert len(world.walkers) == 3 and world.selected == world.walkers[0]
        leans = sorted(world.params[e].trunk_lean for e in world.walkers)
        assert leans == sorted(w.params.trunk_lean for w in saved.walkers) and 12.0 in leans
        for spec, entity in zip(saved.walkers, world.walkers, strict=True):
            assert np.allclose(spec.position, gs.probe(entity).root_ws[[0, 2]], atol=0.3)
    finally:
        demo_world = esper.current_world
        esper.switch_world(before)
        if demo_world != before:
            esper.delete_world(demo_world)
