"""The walking state of one esper world: :class:`GaitWorld` (the walker pool, the terrain, the stages'
shared helpers and the posed output), and the registry that finds it for esper's current world.

Below the stages (:mod:`gait_systems.lod`, :mod:`gait_systems.processors`) and the public API
(:mod:`gait_systems.world`), which import it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import esper
import numpy as np

from engine.assets.model import Model
from engine.terrain.base import GroundHeight
from engine.terrain.checked import CheckedGround
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.components import GaitParamsComponent, Walker
from gait_systems.footsteps import FootstepHub
from gait_systems.kernels import pelvis, pose, steering
from gait_systems.kernels.foot_turn import real_heel_toe
from gait_systems.kernels.frames import bone_frame, walker_to_world_xz, yaw_pitch_matrix
from gait_systems.kernels.gaits import (
    AIRBORNE,
    GAIT_INDEX,
    GAITS,
    RUN_PLANNER,
    TABLES,
    WALK_PLANNER,
    foot_modes,
)
from gait_systems.kernels.planning import keep_planned_stance_in_reach
from gait_systems.outputs import PoseBatch, WalkerProbe
from gait_systems.params import REFERENCE_LEG_LENGTH, GaitParams, gait_for, gait_table
from gait_systems.pool import PERIODIC_OFFSETS, P, WalkerPool
from gait_systems.rig import GaitRig, build_gait_rig, retarget_globals
from gait_systems.run_start import start_running
from gait_systems.start_pose import start_walking

if TYPE_CHECKING:  # annotations only: both sit above this module
    from gait_systems.gait_stage import GaitStage
    from gait_systems.lod import LodState

Array = np.ndarray

_IDENTITIES = np.broadcast_to(np.eye(3), (len(CJ), 3, 3))
"""One identity rotation per canonical joint (a rig's rest rotations are compared with them)."""


class GaitWorld:
    """Walking state and stages of one esper world (see :func:`install_gait_systems`).

    Attributes:
        terrain: the game's terrain object, as installed.
        ground: what the stages query: ``terrain.height`` checked at every call
            (:class:`engine.terrain.CheckedGround`).
    """

    def __init__(self, terrain: GroundHeight) -> None:
        self.ground = CheckedGround(terrain)
        self.pool = WalkerPool()
        self.param_col = P
        self.stages: list[GaitStage] = []
        self.poses: list[PoseBatch] = []
        self._rigs: dict[tuple[int, tuple], GaitRig] = {}
        self.lod: LodState | None = None
        """Level of detail (:func:`gait_systems.lod.set_lod`); None: every walker in full detail."""
        self.footsteps = FootstepHub()
        """The queues of this world's footstep events (:func:`footstep_events`, :func:`footstep_queue`)."""

    @property
    def terrain(self) -> GroundHeight:
        """The game's terrain (setting it swaps the ground the walkers walk on)."""
        return self.ground.terrain

    @terrain.setter
    def terrain(self, terrain: GroundHeight) -> None:
        self.ground = CheckedGround(terrain)

    # -- geometry helpers used by the stages -------------------------------------------------
    def to_world(self, pts_wf: Array, rows: Array | None = None) -> Array:
        """Walker-frame points ``(W, ..., 3)`` (rows ``rows`` of the pool, default all) to world."""
        origin = self.pool.view("origin_ws") if rows is None else self.pool.a["origin_ws"][rows]
        heading = self.pool.view("heading") if rows is None else self.pool.a["heading"][rows]
        out = np.empty(pts_wf.shape)
        out[..., 0], out[..., 2] = walker_to_world_xz(origin, heading, pts_wf[..., 0], pts_wf[..., 2])
        out[..., 1] = pts_wf[..., 1]
        return out

    def ground_wf(self, rows: Array) -> Callable[[Array, Array], Array]:
        """Terrain height callable for walker-frame ``(x, z)`` arrays ``(N, ...)`` of walkers ``rows``."""
        origin = self.pool.a["origin_ws"][rows]
        heading = self.pool.a["heading"][rows]

        def ground(x: Array, z: Array) -> Array:
            return self.ground.height(*walker_to_world_xz(origin, heading, x, z))

        return ground

    def effective_params(self, rows: Array) -> dict[str, Array]:
        """Parameters of walkers ``rows`` scaled to their legs, radians for angles (see planning)."""
        a = self.pool.a
        prm = a["params"][rows]
        scale = a["len_scale"][rows]
        return {
            "step": np.clip(prm[:, P["step_length"]], TABLES.shortest_step[a["gait"][rows]],
                            TABLES.longest_step[a["gait"][rows]]) * scale,
            "width": prm[:, P["step_width"]] * scale + a["extra_width"][rows],
            "fpa": np.radians(prm[:, P["foot_progression_angle"]]),
            "offset": prm[:, P["pelvis_midstance_offset"]] * scale,
            "lateral": prm[:, P["pelvis_lateral"]] * scale,
            "vertical": prm[:, P["pelvis_vertical"]] * scale,
            "height": a["hips_height"][rows]
            - (1.0 - prm[:, P["max_pelvis_height"]]) * scale * REFERENCE_LEG_LENGTH,
            "knee_lift": prm[:, P["knee_lift"]] * scale,
            "weights": prm[:, [P["weight_hip"], P["weight_knee"], P["weight_ankle"]]],
            "stance_knee": np.radians(prm[:, P["stance_knee"]]),
            "swing_heel": prm[:, P["swing_heel"]] * scale,
        }

    def rig_for(self, model: Model, joint_map: dict[str, str] | None) -> tuple[int, GaitRig]:
        """The (cached) gait rig of ``model`` with ``joint_map`` and its model id in the pool."""
        key = (id(model), tuple(sorted((joint_map or {}).items())))
        if key not in self._rigs:
            self._rigs[key] = build_gait_rig(model, joint_map)
            self.pool.rigs.append(self._rigs[key])
        rig = self._rigs[key]
        return next(i for i, r in enumerate(self.pool.rigs) if r is rig), rig

    def write_poses(self) -> None:
        """Recompute :attr:`poses` from the pose rows (one batch per model in use; with level of
        detail on, far walkers' limbs only on their frames, see :mod:`gait_systems.lod`)."""
        if self.lod is not None:
            self.poses = self.lod.poses(self)
            return
        p = self.pool
        models = p.view("model")
        self.poses = [PoseBatch(p.rigs[mid].model, p.a["entity"][rows].copy(), self.pose_rows(int(mid), rows))
                      for mid in np.unique(models) for rows in (np.nonzero(models == mid)[0],)]

    def pose_shape(self, model_id: int) -> tuple[int, int, int]:
        """Shape ``(J, 4, 4)`` of one walker's joint matrices for model ``model_id``."""
        return (self.pool.rigs[model_id].model.skeleton.joint_count, 4, 4)

    def pose_rows(self, model_id: int, rows: Array) -> Array:
        """World matrices ``(N, J, 4, 4)`` float32 of every joint of model ``model_id`` for pool rows
        ``rows`` (all using that model), from their posed canonical joints."""
        a, rig = self.pool.a, self.pool.rigs[model_id]
        count = rows.size
        if count == self.pool.count:  # every walker (rows ascending, unique): views, not copies
            rows = slice(0, count)
        rest = None if np.array_equal(rig.rest_rot_ms, _IDENTITIES) else rig.rest_rot_ms  # skip identities
        args = (a["joint_pos_wf"][rows], a["joint_rot_wf"][rows], rest, a["origin_ws"][rows],
                a["heading"][rows])
        source = rig.retarget_source
        if source.size == a["joint_pos_wf"].shape[1] and np.array_equal(source, np.arange(source.size)):
            # The model's joints are the canonical ones in order: retargeting is a copy, skip it.
            return pose.canonical_world_matrices(*args, out=np.empty((count, *self.pose_shape(model_id)),
                                                                      dtype=np.float32))
        canon = pose.canonical_world_matrices(*args)
        root = np.zeros((count, 4, 4))
        root[:, :3, :3] = yaw_pitch_matrix(a["heading"][rows], np.zeros(count))
        root[:, :3, 3] = a["origin_ws"][rows]
        root[:, 3, 3] = 1.0
        return retarget_globals(rig, canon, root)

    # -- walkers --------------------------------------------------------------------------------
    def spawn(self, entity: int, model_id: int, rig: GaitRig, params: GaitParams,
              position: tuple[float, float], heading: float) -> int:
        """Fill a pool row for a walker standing in gait (left heel just down, right in heel-off)."""
        p = self.pool
        slot = p.allocate()
        a = p.a
        a["entity"][slot] = entity
        a["model"][slot] = model_id
        a["plan_offset"][slot] = (entity * 0.6180339887) % 1.0
        a["heading"][slot] = heading
        a["origin_ws"][slot] = (position[0], 0.0, position[1])
        scale = rig.leg_length / REFERENCE_LEG_LENGTH
        a["len_scale"][slot] = scale
        a["time_scale"][slot] = math.sqrt(rig.hip_height / REFERENCE_LEG_LENGTH)  # Froude: hip height
        a["cycle_s"][slot] = params.cycle_duration * a["time_scale"][slot]
        hips = rig.rest_pos_ms[CJ["hips"]]
        a["hips_height"][slot] = rig.standing_hips_height
        a["extra_width"][slot] = rig.extra_step_width
        a["clearance"][slot] = steering.AVOID_RADIUS * rig.body_scale  # a bigger body keeps further off
        for name, value in (("thigh_len", rig.thigh_len), ("shin_len", rig.shin_len),
                            ("upper_arm_len", rig.upper_arm_len), ("forearm_len", rig.forearm_len),
                            ("heel_off_ms", rig.heel_off_ms), ("toe_off_ms", rig.toe_off_ms),
                            ("toe_len", rig.toe_len), ("heel_rest_ms", rig.heel_off_ms),
                            ("toe_rest_ms", rig.toe_off_ms), ("toe_len_rest", rig.toe_len),
                            ("trunk_lengths", rig.trunk_lengths),
                            ("arm_hang_ms", rig.arm_hang_dirs_ms),
                            ("arm_hinge_ms", rig.arm_hang_hinge_ms), ("arm_flexion", rig.arm_hang_flexion)):
            a[name][slot] = value
        # Rest frames of thigh, shin (hinge: the knee axis), upper arm and forearm (the elbow axis).
        hinges = np.repeat(np.stack([rig.knee_axis_ms, rig.elbow_axis_ms], axis=1), 2, axis=1)
        a["rest_bone_frames_ms"][slot] = bone_frame(rig.rest_bone_dirs_ms, hinges)
        a["rest_rel_ms"][slot] = rig.rest_pos_ms - hips
        gait = GAIT_INDEX[gait_table(params, running=params.runs)]
        a["gait"][slot] = a["gait_wanted"][slot] = gait
        self._write_params(slot, params, initial=True)
        rows = np.array([slot])
        start = start_running if params.runs else start_walking
        start(self.pool.a, slot, self.effective_params(rows), self.ground_wf(rows))
        return slot

    def _write_params(self, slot: int, params: GaitParams, initial: bool) -> None:
        a = self.pool.a
        a["params"][slot] = [getattr(params, name) for name in P]
        changed = pelvis.build_periodic_curves(
            *(np.radians([getattr(params, f)]) for f in ("pelvis_rotation", "pelvis_list", "pelvis_tilt",
                                                          "shoulder_swing", "elbow_swing")))[0]
        if initial:
            a["curves"][slot] = changed
            a["lean"][slot] = math.radians(params.trunk_lean)
            a["spread"][slot] = math.radians(params.arm_spread)
            a["elbow_min"][slot] = math.radians(params.max_elbow_extension)
        else:
            x_now = pelvis.periodic_x(a["tau"][slot:slot + 1], PERIODIC_OFFSETS)[0]
            a["curves"][slot] = pelvis.blend_parameter_change(a["curves"][slot], changed, x_now)
        a["curves_target"][slot] = changed

    def despawn(self, entity: int) -> None:
        """Remove a walker from the pool and delete its entity."""
        walker = esper.try_component(entity, Walker)
        if walker is None:
            raise ValueError(f"despawn_walker: entity {entity} is not a walker of world "
                             f"{esper.current_world!r}")
        self._release(walker.slot)
        esper.delete_entity(entity, immediate=True)
        self.write_poses()

    def _release(self, slot: int) -> None:
        """Free pool row ``slot``; the walker moved into it learns its new row."""
        moved = self.pool.release(slot)
        if moved is not None:
            esper.component_for_entity(moved, Walker).slot = slot

    def drop_deleted_walkers(self) -> None:
        """Forget the pool rows of walkers whose entities are gone without :func:`despawn_walker`
        (``esper.delete_entity``, ``esper.clear_database``, which also restarts entity ids), so no
        ghost walks on and a new entity with a reused id is not confused with it. Cheap when nothing
        was deleted: esper caches the component query."""
        walkers = esper.get_component(Walker)
        count = self.pool.count
        if len(walkers) >= count:
            return
        entity_of = self.pool.a["entity"]
        live = np.zeros(count, dtype=bool)
        for entity, walker in walkers:
            if walker.slot < count and entity_of[walker.slot] == entity:
                live[walker.slot] = True
        for slot in np.nonzero(~live)[0][::-1]:  # highest first: the row moved down is always live
            self._release(int(slot))
        self.write_poses()

    def probe(self, entity: int) -> WalkerProbe:
        """Snapshot of one walker (see :class:`WalkerProbe`)."""
        slot = self.slot_of(entity)
        a = self.pool.a
        rig = self.pool.rigs[a["model"][slot]]
        rows = np.array([slot])
        canon = pose.canonical_world_matrices(a["joint_pos_wf"][rows], a["joint_rot_wf"][rows],
                                              rig.rest_rot_ms, a["origin_ws"][rows], a["heading"][rows])[0]
        joints = {name: canon[i, :3, 3].copy() for name, i in CJ.items()}
        heel_wf, toe_wf = real_heel_toe(a, rows)
        heel = self.to_world(heel_wf, rows)[0]
        toe = self.to_world(toe_wf, rows)[0]
        table = GAITS[int(a["gait"][slot])]
        names = table.phase_names  # the row's gait's phases
        phases = tuple((names[int(ph)], float(t)) for ph, t in zip(a["phase"][slot], a["t"][slot],
                                                                   strict=True))
        contact = foot_modes(a["phase"][rows], a["gait"][rows])[0] != AIRBORNE
        return WalkerProbe(int(entity), joints, heel, toe, phases, contact,
                           joints["hips"], float(a["heading"][slot] + a["steer_yaw_offset"][slot]),
                           a["knee_flex"][slot].copy(), table.gait_name, table.name)

    def slot_of(self, entity: int) -> int:
        """Pool row of ``entity``; ValueError if it is not a walker of this world."""
        walker = esper.try_component(entity, Walker)
        if walker is None:
            raise ValueError(f"entity {entity} is not a walker of world {esper.current_world!r}")
        return walker.slot

    def set_params(self, entity: int, params: GaitParams) -> None:
        """New parameters for a walking walker, blended in without a jump; parameters past the walker's
        run speed (or under it by its hysteresis, for a runner) ask for the other gait
        (:func:`gait_systems.params.gait_for`), which it takes within a stride."""
        if not isinstance(params, GaitParams):
            raise TypeError(f"set_params: params must be GaitParams, got {type(params).__name__}")
        params.validate()
        slot = self.slot_of(entity)
        esper.component_for_entity(entity, GaitParamsComponent).params = params
        a = self.pool.a
        running = gait_for(params, running=bool(TABLES.planner[a["gait_wanted"][slot]] == RUN_PLANNER))
        # taken within a stride (kernels/gait_switch.py)
        a["gait_wanted"][slot] = GAIT_INDEX[gait_table(params, running)]
        self._write_params(slot, params, initial=False)
        rows = np.array([slot])
        if TABLES.planner[self.pool.a["gait"][slot]] == WALK_PLANNER:
            keep_planned_stance_in_reach(self.pool.a, rows, self.ground_wf(rows))


_WORLDS: dict[str, GaitWorld] = {}
"""The gait world of each esper world, by name."""


def gait_world() -> GaitWorld:
    """The :class:`GaitWorld` of esper's current world (RuntimeError if none is installed)."""
    gait = _WORLDS.get(esper.current_world)
    if gait is None:
        raise RuntimeError(f"no gait systems in esper world {esper.current_world!r}; "
                           "call gait_systems.install_gait_systems(terrain) first")
    return gait
