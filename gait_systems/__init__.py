"""Procedural walking as esper systems: Bézier gait phases, two-bone IK, pelvis, trunk and arms.

Public entry points (all act on esper's current world):

* :func:`install_gait_systems` (terrain) adds the walk as one esper processor
  (:class:`GaitSystem`, priority :data:`GAIT_PRIORITY`) running the stages of
  :data:`GAIT_PIPELINE` for each sub-step of a frame;
* :func:`spawn_walker` / :func:`despawn_walker`;
* :class:`WalkIntent` / :class:`PathFollower` components steer a walker (``esper.add_component``);
* :class:`GaitParams`, :func:`param_ranges`, :data:`presets`, :data:`run_presets`, :func:`set_params`;
* :func:`probe` (one walker's joints, heels, toes, phases, contacts);
* :func:`walker_transforms` (every walker's root, heading, speed and phases as arrays, cheaply);
* :func:`footstep_events` / :func:`footstep_queue` (heel strikes and toe offs as data, each kept
  until read);
* :func:`walker_poses` (per model: entities and world matrices of all joints);
* :func:`set_lod` / :class:`LodSettings` / :func:`set_lod_listener`: level of detail for crowds;
* :func:`set_threads`: the opt-in threaded mode (the crowd steering's kernels on several cores,
  results identical);
* :func:`export_motion` (bake a walker's motion into a glTF 2.0 clip, in a scratch copy of the world);
* :mod:`gait_systems.scene` (scenes as JSON files), :mod:`gait_systems.rig_mapping` (any humanoid).

Units: metres, seconds; headings radians about +Y (0 walks toward +X); the angles of
:class:`GaitParams` degrees. ``docs/YOUR_OWN_GAME.md`` is the guide for a game of your own.

Does not import pyglet's GL or window modules: it runs and is tested without a display.
"""

from engine.maths.compiled import set_threads
from gait_systems import frame, processors, rig_mapping, scene
from gait_systems.components import GaitParamsComponent, PathFollower, WalkerModel, WalkIntent
from gait_systems.export import export_motion
from gait_systems.footsteps import FootstepQueue
from gait_systems.frame import GaitSystem, StageTimes
from gait_systems.lod import LodSettings, set_lod, set_lod_listener
from gait_systems.params import RUN_PRESET_DIR, GaitParams, load_presets, param_ranges, preset_for_speed
from gait_systems.pool import FootstepEvent
from gait_systems.walker_arrays import WalkerTransforms, walker_transforms
from gait_systems.world import (
    GaitWorld,
    PoseBatch,
    WalkerProbe,
    despawn_walker,
    footstep_events,
    footstep_queue,
    gait_world,
    install_gait_systems,
    probe,
    set_params,
    spawn_walker,
    walker_poses,
)

GAIT_PIPELINE = processors.GAIT_PIPELINE
"""The gait stages in run order, the clock first and the poses last; :class:`GaitSystem` runs them.
A game's own processors go above :data:`GAIT_PRIORITY` (they write intents, spawn, despawn) or below
it (they read poses, walker_transforms and footstep queues): docs/YOUR_OWN_GAME.md."""

GAIT_PRIORITY = frame.GAIT_PRIORITY
"""esper priority of the walk (:class:`GaitSystem`): a game's processors above it run before the whole
walk of a frame, those below it after."""

presets: dict[str, GaitParams] = load_presets()
"""Named walks (normal, stroll, brisk, elderly, confident, weary), from ``presets/*.json``."""

run_presets: dict[str, GaitParams] = load_presets(RUN_PRESET_DIR)
"""Named runs (jog, run, sprint), from ``presets/run/*.json``: past the run speed, a walker given one runs."""

__all__ = [
    "GAIT_PIPELINE",
    "GAIT_PRIORITY",
    "FootstepEvent",
    "FootstepQueue",
    "GaitParams",
    "GaitParamsComponent",
    "GaitSystem",
    "GaitWorld",
    "LodSettings",
    "PathFollower",
    "PoseBatch",
    "StageTimes",
    "WalkIntent",
    "WalkerModel",
    "WalkerProbe",
    "WalkerTransforms",
    "despawn_walker",
    "export_motion",
    "footstep_events",
    "footstep_queue",
    "gait_world",
    "install_gait_systems",
    "param_ranges",
    "preset_for_speed",
    "presets",
    "run_presets",
    "probe",
    "rig_mapping",
    "scene",
    "set_lod",
    "set_lod_listener",
    "set_params",
    "set_threads",
    "spawn_walker",
    "walker_poses",
    "walker_transforms",
]
