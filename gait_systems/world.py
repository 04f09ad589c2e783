"""The public entry points: install the gait systems, spawn walkers, read poses and probes.

One :class:`gait_systems.state.GaitWorld` (a walker pool, the terrain and the stage processors)
belongs to each esper world, keyed by ``esper.current_world``, so
``esper.switch_world`` switches walkers too. Positions are world space
(:mod:`engine` convention: Y up, heading 0 walks toward +X).
"""

from __future__ import annotations

import math

import esper
import numpy as np

from engine.assets.model import Model
from engine.terrain.base import GroundHeight
from engine.terrain.checked import CheckedGround
from gait_systems.components import GaitParamsComponent, Walker, WalkerModel
from gait_systems.footsteps import MAX_UNREAD, FootstepQueue
from gait_systems.frame import GAIT_PRIORITY, GaitSystem
from gait_systems.outputs import PoseBatch, WalkerProbe
from gait_systems.params import GaitParams
from gait_systems.pool import FootstepEvent
from gait_systems.processors import GAIT_PIPELINE
from gait_systems.state import _WORLDS, GaitWorld, gait_world

Array = np.ndarray

__all__ = ["FootstepEvent", "GaitWorld", "PoseBatch", "WalkerProbe", "despawn_walker", "footstep_events",
           "footstep_queue", "gait_world", "install_gait_systems", "probe", "set_params", "spawn_walker",
           "walker_poses"]


def install_gait_systems(terrain: GroundHeight) -> GaitWorld:
    """Add the walk to esper's current world: one processor, :class:`gait_systems.frame.GaitSystem`, at
    priority :data:`gait_systems.frame.GAIT_PRIORITY`, running the stages of :data:`GAIT_PIPELINE`.

    ``terrain`` is anything with a vectorised ``height(x, z)``: numpy arrays of world x and z of
    one shape in, the ground heights in metres of that shape out, all finite. That is the only
    method the walk calls, and what it returns is checked at every call
    (:class:`engine.terrain.TerrainError` names the method and the first bad point). A
    ``normal(x, z)`` is needed only to draw the ground with :class:`engine.render.scene.SceneRenderer`.
    Installing again in the same world swaps the terrain and keeps the walkers.

    Raises:
        TypeError: ``terrain`` has no ``height`` method.
    """
    ground = CheckedGround(terrain)  # TypeError naming what is missing
    name = esper.current_world
    gait = _WORLDS.get(name)
    if gait is not None and esper.get_processor(GaitSystem) is not None:
        gait.ground = ground
        return gait
    gait = GaitWorld(terrain)
    gait.stages = [cls(gait) for cls in GAIT_PIPELINE]
    if esper.get_processor(GaitSystem) is not None:
        esper.remove_processor(GaitSystem)
    esper.add_processor(GaitSystem(gait), priority=GAIT_PRIORITY)
    _WORLDS[name] = gait
    return gait


def spawn_walker(model: Model, params: GaitParams | None = None, position: tuple[float, float] = (0.0, 0.0),
                 heading: float = 0.0, joint_map: dict[str, str] | None = None) -> int:
    """Create a walker entity standing on the terrain at ``position`` = world (x, z), already in gait.

    Args:
        model: any humanoid: the canonical joint names, or another rig mapped
            automatically (:func:`gait_systems.rig_mapping.joint_map_for`, once per model).
        params: walking parameters (default ``GaitParams()``, the normal walk).
        position: world ``(x, z)`` of the walker's start (the pelvis starts above it).
        heading: walking direction about +Y, radians (0 walks toward +X).
        joint_map: canonical joint name -> model joint name, overriding the automatic mapping.

    Returns:
        The entity.

    Raises:
        ValueError: bad position/heading/params or a model lacking joints.
        TypeError: model or params of the wrong type.
    """
    gait = gait_world()
    if not isinstance(model, Model):
        raise TypeError(f"spawn_walker: model must be an engine.assets.Model, got {type(model).__name__}")
    params = GaitParams() if params is None else params
    if not isinstance(params, GaitParams):
        raise TypeError(f"spawn_walker: params must be GaitParams, got {type(params).__name__}")
    params.validate()
    try:
        x, z = (float(v) for v in position)
    except (TypeError, ValueError):
        raise ValueError(f"spawn_walker: position must be (x, z), got {position!r}") from None
    if not (math.isfinite(x) and math.isfinite(z)):
        raise ValueError(f"spawn_walker: position must be finite (x, z) metres, got {position!r}")
    try:
        heading = float(heading)
    except (TypeError, ValueError):
        raise ValueError(f"spawn_walker: heading must be a number (radians about +Y), "
                         f"got {heading!r}") from None
    if not math.isfinite(heading):
        raise ValueError(f"spawn_walker: heading must be finite (radians about +Y), got {heading!r}")
    model_id, rig = gait.rig_for(model, joint_map)
    entity = esper.create_entity(GaitParamsComponent(params), WalkerModel(model))
    slot = gait.spawn(entity, model_id, rig, params, (x, z), heading)
    esper.add_component(entity, Walker(slot))
    gait.write_poses()
    return entity


def despawn_walker(entity: int) -> None:
    """Remove a walker (its entity is deleted at once)."""
    gait_world().despawn(entity)


def set_params(entity: int, params: GaitParams) -> None:
    """Change a walker's parameters while it walks, with no jump.

    Curves blend the change in from their next segment; steps already planned
    finish as planned; lean, arm spread and elbow limit move toward their new
    values at a bounded rate.

    Raises:
        ValueError: a field out of range (naming it and its range) or not a walker.
    """
    gait_world().set_params(entity, params)


def probe(entity: int) -> WalkerProbe:
    """World-space snapshot of a walker after the last ``esper.process``."""
    return gait_world().probe(entity)


def walker_poses() -> list[PoseBatch]:
    """One :class:`PoseBatch` per model in use, as written by the last ``esper.process`` (no work)."""
    return gait_world().poses


def footstep_events() -> list[FootstepEvent]:
    """Heel strikes and toe offs since the last call (returned and cleared), however many
    ``esper.process`` calls and sub-steps ran between two calls: none is lost.

    This is the world's default :class:`~gait_systems.footsteps.FootstepQueue`; a game where two
    systems want every event (sounds and dust, say) gives each its own :func:`footstep_queue`.
    """
    return gait_world().footsteps.default.read()


def footstep_queue(max_unread: int = MAX_UNREAD) -> FootstepQueue:
    """A new queue receiving every footstep event of esper's current world from now on, kept until
    its :meth:`~gait_systems.footsteps.FootstepQueue.read` (``close()`` unsubscribes it).

    Args:
        max_unread: most events held unread; beyond it the oldest are dropped and counted in
            ``queue.dropped``.
    """
    return gait_world().footsteps.subscribe(max_unread)
