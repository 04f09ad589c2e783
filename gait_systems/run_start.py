"""The pose a runner is spawned in: at cycle time 0 of the run (left heel just down, the right foot half
way through the flight's swing), its feet on the terrain, its first pelvis keys and the right leg's
step planned by the run's own planner (:mod:`gait_systems.kernels.run_planning`)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels import clock, pelvis
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.footholds import flat_foot
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.gaits import TABLES
from gait_systems.kernels.heel_off import heel_off_ankle, knee_reach
from gait_systems.kernels.legs import foot_points, swing_heel
from gait_systems.kernels.run_planning import (
    PUSH_OFF_LIFT,
    SIDE,
    hip_offset_at,
    low_key_height,
    plan_run_steps,
    plan_run_swings,
)
from gait_systems.kernels.swing import LANDING_PITCH

Array = np.ndarray

PELVIS_DUE = 2
"""``plan_stage`` of a leg with nothing planned yet (:data:`gait_systems.kernels.planning.PELVIS_DUE`)."""


def start_running(a: dict[str, Array], slot: int, eff: dict[str, Array],
                  ground: Callable[[Array, Array], Array]) -> None:
    """Initial feet, pelvis keys and leg phases of running pool row ``slot`` at cycle time 0 on the
    terrain (arguments as :func:`gait_systems.start_pose.start_walking`'s)."""
    rows = np.array([slot])
    gait = int(a["gait"][slot])

    def ground_rows(x: Array, z: Array) -> Array:
        return ground(x.reshape(1, -1), z.reshape(1, -1)).reshape(x.shape)

    step, width = eff["step"][0], eff["width"][0]
    holds = np.array([[0.0, 0.0, -0.5 * width], [-step, 0.0, 0.5 * width]])  # left just down, right's last
    holds[:, 1] = ground(holds[None, :, 0], holds[None, :, 2])[0]
    yaws = -SIDE * eff["fpa"][0]
    heel_off, toe_off = a["heel_off_ms"][slot], a["toe_off_ms"][slot]
    ankle, toe, pitch = flat_foot(holds, yaws, heel_off, toe_off, ground_rows)
    for name, value in (("foothold_wf", holds), ("foothold_nominal_x", holds[:, 0]), ("foothold_yaw", yaws),
                        ("foot_yaw", yaws), ("heel_anchor_wf", holds), ("ankle_anchor_wf", ankle),
                        ("toe_anchor_wf", toe), ("anchor_pitch", pitch), ("ground_pitch", pitch)):
        a[name][slot] = value
    a["land_rel"][slot] = LANDING_PITCH
    a["tau"][slot] = 0.0
    a["t"][slot] = TABLES.leg_offsets[gait]
    a["phase"][slot] = clock.phase_of(a["t"][slot:slot + 1], a["gait"][slot:slot + 1])[0]
    # the pelvis keys around the left's stance: its low key and the flights either side
    k0 = pelvis.key_number(np.zeros(1), np.array([gait])) + 1
    reach = knee_reach(a["thigh_len"][slot, 0], a["shin_len"][slot, 0], eff["stance_knee"][0])
    low_xz = np.array([[eff["offset"][0], -0.5 * eff["lateral"][0]]])
    offset = hip_offset_at(a, rows, np.zeros(1, dtype=np.int64), pelvis.key_time(k0, np.array([gait])))
    low_y = low_key_height(low_xz, offset, ankle[:1], np.atleast_1d(reach))[0]
    low = np.array([low_xz[0, 0], low_y, low_xz[0, 1]])
    a["keys"][slot] = 0.0
    high, lat = eff["vertical"][0], eff["lateral"][0]
    for dk, key in ((-2, (low[0] - step, low[1], 0.5 * lat)), (-1, (low[0] - 0.5 * step, low[1] + high, 0.0)),
                    (0, low), (1, (low[0] + 0.5 * step, low[1] + high, 0.0))):
        a["keys"][slot, (k0[0] + dk) % pelvis.RING] = key
    # the right foot took off at its toes, raised, and is in the air: its step planned as the planner would
    lift = np.full(1, PUSH_OFF_LIFT)
    ankle_off = heel_off_ankle(toe[1:], yaws[1:], pitch[1:], lift, toe_off[1:], a["toe_len"][slot, 1:])
    a["swing_start_wf"][slot, 1] = ankle_off[0] + apply(yaw_pitch_matrix(yaws[1:], pitch[1:] - lift),
                                                        heel_off[1:])[0]
    a["swing_start_yaw"][slot, 1] = yaws[1]
    a["swing_rotation"][slot, 1, :, 0] = np.linspace(0.0, 1.0, 4)
    a["swing_rotation"][slot, 1, 0, 1] = pitch[1] - PUSH_OFF_LIFT
    a["swing_ground_y"][slot, 1] = holds[1, 1]
    a["swing_rotation"][slot, 0, :, 0] = np.linspace(0.0, 1.0, 4)
    a["swing_rotation"][slot, 0, :, 1] = LANDING_PITCH
    plan_run_steps(a, rows, np.ones(1, dtype=np.int64), eff, ground)
    plan_run_swings(a, rows, np.ones(1, dtype=np.int64), eff, ground)
    a["plan_stage"][slot, 0] = PELVIS_DUE
    # Until the first process: the rest pose at the pelvis's start, the feet as their phases have them.
    a["joint_pos_wf"][slot] = a["rest_rel_ms"][slot] + pelvis.pelvis_position(
        np.zeros(1), a["keys"][slot:slot + 1], gait=np.array([gait]))[0]
    a["joint_rot_wf"][slot] = np.eye(3)
    swing_share = 1.0 - TABLES.phase_starts[gait, clock.SWING]
    u = (a["t"][slot, 1] - TABLES.phase_starts[gait, clock.SWING]) / swing_share
    leg_rows = {k: a[k][slot, 1:] for k in ("swing_start_wf", "foothold_wf", "swing_ground_y", "swing_height",
                                            "swing_rotation", "swing_start_yaw", "foothold_yaw",
                                            "swing_toe_bend")}
    heel_r, pitch_r, yaw_r, bend_r = swing_heel(leg_rows, np.full(1, u),
                                                a["rest_rel_ms"][slot, CJ["thigh.R"], 2:], gs.SHAPES[gait])
    land_ankle = holds[0] - apply(yaw_pitch_matrix(yaws[0], pitch[0] + LANDING_PITCH), heel_off[0])
    ankle_r = heel_r[0] - apply(yaw_pitch_matrix(yaw_r, pitch_r), heel_off[1:])[0]
    feet = np.stack([land_ankle, ankle_r])
    a["foot_pitch"][slot] = (pitch[0] + LANDING_PITCH, pitch_r[0])
    a["foot_yaw"][slot, 1] = yaw_r[0]
    a["toe_bend"][slot] = (0.0, bend_r[0])
    a["ankle_target_wf"][slot] = feet
    a["heel_wf"][slot], a["toe_wf"][slot] = foot_points(feet, a["foot_yaw"][slot], a["foot_pitch"][slot],
                                                        heel_off, toe_off)
