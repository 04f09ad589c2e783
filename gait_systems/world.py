"""The public entry points: install the gait systems, spawn walkers, read poses and probes.

One :class:`GaitWorld` (a walker pool, the terrain and the stage processors)
belongs to each esper world, keyed by ``esper.current_world``, so
``esper.switch_world`` switches walkers too. Positions are world space
(:mod:`engine` convention: Y up, heading 0 walks toward +X).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import esper
import numpy as np

from engine.assets.model import Model
from engine.terrain.base import GroundHeight
from engine.terrain.checked import CheckedGround
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.components import GaitParamsComponent, Walker, WalkerModel
from gait_systems.footsteps import MAX_UNREAD, FootstepHub, FootstepQueue
from gait_systems.kernels import clock, gait_shape, pelvis, pose, steering
from gait_systems.kernels.footholds import flat_foot
from gait_systems.kernels.frames import apply, bone_frame, walker_to_world_xz, yaw_pitch_matrix
from gait_systems.kernels.heel_off import heel_off_base, heel_off_foot
from gait_systems.kernels.hip_geometry import hip_offsets, pelvis_angles
from gait_systems.kernels.legs import foot_points
from gait_systems.kernels.planning import PELVIS_DUE, SIDE, keep_planned_stance_in_reach
from gait_systems.kernels.reach import REACH_MARGIN, double_support_drop, stance_reach_drop, trailing_heel_off
from gait_systems.kernels.swing import LANDING_PITCH
from gait_systems.params import REFERENCE_LEG_LENGTH, GaitParams
from gait_systems.pool import PERIODIC_OFFSETS, FootstepEvent, P, WalkerPool
from gait_systems.rig import GaitRig, build_gait_rig, retarget_globals

if TYPE_CHECKING:
    from gait_systems.lod import LodState
    from gait_systems.processors import GaitStage

Array = np.ndarray

_IDENTITIES = np.broadcast_to(np.eye(3), (len(CJ), 3, 3))
"""One identity rotation per canonical joint (a rig's rest rotations are compared with them)."""


@dataclass(eq=False)
class PoseBatch:
    """World matrices of every joint of the walkers that use one model (the rendering contract).

    Attributes:
        model: the model.
        entities: ``(W,)`` walker entities, row order of ``joint_ws``.
        joint_ws: ``(W, J, 4, 4)`` float32 world-space global matrices of all
            ``model.skeleton`` joints, skeleton order (multiply by
            ``model.skeleton.inverse_bind`` for skinning).
    """

    model: Model
    entities: Array
    joint_ws: Array


@dataclass(frozen=True)
class WalkerProbe:
    """A walker's state after the last ``esper.process`` (world space, metres, radians).

    Attributes:
        entity: the walker.
        joints_ws: canonical joint name -> ``(3,)`` world position.
        heel_ws, toe_ws: ``(2, 3)`` heel and toe points, left then right.
        phase: ``(name, t)`` per leg, left then right (t = leg phase time in [0, 1)).
        contact: ``(2,)`` bool, True while the foot is in stance.
        root_ws: ``(3,)`` hips (root joint) world position.
        heading: the body's walking direction about +Y (it follows a turn of the walker's frame
            smoothly, see :mod:`gait_systems.kernels.steering`).
        knee_flexion: ``(2,)`` knee flexion, radians.
    """

    entity: int
    joints_ws: dict[str, Array]
    heel_ws: Array
    toe_ws: Array
    phase: tuple[tuple[str, float], tuple[str, float]]
    contact: Array
    root_ws: Array
    heading: float
    knee_flexion: Array

    def joint_ws(self, name: str) -> Array:
        """World position ``(3,)`` of canonical joint ``name`` (KeyError naming the joints if unknown)."""
        try:
            return self.joints_ws[name]
        except KeyError:
            raise KeyError(f"no canonical joint {name!r}; joints are {list(self.joints_ws)}") from None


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
        self.crossed = np.zeros((0, 2), dtype=bool)
        self.tau_old = np.zeros(0)
        self.curve_values = np.zeros((0, len(PERIODIC_OFFSETS)))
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
            "step": prm[:, P["step_length"]] * scale,
            "width": prm[:, P["step_width"]] * scale + a["extra_width"][rows],
            "fpa": np.radians(prm[:, P["foot_progression_angle"]]),
            "offset": prm[:, P["pelvis_midstance_offset"]] * scale,
            "lateral": prm[:, P["pelvis_lateral"]] * scale,
            "vertical": prm[:, P["pelvis_vertical"]] * scale,
            "height": a["hips_height"][rows]
            - (1.0 - prm[:, P["max_pelvis_height"]]) * scale * REFERENCE_LEG_LENGTH,
            "knee_lift": prm[:, P["knee_lift"]] * scale,
            "weights": prm[:, [P["weight_hip"], P["weight_knee"], P["weight_ankle"]]],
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
                            ("toe_len", rig.toe_len),
                            ("trunk_lengths", rig.trunk_lengths),
                            ("arm_hang_ms", rig.arm_hang_dirs_ms),
                            ("arm_hinge_ms", rig.arm_hang_hinge_ms), ("arm_flexion", rig.arm_hang_flexion)):
            a[name][slot] = value
        # Rest frames of thigh, shin (hinge: the knee axis), upper arm and forearm (the elbow axis).
        hinges = np.repeat(np.stack([rig.knee_axis_ms, rig.elbow_axis_ms], axis=1), 2, axis=1)
        a["rest_bone_frames_ms"][slot] = bone_frame(rig.rest_bone_dirs_ms, hinges)
        a["rest_rel_ms"][slot] = rig.rest_pos_ms - hips
        self._write_params(slot, params, initial=True)
        self._start_walking(slot)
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

    def _start_walking(self, slot: int) -> None:
        """Initial feet, pelvis keys and leg phases at cycle time 0 on the terrain."""
        a = self.pool.a
        rows = np.array([slot])
        eff = self.effective_params(rows)
        ground = self.ground_wf(rows)
        step, off = eff["step"][0], eff["offset"][0]
        x_right = -off - 0.37 * step
        holds = np.array([[x_right + step, 0.0, -0.5 * eff["width"][0]],
                          [x_right, 0.0, 0.5 * eff["width"][0]]])
        holds[:, 1] = ground(holds[None, :, 0], holds[None, :, 2])[0]
        yaws = -SIDE * eff["fpa"][0]
        a["foothold_wf"][slot] = holds
        a["foothold_nominal_x"][slot] = holds[:, 0]
        a["foothold_yaw"][slot] = yaws
        a["foot_yaw"][slot] = yaws
        a["heel_anchor_wf"][slot] = holds
        def ground_rows(x: Array, z: Array) -> Array:
            return ground(x.reshape(1, -1), z.reshape(1, -1)).reshape(x.shape)

        ankle, toe, pitch = flat_foot(holds, yaws, a["heel_off_ms"][slot], a["toe_off_ms"][slot],
                                      ground_rows)
        a["ankle_anchor_wf"][slot] = ankle
        a["toe_anchor_wf"][slot] = toe
        a["anchor_pitch"][slot] = pitch
        a["ground_pitch"][slot] = pitch
        a["land_rel"][slot] = LANDING_PITCH  # the left heel just struck, toes up from the ground
        # the right leg is in heel-off, the left just landed
        a["ho_knee0"][slot] = gait_shape.value(gait_shape.KNEE_TERMINAL)
        a["swing_rotation"][slot, :, :, 1] = LANDING_PITCH
        a["swing_rotation"][slot, :, :, 0] = np.linspace(0.0, 1.0, 4)
        a["tau"][slot] = 0.0
        a["t"][slot] = clock.LEG_OFFSETS
        a["phase"][slot] = clock.phase_of(clock.LEG_OFFSETS)
        a["plan_stage"][slot] = PELVIS_DUE
        height, lateral, vertical = eff["height"][0], eff["lateral"][0], eff["vertical"][0]
        ms_r = (x_right + off, holds[1, 1] + height, 0.5 * lateral)
        ms_l = (x_right + step + off, holds[0, 1] + height, -0.5 * lateral)
        ds = (0.5 * (ms_r[0] + ms_l[0]), min(ms_r[1], ms_l[1]) - vertical, 0.0)
        a["keys"][slot] = 0.0
        for k, key in ((-1, ms_r), (0, ds), (1, ms_l)):
            a["keys"][slot, k % 8] = key
        a["keys"][slot, 2] = (ms_l[0] + 0.5 * step, ds[1], 0.0)
        a["keys"][slot, 3] = (ms_l[0] + step, ms_r[1], 0.5 * lateral)
        land_ankle = holds[0] - apply(yaw_pitch_matrix(yaws[0], pitch[0] + LANDING_PITCH),
                                      a["heel_off_ms"][slot, 0])
        leg_len = a["thigh_len"][slot] + a["shin_len"][slot]
        a["ho_base"][slot] = heel_off_base(step, leg_len, np.linalg.norm(a["toe_off_ms"][slot], axis=-1))
        trail_ankle, trail_reach = trailing_heel_off(toe[1:], yaws[1:], pitch[1:], a["ho_knee0"][slot, 1:],
                                                     a["ho_base"][slot, 1:], a["cycle_s"][slot:slot + 1],
                                                     a["toe_off_ms"][slot, 1:],
                                                     a["toe_len"][slot, 1:], a["thigh_len"][slot, 1:],
                                                     a["shin_len"][slot, 1:])
        reach = leg_len * REACH_MARGIN
        hip_rel = a["rest_rel_ms"][slot, [CJ["thigh.L"], CJ["thigh.R"]]]
        # the left hip at its mid-stance key with the pelvis turned and listed there, as planning has it
        ms_angles = pelvis_angles(a["curves"][slot:slot + 1], pelvis.key_time(np.ones((1, 1))))
        ms_hip = a["keys"][slot, 1:2] + hip_offsets(ms_angles, hip_rel[:1])[:, 0]
        a["keys"][slot, 1, 1] -= stance_reach_drop(ms_hip, ankle[:1], reach[:1], eff["step"])[0]
        a["keys"][slot, 0, 1] -= double_support_drop(
            a["keys"][slot:slot + 1], np.zeros(1, dtype=np.int64), a["curves"][slot:slot + 1], hip_rel[:1],
            hip_rel[1:], land_ankle[None], trail_ankle, reach[:1], trail_reach)[0]
        # Until the first process: the rest pose at the pelvis's start, feet at their poses.
        a["joint_pos_wf"][slot] = a["rest_rel_ms"][slot] + pelvis.pelvis_position(
            np.zeros(1), a["keys"][slot:slot + 1])[0]
        a["joint_rot_wf"][slot] = np.eye(3)
        # the right heel already raised as far as its knee's course asks for the hips as they start
        hip_right = a["joint_pos_wf"][slot, CJ["thigh.R"]]
        u_right = (clock.LEG_OFFSETS[1] - clock.PHASE_STARTS[clock.HEEL_OFF]) / (
            clock.PHASE_ENDS[clock.HEEL_OFF] - clock.PHASE_STARTS[clock.HEEL_OFF])
        ankle_right, pitch_right, bend_right = heel_off_foot(
            toe[1], yaws[1], pitch[1], a["ho_knee0"][slot, 1], a["ho_base"][slot, 1], u_right,
            a["toe_off_ms"][slot, 1], a["toe_len"][slot, 1], hip_right, a["thigh_len"][slot, 1],
            a["shin_len"][slot, 1])
        a["ho_lift"][slot, 1] = pitch[1] - pitch_right
        # the feet posed as their phases have them (the left toes up about the landed heel, the right
        # heel raised): a far walker (level of detail) shows this pose until its first update
        feet = np.stack([land_ankle, ankle_right])
        a["foot_pitch"][slot] = (pitch[0] + LANDING_PITCH, pitch_right)
        a["toe_bend"][slot] = (0.0, bend_right)
        a["ankle_target_wf"][slot] = feet
        a["heel_wf"][slot], a["toe_wf"][slot] = foot_points(feet, yaws, a["foot_pitch"][slot],
                                                            a["heel_off_ms"][slot], a["toe_off_ms"][slot])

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
        heel = self.to_world(a["heel_wf"][rows], rows)[0]
        toe = self.to_world(a["toe_wf"][rows], rows)[0]
        phases = tuple((clock.PHASE_NAMES[int(ph)], float(t)) for ph, t in zip(a["phase"][slot], a["t"][slot],
                                                                                  strict=True))
        return WalkerProbe(int(entity), joints, heel, toe, phases, a["phase"][slot] != clock.SWING,
                           joints["hips"], float(a["heading"][slot] + a["steer_yaw_offset"][slot]),
                           a["knee_flex"][slot].copy())

    def slot_of(self, entity: int) -> int:
        """Pool row of ``entity``; ValueError if it is not a walker of this world."""
        walker = esper.try_component(entity, Walker)
        if walker is None:
            raise ValueError(f"entity {entity} is not a walker of world {esper.current_world!r}")
        return walker.slot

    def set_params(self, entity: int, params: GaitParams) -> None:
        """New parameters for a walking walker, blended in without a jump."""
        if not isinstance(params, GaitParams):
            raise TypeError(f"set_params: params must be GaitParams, got {type(params).__name__}")
        params.validate()
        slot = self.slot_of(entity)
        esper.component_for_entity(entity, GaitParamsComponent).params = params
        self._write_params(slot, params, initial=False)
        rows = np.array([slot])
        keep_planned_stance_in_reach(self.pool.a, rows, self.ground_wf(rows))


_WORLDS: dict[str, GaitWorld] = {}

__all__ = ["FootstepEvent", "GaitWorld", "PoseBatch", "WalkerProbe", "despawn_walker", "footstep_events",
           "footstep_queue", "gait_world", "install_gait_systems", "probe", "set_params", "spawn_walker",
           "walker_poses"]


def install_gait_systems(terrain: GroundHeight) -> GaitWorld:
    """Add the gait processors to esper's current world, in :data:`GAIT_PIPELINE` order.

    ``terrain`` is anything with a vectorised ``height(x, z)``: numpy arrays of world x and z of
    one shape in, the ground heights in metres of that shape out, all finite. That is the only
    method the walk calls, and what it returns is checked at every call
    (:class:`engine.terrain.TerrainError` names the method and the first bad point). A
    ``normal(x, z)`` is needed only to draw the ground with :class:`engine.render.scene.SceneRenderer`.
    Installing again in the same world swaps the terrain and keeps the walkers.

    Raises:
        TypeError: ``terrain`` has no ``height`` method.
    """
    from gait_systems.processors import GAIT_PIPELINE

    ground = CheckedGround(terrain)  # TypeError naming what is missing
    name = esper.current_world
    gait = _WORLDS.get(name)
    if gait is not None and all(esper.get_processor(cls) is not None for cls, _ in GAIT_PIPELINE):
        gait.ground = ground
        return gait
    gait = GaitWorld(terrain)
    for cls, priority in GAIT_PIPELINE:
        old = esper.get_processor(cls)
        if old is not None:
            esper.remove_processor(cls)
        stage = cls(gait)
        gait.stages.append(stage)
        esper.add_processor(stage, priority=priority)
    _WORLDS[name] = gait
    return gait


def gait_world() -> GaitWorld:
    """The :class:`GaitWorld` of esper's current world (RuntimeError if none is installed)."""
    gait = _WORLDS.get(esper.current_world)
    if gait is None:
        raise RuntimeError(f"no gait systems in esper world {esper.current_world!r}; "
                           "call gait_systems.install_gait_systems(terrain) first")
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
