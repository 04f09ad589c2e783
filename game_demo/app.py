"""The demo window: simulation clock, scene drawing, mouse and keys, panel, screenshots.

The simulation runs in fixed steps (:class:`engine.app.FixedStepClock`); the
draw callback only reads the gait's poses and the state.
"""

from __future__ import annotations

import os
import time

import numpy as np
import pyglet
from pyglet.window import key, mouse

import gait_systems
from engine.app import FixedStepClock, ProcessorTimer, run
from engine.render.camera import OrbitCamera
from engine.render.picking import ray_capsules, ray_terrain, walker_capsules
from engine.render.scene import MSAA_SAMPLES, SceneRenderer
from engine.render.window import open_window as open_gl_window
from game_demo import play
from game_demo import state as actions
from game_demo.cameras import CAMERA_MODES, chase_camera, follow_camera, orbit_step, place_camera
from game_demo.game import SteerKeys
from game_demo.gui_backend import Gui
from game_demo.options import DemoOptions
from game_demo.panel import PANEL_WIDTH, FrameStats, PanelInputs, draw_panel

FOLLOW_BLEND = 0.08
"""Fraction of the way the camera target moves toward the followed walker per frame."""

STEER_KEYS = {key.UP: "forward", key.W: "forward", key.DOWN: "back", key.S: "back", key.LEFT: "left",
              key.A: "left", key.RIGHT: "right", key.D: "right", key.LSHIFT: "brisk", key.RSHIFT: "brisk"}
"""Keys that steer the player while playing -> the :class:`game_demo.game.SteerKeys` field they hold."""


def open_window(options: DemoOptions) -> pyglet.window.Window:
    """The demo's window (hidden for a fixed number of frames), 8-bit colour
    (:func:`engine.render.window.open_window`).

    Raises:
        DemoError: no OpenGL 3.3 context could be made (no display and no EGL, or an old driver).
    """
    try:
        return open_gl_window(options.width, options.height, caption="pyglet-gait demo",
                              resizable=options.frames is None, visible=options.frames is None)
    except Exception as exc:  # pyglet raises platform-specific types (xlib, EGL, WGL, Cocoa)
        raise actions.DemoError(f"cannot open an OpenGL 3.3 window: {exc}") from None


class DemoApp:
    """Owns the window, renderer, GUI and state; :meth:`run` plays it."""

    def __init__(self, options: DemoOptions, state: actions.DemoState,
                 window: pyglet.window.Window | None = None):
        self.options = options
        self.state = state
        self.window = window if window is not None else open_window(options)  # the loading screen's
        self.renderer = SceneRenderer(msaa=MSAA_SAMPLES if options.msaa else 0)
        self.hud = pyglet.text.Label("", font_size=15, weight="bold", color=(20, 20, 30, 255),
                                     anchor_x="center", anchor_y="top")
        self.renderer.set_terrain(state.terrain, **actions.terrain_mesh_args(state))
        self._terrain_shown = state.terrain
        self._model_shown = state.model
        self.camera = OrbitCamera()
        self.gui = Gui(self.window) if options.panel else None
        self.inputs = PanelInputs(seed=state.seed, roughness=state.roughness)
        self.stats = FrameStats()
        self.clock = FixedStepClock(process=self._step)
        self.timer = ProcessorTimer(state.gait.stages if state.gait is not None else [])
        self._last_frame = time.perf_counter()
        self._mouse = (options.width // 2, options.height // 2)
        self._press = None
        self._size: tuple[object, float] = (None, 1.75)
        self.set_camera_mode(state.camera_mode)
        self.window.push_handlers(self)

    # --- simulation ---------------------------------------------------------------------------------
    def _step(self, dt: float) -> None:
        import esper

        target = self.camera.target
        actions.update_lod(self.state, (float(target[0]), float(target[2])))
        start = time.perf_counter()
        esper.process(dt)
        spent = time.perf_counter() - start
        self.stats.sim_ms += 0.1 * (1000.0 * spent - self.stats.sim_ms)
        self.stats.total_sim_s += spent
        self.stats.steps += 1
        self.state.sim_time += dt
        game = self.state.game
        if game is None:
            actions.wrap_walkers(self.state)
        elif game.player in self.state.walkers:
            play.game_step(game, self.state.walkers, dt)
        elif self.state.walkers:  # a model or terrain switch made new walkers: play on with them
            self.state.game = play.start_game(self.state.walkers, game.seed)
        actions.record_plots(self.state)
        orbit_step(self.camera, self.state.camera_mode, dt)

    # --- drawing (reads state only) -----------------------------------------------------------------
    def selection(self, batches: list) -> tuple[int, int] | None:
        """``(batch index, instance index)`` of the selected walker in ``batches``, or None."""
        for i, b in enumerate(batches):
            entities = np.asarray(b.entities).tolist()
            if self.state.selected in entities:
                return i, entities.index(self.state.selected)
        return None

    def followed_walker(self) -> int | None:
        """The walker the camera follows: the player when playing, else the selected walker, else the
        first one (nothing is selected until the user clicks a walker)."""
        game, walkers = self.state.game, self.state.walkers
        for entity in (game.player if game is not None else None, self.state.selected, *walkers[:1]):
            if entity is not None and entity in walkers:
                return entity
        return None

    def draw(self) -> None:
        """Render the scene and the panel into the window's framebuffer."""
        now = time.perf_counter()
        frame_s = now - self._last_frame
        self._last_frame = now
        self.stats.frame_ms += 0.1 * (1000.0 * frame_s - self.stats.frame_ms)
        self.stats.fps = 1000.0 / max(self.stats.frame_ms, 1e-6)
        if self.state.model is not self._model_shown:  # a model switch: free the old model's GPU copy
            self.renderer.forget_model(self._model_shown)
            self._model_shown = self.state.model
        if self.state.terrain is not self._terrain_shown:
            self.renderer.set_terrain(self.state.terrain, **actions.terrain_mesh_args(self.state))
            self._terrain_shown = self.state.terrain
        batches = actions.pose_batches(self.state)
        selected = self.selection(batches)
        followed = self.followed_walker()
        if followed is not None:  # playing: the camera stays on the player
            probe = gait_systems.probe(followed)
            ground = actions.ground_under(self.state, probe.root_ws)
            if self.state.camera_mode == "chase":
                chase_camera(self.camera, ground, float(probe.heading), FOLLOW_BLEND, self.walker_size())
            else:
                follow_camera(self.camera, ground, FOLLOW_BLEND, self.walker_size())
        width, height = self.window.get_framebuffer_size()
        self.camera.lens_shift = (PANEL_WIDTH / max(self.window.width, 1) if self.gui else 0.0, 0.0)
        start = time.perf_counter()
        game = self.state.game
        beacons = None if game is None else play.beacon_markers(game, self.state.terrain)
        self.renderer.draw(batches, self.camera, width, height, self.state.display, self.state.skinning,
                           selected, markers=beacons)
        if game is not None:
            self.draw_hud(game)
        drawn = time.perf_counter() - start
        self.stats.draw_ms += 0.1 * (1000.0 * drawn - self.stats.draw_ms)
        self.stats.total_draw_s += drawn
        self.stats.total_frame_s += frame_s
        self.stats.frames += 1
        self.stats.draw_calls = self.renderer.draw_calls
        if self.gui is not None:
            self.gui.new_frame()
            draw_panel(self.state, self.clock, self.timer, self.stats, self.inputs, self.set_camera_mode,
                       self.window.height)
            self.gui.render()
        if self.inputs.spawn_request:
            self.inputs.spawn_request = False
            self.spawn_under(0.6 * width, 0.3 * height)  # ground in front of the camera, right of the panel

    def draw_hud(self, game: play.Game) -> None:
        """The game's line (clock, score, streak) at the top of the scene, right of the panel."""
        left = PANEL_WIDTH if self.gui is not None else 0
        self.hud.text = game.run.hud_line()
        self.hud.x, self.hud.y = (left + self.window.width) // 2, self.window.height - 10
        self.hud.draw()

    def set_camera_mode(self, mode: str) -> None:
        """Switch camera placement (see :data:`game_demo.cameras.CAMERA_MODES`)."""
        self.state.camera_mode = mode
        followed = self.followed_walker()
        root = np.zeros(3) if followed is None else gait_systems.probe(followed).root_ws
        ground = actions.ground_under(self.state, root)
        place_camera(self.camera, mode, ground, 0.0, self.walker_size())

    def walker_size(self) -> float:
        """Height of the walkers' model in its bind pose, metres (measured once per model)."""
        model = self.state.model
        if self._size[0] is not model:
            low, high = model.bounds()
            self._size = (model, float(max(high[1] - low[1], 0.1)))
        return self._size[1]

    # --- picking and input --------------------------------------------------------------------------
    def pick_walker(self, x: float, y: float) -> int | None:
        """The walker under pixel ``(x, y)``, or None."""
        width, height = self.window.get_size()
        origin, direction = self.camera.ray(x, y, width, height)
        entities, joints = [], []
        for b in actions.pose_batches(self.state):
            entities += np.asarray(b.entities).tolist()
            joints.append(np.asarray(b.joint_ws, dtype=float))
        if not entities:
            return None
        hit = ray_capsules(origin, direction, *walker_capsules(np.concatenate(joints)))
        return None if hit is None else int(entities[hit])

    def spawn_under(self, x: float, y: float) -> None:
        """Spawn a walker on the ground under pixel ``(x, y)`` and select it."""
        width, height = self.window.get_size()
        origin, direction = self.camera.ray(x, y, width, height)
        point = ray_terrain(self.state.terrain, origin, direction)
        if point is None:
            self.state.message = "no ground under the cursor to spawn on"
            return
        entity = actions.spawn_at(self.state, point[0], point[2])
        if entity is not None:
            actions.select_walker(self.state, entity)

    def _gui_has_mouse(self) -> bool:
        return self.gui is not None and self.gui.wants_mouse

    def on_mouse_motion(self, x: int, y: int, dx: int, dy: int) -> None:
        self._mouse = (x, y)

    def on_mouse_press(self, x: int, y: int, button: int, modifiers: int) -> None:
        self._press = None if self._gui_has_mouse() else (x, y)

    def on_mouse_release(self, x: int, y: int, button: int, modifiers: int) -> None:
        if self._press is None or button != mouse.LEFT:
            return
        if abs(x - self._press[0]) + abs(y - self._press[1]) < 4:
            entity = self.pick_walker(x, y)
            if entity is not None:
                actions.select_walker(self.state, entity)
        self._press = None

    def on_mouse_drag(self, x: int, y: int, dx: int, dy: int, buttons: int, modifiers: int) -> None:
        self._mouse = (x, y)
        if self._press is not None:
            self.camera.orbit(-0.008 * dx, -0.008 * dy)

    def on_mouse_scroll(self, x: int, y: int, scroll_x: float, scroll_y: float) -> None:
        if not self._gui_has_mouse():
            self.camera.zoom(0.9 ** scroll_y)

    def on_key_press(self, symbol: int, modifiers: int) -> None:
        if self.gui is not None and self.gui.wants_keyboard:
            return
        game = self.state.game
        if game is not None and symbol in STEER_KEYS:
            setattr(game.keys, STEER_KEYS[symbol], True)
        elif game is not None and symbol == key.R and self.state.walkers:
            self.state.game = play.start_game(self.state.walkers, game.seed + 1)
        elif game is not None and symbol == key.N:
            self.spawn_under(*self._mouse)
        elif symbol == key.SPACE:
            self.clock.paused = not self.clock.paused
        elif symbol == key.PERIOD:
            self.clock.single_step()
        elif symbol == key.S:
            self.spawn_under(*self._mouse)
        elif symbol == key.C:
            modes = CAMERA_MODES
            self.set_camera_mode(modes[(modes.index(self.state.camera_mode) + 1) % len(modes)])
        elif symbol == key.D:
            self.state.skinning = "dqs" if self.state.skinning == "lbs" else "lbs"
        elif symbol in (key._1, key._2, key._3):
            self.state.display = ("skin", "skeleton", "both")[symbol - key._1]
        elif symbol == key.ESCAPE:
            self.window.close()

    def on_key_release(self, symbol: int, modifiers: int) -> None:
        if self.state.game is not None and symbol in STEER_KEYS:
            setattr(self.state.game.keys, STEER_KEYS[symbol], False)

    def on_deactivate(self) -> None:
        """The window lost the keyboard: its key releases will not come, so let go of every steering key."""
        if self.state.game is not None:
            self.state.game.keys = SteerKeys()

    # --- running ------------------------------------------------------------------------------------
    def save_frame(self, path: str) -> None:
        """Save the current back buffer as a PNG."""
        pyglet.image.get_buffer_manager().get_color_buffer().save(path)

    def run(self) -> None:
        """Play interactively, or for ``options.frames`` frames saving the screenshot / frames asked for."""
        o = self.options

        def after_frame(frame: int) -> None:
            if o.record:
                self.save_frame(os.path.join(o.record, f"frame_{frame:05d}.png"))
            if o.screenshot and frame == o.frames - 1:
                self.save_frame(o.screenshot)

        try:
            run(self.window, self.clock, self.draw, frames=o.frames, after_frame=after_frame)
        finally:
            self.close()
        if o.stats:
            print(self.stats.summary())

    def close(self) -> None:
        """Release the GUI and the window."""
        if self.gui is not None:
            self.gui.shutdown()
            self.gui = None
        self.window.close()
