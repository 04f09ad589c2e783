"""Scenes saved as JSON: terrain settings and walkers (model, place, heading, parameters); no GL.

A scene file is ``{"format_version": 1, "terrain": {...}, "walkers": [{"model": name,
"position": [x, z], "heading": h, "preset": name or null, "params": {field: value}}]}``.
``terrain`` holds the game's own terrain settings (names to numbers, strings
or booleans; this module does not interpret them). Files are written
atomically (a temporary file beside the target, then a rename) from a scene
checked first, so a failed or refused save leaves the old file as it was;
loading checks every key and names the first bad one
(``walkers[2].params.step_length``). :func:`capture_scene` reads the current
esper world's walkers; :func:`spawn_scene` spawns a scene's walkers.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields

import esper

from engine.assets.model import Model
from engine.assets.png import write_bytes_atomically
from gait_systems.components import GaitParamsComponent, WalkerModel
from gait_systems.params import GaitParams
from gait_systems.world import gait_world, probe, spawn_walker

FORMAT_VERSION = 1

MAX_WALKERS = 100_000
"""Most walkers a scene file may hold (a bigger count is refused before anything is built)."""

_SCALARS = (bool, int, float, str)


class SceneFileError(ValueError):
    """A scene that cannot be saved or loaded; the message names the file and the key."""


@dataclass(frozen=True)
class WalkerSpec:
    """One walker of a scene (world space, metres, radians).

    Attributes:
        model: character name or model path the game resolves.
        position: world ``(x, z)``.
        heading: walking direction about +Y (0 walks toward +X).
        params: its walking parameters.
        preset: name of the preset it started from, or None.
    """

    model: str
    position: tuple[float, float]
    heading: float
    params: GaitParams
    preset: str | None = None


@dataclass(frozen=True)
class Scene:
    """Terrain settings and walkers.

    Attributes:
        terrain: the game's terrain settings (name -> number, string or bool).
        walkers: the walkers.
    """

    terrain: Mapping[str, bool | int | float | str] = field(default_factory=dict)
    walkers: tuple[WalkerSpec, ...] = ()


def scene_to_json(scene: Scene) -> dict:
    """The JSON object of ``scene`` (checked: a ValueError names a bad key)."""
    data = {"format_version": FORMAT_VERSION, "terrain": dict(scene.terrain),
            "walkers": [{"model": w.model, "position": [float(w.position[0]), float(w.position[1])],
                         "heading": float(w.heading), "preset": w.preset, "params": w.params.to_dict()}
                        for w in scene.walkers]}
    scene_from_json(data)
    return data


def scene_from_json(data: object) -> Scene:
    """Check a scene file's JSON object and build the :class:`Scene` (ValueError naming the key)."""
    obj = _object(data, "the file")
    version = obj.get("format_version")
    if version != FORMAT_VERSION:
        raise ValueError(f"format_version: expected {FORMAT_VERSION}, got {version!r}")
    _only(obj, "the file", {"format_version", "terrain", "walkers"})
    terrain = _object(obj.get("terrain", {}), "terrain")
    for key, value in terrain.items():
        if not isinstance(value, _SCALARS) or (isinstance(value, float) and not math.isfinite(value)):
            raise ValueError(f"terrain.{key}: expected a finite number, string or bool, got {value!r}")
    walkers = obj.get("walkers", [])
    if not isinstance(walkers, list):
        raise ValueError(f"walkers: expected a list, got {type(walkers).__name__}")
    if len(walkers) > MAX_WALKERS:
        raise ValueError(f"walkers: {len(walkers)} walkers, at most {MAX_WALKERS}")
    return Scene(dict(terrain), tuple(_walker(w, f"walkers[{i}]") for i, w in enumerate(walkers)))


def save_scene(path: str | os.PathLike[str], scene: Scene) -> None:
    """Write ``scene`` to ``path`` atomically; a refused scene or a failed write leaves the old file.

    Raises:
        SceneFileError: a bad value in ``scene`` (naming its key) or a folder that cannot be written.
    """
    path = os.fspath(path)
    try:
        text = json.dumps(scene_to_json(scene), indent=2, sort_keys=True, allow_nan=False) + "\n"
    except ValueError as exc:
        raise SceneFileError(f"scene file {path}: not saved, {exc}") from None
    try:
        write_bytes_atomically(path, text.encode("utf-8"))
    except OSError as exc:
        raise SceneFileError(f"scene file {path}: cannot write it ({exc.strerror or exc})") from None


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read and check a scene file written by :func:`save_scene`.

    Raises:
        SceneFileError: missing or unreadable file, not JSON, another format
            version, or a bad key (the message names the file and the key).
    """
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f, parse_constant=_refuse_constant)
    except OSError as exc:
        raise SceneFileError(f"scene file {path}: cannot read it ({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise SceneFileError(f"scene file {path}: not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise SceneFileError(f"scene file {path}: not JSON ({exc.msg} at line {exc.lineno})") from None
    except RecursionError:
        raise SceneFileError(f"scene file {path}: JSON nested too deeply") from None
    except ValueError as exc:
        raise SceneFileError(f"scene file {path}: {exc}") from None
    try:
        return scene_from_json(data)
    except ValueError as exc:
        raise SceneFileError(f"scene file {path}: {exc}") from None


def capture_scene(model_name: Callable[[Model], str], terrain: Mapping[str, bool | int | float | str],
                  presets: Mapping[int, str] | None = None, entities: Sequence[int] | None = None) -> Scene:
    """Walkers of the current esper world as a scene, each where its hips are now.

    Args:
        model_name: model -> the name or path the game resolves it by again.
        terrain: the game's terrain settings.
        presets: entity -> preset name, where known.
        entities: the walkers to save, in this order (default: all, in pool order).
    """
    chosen = [int(e) for e in gait_world().pool.view("entity")] if entities is None else entities
    walkers = []
    for entity in chosen:
        snapshot = probe(entity)
        root = snapshot.root_ws
        walkers.append(WalkerSpec(model_name(esper.component_for_entity(entity, WalkerModel).model),
                                  (float(root[0]), float(root[2])), snapshot.heading,
                                  esper.component_for_entity(entity, GaitParamsComponent).params,
                                  (presets or {}).get(entity)))
    return Scene(dict(terrain), tuple(walkers))


def spawn_scene(scene: Scene, resolve_model: Callable[[str], Model]) -> list[int]:
    """Spawn every walker of ``scene`` in the current world (models resolved once per name)."""
    models: dict[str, Model] = {}
    entities = []
    for spec in scene.walkers:
        if spec.model not in models:
            models[spec.model] = resolve_model(spec.model)
        entities.append(spawn_walker(models[spec.model], spec.params, spec.position, spec.heading))
    return entities


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number JSON allows")


def _object(value: object, where: str) -> dict:
    if not isinstance(value, dict):
        raise ValueError(f"{where}: expected a JSON object, got {type(value).__name__}")
    return value


def _only(obj: dict, where: str, allowed: set[str]) -> None:
    unknown = sorted(set(obj) - allowed)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed are {sorted(allowed)}")


def _number(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _walker(value: object, where: str) -> WalkerSpec:
    obj = _object(value, where)
    _only(obj, where, {"model", "position", "heading", "preset", "params"})
    for key in ("model", "position", "params"):
        if key not in obj:
            raise ValueError(f"{where}.{key}: missing")
    model = obj["model"]
    if not isinstance(model, str) or not model:
        raise ValueError(f"{where}.model: expected a model name or path, got {model!r}")
    position = obj["position"]
    if not isinstance(position, list) or len(position) != 2:
        raise ValueError(f"{where}.position: expected [x, z], got {position!r}")
    x, z = (_number(v, f"{where}.position[{i}]") for i, v in enumerate(position))
    preset = obj.get("preset")
    if preset is not None and not isinstance(preset, str):
        raise ValueError(f"{where}.preset: expected a preset name or null, got {preset!r}")
    params = _object(obj["params"], f"{where}.params")
    names = {f.name for f in fields(GaitParams)}
    _only(params, f"{where}.params", names)
    values = {name: _number(v, f"{where}.params.{name}") for name, v in params.items()}
    try:
        gait_params = GaitParams(**values)  # checked when made
    except ValueError as exc:
        raise ValueError(f"{where}.params: {exc}") from None
    heading = _number(obj.get("heading", 0.0), f"{where}.heading")
    return WalkerSpec(model, (x, z), heading, gait_params, preset)
