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
from gait_systems.params import GaitParams

Array = np.ndarray

PARAM_NAMES: tuple[str, ...] = tuple(GaitParams.__dataclass_fields__)
"""Order of the parameter columns in ``pool.a["params"]``."""

P = {name: i for i, name in enumerate(PARAM_NAMES)}
"""Parameter name -> column."""

N_CANON = len(CANONICAL_JOINTS)
KEY_RING = 8
"""Pelvis keys kept per walker (ring buffer indexed by key number mod 8)."""

PERIODIC_CURVES = ("rotation", "list", "tilt", "shoulder_l", "shoulder_r", "elbow_l", "elbow_r")
"""Cycle curves with parameter-driven amplitudes, in ``pool.a["curves"]`` order."""

PERIODIC_OFFSETS = np.array([0.0, 0.0, 0.0, 0.06, 0.56, 0.06, 0.56])
"""Cycle time at which each periodic curve's x starts (arms: mid double support)."""

F8, I8, I4, B1 = np.float64, np.int8, np.int64, np.bool_

SCHEMA: dict[str, tuple[tuple[int, ...], type]] = {
    # identity and placement
    "entity": ((), I4), "model": ((), I4), "plan_offset": ((), F8),
    "origin_ws": ((3,), F8), "heading": ((), F8),
    # rig constants copied per walker (scaled metres, model rest space relative to hips)
    "len_scale": ((), F8), "time_scale": ((), F8), "hips_height": ((), F8),
    "thigh_len": ((2,), F8), "shin_len": ((2,), F8), "upper_arm_len": ((2,), F8),
    "forearm_len": ((2,), F8), "heel_off_ms": ((2, 3), F8), "toe_off_ms": ((2, 3), F8), "toe_len": ((2,), F8),
    "rest_rel_ms": ((N_CANON, 3), F8), "trunk_lengths": ((3,), F8),
    "rest_bone_frames_ms": ((2, 4, 3, 3), F8),  # thigh, shin, upper arm, forearm: frames.bone_frame
    "arm_hang_ms": ((2, 2, 3), F8), "arm_hinge_ms": ((2, 3), F8), "arm_flexion": ((2,), F8),
    "extra_width": ((), F8), "clearance": ((), F8),
    # parameters (raw GaitParams fields) and smoothed scalars
    "params": ((len(PARAM_NAMES),), F8), "lean": ((), F8), "spread": ((), F8), "elbow_min": ((), F8),
    # clock
    "tau": ((), F8), "t": ((2,), F8), "phase": ((2,), I8), "cycle_s": ((), F8),
    # legs
    "heel_anchor_wf": ((2, 3), F8), "ankle_anchor_wf": ((2, 3), F8), "toe_anchor_wf": ((2, 3), F8),
    "land_rel": ((2,), F8), "anchor_pitch": ((2,), F8), "ho_knee0": ((2,), F8), "ho_lift": ((2,), F8),
    "ho_base": ((2,), F8),
    "foot_yaw": ((2,), F8), "foot_pitch": ((2,), F8), "toe_bend": ((2,), F8),
    "ankle_target_wf": ((2, 3), F8), "heel_wf": ((2, 3), F8), "toe_wf": ((2, 3), F8),
    "foothold_wf": ((2, 3), F8), "foothold_yaw": ((2,), F8), "foothold_nominal_x": ((2,), F8),
    "plan_stage": ((2,), I8),
    "swing_start_wf": ((2, 3), F8), "swing_start_yaw": ((2,), F8), "swing_toe_bend": ((2,), F8),
    "swing_ground_y": ((2,), F8), "swing_height": ((2, 10, 2), F8), "swing_height_raw": ((2, 10, 2), F8),
    "swing_rotation": ((2, 4, 2), F8), "swing_timing": ((2, TIMING_KNOTS + 1), F8),
    # terrain samples (heel, toe per foot)
    "ground_heel_y": ((2,), F8), "ground_toe_y": ((2,), F8), "ground_pitch": ((2,), F8),
    "foot_terrain_angle": ((2,), F8),
    # pelvis
    "keys": ((KEY_RING, 3), F8), "curves": ((len(PERIODIC_CURVES), 13, 2), F8),
    "curves_target": ((len(PERIODIC_CURVES), 13, 2), F8),
    "pelvis_wf": ((3,), F8), "pelvis_angles": ((3,), F8),
    # output pose (walker frame positions and delta rotations of the canonical joints)
    "joint_pos_wf": ((N_CANON, 3), F8), "joint_rot_wf": ((N_CANON, 3, 3), F8),
    "knee_flex": ((2,), F8),
    # steering (issue 6; kernels/steering.py): set up by the steering stage on a row's first sub-step
    "steer_ready": ((), B1), "steer_steered": ((), B1), "steer_speed": ((), F8), "steer_heading": ((), F8),
    "steer_scale": ((), F8), "steer_turn": ((), F8), "steer_yaw_offset": ((), F8), "steer_yaw_rate": ((), F8),
    "steer_closing": ((2,), B1), "steer_hold": ((), B1),
    "steer_hold_tau": ((), F8), "steer_target": ((2,), F8), "steer_has_target": ((), B1),
    "steer_tempo": ((), F8),
    # walls and ledges ahead (issue 17; kernels/obstacles.py), checked at landings and new wishes
    "ahead_ready": ((), B1), "ahead_wish": ((), F8), "ahead_heading": ((), F8), "ahead_blocked": ((), B1),
    "ahead_stop": ((2,), F8), "ahead_age": ((), F8),
    # feet rolled to the terrain's side slope (issue 6; legs.side_roll_target)
    "sideroll_foot": ((2,), F8),
    # extra heel-off heel lift on steep slopes (issue 6; kernels/slope.limit_heel_off_dorsiflexion)
    "heel_lift": ((2,), F8),
    # the legs stage's pelvis drop keeping planted legs in reach (stance_limits.keep_stance_in_reach)
    "reach_drop": ((), F8),
    # level of detail (issue 8; gait_systems.lod): seconds a far walker's simulation lags the world clock
    "lod_debt_s": ((), F8),
}
"""Pool array name -> (trailing shape, dtype)."""

FIXED: frozenset[str] = frozenset({
    "entity", "model", "plan_offset", "len_scale", "time_scale", "hips_height", "thigh_len", "shin_len",
    "upper_arm_len", "forearm_len", "heel_off_ms", "toe_off_ms", "toe_len", "rest_rel_ms", "trunk_lengths",
    "rest_bone_frames_ms", "arm_hang_ms", "arm_hinge_ms", "arm_flexion",
    "extra_width", "clearance"})
"""Arrays written only at spawn (identity, rig constants): the stages read them and never write them,
so a narrowed pool (:meth:`WalkerPool.narrow`) holds them read-only and does not write them back."""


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
        final_substep: True while the stages run the frame's last sub-step.
    """

    a: dict[str, Array] = field(default_factory=dict)
    count: int = 0
    rigs: list = field(default_factory=list)
    time: float = 0.0
    events: list[FootstepEvent] = field(default_factory=list)
    sub_dt: float = 0.0
    step_dt: Array = field(default_factory=lambda: np.zeros(0))
    final_substep: bool = True
    _narrowed: dict[str, Array] = field(default_factory=dict, repr=False)
    """Buffers the narrowed rows live in (:meth:`narrow`), reused from frame to frame."""

    def __post_init__(self) -> None:
        if not self.a:
            self.a = {name: np.zeros((4, *shape), dtype=dt) for name, (shape, dt) in SCHEMA.items()}

    def allocate(self) -> int:
        """Append one zeroed walker row, growing capacity by doubling; returns the slot."""
        cap = self.a["entity"].shape[0]
        if self.count == cap:
            for name, arr in self.a.items():
                grown = np.zeros((2 * cap, *arr.shape[1:]), dtype=arr.dtype)
                grown[:cap] = arr
                self.a[name] = grown
        slot = self.count
        for arr in self.a.values():
            arr[slot] = 0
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
