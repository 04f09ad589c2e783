"""The demo's scenes saved and loaded: its terrain settings and walkers as a :mod:`gait_systems.scene` file.

The terrain is ``{"kind": one of TERRAIN_KINDS, "seed": int >= 0, "roughness": [0, 1]}``; every walker
uses the demo's one model. A file that does not load, names another terrain or
mixes models, or whose model cannot be loaded, leaves the demo as it was (the
reason goes to ``state.message``); only a file fully checked replaces the crowd.
"""

from __future__ import annotations

from gait_systems.scene import Scene, SceneFileError, capture_scene, load_scene, save_scene
from game_demo import state as actions
from game_demo.terrains import TERRAIN_KINDS


def demo_scene(state: actions.DemoState) -> Scene:
    """The demo's terrain settings and walkers (where each is now) as a scene."""
    terrain = {"kind": state.terrain_kind, "seed": int(state.seed), "roughness": float(state.roughness)}
    return capture_scene(lambda _model: state.model_name, terrain, state.preset, state.walkers)


def save_scene_file(state: actions.DemoState, path: str) -> bool:
    """Save the demo's scene to ``path`` atomically; on failure the error goes to ``message``."""
    return actions.save_reported(state, path, lambda: save_scene(path, demo_scene(state)), SceneFileError)


def load_scene_file(state: actions.DemoState, path: str) -> bool:
    """Replace the demo's terrain and walkers by the scene in ``path``; on failure the error goes to
    ``message`` and nothing changes."""
    try:
        scene = load_scene(path)
        kind, seed, roughness = _terrain_settings(scene, path)
        names = sorted({w.model for w in scene.walkers})
        if len(names) > 1:
            raise SceneFileError(f"scene file {path}: walkers[*].model: the demo walks one model, "
                                 f"got {names}")
        model = actions.resolve_model(names[0]) if names else state.model
    except (SceneFileError, actions.DemoError) as exc:
        state.message = " ".join(str(exc).split())
        return False
    for entity in list(state.walkers):
        actions.despawn(state, entity)
    if names:
        state.model, state.model_name = model, names[0]
    actions.switch_terrain(state, kind, seed, roughness)
    for spec in scene.walkers:
        actions.spawn_at(state, spec.position[0], spec.position[1], spec.heading,
                         spec.preset or "normal", spec.params)
    actions.select_walker(state, state.walkers[0] if state.walkers else None)
    state.message = f"loaded {path}"
    return True


def _terrain_settings(scene: Scene, path: str) -> tuple[str, int, float]:
    terrain = scene.terrain
    kind, seed, roughness = terrain.get("kind"), terrain.get("seed", 1), terrain.get("roughness", 0.5)
    if kind not in TERRAIN_KINDS:
        raise SceneFileError(f"scene file {path}: terrain.kind: expected one of {TERRAIN_KINDS}, "
                             f"got {kind!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SceneFileError(f"scene file {path}: terrain.seed: expected an integer >= 0, got {seed!r}")
    if isinstance(roughness, bool) or not isinstance(roughness, (int, float)) or not 0.0 <= roughness <= 1.0:
        raise SceneFileError(f"scene file {path}: terrain.roughness: expected a number in [0, 1], "
                             f"got {roughness!r}")
    return kind, seed, float(roughness)
