"""The demo off-screen: frames with the panel open, walkers on screen, clean CLI errors, panel actions."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import esper
import numpy as np
import pytest

import gait_systems
from engine.render.picking import ray_terrain
from gait_systems.components import GaitParamsComponent
from game_demo import state as actions
from game_demo.options import parse_options
from tests.shared_models import SHARED_MODELS, needs_shared_models

REPO = Path(__file__).resolve().parents[2]
PIXEL_DIFFERENCE = 30  # summed RGB difference that counts as "something is drawn here"


def walker_params(entity: int) -> gait_systems.GaitParams:
    """The parameters the gait systems hold for ``entity``."""
    return esper.component_for_entity(entity, GaitParamsComponent).params


def run_demo_cli(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYGLET_HEADLESS="true", PYOPENGL_PLATFORM="egl")
    return subprocess.run([sys.executable, "-m", "game_demo", *args], cwd=REPO, env=env, capture_output=True,
                          text=True, timeout=60)


@pytest.mark.parametrize("args, fragment", [
    (["--model", "/no/such/dir/walker.dae", "--frames", "1"], "walker.dae"),
    (["--model", "robot_from_mars", "--frames", "1"], "robot_from_mars"),
    (["--display", "wireframe"], "wireframe"),
    (["--frames", "0"], "--frames"),
    (["--screenshot", "out.png"], "--frames"),
    (["--frames", "1", "--screenshot", "/no/such/dir/shot.png"], "folder does not exist"),
])
def test_bad_input_exits_non_zero_with_one_line(args, fragment):
    result = run_demo_cli(*args)
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert fragment in lines[0]
    assert "Traceback" not in result.stderr


@pytest.fixture
def world():
    state = actions.new_state("adult", "flat", walkers=3)
    assert state.selected is None, "nothing is selected until the user selects"
    actions.select_walker(state, state.walkers[0])
    return state


def test_param_groups_hold_every_parameter_once():
    grouped = [name for names in actions.PARAM_GROUPS.values() for name in names]
    assert sorted(grouped) == sorted(f.name for f in dataclasses.fields(gait_systems.GaitParams))


def test_slider_changes_the_selected_walker_only(world):
    first, second = world.walkers[0], world.walkers[1]
    actions.select_walker(world, second)
    before_first = world.params[first]
    applied = actions.apply_slider(world, "step_width", 0.2)
    assert applied == pytest.approx(0.2)
    assert walker_params(second).step_width == pytest.approx(0.2)
    assert walker_params(first) == before_first


def test_slider_clamps_to_the_range_and_edits_all_at_once(world):
    world.edit_all = True
    low, high = gait_systems.param_ranges()["knee_lift"]
    assert actions.apply_slider(world, "knee_lift", high + 5.0) == pytest.approx(high)
    assert all(walker_params(e).knee_lift == pytest.approx(high) for e in world.walkers)


def test_slider_refuses_a_value_that_is_not_a_number(world):
    before = walker_params(world.selected)
    with pytest.raises(actions.DemoError, match="knee_lift.*finite"):
        actions.apply_slider(world, "knee_lift", float("nan"))
    assert walker_params(world.selected) == before


def test_speed_slider_rederives_the_speed_dependent_fields(world):
    slow = actions.apply_slider(world, "speed", 0.8)
    params = walker_params(world.selected)
    assert params.speed == pytest.approx(slow)
    assert params.step_length < gait_systems.GaitParams().step_length


@needs_shared_models
def test_preset_and_bad_model_switch(world):
    actions.apply_preset(world, "elderly")
    assert walker_params(world.selected) == actions.presets()["elderly"]
    assert not actions.switch_model(world, "/no/such/model.glb")
    assert "model.glb" in world.message and len(world.walkers) == 3
    unwalkable = str(SHARED_MODELS / "dae_riggedsimple_blender" / "riggedSimple.dae")  # two bones
    old_model = world.model
    assert not actions.switch_model(world, unwalkable)
    assert "riggedSimple.dae" in world.message
    assert world.model is old_model and len(world.walkers) == 3, "the crowd keeps its model"


def test_model_and_terrain_switch_keep_the_crowd(world):
    edited = world.walkers[0]
    actions.select_walker(world, edited)
    actions.apply_slider(world, "arm_spread", 20.0)
    assert actions.switch_model(world, "child")
    assert len(world.walkers) == 3 and world.message == ""
    assert {b.model.path for b in gait_systems.walker_poses()} == {world.model.path}
    assert "child" in world.model.path
    assert walker_params(world.walkers[0]).arm_spread == pytest.approx(20.0), "parameters travel along"
    for kind in ("stairs", "hills"):
        actions.switch_terrain(world, kind, seed=2, roughness=0.6)
        assert world.terrain_kind == kind and len(world.walkers) == 3
        assert gait_systems.gait_world().terrain is world.terrain
    hips = gait_systems.probe(world.walkers[0]).root_ws
    assert 0.5 < hips[1] - world.terrain.height(np.array(hips[0]), np.array(hips[2])) < 1.2


def test_options_parse_the_headless_flags():
    o = parse_options(["--frames", "5", "--walkers", "7", "--terrain", "stairs", "--display", "both",
                       "--skinning", "dqs", "--camera", "top", "--size", "400x300"])
    assert (o.frames, o.walkers, o.terrain, o.display, o.skinning, o.camera, o.width, o.height) == (
        5, 7, "stairs", "both", "dqs", "top", 400, 300)


@pytest.mark.gl
def test_demo_runs_120_frames_with_the_panel_and_draws_the_walkers(gl_window, tmp_path, monkeypatch):
    from game_demo import panel
    from game_demo.app import DemoApp, stage_times

    monkeypatch.setattr(panel, "EXPAND_ALL", True)  # every section open: every widget runs

    options = parse_options(["--frames", "120", "--walkers", "10", "--camera", "front", "--size", "800x450"])
    state = actions.new_state(options.model, options.terrain, options.seed, options.roughness,
                              options.walkers)
    state.camera_mode = options.camera
    app = DemoApp(options, state)
    frames = []

    def keep_last(frame: int) -> None:
        if frame == options.frames - 1:
            from engine.render.gpu import read_pixels_rgba

            frames.append(read_pixels_rgba(*app.window.get_framebuffer_size()))
            app.save_frame(str(tmp_path / "shot.png"))

    from engine.app import run

    run(app.window, app.clock, app.draw, frames=options.frames, after_frame=keep_last)
    shot = frames[0]
    assert app.clock.steps == 120
    stages = [cls.__name__ for cls in gait_systems.GAIT_PIPELINE]
    assert list(stage_times().mean_ms) == stages, "every gait stage is timed for the panel"
    assert panel.steering_line(stage_times(), True).startswith("steering ") and \
        panel.steering_line(None, True) == "", "the stats show the steering stage (issue 18)"
    assert (tmp_path / "shot.png").stat().st_size > 1000
    width, height = app.window.get_framebuffer_size()
    # The same view without walkers (and without the panel) is the background to compare against.
    app.window.switch_to()
    app.renderer.draw([], app.camera, width, height)
    from engine.render.gpu import read_pixels_rgba

    empty = read_pixels_rgba(width, height)
    hips = np.concatenate([b.joint_ws[:, 0, :3, 3] for b in gait_systems.walker_poses()])
    chest_up = hips + [0.0, 0.15, 0.0]
    px = app.camera.project(chest_up, width, height)
    from game_demo.panel import PANEL_WIDTH

    visible = [(int(x), int(height - 1 - y)) for x, y in px
               if PANEL_WIDTH + 16 < x < width - 1 and 0 < y < height]
    assert len(visible) >= 3, f"walkers should be on screen beside the panel, got pixels {px.tolist()}"
    differ = [int(np.abs(shot[r, c, :3].astype(int) - empty[r, c, :3].astype(int)).sum()) > PIXEL_DIFFERENCE
              for c, r in visible]
    assert sum(differ) >= 0.8 * len(differ), f"walker pixels look like background at {visible}"
    assert not np.array_equal(shot[:, :PANEL_WIDTH], empty[:, :PANEL_WIDTH]), "the panel is drawn"
    app.close()


@pytest.mark.gl
def test_click_selects_the_walker_under_the_cursor_and_n_spawns_on_the_ground(gl_window):
    from pyglet.window import key, mouse

    from engine.app import run
    from game_demo.app import DemoApp

    options = parse_options(["--frames", "3", "--walkers", "3", "--camera", "front", "--size", "640x360",
                             "--no-panel"])
    state = actions.new_state(options.model, walkers=options.walkers)
    state.camera_mode = options.camera
    app = DemoApp(options, state)
    run(app.window, app.clock, app.draw, frames=options.frames)
    target = state.walkers[2]
    assert state.selected != target
    batch = gait_systems.walker_poses()[0]
    k = batch.entities.tolist().index(target)
    chest = batch.joint_ws[k, 0, :3, 3] + [0.0, 0.2, 0.0]
    x, y = app.camera.project(chest, *app.window.get_size())
    app.on_mouse_press(x, y, mouse.LEFT, 0)
    app.on_mouse_release(x, y, mouse.LEFT, 0)
    assert state.selected == target
    cursor = (320, 54)  # ground in front of the camera
    app.on_mouse_motion(*cursor, 0, 0)
    app.on_key_press(key.N, 0)
    assert len(state.walkers) == 4 and state.selected == state.walkers[-1]
    ground = ray_terrain(state.terrain, *app.camera.ray(*cursor, *app.window.get_size()))
    spawned = gait_systems.probe(state.selected).root_ws
    assert np.hypot(spawned[0] - ground[0], spawned[2] - ground[2]) < 0.3, "spawned under the cursor"
    assert spawned[1] > ground[1] + 0.5, "standing on the ground, hips above it"
    app.close()


@pytest.mark.gl
def test_record_writes_every_frame(tmp_path):
    result = run_demo_cli("--frames", "3", "--walkers", "1", "--size", "200x150", "--no-panel",
                          "--record", str(tmp_path / "frames"))
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == [
        "frame_00000.png", "frame_00001.png", "frame_00002.png"]


def test_no_usable_display_is_one_line():
    env = {k: v for k, v in os.environ.items() if k not in ("PYGLET_HEADLESS", "PYOPENGL_PLATFORM")}
    env["DISPLAY"] = ":987"  # no X server there: pyglet's shadow window cannot open
    result = subprocess.run([sys.executable, "-m", "game_demo", "--frames", "1", "--walkers", "1"], cwd=REPO,
                            env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode != 0
    assert result.stderr.strip().splitlines() == [result.stderr.strip()]
    assert "OpenGL window" in result.stderr and "Traceback" not in result.stderr


def test_walkers_at_the_course_end_start_again_with_their_parameters(world):
    from game_demo.terrains import COURSE_X

    far = actions.spawn_at(world, COURSE_X[1] - 3.0, 1.0, preset_name="brisk")
    actions.select_walker(world, far)
    actions.apply_slider(world, "step_width", 0.25)
    esper.process(1 / 60)
    actions.wrap_walkers(world)
    assert far not in world.walkers and len(world.walkers) == 4
    again = world.selected
    assert again is not None and again != far, "the selection follows the restarted walker"
    assert world.params[again].step_width == pytest.approx(0.25) and world.preset[again] == "brisk"
    assert gait_systems.probe(again).root_ws[0] < actions.START_X + 1.0


def test_a_big_crowd_gets_level_of_detail_around_the_camera_and_a_small_one_none(world, monkeypatch):
    monkeypatch.setattr(actions, "LOD_FROM_WALKERS", 6)  # a small "big crowd": quick to spawn
    actions.update_lod(world, (0.0, 0.0))
    assert gait_systems.gait_world().lod is None, "3 walkers: full detail"
    while len(world.walkers) < actions.LOD_FROM_WALKERS:
        actions.spawn_at(world, -20.0 + 0.7 * len(world.walkers), 6.0)
    actions.update_lod(world, (3.0, -1.0))
    lod = gait_systems.gait_world().lod
    assert lod is not None and lod.settings.near_distance == actions.LOD_NEAR
    assert tuple(lod.listener) == (3.0, -1.0)
    actions.update_lod(world, (5.0, 2.0))
    assert tuple(gait_systems.gait_world().lod.listener) == (5.0, 2.0), "the listener follows the camera"
    for _ in range(10):
        esper.process(1 / 60)
    assert all(np.all(np.isfinite(b.joint_ws)) for b in actions.pose_batches(world))
    actions.despawn(world, world.walkers[-1])
    actions.update_lod(world, (5.0, 2.0))
    assert gait_systems.gait_world().lod is None, "below the crowd size: full detail again"
