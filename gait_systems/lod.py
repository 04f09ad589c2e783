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
the right state.

With :attr:`LodSettings.far_update_interval` N > 1, far walkers are instead
*simulated* only every N frames, all stages at once (each on its own frame,
by its planning offset, spread evenly over the N): on that frame the pool
is narrowed to the walkers due (near ones and that frame's share of far
ones) and a far walker steps the time it owes,
so it keeps the world's pace in steps of N frames (at most
:data:`FAR_STEP_CYCLES` of its cycle per sub-step; longer debts carry over).
A walker whose cycle is too short to step N frames in one sub-step (brisk
walkers at 60 Hz and N >= 6) is simulated every ``floor(FAR_STEP_CYCLES *
cycle / sub-step)`` frames instead, so no far walker falls behind the world
clock. Its pose is drawn interpolated between its last two updates, its
interval behind its simulation (by frame count: after a long frame the far
walkers' drawn motion catches up over the next frames); the pose interval
does not apply then. Near walkers
are simulated as without level of detail (steered ones see the far walkers
not simulated this frame as obstacles at their last place and motion).
Without :func:`set_lod` nothing changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels import steering
from gait_systems.kernels.swing import SAMPLES
from gait_systems.outputs import PoseBatch
from gait_systems.state import GaitWorld, gait_world

Array = np.ndarray

FAR_STEP_CYCLES = 0.1
"""Longest sub-step of a far walker catching up, in its cycles: the clock lets a leg cross one phase
boundary per sub-step, and the shortest phase (loading response) lasts 0.12 cycles."""


@dataclass(frozen=True)
class LodSettings:
    """How much detail far walkers lose (see the module docstring). The defaults are the settings the
    README's crowd figures recommend for crowds above about 1,000 walkers (``benchmarks.crowd``, with
    the compiled kernels: 2,000 walkers 12.8 against 14.9 ms a frame; at 1,000 both 8.3): far walkers
    simulated at most every 8th frame, their swings planned on every sample (fewer samples cost a
    second planning call a frame for about 0.05 ms saved per far step).

    Attributes:
        near_distance: metres (horizontal, hips to listener) within which walkers keep full detail, >= 0.
        far_pose_interval: far walkers' limbs are re-posed every this many frames, integer >= 1
            (1: every frame).
        far_swing_samples: swing samples of far walkers' terrain adaptation, an integer in
            1..SAMPLES that divides SAMPLES (50), so they are a subset of the full samples.
        far_update_interval: far walkers are simulated every this many frames (fewer for walkers whose
            cycle is too short to keep the pace at it, see the module docstring) and drawn
            interpolated between, integer >= 1 (1: simulated every frame, posed every
            ``far_pose_interval``).
    """

    near_distance: float = 20.0
    far_pose_interval: int = 4
    far_swing_samples: int = SAMPLES
    far_update_interval: int = 8

    def validate(self) -> None:
        """ValueError naming the setting that is out of range."""
        if not (isinstance(self.near_distance, int | float) and math.isfinite(self.near_distance)
                and self.near_distance >= 0):
            raise ValueError(f"LodSettings.near_distance must be a finite number >= 0 m, "
                             f"got {self.near_distance!r}")
        for name in ("far_pose_interval", "far_update_interval"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"LodSettings.{name} must be an integer >= 1 frames, got {value!r}")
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
class _TweenCache:
    """The last two updates' poses of each walker of one model (far walkers' simulation every N
    frames): entities ``(W,)``, joint matrices ``prev`` and ``last`` ``(W, J, 4, 4)`` float32, the
    frame of the last update ``(W,)``, whether the walker was near then ``(W,)`` and its update
    interval then ``(W,)`` (frames)."""

    entities: Array
    prev: Array
    last: Array
    frame: Array
    near: Array
    interval: Array


@dataclass
class LodState:
    """The level of detail of one gait world: settings, listener, frame count and pose caches; while
    a frame is simulated on a narrowed pool (``far_update_interval`` > 1) the rows kept and the
    full arrays (:meth:`begin_frame`, :meth:`end_frame`)."""

    settings: LodSettings
    listener: Array
    frame: int = 0
    cache: dict[int, _PoseCache | _TweenCache] = field(default_factory=dict)
    fresh: Array | None = None
    """``(count,)`` True for the walkers simulated this frame (None outside a frame)."""
    near: Array | None = None
    """``(count,)`` True for the walkers within the near distance this frame."""
    intervals: Array | None = None
    """``(count,)`` each walker's update interval this frame (frames; see the module docstring)."""
    narrowed: tuple[Array, dict[str, Array], int] | None = None
    """The pool's kept rows, full arrays and count while it is narrowed."""
    row_of_slot: Array | None = None
    """Full pool slot -> narrowed row (-1: not simulated this frame), while narrowed."""
    obstacles: tuple[Array, Array, Array, Array] | None = None
    """World ``(x, z)`` positions, headings, speeds and clearances of the walkers not simulated this
    frame."""

    def hips_ws(self, gait: GaitWorld, rows: Array | None = None) -> Array:
        """World positions ``(N, 3)`` of the posed hips joint of pool rows ``rows`` (default all)."""
        hips = gait.pool.view("joint_pos_wf")[:, CJ["hips"]] if rows is None else \
            gait.pool.a["joint_pos_wf"][rows, CJ["hips"]]
        return gait.to_world(hips[:, None], rows)[:, 0]

    def far(self, gait: GaitWorld, rows: Array | None = None) -> Array:
        """``(N,)`` True for the walkers in pool rows ``rows`` (default all) beyond the near distance."""
        hips = self.hips_ws(gait, rows)
        d2 = (hips[:, 0] - self.listener[0]) ** 2 + (hips[:, 2] - self.listener[1]) ** 2
        return d2 > self.settings.near_distance ** 2

    def begin_frame(self, gait: GaitWorld, dt: float, substeps: int) -> Array | float:
        """Pick this frame's simulated walkers, narrow the pool to them (far walkers every
        ``far_update_interval`` frames) and return the time ``(count,)`` each steps per sub-step on
        top of the frame's (its debt shared over the sub-steps; 0.0 when nothing is narrowed)."""
        self.end_frame(gait)  # a frame that raised midway left the pool narrowed
        interval = self.settings.far_update_interval
        if interval == 1:
            return 0.0
        p = gait.pool
        entities, cycle_s = p.view("entity"), p.view("cycle_s")
        sub = dt / substeps
        self.intervals = self.update_intervals(cycle_s, sub)
        self.near = ~self.far(gait)
        # Each walker's turn by its planning offset (golden-ratio spread whatever the interval: by
        # entity, walkers of one preset spawned in turn would share the turn of their interval).
        turn = (p.view("plan_offset") * self.intervals).astype(np.int64)
        fresh = self.near | ((turn + self.frame) % self.intervals == 0) | ~self._posed(entities)
        self.fresh = fresh
        self.frame += 1
        debt = p.view("lod_debt_s")
        idle = ~fresh
        debt[idle] += dt
        owed = debt[fresh]
        extra = np.clip(owed / substeps, 0.0, np.maximum(FAR_STEP_CYCLES * cycle_s[fresh] - sub, 0.0))
        left = owed - substeps * extra
        debt[fresh] = np.where(left > 1e-9, left, 0.0)
        if not np.any(idle):
            return extra
        rows = np.arange(p.count)
        points = steering.walker_points(*(p.view(k)[idle] for k in ("origin_ws", "heading", "pelvis_wf",
                                                                     "foothold_wf")))
        self.obstacles = (steering.avoidance_points(*points),  # placed as the simulated ones are
                          p.view("steer_heading")[idle], p.view("steer_speed")[idle],
                          p.view("clearance")[idle])
        kept = rows[fresh]
        self.row_of_slot = np.full(p.count, -1)
        self.row_of_slot[kept] = np.arange(kept.size)
        self.narrowed = (kept, *p.narrow(kept))
        return extra

    def update_intervals(self, cycle_s: Array, sub_dt: float) -> Array:
        """``(W,)`` frames between a far walker's updates: ``far_update_interval``, or the most frames
        of sub-steps ``sub_dt`` long that one sub-step of :data:`FAR_STEP_CYCLES` of its cycle
        ``cycle_s`` ``(W,)`` carries (at least 1), so it keeps the world's pace."""
        carried = np.floor(FAR_STEP_CYCLES * cycle_s / sub_dt + 1e-9)
        return np.clip(carried, 1, self.settings.far_update_interval).astype(np.int64)

    def _posed(self, entities: Array) -> Array:
        """``(count,)`` True for the walkers with a cached pose (all of them but those just spawned)."""
        known = [old.entities for old in self.cache.values()]
        if len(known) == 1 and np.array_equal(known[0], entities):
            return np.ones(entities.size, dtype=bool)
        return np.isin(entities, np.concatenate(known)) if known else np.zeros(entities.size, dtype=bool)

    def end_frame(self, gait: GaitWorld) -> None:
        """Write the narrowed rows back and restore the full pool (no-op when not narrowed)."""
        if self.narrowed is not None:
            gait.pool.widen(*self.narrowed)
            self.narrowed = self.row_of_slot = self.obstacles = None

    def poses(self, gait: GaitWorld) -> list[PoseBatch]:
        """One :class:`PoseBatch` per model: near walkers, far walkers due this frame and walkers
        not posed before get a full pose; the other far walkers their last pose moved with the hips."""
        if self.settings.far_update_interval > 1:
            return self._tweened_poses(gait)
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
            old = old if isinstance(old, _PoseCache) else None
            held = _rows_in(old.entities, entities) if old is not None else np.full(rows.size, -1)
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

    def _tweened_poses(self, gait: GaitWorld) -> list[PoseBatch]:
        """Poses with far walkers simulated every N frames: walkers simulated this frame get a new
        pose; near ones show it, far ones are drawn ``(age / N)`` of the way from their previous
        update's pose to their last (age: frames since the last update), so N frames behind."""
        p = gait.pool
        models = p.view("model")
        fresh, near, intervals = self.fresh, self.near, self.intervals
        if fresh is None or fresh.size != p.count:  # drawn outside a frame (a despawn): nothing new
            fresh = near = np.zeros(p.count, dtype=bool)
            intervals = np.ones(p.count, dtype=np.int64)
        batches, cache = [], {}
        for mid in np.unique(models):
            rows = np.nonzero(models == mid)[0]
            entities = p.a["entity"][rows]
            cur, added = self._tween_cache(gait, int(mid), entities, near[rows], intervals[rows])
            due = fresh[rows] | added
            if np.any(due):
                new = gait.pose_rows(int(mid), rows[due])
                again = due & ~added
                cur.prev[again] = cur.last[again]
                cur.prev[added] = new[added[due]]
                cur.last[due] = new
                cur.frame[due], cur.near[due], cur.interval[due] = self.frame - 1, near[rows][due], \
                    intervals[rows][due]
            cache[int(mid)] = cur
            # last - (last - prev) * (1 - age / interval): exactly the last pose where that is 0 (near)
            age = (self.frame - 1 - cur.frame) / cur.interval
            back = np.where(cur.near, 0.0, 1.0 - np.clip(age, 0.0, 1.0))
            shown = np.subtract(cur.last, cur.prev)
            shown *= back.astype(np.float32)[:, None, None, None]
            np.subtract(cur.last, shown, out=shown)
            batches.append(PoseBatch(p.rigs[mid].model, entities, shown))
        self.cache = cache
        self.fresh = self.near = self.intervals = None
        return batches

    def _tween_cache(self, gait: GaitWorld, model_id: int, entities: Array, near: Array,
                     intervals: Array) -> tuple[_TweenCache, Array]:
        """The pose cache of model ``model_id``'s walkers ``entities`` (in their pool order: the last
        frame's, or rebuilt from it after a spawn or despawn) and ``(W,)`` True for walkers not in it."""
        old = self.cache.get(model_id)
        old = old if isinstance(old, _TweenCache) else None
        if old is not None and np.array_equal(old.entities, entities):
            return old, np.zeros(entities.size, dtype=bool)  # the same walkers in the same rows
        held = _rows_in(old.entities, entities) if old is not None else np.full(entities.size, -1)
        shape = (entities.size, *gait.pose_shape(model_id))
        cur = _TweenCache(entities, np.empty(shape, dtype=np.float32), np.empty(shape, dtype=np.float32),
                          np.full(entities.size, self.frame - 1), near.copy(), intervals.copy())
        kept = held >= 0
        if np.any(kept):
            src = held[kept]
            cur.prev[kept], cur.last[kept] = old.prev[src], old.last[src]
            for name in ("frame", "near", "interval"):
                getattr(cur, name)[kept] = getattr(old, name)[src]
        return cur, ~kept


def _rows_in(old: Array, new: Array) -> Array:
    """For each entity of ``new`` its row in ``old`` (-1: not there)."""
    held = np.full(new.size, -1)
    if old.size:
        order = np.argsort(old)
        pos = np.minimum(np.searchsorted(old, new, sorter=order), order.size - 1)
        found = old[order[pos]] == new
        held[found] = order[pos[found]]
    return held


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
