"""Level of detail for crowds (issue 8): distant walkers cost less, near ones are unchanged.

The game sets a listener point (usually the camera's ground point) with
:func:`set_lod` / :func:`set_lod_listener`. A walker whose hips are farther
than :attr:`LodSettings.near_distance` from it (horizontal distance) is *far*:

* its limbs are re-posed only every :attr:`LodSettings.far_pose_interval`
  frames (each far walker on its own frame, by entity, so no frame re-poses
  all of them); between those frames its last pose moves with its hips, which
  are simulated every frame, so it glides at full rate and does not stutter
  across the ground;
* its swing planning adapts the foot's path to the terrain on
  :attr:`LodSettings.far_swing_samples` samples instead of
  :data:`gait_systems.kernels.swing.SAMPLES`.

Everything else (clock, planning of footholds and pelvis, IK, events) runs
for all walkers every frame, so a far walker that comes near is already in
the right state. Without :func:`set_lod` nothing changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.swing import SAMPLES
from gait_systems.world import GaitWorld, PoseBatch, gait_world

Array = np.ndarray


@dataclass(frozen=True)
class LodSettings:
    """How much detail far walkers lose (see the module docstring).

    Attributes:
        near_distance: metres (horizontal, hips to listener) within which walkers keep full detail, >= 0.
        far_pose_interval: far walkers' limbs are re-posed every this many frames, integer >= 1
            (1: every frame).
        far_swing_samples: swing samples of far walkers' terrain adaptation, an integer in
            1..SAMPLES that divides SAMPLES (50), so they are a subset of the full samples.
    """

    near_distance: float = 20.0
    far_pose_interval: int = 4
    far_swing_samples: int = 10

    def validate(self) -> None:
        """ValueError naming the setting that is out of range."""
        if not (isinstance(self.near_distance, int | float) and math.isfinite(self.near_distance)
                and self.near_distance >= 0):
            raise ValueError(f"LodSettings.near_distance must be a finite number >= 0 m, "
                             f"got {self.near_distance!r}")
        if isinstance(self.far_pose_interval, bool) or not isinstance(self.far_pose_interval, int) \
                or self.far_pose_interval < 1:
            raise ValueError(f"LodSettings.far_pose_interval must be an integer >= 1 frames, "
                             f"got {self.far_pose_interval!r}")
        n = self.far_swing_samples
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= SAMPLES or SAMPLES % n:
            raise ValueError(f"LodSettings.far_swing_samples must be an integer in 1..{SAMPLES} dividing "
                             f"{SAMPLES}, got {n!r}")


@dataclass
class _PoseCache:
    """Last full pose of each walker of one model: entities ``(W,)``, joint matrices ``(W, J, 4, 4)``
    float32, hips world position ``(W, 3)`` when posed."""

    entities: Array
    joint_ws: Array
    hips_ws: Array


@dataclass
class LodState:
    """The level of detail of one gait world: settings, listener, frame count and pose caches."""

    settings: LodSettings
    listener: Array
    frame: int = 0
    cache: dict[int, _PoseCache] = field(default_factory=dict)

    def hips_ws(self, gait: GaitWorld, rows: Array) -> Array:
        """World positions ``(N, 3)`` of the posed hips joint of pool rows ``rows``."""
        return gait.to_world(gait.pool.a["joint_pos_wf"][rows, CJ["hips"]][:, None], rows)[:, 0]

    def far(self, gait: GaitWorld, rows: Array) -> Array:
        """``(N,)`` True for the walkers in pool rows ``rows`` beyond the near distance."""
        hips = self.hips_ws(gait, rows)
        d2 = (hips[:, 0] - self.listener[0]) ** 2 + (hips[:, 2] - self.listener[1]) ** 2
        return d2 > self.settings.near_distance ** 2

    def poses(self, gait: GaitWorld) -> list[PoseBatch]:
        """One :class:`PoseBatch` per model: near walkers, far walkers due this frame and walkers
        not posed before get a full pose; the other far walkers their last pose moved with the hips."""
        p = gait.pool
        models = p.view("model")
        interval = self.settings.far_pose_interval
        batches, cache = [], {}
        for mid in np.unique(models):
            rows = np.nonzero(models == mid)[0]
            entities = p.a["entity"][rows].copy()
            hips = self.hips_ws(gait, rows)
            due = ~self.far(gait, rows) | ((entities + self.frame) % interval == 0)
            old = self.cache.get(int(mid))
            held = np.zeros(rows.size, dtype=np.int64) - 1
            if old is not None:
                order = np.argsort(old.entities)
                pos = np.minimum(np.searchsorted(old.entities, entities, sorter=order), order.size - 1)
                found = old.entities[order[pos]] == entities
                held[found] = order[pos[found]]
            due |= held < 0
            joint_ws = np.empty((rows.size, *gait.pose_shape(int(mid))), dtype=np.float32)
            if np.any(due):
                joint_ws[due] = gait.pose_rows(int(mid), rows[due])
            keep = ~due
            if np.any(keep):
                src = held[keep]
                joint_ws[keep] = old.joint_ws[src]
                joint_ws[keep, :, :3, 3] += (hips[keep] - old.hips_ws[src])[:, None].astype(np.float32)
            cache[int(mid)] = _PoseCache(entities, joint_ws, hips)
            batches.append(PoseBatch(p.rigs[mid].model, entities, joint_ws))
        self.cache = cache
        self.frame += 1
        return batches


def set_lod(settings: LodSettings | None = None, listener: tuple[float, float] = (0.0, 0.0)) -> None:
    """Turn level of detail on (``settings``, default :class:`LodSettings`) or off (None) in esper's
    current world, with the listener at world ``(x, z)``.

    Raises:
        RuntimeError: no gait systems installed in the current world.
        TypeError / ValueError: bad settings (naming the field) or listener.
    """
    gait = gait_world()
    if settings is None:
        gait.lod = None
        return
    if not isinstance(settings, LodSettings):
        raise TypeError(f"set_lod: settings must be LodSettings or None, got {type(settings).__name__}")
    settings.validate()
    gait.lod = LodState(settings, _point(listener))


def set_lod_listener(listener: tuple[float, float]) -> None:
    """Move the listener (camera) point to world ``(x, z)``; call it each frame the camera moves.

    Raises:
        RuntimeError: level of detail is not on in the current world (see :func:`set_lod`).
        ValueError: the point is not two finite numbers.
    """
    gait = gait_world()
    if gait.lod is None:
        raise RuntimeError("set_lod_listener: level of detail is off in this world; call set_lod first")
    gait.lod.listener = _point(listener)


def _point(listener: tuple[float, float]) -> Array:
    try:
        point = np.array([float(v) for v in listener])
    except (TypeError, ValueError):
        raise ValueError(f"LOD listener must be a world (x, z) pair of numbers, got {listener!r}") from None
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise ValueError(f"LOD listener must be a world (x, z) pair of finite numbers, got {listener!r}")
    return point
