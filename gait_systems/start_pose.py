"""The pose a walker is spawned in: standing in gait at cycle time 0 (left heel just down, right in
heel-off), its feet on the terrain and its first pelvis keys planned as the step planning would."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels import clock, gait_shape, pelvis
from gait_systems.kernels.footholds import flat_foot
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.gaits import AIRBORNE, TABLES, TOE_PIVOT, behaviour_start
from gait_systems.kernels.heel_off import heel_off_base, heel_off_foot, people_foot
from gait_systems.kernels.hip_geometry import hip_offsets, pelvis_angles
from gait_systems.kernels.legs import foot_points
from gait_systems.kernels.planning import PELVIS_DUE, SIDE
from gait_systems.kernels.reach import (
    REACH_MARGIN,
    double_support_drop,
    ground_roughness,
    stance_reach_drop,
    step_level,
    trailing_heel_off,
)
from gait_systems.kernels.swing import LANDING_PITCH

Array = np.ndarray


def start_walking(a: dict[str, Array], slot: int, eff: dict[str, Array],
                  ground: Callable[[Array, Array], Array]) -> None:
    """Initial feet, pelvis keys and leg phases of pool row ``slot`` at cycle time 0 on the terrain.

    Args:
        a: the pool arrays (the row's rig constants, parameters and curves already written).
        slot: the row.
        eff: the row's effective parameters (:meth:`gait_systems.state.GaitWorld.effective_params`).
        ground: walker-frame ground heights ``(1, K)`` at ``(1, K)`` x and z.
    """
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
    a["t"][slot] = TABLES.leg_offsets[a["gait"][slot]]
    a["phase"][slot] = clock.phase_of(a["t"][slot:slot + 1], a["gait"][slot:slot + 1])[0]
    a["plan_stage"][slot] = PELVIS_DUE
    height, lateral, vertical = eff["height"][0], eff["lateral"][0], eff["vertical"][0]
    ms_r = (x_right + off, holds[1, 1] + height, 0.5 * lateral)
    ms_l = (x_right + step + off, holds[0, 1] + height, -0.5 * lateral)
    ds = (0.5 * (ms_r[0] + ms_l[0]), min(ms_r[1], ms_l[1]) - vertical, 0.0)
    a["keys"][slot] = 0.0
    for k, key in ((-1, ms_r), (0, ds), (1, ms_l)):
        a["keys"][slot, k % pelvis.RING] = key
    a["keys"][slot, 2] = (ms_l[0] + 0.5 * step, ds[1], 0.0)
    a["keys"][slot, 3] = (ms_l[0] + step, ms_r[1], 0.5 * lateral)
    land_ankle = holds[0] - apply(yaw_pitch_matrix(yaws[0], pitch[0] + LANDING_PITCH),
                                  a["heel_off_ms"][slot, 0])
    leg_len = a["thigh_len"][slot] + a["shin_len"][slot]
    ball = np.linalg.norm(a["toe_off_ms"][slot], axis=-1)
    a["ho_base"][slot] = heel_off_base(step, leg_len, ball)
    # the right heel-off's shape row for its ground, as the step planning chooses it (kernels/reach.py)
    level = step_level(ground_roughness(toe[1:], holds[:1], ground), holds[:1, 1] - holds[1:, 1], np.ones(1),
                       a["travel_yaw"][slot:slot + 1], people_foot(leg_len[1:], ball[1:]))
    a["ho_level"][slot, 1] = level[0]
    row = gait_shape.blend_rows(a["gait"][slot:slot + 1], level)
    trail_ankle, trail_reach = trailing_heel_off(toe[1:], yaws[1:], pitch[1:], a["ho_knee0"][slot, 1:],
                                                 a["ho_base"][slot, 1:], a["cycle_s"][slot:slot + 1],
                                                 a["toe_off_ms"][slot, 1:],
                                                 a["toe_len"][slot, 1:], a["thigh_len"][slot, 1:],
                                                 a["shin_len"][slot, 1:], shape=row)
    reach = leg_len * REACH_MARGIN
    hip_rel = a["rest_rel_ms"][slot, [CJ["thigh.L"], CJ["thigh.R"]]]
    # the left hip at its mid-stance key with the pelvis turned and listed there, as planning has it
    gaits = a["gait"][slot:slot + 1]
    ms_angles = pelvis_angles(a["curves"][slot:slot + 1], pelvis.key_time(np.ones((1, 1)), gaits[:, None]))
    ms_hip = a["keys"][slot, 1:2] + hip_offsets(ms_angles, hip_rel[:1])[:, 0]
    a["keys"][slot, 1, 1] -= stance_reach_drop(ms_hip, ankle[:1], reach[:1], eff["step"], gaits)[0]
    a["keys"][slot, 0, 1] -= double_support_drop(
        a["keys"][slot:slot + 1], np.zeros(1, dtype=np.int64), a["curves"][slot:slot + 1], hip_rel[:1],
        hip_rel[1:], land_ankle[None], trail_ankle, reach[:1], trail_reach,
        row[:, gait_shape.HEEL_OFF_END], gait=gaits)[0]
    # Until the first process: the rest pose at the pelvis's start, feet at their poses.
    a["joint_pos_wf"][slot] = a["rest_rel_ms"][slot] + pelvis.pelvis_position(
        np.zeros(1), a["keys"][slot:slot + 1], shape=gait_shape.TABLE, gait=gaits)[0]
    a["joint_rot_wf"][slot] = np.eye(3)
    # the right heel already raised as far as its knee's course asks for the hips as they start
    hip_right = a["joint_pos_wf"][slot, CJ["thigh.R"]]
    gait = a["gait"][slot]
    ho_start = behaviour_start(gait, TOE_PIVOT)
    u_right = (TABLES.leg_offsets[gait, 1] - ho_start) / (behaviour_start(gait, AIRBORNE) - ho_start)
    ankle_right, pitch_right, bend_right = heel_off_foot(
        toe[1], yaws[1], pitch[1], a["ho_knee0"][slot, 1], a["ho_base"][slot, 1], u_right,
        a["toe_off_ms"][slot, 1], a["toe_len"][slot, 1], hip_right, a["thigh_len"][slot, 1],
        a["shin_len"][slot, 1], row[0])
    a["ho_lift"][slot, 1] = pitch[1] - pitch_right
    # the feet posed as their phases have them (the left toes up about the landed heel, the right
    # heel raised): a far walker (level of detail) shows this pose until its first update
    feet = np.stack([land_ankle, ankle_right])
    a["foot_pitch"][slot] = (pitch[0] + LANDING_PITCH, pitch_right)
    a["toe_bend"][slot] = (0.0, bend_right)
    a["ankle_target_wf"][slot] = feet
    a["heel_wf"][slot], a["toe_wf"][slot] = foot_points(feet, yaws, a["foot_pitch"][slot],
                                                        a["heel_off_ms"][slot], a["toe_off_ms"][slot])
