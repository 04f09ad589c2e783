"""The ImGui panel (GAIT_SPEC §12): every widget calls an action of :mod:`game_demo.state`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

import assets
import gait_systems
from engine.render.modes import DISPLAY_MODES
from engine.render.palette import SKINNING_MODES
from game_demo import scene_files
from game_demo import state as actions
from game_demo.cameras import CAMERA_MODES
from game_demo.game import KEYS_HELP
from game_demo.gui_backend import imgui, implot
from game_demo.session import Session
from game_demo.terrains import TERRAIN_KINDS

PANEL_WIDTH = 390
"""Panel width in pixels (the camera centres the scene in the rest of the window)."""


LABEL_WIDTH = 172
"""Pixels kept right of each slider for its label (the longest parameter name fits)."""

EXPAND_ALL = False
"""Open every section and tree (tests set it so that every widget of the panel runs)."""


def _header(label: str, default_open: bool = False) -> bool:
    """A collapsing section header; True when the section is open."""
    if EXPAND_ALL:
        imgui.set_next_item_open(True)
    return imgui.collapsing_header(label, imgui.TreeNodeFlags_.default_open if default_open else 0)


@dataclass
class PanelInputs:
    """Text fields and pending choices the panel keeps between frames."""

    model_path: str = ""
    preset_path: str = "my_walk.json"
    scene_path: str = "my_scene.json"
    seed: int = 1
    roughness: float = 0.5
    spawn_request: bool = False
    frame_ms: list[float] = field(default_factory=list)


@dataclass
class FrameStats:
    """What the stats section shows (times smoothed from their first value on, so no early nonsense).

    Attributes:
        fps: frames per real second over the last second of frames, None before the second frame.
    """

    fps: float | None = None
    frame_ms: float = 0.0
    draw_ms: float = 0.0
    sim_ms: float = 0.0
    draw_calls: int = 0
    frames: int = 0
    total_frame_s: float = 0.0
    total_draw_s: float = 0.0
    total_sim_s: float = 0.0
    steps: int = 0

    def count_frame(self, frame_s: float, fps: float) -> None:
        """A frame ``frame_s`` real seconds after the previous one, at ``fps`` over the last second."""
        self.fps = fps
        self.frame_ms = 1000.0 * frame_s if self.frames <= 1 else self.frame_ms + 0.1 * (1000.0 * frame_s
                                                                                         - self.frame_ms)
        self.total_frame_s += frame_s

    def count_draw(self, draw_s: float) -> None:
        """A frame drawn in ``draw_s`` seconds (every frame, the first too)."""
        self.draw_ms = 1000.0 * draw_s if not self.frames else self.draw_ms + 0.1 * (1000.0 * draw_s
                                                                                     - self.draw_ms)
        self.total_draw_s += draw_s
        self.frames += 1

    def summary(self) -> str:
        """Mean figures over the whole run, one line."""
        n, s = max(self.frames, 1), max(self.steps, 1)
        frame = 1000.0 * self.total_frame_s / max(self.frames - 1, 1)
        return (f"{self.frames} frames: {frame:.1f} ms per frame ({1000.0 / max(frame, 1e-9):.1f} fps), "
                f"scene draw {1000.0 * self.total_draw_s / n:.1f} ms, simulation "
                f"{1000.0 * self.total_sim_s / s:.1f} ms per step, {self.draw_calls} draw calls per frame")


def draw_panel(state: actions.DemoState, session: Session, times: gait_systems.StageTimes | None,
               stats: FrameStats, inputs: PanelInputs, on_camera: Callable[[str], None],
               window_height: int) -> None:
    """Lay out the whole panel for this frame (between ``Gui.new_frame`` and ``Gui.render``)."""
    imgui.set_next_window_pos((8, 8), imgui.Cond_.first_use_ever)
    imgui.set_next_window_size((PANEL_WIDTH, window_height - 16), imgui.Cond_.first_use_ever)
    imgui.begin("pyglet-gait")
    imgui.push_item_width(-LABEL_WIDTH)
    _stats_section(state, stats, times)
    if state.game is not None:
        _game_section(state, session)
    if state.message:
        imgui.push_style_color(imgui.Col_.text, (1.0, 0.55, 0.45, 1.0))
        imgui.text_wrapped(state.message)  # a long loader error stays inside the panel
        imgui.pop_style_color()
    _simulation_section(state, session, inputs)
    _view_section(state, on_camera)
    _model_section(state, inputs)
    _terrain_section(state, inputs)
    _preset_section(state, inputs)
    _parameter_sections(state)
    _plot_section(state)
    imgui.pop_item_width()
    imgui.end()


def _stats_section(state: actions.DemoState, stats: FrameStats,
                   times: gait_systems.StageTimes | None) -> None:
    fps = "  --" if stats.fps is None else f"{stats.fps:5.1f}"
    imgui.text(f"{fps} fps   frame {stats.frame_ms:5.1f} ms   draw {stats.draw_ms:5.1f} ms")
    imgui.text(f"simulation {stats.sim_ms:5.1f} ms per step")
    lod_on = state.gait is not None and gait_systems.gait_world().lod is not None
    imgui.text(f"{len(state.walkers)} walkers   {stats.draw_calls} draw calls"
               + ("   (level of detail)" if lod_on else ""))
    steering = steering_line(times, state.gait is not None)
    if steering:
        imgui.text(steering)
    if EXPAND_ALL:
        imgui.set_next_item_open(True)
    if times is not None and times.mean_ms and imgui.tree_node("Time per gait stage"):
        for name, ms in times.mean_ms.items():
            imgui.text(f"{name:<28s} {ms:7.3f} ms")
        imgui.tree_pop()


def steering_line(times: gait_systems.StageTimes | None, installed: bool) -> str:
    """The stats section's steering line (issue 18: what steering round each other costs):
    the steering stage's smoothed time per step and how many walkers it steers; "" before the
    walk is installed or timed."""
    ms = None if times is None else times.mean_ms.get("SteeringProcessor")
    if ms is None or not installed:
        return ""
    steered = int(np.count_nonzero(gait_systems.gait_world().pool.view("steer_steered")))
    return f"steering {ms:5.2f} ms per step   {steered} steered"


def _game_section(state: actions.DemoState, session: Session) -> None:
    if not _header("Game", default_open=True):
        return
    game = state.game
    imgui.text_wrapped(game.run.hud_line())
    imgui.text_wrapped(KEYS_HELP)
    _, game.steering.cruise_control = imgui.checkbox("Cruise control (K): the speed stays",
                                                     game.steering.cruise_control)
    if imgui.button("Play again (R)") and state.walkers:
        session.play_again()


def _simulation_section(state: actions.DemoState, session: Session, inputs: PanelInputs) -> None:
    if not _header("Simulation"):
        return
    clock = session.clock
    _, clock.paused = imgui.checkbox("Pause (space)", clock.paused)
    imgui.same_line()
    if imgui.button("Single step (.)"):
        clock.single_step()
    _, clock.time_scale = imgui.slider_float("Time scale", clock.time_scale, 0.05, 1.0)
    if imgui.button("Spawn walker (N: under the cursor)"):
        inputs.spawn_request = True
    imgui.same_line()
    if imgui.button("Remove selected") and state.selected is not None:
        actions.despawn(state, state.selected)
    _, state.edit_all = imgui.checkbox("Edit all walkers at once", state.edit_all)
    shown = state.selected if state.selected is not None else "- (the sliders edit all)"
    imgui.text(f"selected: {shown} (click a walker)")


def _view_section(state: actions.DemoState, on_camera: Callable[[str], None]) -> None:
    if not _header("View", default_open=True):
        return
    state.display = _radio_row("Display", DISPLAY_MODES, state.display)
    state.skinning = _radio_row("Skinning", SKINNING_MODES, state.skinning)
    camera = _radio_row("Camera", CAMERA_MODES, state.camera_mode)
    if camera != state.camera_mode:
        on_camera(camera)


def _radio_row(label: str, choices: tuple[str, ...], current: str) -> str:
    """A label and a radio button per choice, wrapped onto more lines where the panel is too narrow."""
    imgui.text(label)
    for choice in choices:
        needed = imgui.calc_text_size(choice).x + 2.0 * imgui.get_frame_height()
        imgui.same_line()
        if imgui.get_content_region_avail().x < needed:
            imgui.new_line()
        if imgui.radio_button(f"{choice}##{label}", current == choice):
            current = choice
    return current


def _model_section(state: actions.DemoState, inputs: PanelInputs) -> None:
    if not _header("Model"):
        return
    for name in assets.CHARACTER_NAMES:
        if imgui.radio_button(name, state.model_name == name) and state.model_name != name:
            actions.switch_model(state, name)
        imgui.same_line()
    imgui.new_line()
    _, inputs.model_path = imgui.input_text("File", inputs.model_path)
    if imgui.button("Open model file") and inputs.model_path:
        actions.switch_model(state, inputs.model_path)


def _terrain_section(state: actions.DemoState, inputs: PanelInputs) -> None:
    if not _header("Terrain"):
        return
    kind = _radio_row("Kind", TERRAIN_KINDS, state.terrain_kind)
    _, inputs.roughness = imgui.slider_float("Roughness H", inputs.roughness, 0.0, 1.0)
    _, inputs.seed = imgui.input_int("Seed", inputs.seed)
    if kind != state.terrain_kind or imgui.button("Regenerate"):
        actions.switch_terrain(state, kind, inputs.seed, inputs.roughness)


def _preset_section(state: actions.DemoState, inputs: PanelInputs) -> None:
    if not _header("Presets"):
        return
    for i, name in enumerate(sorted(actions.presets())):
        if i % 3:
            imgui.same_line()
        if imgui.button(name, (110, 0)):
            actions.apply_preset(state, name)
    inputs.preset_path = _file_row("Preset file", inputs.preset_path, state, (
        ("Save shown parameters", actions.save_preset_file),
        ("Load into edited walkers", actions.load_preset_file)))
    inputs.scene_path = _file_row("Scene file", inputs.scene_path, state, (
        ("Save scene", scene_files.save_scene_file), ("Load scene", scene_files.load_scene_file)))


def _file_row(label: str, path: str, state: actions.DemoState,
              buttons: tuple[tuple[str, Callable[[actions.DemoState, str], object]], ...]) -> str:
    """A file-name field and its buttons on one row; a pressed button runs ``action(state, path)``.
    Returns the (edited) path."""
    _, path = imgui.input_text(label, path)
    for i, (text, action) in enumerate(buttons):
        if i:
            imgui.same_line()
        if imgui.button(text):
            action(state, path)
    return path


def _parameter_sections(state: actions.DemoState) -> None:
    ranges = gait_systems.param_ranges()
    shown = actions.shown_params(state)
    for group, names in actions.PARAM_GROUPS.items():
        if not _header(f"Parameters: {group}", default_open=group == "Top level"):
            continue
        for name in names:
            low, high = ranges[name]
            changed, value = imgui.slider_float(name, float(getattr(shown, name)), low, high)
            if changed:
                actions.apply_slider(state, name, value)


def _plot_section(state: actions.DemoState) -> None:
    if not _header("Curves of the selected walker", default_open=True):
        return
    plots = state.plots
    if len(plots.time) < 2:
        imgui.text("(no samples yet)")
        return
    t = np.asarray(plots.time, dtype=np.float64)
    series = [
        ("Heel height (m)", {"left": np.asarray(plots.heel_height)[:, 0],
                             "right": np.asarray(plots.heel_height)[:, 1]}),
        ("Pelvis height (m)", {"hips": np.asarray(plots.pelvis_height)}),
        ("Foot angle (deg)", {"left": np.asarray(plots.foot_angle)[:, 0],
                              "right": np.asarray(plots.foot_angle)[:, 1]}),
    ]
    flags = implot.AxisFlags_.auto_fit
    for title, lines in series:
        if implot.begin_plot(title, (-1, 140)):
            implot.setup_axes("t (s)", "", flags, flags)
            for label, y in lines.items():
                implot.plot_line(label, t, np.ascontiguousarray(y, dtype=np.float64))
            implot.end_plot()
