"""Measures of a recorded walk (issue 4's list), shared by the tests and the report.

Every function takes a :class:`gait_systems.recording.Recording` (and the
terrain where heights matter) and returns plain numpy results; none asserts.
"""

from __future__ import annotations

import numpy as np

from engine.terrain.base import Terrain
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.canonical import CANONICAL_PARENTS
from gait_systems.kernels.clock import HEEL_OFF, LOADING, MIDSTANCE, SWING
from gait_systems.kernels.legs import sagittal_leg_angles
from gait_systems.kernels.stance_room import centre_line_gap
from gait_systems.recording import Recording

Array = np.ndarray


def planted_slip(rec: Recording) -> Array:
    """Horizontal slip of each planted contact, metres, one value per stance (step).

    The contact point is the heel in loading response, heel and toe in
    mid-stance, the toes' tip in heel-off (which stays on the ground as the
    heel rises about the ball and the foot then rolls onto the toes, lifting the
    ball); a foot turned round for a backward step (``rec.turned``) lands on the
    ball, its toes flat to their tip, and rolls onto the heel, so its points swap
    parts (the tip held through loading, the heel through heel-off). Within each phase
    the point is compared with its position in the phase's first frame. Returns
    ``(S,)`` the largest slip of every stance that started and ended inside the
    recording.
    """
    out = []
    for w in range(rec.phase.shape[1]):
        for leg in range(2):
            ph = rec.phase[:, w, leg]
            heel, toe = rec.heel_ws[:, w, leg][:, [0, 2]], rec.toe_ws[:, w, leg][:, [0, 2]]
            tip = rec.tip_ws[:, w, leg][:, [0, 2]]
            stance_start = np.nonzero((ph[1:] != SWING) & (ph[:-1] == SWING))[0] + 1
            for a, b in zip(stance_start[:-1], stance_start[1:], strict=True):
                worst = 0.0
                land, lift = (tip, heel) if rec.turned[a, w, leg] else (heel, tip)
                for phase, points in ((LOADING, (land,)), (MIDSTANCE, (heel, toe)), (HEEL_OFF, (lift,))):
                    idx = np.arange(a, b)[ph[a:b] == phase]
                    for pts in points:
                        if idx.size:
                            worst = max(worst, float(np.max(np.linalg.norm(pts[idx] - pts[idx[0]], axis=-1))))
                out.append(worst)
    return np.array(out)


def clearance(rec: Recording, terrain: Terrain) -> tuple[Array, Array]:
    """Heel and toe height above the terrain ``(F, W, 2, 2)`` [..., (heel, toe)] and the swing mask."""
    pts = np.stack([rec.heel_ws, rec.toe_ws], axis=3)
    ground = terrain.height(pts[..., 0], pts[..., 2])
    return pts[..., 1] - ground, rec.phase == SWING


def stance_and_double_support(rec: Recording) -> tuple[Array, Array]:
    """Stance share per walker and leg ``(W, 2)`` and double-support share per walker ``(W,)``."""
    contact = rec.phase != SWING
    return contact.mean(axis=0), 0.5 * np.all(contact, axis=2).mean(axis=0)


def average_speed(rec: Recording, skip_s: float = 2.0) -> Array:
    """Mean forward pelvis speed ``(W,)`` in m/s over whole cycles after ``skip_s`` seconds."""
    start = int(round(skip_s / rec.dt))
    cycles = np.floor((rec.pelvis_wf.shape[0] - 1 - start) * rec.dt / rec.cycle_s)
    frames = np.round(cycles * rec.cycle_s / rec.dt).astype(int)
    w = np.arange(rec.pelvis_wf.shape[1])
    dist = rec.pelvis_wf[start + frames, w, 0] - rec.pelvis_wf[start, w, 0]
    return dist / (frames * rec.dt)


def heel_strikes(rec: Recording, walker: int, leg: int, after_s: float = 0.0) -> tuple[Array, Array]:
    """Times ``(K,)`` (s) and world heel positions ``(K, 3)`` of one foot's heel strikes after ``after_s``."""
    ph = rec.phase[:, walker, leg]
    frames = np.nonzero((ph[1:] == LOADING) & (ph[:-1] != LOADING))[0] + 1
    frames = frames[frames * rec.dt >= after_s]
    return frames * rec.dt, rec.heel_ws[frames, walker, leg]


def cadence_stride_speed(rec: Recording, walker: int, after_s: float = 2.0) -> tuple[float, float, float]:
    """Cadence (steps/min), mean stride (m) and speed (m/s, along the ground) of one walker, measured
    between its first and last left heel strikes after ``after_s`` (whole strides, any heading)."""
    t, at = heel_strikes(rec, walker, 0, after_s)
    strides = np.linalg.norm(np.diff(at[:, ::2], axis=0), axis=1)
    span = t[-1] - t[0]
    return 120.0 * (t.size - 1) / span, float(strides.mean()), float(strides.sum() / span)


def pelvis_peak_to_peak(rec: Recording, skip_s: float = 2.0) -> tuple[Array, Array]:
    """Median per-stride vertical and lateral peak-to-peak pelvis displacement ``(W,)`` each, metres."""
    start = int(round(skip_s / rec.dt))
    vert, lat = [], []
    for w in range(rec.pelvis_wf.shape[1]):
        per = max(2, int(round(rec.cycle_s[w] / rec.dt)))
        y = rec.pelvis_wf[start:, w, 1]
        z = rec.pelvis_wf[start:, w, 2]
        n = (y.size // per) * per
        vert.append(np.median(np.ptp(y[:n].reshape(-1, per), axis=1)))
        lat.append(np.median(np.ptp(z[:n].reshape(-1, per), axis=1)))
    return np.array(vert), np.array(lat)


def knee_bend_side(rec: Recording, heading: Array | None = None) -> Array:
    """Signed distance ``(F, W, 2)`` of each knee from its hip-ankle line toward the knee's
    reference direction (forward, turned by the foot's yaw); negative means bent backwards.
    ``heading``: the walkers' frame headings ``(F, W)`` frame by frame, for walkers that turned
    (default: the recording's last, ``rec.heading``, for every frame)."""
    out = np.empty(rec.phase.shape)
    for leg, sfx in enumerate("LR"):
        hip = rec.joints_ws[:, :, CJ[f"thigh.{sfx}"]]
        knee = rec.joints_ws[:, :, CJ[f"shin.{sfx}"]]
        ankle = rec.joints_ws[:, :, CJ[f"foot.{sfx}"]]
        yaw = rec.foot_yaw[:, :, leg] + (rec.heading[None, :] if heading is None else heading)
        ref = np.stack([np.cos(yaw), np.zeros_like(yaw), -np.sin(yaw)], axis=-1)
        axis = ankle - hip
        axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
        off = knee - hip
        off -= np.sum(off * axis, axis=-1, keepdims=True) * axis
        out[..., leg] = np.sum(off * ref, axis=-1)
    return out


def joint_angle_steps(rec: Recording) -> Array:
    """Largest frame-to-frame change of each joint's local rotation ``(F-1, W, 21)``, radians."""
    rot = rec.rot_ws
    names = list(CJ)
    parents = [CJ[CANONICAL_PARENTS[n]] if CANONICAL_PARENTS[n] else -1 for n in names]
    local = np.empty_like(rot)
    for j, p in enumerate(parents):
        local[:, :, j] = rot[:, :, j] if p < 0 else np.swapaxes(rot[:, :, p], -1, -2) @ rot[:, :, j]
    change = np.swapaxes(local[:-1], -1, -2) @ local[1:]
    cos = np.clip((np.trace(change, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    return np.arccos(cos)


def leg_angles(rec: Recording, walker: int = 0) -> Array:
    """Sagittal hip, knee and ankle angles ``(F, 2, 3)`` (radians, walker frame) of one walker.

    Hip flexion is measured against the pelvis (its tilt removed).
    """
    c, s = np.cos(rec.heading[walker]), np.sin(rec.heading[walker])
    unturn = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    out = np.empty((rec.phase.shape[0], 2, 3))
    for leg, sfx in enumerate("LR"):
        hip, knee, ankle = (rec.joints_ws[:, walker, CJ[f"{n}.{sfx}"]] @ unturn.T
                            for n in ("thigh", "shin", "foot"))
        out[:, leg] = sagittal_leg_angles(hip, knee, ankle, rec.foot_pitch[:, walker, leg])
        out[:, leg, 0] -= rec.pelvis_angles[:, walker, 2]
    return out


def all_finite(rec: Recording) -> bool:
    """True when no recorded array holds NaN or infinity."""
    return all(np.all(np.isfinite(getattr(rec, f))) for f in ("joints_ws", "rot_ws", "heel_ws", "toe_ws",
                                                              "pelvis_wf", "pelvis_angles"))


def swing_foot_gap(rec: Recording) -> Array:
    """Closest distance ``(F, W)`` (m) between the centre lines (heel to toes' tip) of a swinging foot
    and the other, planted foot, in each frame where exactly one foot swings (inf in the others): how
    near a swing passes the stance foot (issue 23: side steps keep 5 cm)."""
    heel, tip = rec.heel_ws, rec.tip_ws
    gap = centre_line_gap(heel[:, :, 0], tip[:, :, 0], heel[:, :, 1], tip[:, :, 1])
    one_swings = (rec.phase == SWING).sum(axis=2) == 1
    return np.where(one_swings, gap, np.inf)
