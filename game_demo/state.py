"""The demo's game state and every action the panel and the keys perform (no GL, no ImGui).

The panel only calls the functions here (:func:`apply_slider`,
:func:`apply_preset`, :func:`switch_model`, :func:`switch_terrain`,
:func:`spawn_at`, :func:`select_walker`), so the same code path is what
tests drive.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field

import esper
import numpy as np

import assets
import gait_systems
from engine.assets import Model, load_model
from engine.terrain.base import Terrain
from gait_systems import GaitParams
from gait_systems.rig import build_gait_rig
from game_demo.arena import Arena
from game_demo.play import Game
from game_demo.plots import PlotHistory
from game_demo.preset_files import PresetFileError, load_preset, save_preset
from game_demo.terrains import COURSE, COURSE_X, COURSE_Z, CourseLayout, make_terrain

Array = np.ndarray

PARAM_GROUPS: dict[str, tuple[str, ...]] = {
    "Top level": ("speed",),
    "Pelvis": ("pelvis_rotation", "pelvis_list", "pelvis_tilt", "pelvis_lateral", "pelvis_vertical",
               "max_pelvis_height", "trunk_lean", "pelvis_midstance_offset"),
    "Legs": ("step_length", "step_width", "foot_progression_angle", "knee_lift", "cycle_duration"),
    "Arms": ("shoulder_swing", "elbow_swing", "arm_spread", "max_elbow_extension"),
    "Optimiser": ("weight_hip", "weight_knee", "weight_ankle"),
    "Running": ("run_speed", "run_hysteresis", "stance_knee", "swing_heel"),
}
"""Sliders grouped as in GAIT_SPEC §12."""

WRAP_MARGIN = 4.0
"""Walkers this close to the course end (m) start again at its beginning."""

START_X = -3.0
"""World x where walkers are spawned and restarted, metres."""


class DemoError(ValueError):
    """Something the user asked for that cannot be done (shown in the panel or as one CLI line)."""


@dataclass
class DemoState:
    """Everything the demo simulates and shows.

    Attributes:
        terrain: the ground the gait systems walk on.
        terrain_kind: ``flat``, ``stairs`` or ``random``.
        seed: random terrain seed.
        roughness: random terrain H.
        model: the model new walkers use.
        model_name: character name or file path of ``model``.
        walkers: live walker entities, oldest first.
        params: entity -> its current parameters.
        preset: entity -> name of the preset it started from (speed changes keep it).
        selected: the selected walker, or None.
        edit_all: when True, sliders and presets change every walker.
        display: ``skin``, ``skeleton`` or ``both``.
        skinning: ``lbs`` or ``dqs``.
        camera_mode: see :data:`game_demo.cameras.CAMERA_MODES`.
        message: the latest error or notice for the panel ("" when none).
        plots: the selected walker's curve history.
        sim_time: simulated seconds.
        gait: the gait systems of the demo's esper world (their ``stages`` are timed).
        game: the running game (player, beacons, score), or None when only watching.
        arena: the drawn ground the walkers reach (:mod:`game_demo.arena`; rebuilt with the terrain
            and the model).
    """

    terrain: Terrain
    terrain_kind: str
    seed: int
    roughness: float
    model: Model
    model_name: str
    walkers: list[int] = field(default_factory=list)
    params: dict[int, GaitParams] = field(default_factory=dict)
    preset: dict[int, str] = field(default_factory=dict)
    selected: int | None = None
    edit_all: bool = False
    display: str = "skin"
    skinning: str = "lbs"
    camera_mode: str = "follow"
    message: str = ""
    plots: PlotHistory = field(default_factory=PlotHistory)
    sim_time: float = 0.0
    gait: gait_systems.GaitWorld | None = None
    game: Game | None = None
    arena: Arena | None = None

    @property
    def layout(self) -> CourseLayout | None:
        """The course's layout when the terrain is the course, else None."""
        return COURSE if self.terrain_kind == "course" else None


def presets() -> dict[str, GaitParams]:
    """Preset name -> parameters (the gait package's walks and runs)."""
    return dict(gait_systems.presets) | dict(gait_systems.run_presets)


def resolve_model(name_or_path: str) -> Model:
    """Load a shipped character by name, or any model file by path.

    Raises:
        DemoError: an unknown name, a missing file or a file that does not load (one line).
    """
    if name_or_path in assets.CHARACTER_NAMES:
        path = assets.character_path(name_or_path)
    else:
        path = os.path.expanduser(name_or_path)
        if not os.path.splitext(path)[1]:
            raise DemoError(f"model {name_or_path!r} is neither a shipped character "
                            f"{list(assets.CHARACTER_NAMES)} nor a model file path")
    try:
        return load_model(path)
    except (OSError, ValueError) as exc:
        raise DemoError(" ".join(str(exc).split())) from None


_WORLD_COUNT = [0]


def new_state(model_name: str, terrain_kind: str = "flat", seed: int = 1, roughness: float = 0.5,
              walkers: int = 5) -> DemoState:
    """A fresh esper world with the gait systems and ``walkers`` walkers of ``model_name``.

    The previous demo world, if any, is deleted.

    Raises:
        DemoError: the model cannot be loaded or walked.
    """
    model = resolve_model(model_name)
    terrain = make_terrain(terrain_kind, seed, roughness)
    state = DemoState(terrain, terrain_kind, seed, roughness, model, model_name)
    old = esper.current_world
    _WORLD_COUNT[0] += 1
    esper.switch_world(f"game_demo_{_WORLD_COUNT[0]}")
    if old.startswith("game_demo_"):
        esper.delete_world(old)
    state.gait = gait_systems.install_gait_systems(terrain)
    build_arena(state)
    spawn_crowd(state, walkers)
    if walkers and not state.walkers:
        raise DemoError(state.message)
    return state


def build_arena(state: DemoState) -> None:
    """The playing area of ``state``'s terrain (the course's, else the drawn strip), filled from the
    start for the legs of ``state.model``."""
    rig = build_gait_rig(state.model)
    leg = float(np.mean(rig.thigh_len + rig.shin_len))
    layout = state.layout
    if layout is not None:
        x_range, z_range, pieces = layout.x_range, layout.z_range, [layout.stairs_rect(), layout.ramp_rect()]
    else:
        x_range, z_range, pieces = COURSE_X, COURSE_Z, []
    state.arena = Arena.build(state.terrain, x_range, z_range, crowd_position(0, 1), leg, pieces)


def crowd_position(i: int, count: int, spacing: float = 1.0) -> tuple[float, float]:
    """World ``(x, z)`` of walker ``i`` of ``count``: rows of up to 7 across the course (14 m at most),
    staggered, ``spacing`` times a person's distances apart (:func:`model_spacing`).

    The first walker (the one the camera follows until the user selects one) is nearest the side
    camera (+z).
    """
    across = max(1, min(count, 7, int(14.0 / (1.3 * spacing)) + 1))  # a row spans at most 14 m
    row, col = divmod(i, across)
    return START_X - spacing * (1.8 * row - 0.45 * (col % 2)), spacing * (0.5 * (across - 1) - col) * 1.3


def model_spacing(model: Model) -> float:
    """How far apart walkers of ``model`` stand, in shares of a person's distances: its height over the
    shipped adult's 1.75 m, never less (RobotExpressive, authored 4.5 m tall, stood in its neighbours)."""
    low, high = model.bounds()
    return max(1.0, float(high[1] - low[1]) / 1.75)


def spawn_crowd(state: DemoState, count: int) -> None:
    """Spawn ``count`` walkers in rows across the course, cycling through the presets."""
    names = sorted(presets())
    spacing = model_spacing(state.model)
    for i in range(count):
        x, z = crowd_position(i, count, spacing)
        if spawn_at(state, x, z, preset_name=names[(i + 1) % len(names)] if i else "normal") is None:
            return
    show_walkers(state)


def show_walkers(state: DemoState) -> None:
    """Pose every walker now, so that walkers spawned while paused are drawn before the next step."""
    if state.gait is not None:
        gait_systems.gait_world().write_poses()


def spawn_near(state: DemoState, x: float, z: float) -> int | None:
    """Spawn a walker at the free, reachable place nearest world ``(x, z)`` (:meth:`Arena.free_spot`:
    never inside another walker, over the void or on a wall); None (and a message) when there is none."""
    points = walker_ground_points(state)
    others = [] if points is None else [(float(p[0]), float(p[2])) for p in points]
    spot = state.arena.free_spot(x, z, others) if state.arena is not None else (x, z)
    if spot is None:
        state.message = "no room to spawn a walker there (the ground's edge, a wall or other walkers)"
        return None
    entity = spawn_at(state, *spot)
    show_walkers(state)
    return entity


def spawn_at(state: DemoState, x: float, z: float, heading: float = 0.0,
             preset_name: str = "normal", params: GaitParams | None = None) -> int | None:
    """Spawn a walker of ``state.model`` at world ``(x, z)``; None (and a message) if the gait refuses it."""
    params = params if params is not None else presets().get(preset_name, GaitParams())
    try:
        entity = gait_systems.spawn_walker(state.model, params=params, position=(float(x), float(z)),
                                           heading=float(heading))
    except (KeyError, ValueError, TypeError) as exc:
        state.message = f"cannot walk {state.model_name}: {' '.join(str(exc).split())}"
        return None
    state.walkers.append(entity)
    state.params[entity] = params
    state.preset[entity] = preset_name
    return entity


def despawn(state: DemoState, entity: int) -> None:
    """Remove a walker (and the selection if it was selected)."""
    if entity not in state.params:
        return
    gait_systems.despawn_walker(entity)
    state.walkers.remove(entity)
    state.params.pop(entity)
    state.preset.pop(entity, None)
    if state.selected == entity:
        state.selected = None
        state.plots.clear()


def select_walker(state: DemoState, entity: int | None) -> None:
    """Select a walker (None clears the selection) and restart the plots."""
    if entity is not None and entity not in state.params:
        raise DemoError(f"no walker {entity}")
    if entity != state.selected:
        state.plots.clear()
    state.selected = entity


def edited_walkers(state: DemoState) -> list[int]:
    """The walkers a slider or preset changes: all of them, or the selected one (all while nothing is
    selected)."""
    if state.edit_all or state.selected is None:
        return list(state.walkers)
    return [state.selected]


def shown_params(state: DemoState) -> GaitParams:
    """The parameters the sliders show (the selected walker's, else the first walker's, else defaults)."""
    for entity in (state.selected, *state.walkers):
        if entity is not None and entity in state.params:
            return state.params[entity]
    return GaitParams()


def apply_slider(state: DemoState, name: str, value: float) -> float:
    """What a parameter slider does: clamp ``value`` to its range and give it to the edited walkers.

    Moving ``speed`` re-derives every speed-dependent field from the walker's
    preset (GAIT_SPEC §12); any other field is set alone.

    Returns:
        The clamped value applied.

    Raises:
        DemoError: an unknown parameter name or a value that is not a finite number.
    """
    ranges = gait_systems.param_ranges()
    if name not in ranges:
        raise DemoError(f"unknown gait parameter {name!r}")
    low, high = ranges[name]
    if not math.isfinite(float(value)):
        raise DemoError(f"gait parameter {name!r} must be a finite number, got {value!r}")
    value = float(min(max(float(value), low), high))
    for entity in edited_walkers(state):
        if name == "speed":
            new = gait_systems.preset_for_speed(state.preset.get(entity, "normal"), value)
        else:
            new = dataclasses.replace(state.params[entity], **{name: value})
        gait_systems.set_params(entity, new)
        state.params[entity] = new
    return value


def apply_preset(state: DemoState, name: str) -> None:
    """Give the edited walkers the preset ``name``."""
    table = presets()
    if name not in table:
        raise DemoError(f"no preset {name!r}; presets are {sorted(table)}")
    _give_params(state, table[name], name)


def _give_params(state: DemoState, params: GaitParams, preset_name: str | None = None) -> None:
    """Set ``params`` on every edited walker (and the preset its speed slider derives from)."""
    for entity in edited_walkers(state):
        gait_systems.set_params(entity, params)
        state.params[entity] = params
        if preset_name is not None:
            state.preset[entity] = preset_name


def save_reported(state: DemoState, path: str, save: Callable[[], None],
                  errors: type[Exception] | tuple[type[Exception], ...]) -> bool:
    """Run ``save()`` (which writes ``path``) and say the outcome in ``message``; False on ``errors``."""
    try:
        save()
    except errors as exc:
        state.message = str(exc)
        return False
    state.message = f"saved {path}"
    return True


def save_preset_file(state: DemoState, path: str) -> bool:
    """Save the parameters the sliders show to a preset file; on failure the error goes to ``message``."""
    return save_reported(state, path, lambda: save_preset(path, shown_params(state)), PresetFileError)


def load_preset_file(state: DemoState, path: str) -> bool:
    """Give the edited walkers the parameters of a preset file; on failure the error goes to ``message``."""
    try:
        params = load_preset(path)
    except PresetFileError as exc:
        state.message = str(exc)
        return False
    _give_params(state, params)
    state.message = f"loaded {path}"
    return True


def restart_crowd(state: DemoState) -> None:
    """Despawn every walker and spawn it again with ``state.model`` (same place across, start of course)."""
    old = [(state.params[e], state.preset[e]) for e in state.walkers]
    chosen = state.walkers.index(state.selected) if state.selected in state.walkers else None
    for entity in list(state.walkers):
        despawn(state, entity)
    state.plots.clear()
    spacing = model_spacing(state.model)
    for i, (params, preset_name) in enumerate(old):
        spawn_at(state, *crowd_position(i, len(old), spacing), preset_name=preset_name, params=params)
    if chosen is not None and chosen < len(state.walkers):  # the selection stays with its place
        select_walker(state, state.walkers[chosen])
    show_walkers(state)


def switch_model(state: DemoState, name_or_path: str) -> bool:
    """Use another model for every walker; on failure keep the old one and put the error in ``message``."""
    try:
        model = resolve_model(name_or_path)
        build_gait_rig(model)  # can it walk, mapped as spawn_walker maps it? (before the crowd is replaced)
    except (DemoError, ValueError) as exc:
        state.message = f"cannot walk {name_or_path}: {' '.join(str(exc).split())}"
        return False
    state.model, state.model_name = model, name_or_path
    state.message = ""
    build_arena(state)  # legs of another length reach other ground
    restart_crowd(state)
    return True


def switch_terrain(state: DemoState, kind: str, seed: int | None = None,
                   roughness: float | None = None) -> None:
    """Use another terrain; walkers are placed again at the course start."""
    seed = state.seed if seed is None else int(seed)
    roughness = state.roughness if roughness is None else float(roughness)
    state.terrain = make_terrain(kind, seed, roughness)
    state.terrain_kind, state.seed, state.roughness = kind, seed, roughness
    gait_systems.install_gait_systems(state.terrain)  # same world: swaps the terrain
    build_arena(state)
    restart_crowd(state)


def pose_batches(state: DemoState) -> list:
    """The gait's poses of the demo's world (``gait_systems.walker_poses()``)."""
    return gait_systems.walker_poses()


def walker_ground_points(state: DemoState) -> Array | None:
    """Root (hips) positions ``(W, 3)`` of ``state.walkers`` in order, or None with no walkers."""
    if not state.walkers:
        return None
    out = np.zeros((len(state.walkers), 3))
    order = {e: i for i, e in enumerate(state.walkers)}
    for batch in pose_batches(state):
        for k, entity in enumerate(np.asarray(batch.entities).tolist()):
            if entity in order:
                out[order[entity]] = np.asarray(batch.joint_ws[k, 0, :3, 3], dtype=float)
    return out


LOD_FROM_WALKERS = 1500
"""Crowds of this many walkers or more get level of detail (:func:`update_lod`): below it the level
of detail's own cost outweighs what it saves, now that the kernels are compiled
(``python -m benchmarks.crowd --no-render --frames 150 --counts 1000 2000 --lod-also``: medians
8.3 / 14.9 ms without, 8.3 / 12.8 ms with, and a worse 95th percentile with it at 1,000)."""

LOD_NEAR = 15.0
"""Distance (m) from the camera's look-at point within which walkers keep full detail."""


def update_lod(state: DemoState, listener_xz: tuple[float, float]) -> None:
    """Level of detail on for crowds of :data:`LOD_FROM_WALKERS` or more, centred on ``listener_xz``
    (world ``(x, z)``, the camera's look-at point), off for smaller ones: far walkers are then
    simulated at most every 8th frame (:class:`gait_systems.LodSettings`' defaults)."""
    if state.gait is None:
        return
    crowd = len(state.walkers) >= LOD_FROM_WALKERS
    lod = gait_systems.gait_world().lod  # the world's own (a terrain switch reinstalls the gait)
    if crowd and lod is None:
        gait_systems.set_lod(gait_systems.LodSettings(near_distance=LOD_NEAR), listener=listener_xz)
    elif crowd:
        gait_systems.set_lod_listener(listener_xz)
    elif lod is not None:
        gait_systems.set_lod(None)


def wrap_walkers(state: DemoState) -> None:
    """Walkers near the end of the course start again at its beginning (same z, parameters and preset)."""
    points = walker_ground_points(state)
    if points is None:
        return
    for entity, p in zip(list(state.walkers), points, strict=True):
        if p[0] > COURSE_X[1] - WRAP_MARGIN or abs(p[2]) > COURSE_Z[1] - 1.0:
            params, preset_name = state.params[entity], state.preset[entity]
            was_selected = state.selected == entity
            despawn(state, entity)
            new = spawn_at(state, START_X, float(np.clip(p[2], COURSE_Z[0] + 2, COURSE_Z[1] - 2)),
                           preset_name=preset_name, params=params)
            if was_selected and new is not None:
                select_walker(state, new)
