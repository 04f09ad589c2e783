"""The legs stage's limits on the planned motion, applied every sub-step after the feet are placed.

The net under the planning (a planted leg never stretched past :data:`STANCE_REACH`: the pelvis comes
down instead), heel-off feet raised where the ankle would bend too far on slopes, and the feet rolled
to the terrain's side slope. In place on the pool's live rows ``s`` (name -> array views).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels import clock, ik, side_roll, slope
from gait_systems.kernels.gaits import TABLES

Array = np.ndarray

STANCE_REACH = 0.999
"""Share of thigh + shin a planted leg may span (knee about 5 degrees for equal segments): the
planning keeps stance legs within 0.995; the legs stage lowers the pelvis past this."""
STANCE_REACH_SOFTNESS = 0.001
"""Metres over which that pelvis drop eases in (:func:`gait_systems.kernels.ik.drop_into_reach`)."""
STANCE_REACH_RELAX = 0.1
"""Metres a second at which that drop may shrink: a leg leaving the ground (or a planted leg
coming back within reach) lets the pelvis up gradually, not in one frame."""

FEET, TOES = [CJ["foot.L"], CJ["foot.R"]], [CJ["toe.L"], CJ["toe.R"]]


def keep_stance_in_reach(s: dict[str, Array], phase: Array, pos: Array, hip_wf: Array,
                         step_dt: Array) -> None:
    """The net under the planning: where the planned pelvis would stretch a planted leg past
    :data:`STANCE_REACH` of its length (a parameter change, curved ground), lower the whole pelvis
    (the pose's hips ``pos`` and the hips ``hip_wf``; the pelvis stage's ``pelvis_wf`` stays as the keys
    put it) smoothly by what that leg needs, so
    the IK never pulls a planted foot off its anchor. The drop shrinks back at most
    :data:`STANCE_REACH_RELAX` per second of ``step_dt`` (``reach_drop`` holds it between sub-steps)."""
    planted = phase != clock.SWING
    reach = STANCE_REACH * (s["thigh_len"] + s["shin_len"])
    need = np.max(np.where(planted, ik.drop_into_reach(hip_wf, s["ankle_target_wf"], reach,
                                                        STANCE_REACH_SOFTNESS), 0.0), axis=1)
    drop = np.maximum(need, s["reach_drop"] - STANCE_REACH_RELAX * step_dt)
    s["reach_drop"][:] = drop
    if np.any(drop > 1e-9):
        drop = np.where(drop > 1e-9, drop, 0.0)  # per row, whoever shares the batch
        hips = CJ["hips"]
        pos[:, hips, 1] -= drop
        hip_wf[..., 1] -= drop[:, None]


def limit_dorsiflexion(s: dict[str, Array], t: Array, phase: Array, hip_wf: Array, step_dt: Array) -> None:
    """Heel-off feet raised further where the ankle would bend too far (see
    :func:`slope.limit_heel_off_dorsiflexion`); the toes bend back to stay flat."""
    time_left = (TABLES.phase_ends[s["gait"], clock.HEEL_OFF][:, None] - t) * s["cycle_s"][:, None]
    step_dt = np.broadcast_to(step_dt[:, None], t.shape)
    ground_slope = np.maximum(np.abs(s["anchor_pitch"]), np.abs(s["sideroll_foot"]))
    rate = slope.lift_rate(s["toe_off_ms"], s["thigh_len"] + s["shin_len"])
    # the pool's own arrays, flattened to feet (views), are written in place
    slope.limit_heel_off_dorsiflexion(
        (phase == clock.HEEL_OFF).ravel(), hip_wf.reshape(-1, 3), s["toe_anchor_wf"].reshape(-1, 3),
        s["foot_yaw"].ravel(), s["anchor_pitch"].ravel(), s["foot_pitch"].reshape(-1),
        ground_slope.ravel(),
        s["heel_lift"].reshape(-1), rate.ravel(), step_dt.ravel(), time_left.ravel(),
        s["toe_off_ms"].reshape(-1, 3), s["toe_len"].ravel(), s["thigh_len"].ravel(),
        s["shin_len"].ravel(),
        s["ankle_target_wf"].reshape(-1, 3),
        s["toe_bend"].reshape(-1))


def roll_feet(s: dict[str, Array], pos: Array, rot: Array, ground: Callable[[Array, Array], Array],
              step_dt: Array) -> None:
    """Feet follow the terrain's side slope (walker-frame ``ground``), at a bounded rate (see
    :func:`side_roll.side_roll_target`); ``pos``, ``rot``: the pose's joints."""
    lift = np.minimum(s["heel_wf"][..., 1] - s["ground_heel_y"], s["toe_wf"][..., 1] - s["ground_toe_y"])
    want = side_roll.side_roll_target(s["heel_wf"], s["toe_wf"], s["foot_yaw"], lift, ground)
    roll = s["sideroll_foot"]
    limit = side_roll.SIDE_ROLL_RATE * step_dt[:, None]
    roll += np.clip(want - roll, -limit, limit)
    if np.any(roll != 0.0):
        side_roll.roll_feet(pos, rot, roll, s["foot_yaw"], FEET, TOES)
