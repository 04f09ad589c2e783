"""The demo window: scene drawing, mouse and keys, panel, HUD, screenshots.

The simulation and the keys' actions live in :class:`game_demo.session.Session` (no window); this
module gives it the window's keys by name, draws what the state holds and keeps what needs the
picture (picking, spawning under the cursor, the camera).
"""

from __future__ import annotations

import os
import time
from collections import deque

import esper
import numpy as np
import pyglet
from pyglet.window import key, mouse

import gait_systems
from engine.app import FixedStepClock, run
from engine.render.camera import OrbitCamera
from engine.render.picking import ray_capsules, ray_terrain, walker_capsules
from engine.render.scene import MSAA_SAMPLES, SceneRenderer
from engine.render.window import is_software_renderer
from engine.render.window import open_window as open_gl_window
from game_demo import play, terrain_view
from game_demo import state as actions
from game_demo.cameras import CAMERA_MODES, chase_camera, follow_camera, orbit_step, place_camera
from game_demo.game import view_heading
from game_demo.gui_backend import Gui
from game_demo.hud import Hud, HudView, result_lines, screen_angle
from game_demo.options import DemoOptions, msaa_samples
from game_demo.panel import PANEL_WIDTH, FrameStats, PanelInputs, draw_panel
from game_demo.route import point_along, way_length
from game_demo.session import Session

FPS_WINDOW_S = 1.0
"""Real seconds of frames the frame rate is counted over."""
ARROW_AHEAD = 2.5
"""The HUD's arrow points at the place this far (m) along the way to the beacon (round walls, to stairs)."""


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


def stage_times() -> gait_systems.StageTimes | None:
    """The gait stages' times in esper's current world (None before the walk is installed)."""
    system = esper.get_processor(gait_systems.GaitSystem)
    return system.times if system is not None else None


class DemoApp:
    """Owns the window, renderer, GUI and the session; :meth:`run` plays it."""

    def __init__(self, options: DemoOptions, state: actions.DemoState,
                 window: pyglet.window.Window | None = None):
        self.options = options
        self.state = state
        self.session = Session(state, on_step=lambda dt: orbit_step(self.camera, self.state.camera_mode, dt))
        self.window = window if window is not None else open_window(options)  # the loading screen's
        software = is_software_renderer(self.window.context.get_info().get_renderer())
        self.renderer = SceneRenderer(msaa=msaa_samples(options.msaa, software, MSAA_SAMPLES))
        self.hud = Hud()
        self.renderer.set_terrain(state.terrain, **terrain_view.terrain_mesh_args(state))
        self._terrain_shown = state.terrain
        self._model_shown = state.model
        self.camera = OrbitCamera()
        self.gui = Gui(self.window) if options.panel else None
        self.inputs = PanelInputs(seed=state.seed, roughness=state.roughness)
        self.stats = FrameStats()
        self._last_frame: float | None = None
        self._last_sim = 0.0
        self._frame_times: deque[float] = deque()
        self._mouse = (options.width // 2, options.height // 2)
        self._press = None
        self._size: tuple[object, float] = (None, 1.75)
        self.set_camera_mode(state.camera_mode)
        self.window.push_handlers(self)

    @property
    def clock(self) -> FixedStepClock:
        """The simulation clock (the session's)."""
        return self.session.clock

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

    def panel_shown(self) -> bool:
        """True when the parameter panel is drawn (it is there and the session has it open)."""
        return self.gui is not None and self.session.panel_open

    def _count_frame(self) -> tuple[float, float]:
        """Real and simulated seconds since the previous frame (0 on the first), counted into the frame
        rate and the game clock's share of real time."""
        now = time.perf_counter()
        frame_s = 0.0 if self._last_frame is None else now - self._last_frame
        self._last_frame = now
        if frame_s > 0.0:
            self._frame_times.append(frame_s)
            while sum(self._frame_times) - self._frame_times[0] > FPS_WINDOW_S:
                self._frame_times.popleft()
            self.stats.count_frame(frame_s, len(self._frame_times) / sum(self._frame_times))
        sim_s = self.clock.sim_time - self._last_sim
        if self.options.frames is None:  # interactive: is the game clock keeping to real time?
            self.session.measure_clock(frame_s, sim_s)
        self._last_sim = self.clock.sim_time
        return frame_s, sim_s

    def draw(self) -> None:
        """Render the scene, the markers, the HUD and the panel into the window's framebuffer."""
        frame_s, sim_s = self._count_frame()
        if self.state.model is not self._model_shown:  # a model switch: free the old model's GPU copy
            self.renderer.forget_model(self._model_shown)
            self._model_shown = self.state.model
        if self.state.terrain is not self._terrain_shown:
            self.renderer.set_terrain(self.state.terrain, **terrain_view.terrain_mesh_args(self.state))
            self._terrain_shown = self.state.terrain
        batches = actions.pose_batches(self.state)
        selected = self.selection(batches)
        self._follow(frame_s if self.options.frames is None else sim_s)  # a fixed run: its simulated time
        self._aim_mouse()
        width, height = self.window.get_framebuffer_size()
        self.camera.lens_shift = (PANEL_WIDTH / max(self.window.width, 1) if self.panel_shown() else 0.0, 0.0)
        start = time.perf_counter()
        game = self.state.game
        playing = game is not None and game.player in self.state.walkers
        beacons = play.beacon_markers(game, self.state.terrain) if playing else None
        player = play.player_highlight(game, batches) if playing else None
        self.renderer.draw(batches, self.camera, width, height, self.state.display, self.state.skinning,
                           selected, highlights=[player] if player is not None else [], markers=beacons)
        self.hud.draw(self.hud_view(), self.window.width, self.window.height,
                      PANEL_WIDTH if self.panel_shown() else 0)
        self.stats.count_draw(time.perf_counter() - start)
        self.stats.sim_ms, self.stats.total_sim_s, self.stats.steps = (self.session.sim_ms or 0.0,
                                                                       self.session.total_sim_s,
                                                                       self.session.steps)
        self.stats.draw_calls = self.renderer.draw_calls
        if self.panel_shown():
            self.gui.new_frame()
            draw_panel(self.state, self.session, stage_times(), self.stats, self.inputs, self.set_camera_mode,
                       self.window.height)
            self.gui.render()
        if self.inputs.spawn_request:
            self.inputs.spawn_request = False
            self.spawn_under(0.6 * width, 0.3 * height)  # ground in front of the camera, right of the panel

    def _follow(self, dt: float) -> None:
        """Keep the camera on the player (playing) or the selected walker."""
        game, followed = self.state.game, self.followed_walker()
        if followed is None:
            return
        probe = gait_systems.probe(followed)
        ground = terrain_view.ground_under(self.state, probe.root_ws)
        if self.state.camera_mode == "chase":
            aim = game.steering.heading if game is not None else float(probe.heading)
            chase_camera(self.camera, ground, aim, dt, self.walker_size())
        else:
            follow_camera(self.camera, ground, dt, self.walker_size())
        self.session.focus = (float(self.camera.target[0]), float(self.camera.target[2]))

    def _aim_mouse(self) -> None:
        """In the mouse-facing mode (M), tell the game the ground under the cursor and where the camera
        looks (the keys move the walker relative to it)."""
        game = self.state.game
        if game is None or not game.mouse.on:
            return
        width, height = self.window.get_size()
        origin, direction = self.camera.ray(*self._mouse, width, height)
        point = ray_terrain(self.state.terrain, origin, direction)
        game.mouse.look_at = None if point is None else (float(point[0]), float(point[2]))
        game.mouse.view_heading = view_heading(self.camera.yaw)

    def hud_view(self) -> HudView:
        """What the HUD shows now (the game's clock, score and arrow; help, pause, result)."""
        game, session = self.state.game, self.session
        view = HudView(paused=self.clock.paused, help=session.help and game is not None,
                       started=game is not None and game.started,
                       slow=session.clock_share)
        if game is None or game.player not in self.state.walkers:
            view.hint = "Tab panel   Space pause" if self.gui is not None else "Space pause"
            return view
        run_ = game.run
        view.clock = f"time {run_.time_left:.1f} s"
        view.score = f"score {run_.score}   beacons {run_.reached}   streak x{max(run_.streak, 1)}"
        view.bonus = f"bonus {run_.bonus:.0f}" + (f"   {run_.notice}" if run_.notice else "")
        if run_.over:
            view.bonus = ""
            view.result = result_lines(run_.score, run_.reached, run_.best_streak, session.best_before)
        else:
            player, way = play.player_xz(game), session.guide.way or [run_.beacon]
            view.arrow = screen_angle(self.camera.yaw, player, point_along(player, way, ARROW_AHEAD))
            view.distance = way_length(player, way)
        return view

    def set_camera_mode(self, mode: str) -> None:
        """Switch camera placement (see :data:`game_demo.cameras.CAMERA_MODES`)."""
        self.state.camera_mode = mode
        game, followed = self.state.game, self.followed_walker()
        root, heading = np.zeros(3), 0.0
        if followed is not None:
            probe = gait_systems.probe(followed)
            root = probe.root_ws
            heading = game.steering.heading if game is not None else float(probe.heading)
        place_camera(self.camera, mode, terrain_view.ground_under(self.state, root), heading,
                     self.walker_size())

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
        """Spawn a walker on free, reachable ground under pixel ``(x, y)`` (or nearest it) and select it."""
        width, height = self.window.get_size()
        origin, direction = self.camera.ray(x, y, width, height)
        point = ray_terrain(self.state.terrain, origin, direction)
        if point is None:
            self.state.message = "no ground under the cursor to spawn on"
            return
        entity = actions.spawn_near(self.state, point[0], point[2])
        if entity is not None:
            actions.select_walker(self.state, entity)

    def _gui_has_mouse(self) -> bool:
        return self.panel_shown() and self.gui.wants_mouse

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
        if self.panel_shown() and self.gui.wants_keyboard:
            return
        todo = self.session.press(key.symbol_string(symbol))
        if todo == "spawn":
            self.spawn_under(*self._mouse)
        elif todo == "camera":
            modes = CAMERA_MODES
            self.set_camera_mode(modes[(modes.index(self.state.camera_mode) + 1) % len(modes)])
        elif todo == "close":
            self.window.close()

    def on_key_release(self, symbol: int, modifiers: int) -> None:
        self.session.release(key.symbol_string(symbol))

    def on_deactivate(self) -> None:
        """The window lost the keyboard: its key releases will not come, so let go of every steering key."""
        self.session.release_all()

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
