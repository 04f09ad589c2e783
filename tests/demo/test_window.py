"""The game window as a newcomer meets it (issue 17): HUD laid out at every size, the player marked,
help, pause and result screens, the panel behind a key, an honest frame rate; and a randomised
player hammering every control for thousands of frames."""

from __future__ import annotations

import os

import numpy as np
import pytest

import assets
import gait_systems
from engine.app import run
from engine.render.highlight import RING_RADIUS_SHARE
from game_demo import play
from game_demo import state as actions
from game_demo.app import FPS_WINDOW_S
from game_demo.options import parse_options

pytestmark = pytest.mark.gl


def open_game(size: str, walkers: int = 2, extra: tuple[str, ...] = ()):
    from game_demo.app import DemoApp

    options = parse_options(["--frames", "1", "--walkers", str(walkers), "--play", "--size", size, *extra])
    state = actions.new_state(options.model, options.terrain, options.seed, walkers=options.walkers)
    state.game = play.start_game(state.walkers, state.arena, options.seed, state.layout)
    state.camera_mode = options.camera
    return DemoApp(options, state)


def _overlap(a, b) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


@pytest.mark.parametrize("size", ["800x500", "1024x600", "1280x720", "1920x1080"])
def test_the_hud_fits_the_window_at_every_size(gl_window, size):
    app = open_game(size)
    width, height = app.window.get_size()
    for screen in ("help", "playing", "paused", "result"):
        if screen == "playing":
            app.session.press("UP")
        if screen == "paused":
            app.session.press("SPACE")
        if screen == "result":
            app.session.press("SPACE")
            app.state.game.run.time_left = 0.0
        run(app.window, app.clock, app.draw, frames=2)
        boxes = app.hud.boxes
        for name, (x, y, w, h) in boxes.items():
            assert 0 <= x and x + w <= width and 0 <= y and y + h <= height, f"{size} {screen}: {name} cut"
        top = [boxes[n] for n in ("clock", "score", "hint") if n in boxes]
        assert not any(_overlap(a, b) for i, a in enumerate(top) for b in top[i + 1:]), f"{size} {screen}"
        assert ("overlay" in boxes) == (screen != "playing"), f"{size}: {screen} screen shown"
        if screen == "playing":
            assert {"clock", "score", "arrow"} <= set(boxes), f"{size}: clock, score and the arrow"
    app.close()


def test_the_player_is_marked_the_panel_opens_with_tab_and_pause_shades_the_scene(gl_window):
    from engine.render.gpu import read_pixels_rgba

    app = open_game("640x400", walkers=3)
    assert app.gui is not None and not app.panel_shown(), "the panel waits behind Tab while playing"
    app.session.press("UP")
    run(app.window, app.clock, app.draw, frames=3)
    playing = read_pixels_rgba(640, 400)
    x, z = play.player_xz(app.state.game)
    ground = float(app.state.terrain.height(np.array(x), np.array(z)))
    around = np.linspace(0.0, 2.0 * np.pi, 24, endpoint=False)
    radius = RING_RADIUS_SHARE * app.walker_size()
    ring = np.stack([x + radius * np.cos(around), np.full(24, ground), z + radius * np.sin(around)], axis=1)
    px = app.camera.project(ring, 640, 400).astype(int)
    near = [playing[400 - 1 - r - 2:400 - 1 - r + 3, c - 2:c + 3, :3].astype(int) for c, r in px]
    ringed = [np.any((p[..., 2] > p[..., 0] + 60) & (p[..., 1] > p[..., 0] + 40)) for p in near]
    assert sum(ringed) >= 6, f"a cyan ring round the player's feet ({sum(ringed)} of 24 points)"
    app.session.press("SPACE")
    run(app.window, app.clock, app.draw, frames=1)
    paused = read_pixels_rgba(640, 400)
    assert paused[..., :3].mean() < 0.8 * playing[..., :3].mean(), "pause shades the scene"
    app.session.press("SPACE")
    app.session.press("TAB")
    run(app.window, app.clock, app.draw, frames=1)
    assert app.panel_shown(), "Tab opens the panel"
    app.close()


def test_the_frame_rate_is_honest_from_the_first_frame(gl_window):
    import time

    app = open_game("320x200")
    run(app.window, app.clock, app.draw, frames=1)
    assert app.stats.fps is None, "one frame: no rate yet (was 1071.7 fps)"
    stamps = [time.perf_counter()]
    # frames for over a second, so the panel's window (one second, counted from each draw's start) has
    # left the first frame's one-off setup behind, as the stamps (from its end) do: over 20 frames (half a
    # second) a first frame slow to set up, run alone, pulled the panel's rate 35-40 % under the stamps'
    while stamps[-1] - stamps[0] < 1.5 * FPS_WINDOW_S and len(stamps) < 400:
        run(app.window, app.clock, app.draw, frames=1)
        stamps.append(time.perf_counter())
    gaps = list(np.diff(stamps))
    while sum(gaps) - gaps[0] > FPS_WINDOW_S:  # the last second of frames, which the panel's rate counts
        gaps.pop(0)
    rate = len(gaps) / sum(gaps)  # on a loaded machine the 20 frames' mean rate was 35 % off it
    assert app.stats.fps == pytest.approx(rate, rel=0.35), "the rate the frames came at"
    app.close()


KEYS = ("UP", "W", "DOWN", "S", "LEFT", "A", "RIGHT", "D", "LSHIFT", "RSHIFT", "R", "N", "SPACE", "PERIOD",
        "C", "_1", "_2", "_3", "H", "TAB", "K")


def test_a_random_player_drives_every_control_for_thousands_of_frames(gl_window, monkeypatch):
    """Keys, clicks, drags, scrolls, panel actions, terrain and model switches, pause, spawn spam:
    no exception, poses always finite."""
    from pyglet.window import key, mouse

    from game_demo import panel

    monkeypatch.setattr(panel, "EXPAND_ALL", True)  # with the panel open every widget runs
    app = open_game("320x200", walkers=3, extra=("--no-msaa",))  # software GL's MSAA tripled the test's time
    rng = np.random.default_rng(17)
    held: set[str] = set()
    ranges = gait_systems.param_ranges()
    names = sorted(ranges)
    kinds = ("flat", "stairs", "random", "hills", "course")
    running = 0  # frames not paused (Space, or H's help during a game, pause)
    for frame in range(int(os.environ.get("FUZZ_FRAMES", "2000"))):
        if rng.random() < 0.25:
            name = str(rng.choice(KEYS))
            app.on_key_press(getattr(key, name), 0)
            held.add(name)
        for name in [n for n in held if rng.random() < 0.15]:
            app.on_key_release(getattr(key, name), 0)
            held.discard(name)
        if rng.random() < 0.03:
            x, y = int(rng.integers(0, 320)), int(rng.integers(0, 200))
            app.on_mouse_press(x, y, mouse.LEFT, 0)
            if rng.random() < 0.5:
                app.on_mouse_drag(x + 20, y - 10, 20, -10, mouse.LEFT, 0)
            app.on_mouse_release(x, y, mouse.LEFT, 0)
        if rng.random() < 0.01:
            app.on_mouse_scroll(160, 100, 0, float(rng.choice([-1.0, 1.0])))
        if rng.random() < 0.01:
            name = names[int(rng.integers(len(names)))]
            actions.apply_slider(app.state, name, float(rng.uniform(*ranges[name])))
        if rng.random() < 0.005:
            actions.apply_preset(app.state, str(rng.choice(sorted(actions.presets()))))
        if rng.random() < 0.004:
            actions.switch_terrain(app.state, str(rng.choice(kinds)), int(rng.integers(0, 9)))
        if frame in (600, 1400):
            actions.switch_model(app.state, assets.CHARACTER_NAMES[frame % len(assets.CHARACTER_NAMES)])
        if rng.random() < 0.005 and app.state.selected is not None:
            actions.despawn(app.state, app.state.selected)
        if len(app.state.walkers) > 12:  # spawn spam meets removal (and the test's time stays bounded)
            actions.despawn(app.state, app.state.walkers[-1])
        if rng.random() < 0.003:
            app.session.play_again()
        if rng.random() < 0.01:
            app.state.game.run.time_left = 0.0  # the clock runs out now and then
        app.window.switch_to()
        running += not app.clock.paused
        app.clock.advance(app.clock.step_s)
        app.draw()
        app.window.flip()
        assert all(np.all(np.isfinite(b.joint_ws)) for b in gait_systems.walker_poses()), f"frame {frame}"
    assert running > 0.1 * frame and app.clock.steps >= 0.95 * running, "the game ran whenever not paused"
    app.close()
