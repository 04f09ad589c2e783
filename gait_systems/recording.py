"""Recording a simulation frame by frame, for measurements, plots and tests (no GL).

:func:`record_walk` runs ``esper.process`` and copies, for every walker of
the current world, what the measures in :mod:`gait_systems.metrics` need.
"""

from __future__ import annotations

from dataclasses import dataclass

import esper
import numpy as np

from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.foot_turn import real_foot_angles, real_heel_toe
from gait_systems.kernels.frames import yaw_pitch_matrix
from gait_systems.world import gait_world

Array = np.ndarray


@dataclass
class Recording:
    """Per-frame state of ``W`` walkers over ``F`` frames (world space, metres, radians).

    Attributes:
        dt: frame time step, seconds.
        entities: ``(W,)``.
        joints_ws: ``(F, W, 21, 3)`` canonical joint positions.
        rot_ws: ``(F, W, 21, 3, 3)`` canonical joint delta rotations (world, rest removed).
        heel_ws, toe_ws: ``(F, W, 2, 3)``.
        tip_ws: ``(F, W, 2, 3)`` the toes' tips (the toe point, the ball, plus the toes' length along the
            toes: the contact a heel-off foot rolls onto,
            :func:`gait_systems.kernels.heel_off.heel_off_ankle_into`).
        phase, t: ``(F, W, 2)`` leg phases and phase times.
        foot_yaw, foot_pitch: ``(F, W, 2)`` walker-frame foot yaw and pitch.
        pelvis_wf: ``(F, W, 3)`` pelvis (the pose's hips) in the walker frame (x forward, z right).
        pelvis_angles: ``(F, W, 3)`` pelvic rotation, list, tilt.
        heading: ``(W,)``.
        stride_len, cycle_s: ``(W,)`` actual stride length (m) and cycle duration (s) at the end.
        swing_height_raw, swing_height: ``(W, 2, 10, 2)`` last planned heel-height
            curves before and after terrain adaptation.
        turned: ``(F, W, 2)`` True where the leg walks on its foot turned round (a backward step lands
            toe first and rolls onto the heel: :mod:`gait_systems.kernels.foot_turn`).
    """

    dt: float
    entities: Array
    joints_ws: Array
    rot_ws: Array
    heel_ws: Array
    toe_ws: Array
    tip_ws: Array
    phase: Array
    t: Array
    foot_yaw: Array
    foot_pitch: Array
    pelvis_wf: Array
    pelvis_angles: Array
    heading: Array
    stride_len: Array
    cycle_s: Array
    swing_height_raw: Array
    swing_height: Array
    turned: Array


def toe_tips(toe_wf: Array, yaw: Array, toes_pitch: Array, toe_len: Array) -> Array:
    """Tips ``(..., 3)`` of toes of length ``toe_len`` from the toe points ``toe_wf`` ``(..., 3)``, pitched
    ``toes_pitch`` (the foot's pitch plus the toe joint's bend) and turned ``yaw``, walker frame."""
    c = np.cos(toes_pitch)
    return toe_wf + toe_len[..., None] * np.stack([np.cos(yaw) * c, np.sin(toes_pitch), -np.sin(yaw) * c], -1)


def record_walk(frames: int, dt: float = 1.0 / 60.0, on_frame=None) -> Recording:
    """Process ``frames`` frames of ``dt`` and record every walker of the current world.

    Args:
        frames: number of frames, >= 1.
        dt: seconds per frame.
        on_frame: optional ``callable(frame_index)`` run before each frame's
            ``esper.process`` (to change parameters mid-walk, say).
    """
    gait = gait_world()
    pool = gait.pool
    w = pool.count
    keep: dict[str, list[Array]] = {k: [] for k in ("joints", "rot", "heel", "toe", "tip", "phase", "t",
                                                    "yaw", "pitch", "pelvis", "angles", "turned")}
    for i in range(frames):
        if on_frame is not None:
            on_frame(i)
        esper.process(dt)
        turn = yaw_pitch_matrix(pool.view("heading"), np.zeros(w))  # steered walkers' frames turn
        keep["joints"].append(gait.to_world(pool.view("joint_pos_wf")))
        keep["rot"].append(turn[:, None] @ pool.view("joint_rot_wf"))
        # the real feet (a backward step's foot walks turned round: kernels/foot_turn.py)
        heel, toe = real_heel_toe(pool.a, np.arange(w))
        yaw, pitch, bend = real_foot_angles(pool.view("foot_yaw"), pool.view("foot_pitch"),
                                            pool.view("toe_bend"), pool.view("foot_turned"))
        keep["heel"].append(gait.to_world(heel))
        keep["toe"].append(gait.to_world(toe))
        keep["tip"].append(gait.to_world(toe_tips(toe, yaw, pitch + bend, pool.view("toe_len_rest"))))
        keep["yaw"].append(np.array(yaw))  # (copies: with no foot turned these are the pool's own)
        keep["pitch"].append(np.array(pitch))
        keep["turned"].append(pool.view("foot_turned") != 0.0)
        for key, name in (("phase", "phase"), ("t", "t"), ("angles", "pelvis_angles")):
            keep[key].append(pool.view(name).copy())
        keep["pelvis"].append(pool.view("joint_pos_wf")[:, CJ["hips"]].copy())  # (the legs lower it)
    eff = gait.effective_params(np.arange(w))
    cycle = pool.view("cycle_s")
    return Recording(
        dt=dt, entities=pool.view("entity").copy(),
        joints_ws=np.array(keep["joints"]), rot_ws=np.array(keep["rot"]),
        heel_ws=np.array(keep["heel"]), toe_ws=np.array(keep["toe"]), tip_ws=np.array(keep["tip"]),
        phase=np.array(keep["phase"]), t=np.array(keep["t"]), foot_yaw=np.array(keep["yaw"]),
        foot_pitch=np.array(keep["pitch"]), pelvis_wf=np.array(keep["pelvis"]),
        pelvis_angles=np.array(keep["angles"]), heading=pool.view("heading").copy(),
        stride_len=2.0 * eff["step"], cycle_s=cycle.copy(),
        swing_height_raw=pool.view("swing_height_raw").copy(), swing_height=pool.view("swing_height").copy(),
        turned=np.array(keep["turned"]),
    )
