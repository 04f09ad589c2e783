"""Bake a walker's motion into a glTF 2.0 animation or a BVH file that other tools can play.

:func:`export_motion` runs a scratch copy of the esper world forward at a fixed step
(:func:`gait_systems.scratch.scratch_copy`: same terrain, every walker as it is now, the
gait stages only), records the walker's joint world matrices each frame (the same matrices the renderer
skins with, :func:`gait_systems.walker_poses`), and writes them: ``.glb`` /
``.gltf`` as the model with the clip of local joint transforms
(:func:`engine.assets.gltf_writer.write_gltf`), ``.bvh`` as the model's skeleton
with Euler rotations per frame (:func:`engine.assets.bvh_writer.write_bvh`).
Root joints carry the walker's world placement, so the clip walks through the
scene as the game showed it. The game's world is left as it was: its walkers, clock,
processors and footstep queues.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import esper
import numpy as np

from engine.assets.bvh_writer import write_bvh
from engine.assets.gltf_writer import write_gltf
from engine.skeleton import Skeleton
from gait_systems.components import WalkerModel
from gait_systems.scratch import scratch_copy
from gait_systems.world import gait_world, walker_poses

Array = np.ndarray

FORMATS = (".glb", ".gltf", ".bvh")
"""File extensions :func:`export_motion` writes."""

MAX_FRAMES = 100_000
"""Most frames one export may bake (about 55 minutes at 30 fps)."""


@dataclass(frozen=True, eq=False)
class ExportedMotion:
    """What :func:`export_motion` wrote.

    Attributes:
        path: the file.
        times: ``(F,)`` key times, seconds from the start of the clip.
        joint_ws: ``(F, J, 4, 4)`` world matrices of every model joint at each key.
    """

    path: str
    times: Array
    joint_ws: Array


def export_motion(entity: int, path: str | os.PathLike[str], seconds: float,
                  fps: float = 30) -> ExportedMotion:
    """Simulate ``entity`` forward in a scratch copy of its world and write its model with the baked
    walk to ``path``; the game's world does not move.

    The first key is the walker's pose now; then the copy steps ``round(seconds * fps)``
    times by ``1 / fps`` with the gait stages only: the same terrain, every other walker
    walking on from where it is (they avoid each other as in the game), each walker's
    :class:`WalkIntent` / :class:`PathFollower` as it stands now. The game's own processors
    do not run in the copy, and the game's walkers, clock, processors and footstep events
    are exactly as before the call.

    Args:
        entity: a walker of esper's current world.
        path: ``.glb``, ``.gltf`` (with a ``.bin`` beside it) or ``.bvh`` (skeleton and motion
            only; ZXY Euler degrees, model units).
        seconds: clip length, > 0.
        fps: keys per second, > 0.

    Returns:
        The key times and joint world matrices written (for checks).

    Raises:
        ValueError: not a walker, seconds/fps not positive and finite, too many
            frames, or a file extension not in :data:`FORMATS` (named in the message).
    """
    seconds, fps = float(seconds), float(fps)
    if not (math.isfinite(seconds) and seconds > 0):
        raise ValueError(f"export_motion: seconds must be positive and finite, got {seconds}")
    if not (math.isfinite(fps) and fps > 0):
        raise ValueError(f"export_motion: fps must be positive and finite, got {fps}")
    steps = max(1, round(seconds * fps))
    if steps + 1 > MAX_FRAMES:
        raise ValueError(f"export_motion: {steps + 1} frames exceed the limit of {MAX_FRAMES}")
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in FORMATS:
        raise ValueError(f"export_motion: {path}: unknown extension {ext or '(none)'!r}; "
                         f"use one of {', '.join(FORMATS)}")
    gait_world().slot_of(entity)
    model = esper.component_for_entity(entity, WalkerModel).model
    with scratch_copy():
        frames = [_joint_ws(entity)]
        for _ in range(steps):
            esper.process(1.0 / fps)
            frames.append(_joint_ws(entity))
    joint_ws = np.stack(frames)
    times = np.arange(steps + 1) / fps
    if ext == ".bvh":
        write_bvh(model.skeleton, path, joint_ws, 1.0 / fps)
    else:
        write_gltf(model, path, times=times, local_ls=local_from_global(model.skeleton, joint_ws),
                   animation_name="walk", generator="pyglet-gait gait_systems.export_motion")
    return ExportedMotion(os.fspath(path), times, joint_ws)


def local_from_global(skeleton: Skeleton, joint_ws: Array) -> Array:
    """Local joint transforms ``(..., J, 4, 4)`` from world ones ``joint_ws`` ``(..., J, 4, 4)``.

    ``local = inverse(parent_ws) @ joint_ws``; roots keep their world matrix.
    """
    joint_ws = np.asarray(joint_ws, dtype=float)
    local = joint_ws.copy()
    child = np.nonzero(skeleton.parents >= 0)[0]
    parent_ws = joint_ws[..., skeleton.parents[child], :, :]
    local[..., child, :, :] = np.linalg.inv(parent_ws) @ joint_ws[..., child, :, :]
    return local


def _joint_ws(entity: int) -> Array:
    """``(J, 4, 4)`` world matrices of ``entity``'s joints from the last processed frame."""
    for batch in walker_poses():
        rows = np.nonzero(batch.entities == entity)[0]
        if rows.size:
            return np.asarray(batch.joint_ws[rows[0]], dtype=float)
    raise ValueError(f"export_motion: walker {entity} has no pose (was it despawned?)")
