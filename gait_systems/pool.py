"""Structure-of-arrays state of every walker of one esper world.

One :class:`WalkerPool` per world holds the hot per-walker state as numpy
arrays with the walker axis first (``pool.a["name"][:pool.count]``); an
entity holds only its slot (:class:`gait_systems.components.Walker`).
Despawning moves the last walker into the freed slot, so the live walkers
are always the first ``count`` rows and every kernel runs on contiguous
slices. Space suffixes: ``_wf`` walker frame (x forward along the heading, y
up = world height, z to the walker's right, origin at the spawn point),
``_ws`` world.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gait_systems.canonical import CANONICAL_JOINTS
from gait_systems.kernels.curves import TIMING_KNOTS
from gait_systems.kernels.pelvis import RING
from gait_systems.kernels.spaces import FRAME, NO_SPACE, TURNED, WF_POINT, WF_ROTATION, WF_X, WF_YAW
from gait_systems.kernels.upper_body import UPPER_JOINTS
from gait_systems.params import GaitParams

Array = np.ndarray

PARAM_NAMES: tuple[str, ...] = tuple(GaitParams.__dataclass_fields__)
"""Order of the parameter columns in ``pool.a["params"]``."""

P = {name: i for i, name in enumerate(PARAM_NAMES)}
"""Parameter name -> column."""

N_CANON = len(CANONICAL_JOINTS)

PERIODIC_CURVES = ("rotation", "list", "tilt", "shoulder_l", "shoulder_r", "elbow_l", "elbow_r")
"""Cycle curves with parameter-driven amplitudes, in ``pool.a["curves"]`` order."""

PERIODIC_OFFSETS = np.array([0.0, 0.0, 0.0, 0.06, 0.56, 0.06, 0.56])
"""Cycle time at which each periodic curve's x starts (arms: mid double support)."""

F8, I8, I4, B1 = np.float64, np.int8, np.int64, np.bool_

SPAWN, PARAMS = "spawn", "params"
"""Owners outside the stages: written when a walker is spawned (identity, rig constants), and by
:func:`gait_systems.set_params` (and spawn) between frames."""

STAGES = ("clock", "steering", "terrain", "planning", "pelvis", "legs", "upper_body")
"""The stages that own pool columns, in run order (each processor's ``stage``; the posing writes none)."""

LOD = "lod"
"""Level of detail (:mod:`gait_systems.lod`), which keeps a far walker's lag between frames."""

OWNERS = (SPAWN, PARAMS, *STAGES, LOD)
"""Everything a column's owner can be."""


@dataclass(frozen=True)
class Column:
    """One pool column: trailing shape, dtype, the one stage that writes it during a frame (or
    :data:`SPAWN` / :data:`PARAMS`), its space and the value a spawned row starts from. A column whose
    rows (its first trailing axis) are written by different stages names the other stages' rows in
    ``rows``: each datum still has one writer."""

    shape: tuple[int, ...]
    dtype: type
    owner: str
    space: str = NO_SPACE
    """One of :mod:`gait_systems.kernels.spaces`'."""
    default: float = 0.0
    rows: tuple[tuple[str, tuple[int, ...]], ...] = ()
    """``(stage, rows)`` pairs: rows of the first trailing axis that ``stage`` owns; ``owner`` the rest."""

    @property
    def writers(self) -> frozenset[str]:
        """Every stage that owns some of the column."""
        return frozenset((self.owner, *(stage for stage, _ in self.rows)))

    def row_owner(self, row: int) -> str:
        """The stage that writes row ``row`` (of the first trailing axis)."""
        return next((stage for stage, rows in self.rows if row in rows), self.owner)


def _cols(owner: str, space: str = NO_SPACE, default: float = 0.0, dtype: type = F8,
          rows: tuple[tuple[str, tuple[int, ...]], ...] = (), **shapes: tuple[int, ...]) -> dict[str, Column]:
    return {name: Column(shape, dtype, owner, space, default, rows) for name, shape in shapes.items()}


UPPER_ROWS = (("upper_body", tuple(int(j) for j in UPPER_JOINTS)),)
"""The pose's rows the upper body owns (trunk, head, arms); the legs own the hips' and the legs'."""


PERIODIC_SHAPE = (len(PERIODIC_CURVES), 13, 2)

SCHEMA: dict[str, Column] = {
    # identity and rig constants copied per walker (scaled metres, model rest space relative to hips)
    **_cols(SPAWN, dtype=I4, entity=(), model=()),
    **_cols(SPAWN, plan_offset=(), len_scale=(), time_scale=(), hips_height=(), thigh_len=(2,), shin_len=(2,),
            upper_arm_len=(2,), forearm_len=(2,), heel_rest_ms=(2, 3), toe_rest_ms=(2, 3), toe_len_rest=(2,),
            rest_rel_ms=(N_CANON, 3), trunk_lengths=(3,),
            rest_bone_frames_ms=(2, 4, 3, 3),  # thigh, shin, upper arm, forearm: frames.bone_frame
            arm_hang_ms=(2, 2, 3), arm_hinge_ms=(2, 3), arm_flexion=(2,), extra_width=(), clearance=()),
    # parameters (raw GaitParams fields) and the pelvis curves they ask for
    **_cols(PARAMS, params=(len(PARAM_NAMES),), curves_target=PERIODIC_SHAPE),
    **_cols(PARAMS, dtype=I8, gait_wanted=()),  # the gait the parameters ask for (params.gait_for)
    # the walker frame (turned at landings by the steering)
    **_cols("steering", FRAME, origin_ws=(3,), heading=()),
    # clock; tau_old and crossed: the sub-step's start and the legs that crossed a phase boundary in it
    **_cols("clock", tau=(), tau_old=(), t=(2,), cycle_s=()),
    **_cols("clock", dtype=I8, phase=(2,), gait=()),  # gait: the row's table (kernels/gaits.py; 0: the walk)
    **_cols("clock", dtype=I8, default=-1, gait_from=()),  # the gait left this sub-step (kernels/gait_switch)
    **_cols("clock", dtype=B1, crossed=(2,)),
    # steering (issue 6; kernels/steering.py): set up by the steering stage on a row's first sub-step
    **_cols("steering", dtype=B1, steer_ready=(), steer_steered=(), steer_hold=(), steer_has_target=(),
            ahead_ready=(), ahead_blocked=(), steer_replan=(2,), steer_spot=()),
    **_cols("steering", steer_speed=(), steer_heading=(), steer_turn=(), steer_yaw_rate=(),
            steer_hold_tau=(), steer_target=(2,)),
    # the component's wished speed (m/s) before avoidance: past the run speed it runs (intent_gaits.py)
    **_cols("steering", steer_wish=()),
    **_cols("steering", default=1.0, steer_scale=(), steer_tempo=()),
    # the most the speed may rise a second, m/s^2 (steering.ACCEL; more walking out of a pivot step)
    **_cols("steering", default=1.0, steer_accel=()),
    # the avoidance's last answer as a bend of the wished heading and a share of the wished speed, held
    # between its refreshes (steering_stage.SteeringProcessor._avoid)
    **_cols("steering", avoid_bend=(), avoid_age=()),
    **_cols("steering", default=1.0, avoid_share=()),
    **_cols("steering", WF_YAW, steer_yaw_offset=()),
    # the walking direction relative to the body's facing (issue 23; kernels/travel.py): 0 walks where the
    # walker faces; a frame turn leaves it (the body turns with the frame)
    **_cols("steering", travel_yaw=()),
    # the backward share of the pelvis's and arms' swings (travel.swing_back_toward: 0 ahead, 1 backward)
    **_cols("steering", swing_back=()),
    # walls and ledges ahead (issue 17; kernels/obstacles.py), checked at landings and new wishes
    **_cols("steering", ahead_wish=(), ahead_heading=(), ahead_stop=(2,), ahead_age=()),
    # terrain samples (heel, toe per foot)
    **_cols("terrain", ground_heel_y=(2,), ground_toe_y=(2,), ground_pitch=(2,), foot_terrain_angle=(2,)),
    # step planning: footholds, the pelvis keys, the swing's curves and pace
    **_cols("planning", WF_POINT, foothold_wf=(2, 3), keys=(RING, 3)),
    **_cols("planning", WF_YAW, foothold_yaw=(2,)),
    **_cols("planning", WF_X, foothold_nominal_x=(2,)),
    **_cols("planning", dtype=I8, plan_stage=(2,), plan_gait=(2,)),  # plan_gait: the gait wished at the plan
    **_cols("planning", dtype=B1, steer_closing=(2,)),
    **_cols("planning", foot_turn_next=(2,)),  # the foot the planned step lands on (1: turned round)
    # how even the ground of a leg's next heel-off and of its planned swing is (1 level and even, 0 rough,
    # stairs or steep: reach.ground_level); their shape rows blend from the gait's rough one by it
    **_cols("planning", default=1.0, ho_level=(2,), swing_level=(2,)),
    # the least heel rise of a leg's heel-off (heel_off.heel_off_base): set as the heel-off begins, or
    # foreseen by a step planned before it
    **_cols("planning", ho_base=(2,)),
    **_cols("planning", swing_height=(2, 10, 2), swing_height_raw=(2, 10, 2), swing_rotation=(2, 4, 2),
            swing_timing=(2, TIMING_KNOTS + 1)),
    # the swings begun (the legs' count) whose curves start from the foot (planning.start_swings_from_feet)
    **_cols("planning", dtype=I4, swings_started=(2,)),
    # a step along a travel direction (swing_along): its swing's sideways bulge (else toward the hip line)
    **_cols("planning", swing_bulge=(2,)),
    **_cols("planning", dtype=B1, swing_along=(2,)),
    # pelvis; curve_values: the periodic curves' values this sub-step (the arms' read theirs); pelvis_wf and
    # pelvis_rot_wf: the hips as the keys and curves place them (the pose's hips: the legs')
    **_cols("pelvis", curves=PERIODIC_SHAPE, pelvis_angles=(3,), curve_values=(len(PERIODIC_CURVES),)),
    **_cols("pelvis", WF_POINT, pelvis_wf=(3,)),
    **_cols("pelvis", WF_ROTATION, pelvis_rot_wf=(3, 3)),
    # legs: the pose's hips (the pelvis's, lowered where a planted leg needs it: stance_limits) and leg rows
    # (its trunk, head and arm rows the upper body's), the foot each leg walks on (kernels/foot_turn.py: the
    # rest foot, or turned round for a backward step; the rest geometry where foot_turned is 0), anchors,
    # heel-off, the foot's pose, the swing's start, the stance limits
    **_cols("legs", WF_POINT, rows=UPPER_ROWS, joint_pos_wf=(N_CANON, 3)),
    **_cols("legs", WF_ROTATION, rows=UPPER_ROWS, joint_rot_wf=(N_CANON, 3, 3)),
    **_cols("legs", heel_off_ms=(2, 3), toe_off_ms=(2, 3), toe_len=(2,), foot_turned=(2,)),
    **_cols("legs", WF_POINT, heel_anchor_wf=(2, 3), ankle_anchor_wf=(2, 3), toe_anchor_wf=(2, 3),
            ankle_target_wf=(2, 3), heel_wf=(2, 3), toe_wf=(2, 3), swing_start_wf=(2, 3)),
    **_cols("legs", WF_YAW, foot_yaw=(2,), swing_start_yaw=(2,)),
    **_cols("legs", dtype=I4, swings=(2,)),  # swings begun
    **_cols("legs", land_rel=(2,), anchor_pitch=(2,), ho_knee0=(2,), ho_lift=(2,),
            foot_pitch=(2,), toe_bend=(2,), swing_toe_bend=(2,), swing_ground_y=(2,), knee_flex=(2,),
            sideroll_foot=(2,),  # feet rolled to the terrain's side slope (side_roll.side_roll_target)
            heel_lift=(2,),  # extra heel-off lift on steep slopes (slope.limit_heel_off_dorsiflexion)
            # how far a swing's planned height and pitch start from the foot as it was (legs.enter_phases)
            swing_rise=(2,), swing_turn=(2,),
            reach_drop=()),  # the pelvis drop keeping planted legs in reach (stance_limits)
    # upper body: the directly used angles, moving toward their parameters
    **_cols("upper_body", lean=(), spread=(), elbow_min=()),
    # level of detail (issue 8; gait_systems.lod): seconds a far walker's simulation lags the world clock
    **_cols(LOD, lod_debt_s=()),
}
"""Pool column name -> :class:`Column` (shape, dtype, owner, space, default)."""

STAGE_READS: dict[str, tuple[str, ...]] = {
    "clock": (
        "gait_wanted", "params", "plan_gait", "steer_hold", "steer_hold_tau", "steer_steered", "steer_tempo",
        "time_scale",
    ),
    "steering": (
        "ankle_anchor_wf", "ankle_target_wf", "clearance", "crossed", "cycle_s", "entity", "foot_turned",
        "foot_yaw", "foothold_nominal_x", "foothold_wf", "foothold_yaw", "gait", "heel_anchor_wf",
        "heel_off_ms", "heel_rest_ms", "heel_wf", "joint_pos_wf", "joint_rot_wf", "keys", "len_scale",
        "params", "pelvis_rot_wf", "pelvis_wf", "phase", "shin_len", "steer_closing", "swing_start_wf",
        "swing_start_yaw", "t",
        "tau", "thigh_len", "time_scale", "toe_anchor_wf", "toe_len_rest", "toe_off_ms", "toe_rest_ms",
        "toe_wf",
    ),
    "terrain": (
        "foot_yaw", "foothold_wf", "foothold_yaw", "gait", "heading", "heel_anchor_wf", "heel_off_ms",
        "heel_wf", "origin_ws", "phase", "toe_off_ms", "toe_wf",
    ),
    "planning": (
        "anchor_pitch", "crossed", "curves", "curves_target", "cycle_s", "extra_width", "foot_turned",
        "foot_yaw", "gait", "gait_from", "gait_wanted", "heading", "heel_anchor_wf", "heel_off_ms",
        "heel_rest_ms", "hips_height", "ho_knee0", "ho_lift", "len_scale", "origin_ws", "params", "phase",
        "plan_offset", "rest_rel_ms", "shin_len", "steer_has_target", "steer_replan", "steer_scale",
        "steer_target", "steer_yaw_offset", "steer_yaw_rate", "swing_start_wf", "swing_toe_bend", "t", "tau",
        "thigh_len", "toe_anchor_wf", "toe_len", "toe_len_rest", "toe_off_ms", "toe_rest_ms", "travel_yaw",
        "swing_back", "swing_rise", "swing_turn", "swings",
    ),
    "pelvis": (
        "curves_target", "gait", "keys", "steer_yaw_offset", "swing_back", "tau", "tau_old", "travel_yaw",
    ),
    "legs": (
        "crossed", "cycle_s", "entity", "foot_turn_next", "foothold_wf", "foothold_yaw", "gait", "ho_base",
        "ho_level", "swing_level", "ground_heel_y", "ground_pitch", "ground_toe_y", "heading", "heel_rest_ms",
        "origin_ws", "pelvis_rot_wf", "pelvis_wf", "phase", "rest_bone_frames_ms", "rest_rel_ms", "shin_len",
        "swing_along", "swing_bulge", "swing_height", "swing_rotation", "swing_timing", "swings_started", "t",
        "thigh_len", "toe_len_rest", "toe_rest_ms", "travel_yaw",
    ),
    "upper_body": (
        "arm_flexion", "arm_hang_ms", "arm_hinge_ms", "curve_values", "forearm_len", "params",
        "pelvis_angles", "rest_bone_frames_ms", "rest_rel_ms", "steer_yaw_offset", "trunk_lengths",
        "upper_arm_len",
    ),
}
"""Stage -> the columns it reads that it owns no part of: with those, the whole of what the stage touches
(:data:`STAGE_COLUMNS`). ``tests/gait/test_column_owners.py`` records
every read over a mixed walk and fails on a read not listed here, or on a listed one no longer made."""

STAGE_COLUMNS: dict[str, frozenset[str]] = {
    stage: frozenset(name for name, col in SCHEMA.items() if stage in col.writers) | set(reads)
    for stage, reads in STAGE_READS.items()}
"""Stage -> every column it may read or write (:meth:`WalkerPool.stage_view`)."""


FIXED: frozenset[str] = frozenset(name for name, col in SCHEMA.items() if col.owner == SPAWN)
"""Arrays written only at spawn (identity, rig constants): the stages read them and never write them,
so a narrowed pool (:meth:`WalkerPool.narrow`) holds them read-only and does not write them back."""


def columns_in(space: str) -> tuple[str, ...]:
    """The pool columns declared in ``space`` (:mod:`gait_systems.kernels.spaces`)."""
    return tuple(name for name, col in SCHEMA.items() if col.space == space)


TURNED_COLUMNS: dict[str, tuple[str, ...]] = {space: columns_in(space) for space in TURNED}
"""Space -> the columns in it that a turn of the walker frame transforms
(:func:`gait_systems.kernels.steering.reanchor`)."""


class StageView(dict):
    """The live rows of the columns one stage touches (:data:`STAGE_COLUMNS`), by name: the stage's typed
    contract with the pool. A column outside it raises KeyError naming the stage and the column."""

    def __init__(self, stage: str, arrays: dict[str, Array]) -> None:
        super().__init__(arrays)
        self.stage = stage

    def __missing__(self, name: str) -> Array:
        raise KeyError(f"stage {self.stage!r} touches pool column {name!r}, which it neither owns nor "
                       "declares in gait_systems.pool.STAGE_READS")


@dataclass
class FootstepEvent:
    """A heel strike or toe off: the data a game reads for sounds and dust.

    Attributes:
        entity: the walker.
        foot: ``"L"`` or ``"R"``.
        kind: ``"heel_strike"`` or ``"toe_off"``.
        time: world simulation time of the event, seconds.
        position_ws: ``(3,)`` world position of the heel (strike) or toe (toe off).
    """

    entity: int
    foot: str
    kind: str
    time: float
    position_ws: Array


@dataclass
class WalkerPool:
    """All walkers of one world (see the module docstring).

    Attributes:
        a: pool arrays by name (:data:`SCHEMA`), capacity rows, first ``count`` live.
        count: number of live walkers.
        rigs: gait rigs, indexed by the rows' ``model`` column.
        time: simulated seconds so far.
        events: footstep events of the last ``esper.process`` call.
        sub_dt: length of the sub-step being processed.
        step_dt: ``(count,)`` each live row's length of that sub-step: ``sub_dt``, more for a far walker
            catching up (see :mod:`gait_systems.lod`); the stages' rates use it.
    """

    a: dict[str, Array] = field(default_factory=dict)
    count: int = 0
    rigs: list = field(default_factory=list)
    time: float = 0.0
    events: list[FootstepEvent] = field(default_factory=list)
    sub_dt: float = 0.0
    step_dt: Array = field(default_factory=lambda: np.zeros(0))
    _narrowed: dict[str, Array] = field(default_factory=dict, repr=False)
    """Buffers the narrowed rows live in (:meth:`narrow`), reused from frame to frame."""

    def __post_init__(self) -> None:
        if not self.a:
            self.a = {name: np.zeros((4, *col.shape), dtype=col.dtype) for name, col in SCHEMA.items()}

    def allocate(self) -> int:
        """Append one walker row at its columns' defaults, growing capacity by doubling; returns the slot."""
        cap = self.a["entity"].shape[0]
        if self.count == cap:
            for name, arr in self.a.items():
                grown = np.zeros((2 * cap, *arr.shape[1:]), dtype=arr.dtype)
                grown[:cap] = arr
                self.a[name] = grown
        slot = self.count
        for name, arr in self.a.items():
            arr[slot] = SCHEMA[name].default
        self.count += 1
        return slot

    def release(self, slot: int) -> int | None:
        """Remove ``slot`` by moving the last walker into it; returns the moved entity or None."""
        last = self.count - 1
        moved = None
        if slot != last:
            for arr in self.a.values():
                arr[slot] = arr[last]
            moved = int(self.a["entity"][slot])
        self.count -= 1
        return moved

    def narrow(self, rows: Array) -> tuple[dict[str, Array], int]:
        """Make rows ``rows`` (ascending) the live rows ``0 .. rows.size - 1`` (copied into buffers
        kept between frames, so no frame allocates them), so stages run on them only; returns the
        full arrays and count for :meth:`widen`. The :data:`FIXED` arrays are read-only meanwhile."""
        full, count = self.a, self.count
        k = int(rows.size)
        buffers = self._narrowed
        if not buffers or next(iter(buffers.values())).shape[0] < k:  # a quarter spare: rows vary
            rows_kept = min(count, k + k // 4 + 16)
            buffers = self._narrowed = {name: np.empty((rows_kept, *arr.shape[1:]), dtype=arr.dtype)
                                        for name, arr in full.items()}
        self.a = {}
        for name, arr in full.items():
            part = np.take(arr, rows, axis=0, out=buffers[name][:k])
            part.flags.writeable = name not in FIXED
            self.a[name] = part
        self.count = k
        return full, count

    def widen(self, rows: Array, full: dict[str, Array], count: int) -> None:
        """Undo :meth:`narrow`: write the narrowed rows back to ``rows`` of ``full`` (all but the
        :data:`FIXED` arrays, which the stages did not change) and restore it."""
        for name, arr in self.a.items():
            if name not in FIXED:
                full[name][rows] = arr
        self.a, self.count = full, count

    def view(self, name: str) -> Array:
        """The live rows of array ``name`` (a view: writes go to the pool)."""
        return self.a[name][: self.count]

    def stage_view(self, stage: str) -> StageView:
        """The live rows of every column ``stage`` touches (:data:`STAGE_COLUMNS`), as views."""
        return StageView(stage, {name: self.a[name][: self.count] for name in STAGE_COLUMNS[stage]})
