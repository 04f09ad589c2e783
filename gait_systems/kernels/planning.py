"""Per-step planning (GAIT_SPEC §8, §10), batched over the legs that plan this frame.

Before a leg pushes off, its step is planned once: the next foothold (one
step length ahead of the other foot, at the step width, toes out by the
progression angle), the pelvis keys around the landing (mid-stance above the
new foothold, double support by the search of
:mod:`gait_systems.kernels.pelvis_search`), then the swing's curves with the
uphill landing try and the terrain adaptation of
:mod:`gait_systems.kernels.swing`. Legs plan during heel-off, each walker at
its own offset in that window, so a crowd spreads the cost over frames.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from engine.maths.compiled import as_rows, jit
from gait_systems.canonical import CANONICAL_INDEX
from gait_systems.kernels import gait_shape
from gait_systems.kernels.clock import HEEL_OFF, LEG_OFFSETS, PHASE_STARTS, SWING
from gait_systems.kernels.curves import thirds_at, uniform_segment_y
from gait_systems.kernels.frames import apply, apply_into, yaw_pitch_matrix, yaw_roll_pitch_into
from gait_systems.kernels.heel_off import (
    BALL_LIFT,
    MAX_LIFT,
    heel_off_ankle,
    heel_off_base,
    heel_off_floor,
    heel_off_foot,
    heel_off_knee,
    knee_reach,
    lift_at_toe_off,
)
from gait_systems.kernels.pelvis import (
    KEY_START,
    height_ease,
    key_number,
    key_time,
    next_cycle_curves,
    pelvis_position,
)
from gait_systems.kernels.pelvis_search import FEASIBLE, HALF_SAMPLES, choose_double_support
from gait_systems.kernels.safety import foot_slope, safe_foothold
from gait_systems.kernels.slope import (
    double_support_height,
    downhill_landing,
    slope_step_share,
)
from gait_systems.kernels.steering import body_yaw_ahead, pelvis_turned
from gait_systems.kernels.swing import (
    LANDING_PITCH,
    SAMPLES,
    adapt_swing_to_terrain,
    build_swing_curves,
    correct_uphill_landing,
    ground_rows,
)
from gait_systems.kernels.swing_timing import swing_pace, timing_table

Array = np.ndarray
Ground = Callable[[Array, Array], Array]

PLAN_WINDOW = (0.35, 0.55)
"""Leg phase times between which a walker plans its leg's next step (its own offset inside)."""

SWING_PLAN_DELAY = 0.03
"""Leg phase time between the pelvis planning of a step and its swing planning."""

PLANNED, SWING_DUE, PELVIS_DUE = 0, 1, 2
"""``plan_stage`` values of a leg: step fully planned, swing still to plan, nothing planned yet."""

REACH_MARGIN = 0.995
"""Share of thigh + shin the planned stance, landing and pushing-off legs may stretch to (the knee
stays about 11 deg off straight, where it would turn fast for small foot moves)."""

DS_REACH_MARGIN = 0.97
"""Share of thigh + shin the landing leg (at heel strike) and the pushing-off leg (at toe off) may
stretch to in the double-support drop (knee about 28 deg off straight): at :data:`REACH_MARGIN` a leg
met full reach around those instants on rough ground and stairs, and its knee, near straight, turned
10-37 deg in a frame as the pelvis kept moving (issue 4's joint-jump measure)."""

ROUGH_REACH_MARGIN = 0.91
""":data:`DS_REACH_MARGIN` over rough ground (knee about 49 deg off straight): where the ground between
the trailing toes and the new foothold leaves their straight line by :data:`ROUGH_DEPTH` or more (a
stair's nose, a jag of H = 0.1 ground), the pelvis comes lower through double support, so neither the
landing knee nor the pushing-off knee meets full reach while the pelvis climbs or falls onto the new
level (issue 4, 30 s of every preset: frames with a joint over 10 deg a frame, stairs 46 -> 17, H = 0.1
17 -> 2 at 0.93; in the issue's 60 s, before :data:`STEP_UP_MARGIN`, 0.91 kept one frame over 10 deg
(10.4), 0.93 three (up to 11.2), 0.89 one (10.1), 0.95 eleven). Level ground and even ramps keep
:data:`DS_REACH_MARGIN`: a lower pelvis there deepens the stance knee and ankle beyond people's (up 10
deg: dorsiflexion 32 deg) and doubles the pelvis's vertical travel at 0.7 m/s."""

STEP_UP_MARGIN, STEP_UP_FULL = 0.02, 0.1
"""Share of thigh + shin the landing leg's double-support margin drops by further over rough ground
when the new foothold is higher (in proportion up to :data:`STEP_UP_FULL` metres of rise): landing
onto a high jag of H = 0.1 ground with the knee near its margin, the knee then folded 10.4 deg in the
first frame of loading response as the pelvis came over it (the issue's 60 s; now every lane stays
under 10 deg a frame for the full minute)."""

ROUGH_DEPTH = 0.04
"""Departure (m) of the ground from the straight line between trailing toes and new foothold from which
the double support uses :data:`ROUGH_REACH_MARGIN` (between, in proportion)."""

DS_SPAN = FEASIBLE
"""Shares of the way between the two mid-stance keys the double-support key's forward position is
kept within: the search's first-round span, which its second round overshot up to 0.81. The pelvis's
forward speed into and out of double support then differs at most 3:1: at the top of the down 10 deg
ramp it fell from 4.1 to 0.9 cm a frame at heel strike, and the trailing knee, its toes pinned,
straightened 13.0 deg in that frame (now 6.8 at most; (0.3, 0.7) bent the up-20 stance ankle to 33 deg
and the down-10 knee to 67)."""


THIGHS = [CANONICAL_INDEX["thigh.L"], CANONICAL_INDEX["thigh.R"]]
SWING_START = float(PHASE_STARTS[SWING])
HEEL_OFF_START = float(PHASE_STARTS[HEEL_OFF])
SIDE = np.array([-1.0, 1.0])
"""Lateral sign of the left and right leg (left is -Z)."""


def pelvis_angles(periodic: Array, tau: Array, later: tuple[Array, Array] | None = None) -> Array:
    """Pelvic rotation, list, tilt ``(N, S, 3)`` from the periodic curves ``(N, >=3, 13, 2)`` at cycle
    times ``tau`` ``(N, S)``.

    ``later``: ``(target curves (N, >=3, 13, 2), tau_now (N,))``; times in a later cycle than
    ``tau_now`` then read the target curves, which replace the current ones when their cycle wraps
    (a parameter change is in the target at once, in the current curves from their next segment):
    a step planned after a change and landing in the next cycle gets the hips it will have. They
    read them as the wrap makes them, their first point and handle continuing the current curves
    (:func:`gait_systems.kernels.pelvis.next_cycle_curves`): read as they stand, a step planned just
    before its walker's cycle wrapped got other hips than one planned just after (0.1 deg of list).
    """
    tau = as_rows(tau)
    if later is None:
        target, tau_now = periodic, np.full(tau.shape[0], np.inf)
    else:
        target, tau_now = next_cycle_curves(periodic, later[0]), later[1]
    out = np.empty((*tau.shape, 3))
    _angle_rows(as_rows(periodic), as_rows(target), tau, as_rows(tau_now), out)
    return out


@jit
def _angle_rows(periodic: Array, target: Array, tau: Array, tau_now: Array, out: Array) -> None:
    for i in range(tau.shape[0]):
        for j in range(tau.shape[1]):
            curves = target[i] if math.floor(tau[i, j]) > math.floor(tau_now[i]) else periodic[i]
            x = tau[i, j] % 1.0
            for c in range(3):
                out[i, j, c] = thirds_at(curves[c], x)


def hip_offsets(angles: Array, hip_rel_ms: Array) -> Array:
    """Hip joint minus pelvis ``(N, S, 3)`` for pelvis angles ``(N, S, 3)`` and rest offsets ``(N, 3)``."""
    angles = as_rows(angles)
    out = np.empty(angles.shape)
    _hip_rows(angles, as_rows(hip_rel_ms), out)
    return out


@jit
def _hip_rows(angles: Array, hip_rel: Array, out: Array) -> None:
    rot = np.empty((3, 3))
    for i in range(angles.shape[0]):
        for j in range(angles.shape[1]):
            yaw_roll_pitch_into(angles[i, j, 0], angles[i, j, 1], -angles[i, j, 2], rot)
            apply_into(rot, hip_rel[i], out[i, j])


def flat_foot(heel_wf: Array, yaw: Array, heel_off_ms: Array, toe_off_ms: Array,
              ground: Ground) -> tuple[Array, Array, Array]:
    """Ankle, toe and ground pitch of a foot put flat on the terrain with its heel at ``heel_wf``."""
    level_toe = heel_wf + apply(yaw_pitch_matrix(yaw, np.zeros_like(yaw)), toe_off_ms - heel_off_ms)
    g = ground(np.stack([heel_wf[:, 0], level_toe[:, 0]], 1), np.stack([heel_wf[:, 2], level_toe[:, 2]], 1))
    run = np.maximum(np.hypot(level_toe[:, 0] - heel_wf[:, 0], level_toe[:, 2] - heel_wf[:, 2]), 1e-6)
    pitch = np.arctan2(g[:, 1] - g[:, 0], run)
    rot = yaw_pitch_matrix(yaw, pitch)
    ankle = heel_wf - apply(rot, heel_off_ms)
    return ankle, ankle + apply(rot, toe_off_ms), pitch


FOOTHOLD_SHIFTS = np.array([0.0, -0.04, 0.04, -0.08, 0.08, -0.12, 0.12, -0.16, -0.20, -0.24])
"""Forward shifts (m) of a foothold tried when the foot would stand on uneven ground; on a tie of
:func:`foothold_shift`'s cost the earlier one wins."""

EDGE_STEP = 0.02
"""Height variation under a foot (m) from which a foothold costs more (see :func:`foothold_shift`)."""

EDGE_LIMIT = 0.05
"""Height variation under a foot (m) a foothold is never given while another shift avoids it: stairs'
edges (12 cm) always get whole-foot treads."""

SPREAD_TIE = 0.002
"""Height variations (m) within this of the least count as equal when every shift straddles an edge:
an even slope, alike under every shift, keeps its foothold (was: the shift float noise made least, up to
0.16 m, issue 9)."""

LONG_STEP_WEIGHT = 2.0
"""Cost per square metre of a step made longer than its nominal length by the shifts of its two footholds
(this one's minus the stance foot's), against 1 per square metre of shift: a foot set back stays back a
step or two rather than being followed by a long step, whose double support the pelvis must crouch through
(issue 4: steps of 1.0-1.07 m for a 0.83 m nominal drove toe-off joint turns of 12-16 deg a frame)."""

LONGEST_GROWTH = 0.2
"""Most (m) the shifts may lengthen a step beyond its nominal length: a longer one is never chosen (on
rough ground the only even foothold was 27 cm beyond a stance foot set back, and the legs spanned
1.07 m and 20 cm up through a 38 cm deep double support)."""

SPREAD_WEIGHT = 1.0
"""Cost per square metre of height variation under the foot beyond :data:`EDGE_STEP`: on rough ground a
slightly uneven foothold beats a shift (the hard rule of 2 cm sent brisk walkers on H = 0.3 ground into
long steps, 13.6 deg a frame at toe off; now 9.7)."""


FOOT_MARGIN = 0.01
"""Ground (m) sampled behind the heel and beyond the toes' tip when a foothold is chosen."""


def foothold_shift(heel_x: Array, heel_z: Array, yaw: Array, heel_to_toe_ms: Array, toe_len: Array,
                   ground: Ground, prev_shift: Array) -> Array:
    """Forward shift ``(N,)`` that keeps a planned foot off terrain edges and steps near their length
    (ours, beyond the spec).

    The ground is sampled at 8 points over the foot's own length, from :data:`FOOT_MARGIN` behind the
    heel to as far beyond the toes' tip (``toe_len`` ahead of the toe point), for each shift in
    :data:`FOOTHOLD_SHIFTS`: a longer span (it was 2.1 heel-to-ball lengths, 0.36 m for the adult)
    straddles every 35 cm tread, so no shift was free of the edge and a toe landed 4 cm inside the
    riser. Shifts whose height variation reaches :data:`EDGE_LIMIT` are
    out while any other is in (else those within :data:`SPREAD_TIE` of the least variation remain);
    of the rest the cheapest wins: shift squared, the lengthening of the step beyond its nominal
    (``shift - prev_shift``, the stance foot's own shift) squared times :data:`LONG_STEP_WEIGHT`, and
    the variation beyond :data:`EDGE_STEP` squared times :data:`SPREAD_WEIGHT`. Smooth ground keeps
    the nominal foothold; stairs get whole-foot treads.
    """
    run = np.maximum(np.hypot(heel_to_toe_ms[:, 0], heel_to_toe_ms[:, 2]), 1e-6)
    along = (np.linspace(0.0, 1.0, 8)[None] * (run + toe_len + 2.0 * FOOT_MARGIN)[:, None]
             - FOOT_MARGIN) / run[:, None]
    dx = heel_to_toe_ms[:, 0] * np.cos(yaw) + heel_to_toe_ms[:, 2] * np.sin(yaw)
    dz = -heel_to_toe_ms[:, 0] * np.sin(yaw) + heel_to_toe_ms[:, 2] * np.cos(yaw)
    xs = heel_x[:, None, None] + FOOTHOLD_SHIFTS[None, :, None] + (dx[:, None] * along)[:, None, :]
    zs = np.broadcast_to(heel_z[:, None, None] + (dz[:, None] * along)[:, None, :], xs.shape)
    n, k, m = xs.shape
    heights = ground(xs.reshape(n, k * m), zs.reshape(n, k * m)).reshape(n, k, m)
    spread = np.ptp(heights, axis=2)
    longer = np.maximum(FOOTHOLD_SHIFTS - prev_shift[:, None], 0.0)
    short = longer <= LONGEST_GROWTH
    ok = (spread < EDGE_LIMIT) & short
    tie = spread <= np.min(np.where(short, spread, np.inf), axis=1, keepdims=True) + SPREAD_TIE
    allowed = np.where(np.any(ok, axis=1, keepdims=True), ok, tie & short)
    cost = (FOOTHOLD_SHIFTS ** 2 + LONG_STEP_WEIGHT * longer ** 2
            + SPREAD_WEIGHT * np.maximum(spread - EDGE_STEP, 0.0) ** 2 + 1e-9 * np.arange(k))
    return FOOTHOLD_SHIFTS[np.argmin(np.where(allowed, cost, np.inf), axis=1)]


def plan_steps(s: dict[str, Array], walkers: Array, legs: Array, eff: dict[str, Array],
               ground: Ground) -> None:
    """First planning stage of leg ``legs[i]`` of walker ``walkers[i]``'s next step (in place on ``s``):
    the foothold, its pelvis keys and the double-support search (:func:`plan_swings` follows).

    Args:
        s: pool arrays (full rows, indexed by walker).
        walkers: ``(N,)`` walker rows.
        legs: ``(N,)`` 0 (left) or 1 (right).
        eff: effective parameters ``(N,)`` each, scaled to the walker's leg:
            ``step``, ``width``, ``fpa`` (rad), ``offset``, ``lateral``, ``vertical``,
            ``height`` (hip height at mid-stance above the ground), ``knee_lift``,
            ``weights`` ``(N, 3)``.
        ground: terrain heights at walker-frame ``(x, z)`` of shape ``(N, ...)``.
    """
    n = walkers.size
    w, leg, other = walkers, legs, 1 - legs
    side = SIDE[leg]
    tau = s["tau"][w]
    t_leg = np.mod(tau + LEG_OFFSETS[leg], 1.0)
    tau_land = tau + (1.0 - t_leg)
    k_ds = np.rint(4.0 * tau_land).astype(np.int64)
    heel_off, toe_off = s["heel_off_ms"][w, leg], s["toe_off_ms"][w, leg]
    heel_off_o, toe_off_o = s["heel_off_ms"][w, other], s["toe_off_ms"][w, other]
    thigh, shin = s["thigh_len"][w, leg], s["shin_len"][w, leg]

    # 1. Next foothold and its pelvis keys.
    hold_other = s["foothold_wf"][w, other]
    new_z = side * 0.5 * eff["width"]
    yaw_new = -side * eff["fpa"]

    prev_shift = hold_other[:, 0] - s["foothold_nominal_x"][w, other]

    def place(nominal_x: Array) -> tuple[Array, Array, Array]:
        x = nominal_x + foothold_shift(nominal_x, new_z, yaw_new, toe_off - heel_off, s["toe_len"][w, leg],
                                         ground, prev_shift)
        return x, ground(x[:, None], new_z[:, None])[:, 0], foot_slope(x, new_z, yaw_new, toe_off - heel_off,
                                                                       ground)

    nominal = s["foothold_nominal_x"][w, other] + eff["step"]
    new_x, new_y, slope = place(nominal)
    share = slope_step_share(flat_foot(np.stack([new_x, new_y, new_z], 1), yaw_new, heel_off, toe_off,
                                       ground)[2])
    if np.any(share < 1.0):
        nominal = s["foothold_nominal_x"][w, other] + share * eff["step"]
        new_x, new_y, slope = place(nominal)
    nominal, hold_new = safe_foothold(nominal, np.stack([new_x, new_y, new_z], axis=1), slope,
                                      s["foothold_nominal_x"][w, other], hold_other,
                                      s["foothold_nominal_x"][w, leg], s["foothold_wf"][w, leg],
                                      share * eff["step"], thigh + shin, place, ground)
    new_x, new_y = hold_new[:, 0], hold_new[:, 1]
    keys = s["keys"][w].copy()
    rows = np.arange(n)
    ms_other = keys[rows, np.mod(k_ds - 1, 8)]
    ms_new = np.stack([new_x + eff["offset"], new_y + eff["height"], side * 0.5 * eff["lateral"]], 1)
    ds_y = double_support_height(ms_other[:, 1], new_y - hold_other[:, 1], new_x - hold_other[:, 0],
                                 eff["vertical"])
    keys[rows, np.mod(k_ds, 8)] = np.stack([0.5 * (ms_other[:, 0] + ms_new[:, 0]), ds_y,
                                            np.zeros(n)], 1)
    keys[rows, np.mod(k_ds + 1, 8)] = ms_new

    # 2. Double-support search: stance foot of both halves at 25 + 25 samples.
    half = np.linspace(0.0, 1.0, HALF_SAMPLES, endpoint=False)
    tau_ms_other = key_time(k_ds - 1)
    tau_s = tau_ms_other[:, None] + 0.25 * np.concatenate([half, 1.0 + np.linspace(0, 1, HALF_SAMPLES)])
    yaw_o = s["foothold_yaw"][w, other]
    ankle_o, toe_o, pitch_o = flat_foot(hold_other, yaw_o, heel_off_o, toe_off_o, ground)
    curves_now = s["curves"][w]
    later = (s["curves_target"][w], tau)
    angles = pelvis_angles(curves_now, tau_s, later)
    hip_rel = s["rest_rel_ms"][w][:, THIGHS]
    offs = np.concatenate([hip_offsets(angles[:, :HALF_SAMPLES], hip_rel[rows, other]),
                           hip_offsets(angles[:, HALF_SAMPLES:], hip_rel[rows, leg])], 1)
    # the old stance foot in heel-off under the hips of the keys as they stand (the double-support key
    # at its first guess), as the legs will raise its heel
    u_ho = ((KEY_START + 0.25 * (1.0 + half) - HEEL_OFF_START) / (SWING_START - HEEL_OFF_START))[None, :]
    hip_first = pelvis_position(tau_s[:, :HALF_SAMPLES], keys[:, None]) + offs[:, :HALF_SAMPLES]
    ankle1, pitch1, _ = heel_off_foot(toe_o[:, None], yaw_o[:, None], pitch_o[:, None],
                                      s["ho_knee0"][w, other][:, None], s["ho_base"][w, other][:, None],
                                      np.broadcast_to(u_ho, hip_first.shape[:2]),
                                      toe_off_o[:, None], s["toe_len"][w, other][:, None], hip_first,
                                      s["thigh_len"][w, other][:, None], s["shin_len"][w, other][:, None])
    ankle_n, _, pitch_n = flat_foot(hold_new, yaw_new, heel_off, toe_off, ground)
    stance = {
        "ankle_wf": np.concatenate([ankle1, np.repeat(ankle_n[:, None], HALF_SAMPLES, 1)], 1),
        "foot_pitch": np.concatenate([pitch1, np.repeat(pitch_n[:, None], HALF_SAMPLES, 1)], 1),
        "foot_yaw": np.concatenate([np.repeat(yaw_o[:, None], HALF_SAMPLES, 1),
                                    np.repeat(yaw_new[:, None], HALF_SAMPLES, 1)], 1),
        "thigh_len": np.concatenate([np.repeat(s["thigh_len"][w, other][:, None], HALF_SAMPLES, 1),
                                     np.repeat(thigh[:, None], HALF_SAMPLES, 1)], 1),
        "shin_len": np.concatenate([np.repeat(s["shin_len"][w, other][:, None], HALF_SAMPLES, 1),
                                    np.repeat(shin[:, None], HALF_SAMPLES, 1)], 1),
    }
    # The new mid-stance maximum must let the stance leg reach its flat foot.
    reach_l = (thigh + shin) * REACH_MARGIN
    ms_hip = ms_new + hip_offsets(pelvis_angles(curves_now, key_time(k_ds + 1)[:, None], later),
                                  hip_rel[rows, leg])[:, 0]
    keys[rows, np.mod(k_ds + 1, 8), 1] -= stance_reach_drop(ms_hip, ankle_n, reach_l, eff["step"])
    land_ankle = hold_new - apply(yaw_pitch_matrix(yaw_new, np.full(n, LANDING_PITCH)), heel_off)
    margin, land_margin = double_support_margins(toe_o, hold_new, new_y - hold_other[:, 1], ground,
                                                 knee_reach(thigh, shin,
                                                            gait_shape.value(gait_shape.LANDING_KNEE))
                                                 / (thigh + shin))
    base_o = heel_off_base(eff["step"], thigh + shin, np.linalg.norm(toe_off_o, axis=-1))
    trail_ankle, reach_o = trailing_heel_off(toe_o, yaw_o, pitch_o, s["ho_knee0"][w, other], base_o,
                                             s["cycle_s"][w], toe_off_o,
                                             s["toe_len"][w, other], s["thigh_len"][w, other],
                                             s["shin_len"][w, other], margin)

    # The hip offsets at heel strike and through heel-off do not depend on the keys: once per walker.
    offs_at = ds_hip_offsets(k_ds, curves_now, hip_rel[rows, leg], hip_rel[rows, other], later)

    def drop_for(trial_keys: Array, idx: Array) -> Array:
        return double_support_drop(trial_keys, k_ds[idx], curves_now[idx], hip_rel[idx, leg[idx]],
                                   hip_rel[idx, other[idx]], land_ankle[idx], trail_ankle[idx],
                                   reach_l[idx] * (land_margin[idx] / REACH_MARGIN), reach_o[idx],
                                   offs_at[idx])

    keys[rows, np.mod(k_ds, 8), 0] = choose_double_support(keys, k_ds, stance, offs, eff["weights"], drop_for)
    x_ms, span = ms_other[:, 0], keys[rows, np.mod(k_ds + 1, 8), 0] - ms_other[:, 0]
    keys[rows, np.mod(k_ds, 8), 0] = np.clip(keys[rows, np.mod(k_ds, 8), 0], x_ms + DS_SPAN[0] * span,
                                             x_ms + DS_SPAN[1] * span)

    # 3. Keep both legs in reach around the landing: lower the minimum if still needed.
    keys[rows, np.mod(k_ds, 8), 1] -= drop_for(keys, np.arange(n))

    # 4. A deep double support recovers over the next steps, not in one quarter cycle.
    top = keys[rows, np.mod(k_ds, 8), 1] + recovery_rise(eff["vertical"], new_y - hold_other[:, 1])
    keys[rows, np.mod(k_ds + 1, 8), 1] = np.minimum(keys[rows, np.mod(k_ds + 1, 8), 1], top)

    s["keys"][w] = keys
    s["foothold_wf"][w, leg] = hold_new
    s["foothold_nominal_x"][w, leg] = nominal
    s["foothold_yaw"][w, leg] = yaw_new
    s["plan_stage"][w, leg] = SWING_DUE
    # the least heel rise of this leg's next heel-off, from this step; a heel-off under way keeps its own
    # (a stop replanned mid heel-off shortened it: the heel stopped rising for a frame as the hips went on,
    # and the knee straightened 10 deg)
    rising = s["phase"][w, leg] == HEEL_OFF
    s["ho_base"][w, leg] = np.where(rising, s["ho_base"][w, leg],
                                    heel_off_base(eff["step"], thigh + shin,
                                                  np.linalg.norm(s["toe_off_ms"][w, leg], axis=-1)))


def plan_swings(s: dict[str, Array], walkers: Array, legs: Array, eff: dict[str, Array],
                ground: Ground, samples: int = SAMPLES) -> None:
    """Second planning stage: the swing's curves, uphill landing try, adaptation to terrain and pace.

    Runs a few frames after :func:`plan_steps` (the pelvis keys and the
    foothold are known), so a step's two expensive parts fall in different
    frames. Arguments as :func:`plan_steps`, and ``samples``: swing samples the
    terrain adaptation checks (fewer for distant walkers, :mod:`gait_systems.lod`);
    writes ``swing_height``, ``swing_height_raw``, ``swing_rotation`` and the swing's pace
    ``swing_timing`` (:mod:`gait_systems.kernels.swing_timing`).
    """
    n = walkers.size
    w, leg = walkers, legs
    rows = np.arange(n)
    tau = s["tau"][w]
    tau_land = tau + (1.0 - np.mod(tau + LEG_OFFSETS[leg], 1.0))
    heel_off, toe_off = s["heel_off_ms"][w, leg], s["toe_off_ms"][w, leg]
    thigh, shin = s["thigh_len"][w, leg], s["shin_len"][w, leg]
    hold_new, yaw_new = s["foothold_wf"][w, leg], s["foothold_yaw"][w, leg]
    new_y = hold_new[:, 1]
    hip_rel = s["rest_rel_ms"][w][:, THIGHS]
    u = np.linspace(0.0, 1.0, samples + 1)  # the push-off (u = 0) is simulated for the timing only
    tau_sw = tau_land[:, None] - (1.0 - SWING_START) * (1.0 - u)[None, :]
    hip_sw = _hips_at(s, w, leg, tau, tau_sw)
    # the foot at toe off, its heel raised as the legs will raise it for the hips of heel-off, followed
    # from heel-off's start whenever the planning runs (from the lift at the planning, the swing
    # depended on the walker's planning offset and on its planning turn: a crowd, a lone walker and
    # two walkers of one model then walked millimetres apart); a leg already in swing has its own
    t_now = np.mod(tau + LEG_OFFSETS[leg], 1.0)
    t_ho = HEEL_OFF_START + (SWING_START - HEEL_OFF_START) * np.arange(1, TOE_OFF_STEPS + 1) / TOE_OFF_STEPS
    yaw, anchor_pitch = s["foot_yaw"][w, leg], s["anchor_pitch"][w, leg]
    toe_anchor, toe_len = s["toe_anchor_wf"][w, leg], s["toe_len"][w, leg]
    swinging = s["phase"][w, leg] == SWING
    lift = lift_at_toe_off(np.where(swinging, s["ho_lift"][w, leg], 0.0),
                           np.where(swinging, SWING_START, HEEL_OFF_START),
                           _hips_at(s, w, leg, tau, tau[:, None] + t_ho[None, :] - t_now[:, None]),
                           s["cycle_s"][w], toe_anchor, yaw, anchor_pitch, s["ho_knee0"][w, leg],
                           s["ho_base"][w, leg], toe_off, toe_len, thigh, shin)
    ankle_end = heel_off_ankle(toe_anchor, yaw, anchor_pitch, lift, toe_off, toe_len)
    pitch_start, bend = anchor_pitch - lift, np.minimum(lift, BALL_LIFT)
    start_heel = ankle_end + apply(yaw_pitch_matrix(yaw, pitch_start), heel_off)
    ground_start = s["heel_anchor_wf"][w, leg, 1]
    height, rotation = build_swing_curves(start_heel[:, 1], ground_start, new_y, pitch_start,
                                          eff["knee_lift"])
    rotation = downhill_landing(rotation, flat_foot(hold_new, yaw_new, heel_off, toe_off, ground)[2])
    raw = height.copy()
    rotation = correct_uphill_landing(rotation, hip_sw[:, -1], hold_new, yaw_new, thigh, shin,
                                      heel_off, toe_off, ground)
    swing_rows = {
        "swing_start_wf": start_heel, "foothold_wf": hold_new, "swing_ground_y": ground_start,
        "swing_height": height, "swing_rotation": rotation,
        "swing_start_yaw": s["foot_yaw"][w, leg], "foothold_yaw": yaw_new, "swing_toe_bend": bend,
    }
    height = adapt_swing_to_terrain(swing_rows, hip_sw[:, 1:], u[1:], hip_rel[rows, leg, 2], thigh, shin,
                                    heel_off, toe_off, ground)
    progress = swing_pace({**swing_rows, "swing_height": height}, hip_sw, hip_rel[rows, leg, 2], thigh, shin,
                          heel_off, toe_off, (1.0 - SWING_START) * s["cycle_s"][w])
    s["swing_timing"][w, leg] = timing_table(progress)
    s["swing_height"][w, leg] = height
    s["swing_height_raw"][w, leg] = raw
    s["swing_rotation"][w, leg] = rotation
    s["plan_stage"][w, leg] = PLANNED


TOE_OFF_STEPS = 20
"""Evenly spaced instants of heel-off, the last at toe off, at which :func:`plan_swings` follows the
heel's rise (0.019 cycles apart, as the 12 from the planning to toe off were)."""


def _hips_at(s: dict[str, Array], w: Array, leg: Array, tau: Array, tau_at: Array) -> Array:
    """Hips ``(N, M, 3)`` of legs ``leg`` of walkers ``w`` (walker frame) at cycle times ``tau_at``
    ``(N, M)`` as the pelvis keys and curves now plan them (``tau``: ``(N,)`` the walkers' cycle time), the
    body turned as far as it will still be catching up with its frame."""
    yaw_ahead = body_yaw_ahead(s, w, tau_at)
    angles = pelvis_angles(s["curves"][w], tau_at, (s["curves_target"][w], tau))
    angles[..., 0] += yaw_ahead
    keys = np.broadcast_to(s["keys"][w][:, None], (*tau_at.shape, 8, 3))
    hip_rel = s["rest_rel_ms"][w, np.asarray(THIGHS)[leg]]
    return pelvis_turned(tau_at, keys, yaw_ahead) + hip_offsets(angles, hip_rel)


def keep_planned_stance_in_reach(s: dict[str, Array], walkers: Array, ground: Ground) -> None:
    """Lower the planned mid-stance keys of walkers ``walkers`` that the pelvis is not yet heading
    for, so their stance legs still reach the flat feet with the rotation curves as they are now.

    A parameter change blends the pelvis rotation, list and tilt in from the next curve segment, which
    moves the hips of steps planned before it: the stance leg of a coming mid-stance lost reach (up to
    0.7 % of thigh + shin) and the flat heel rose and fell 3-5 mm (issue 9's soak). Run after a
    parameter change (in place on ``s``). A key is only moved while the pelvis is before the segment
    that ends on it, so the pelvis path does not jump: in a mid-stance -> double-support segment
    (key ``k`` odd) the mid-stance keys ``k + 2`` (planned) and ``k + 4`` (when planned), else ``k + 3``
    (when planned).

    Args:
        s: pool arrays (full rows); walkers: ``(N,)`` rows; ground: terrain heights as in :func:`plan_steps`.
    """
    k = key_number(s["tau"][walkers])
    odd = np.mod(k, 2) == 1
    for k_ms, always in ((k + np.where(odd, 2, 3), odd), (k + 4, np.zeros_like(odd))):
        leg = np.mod((k_ms - 1) // 2, 2)  # the leg landing at the double-support key before k_ms
        ready = (always | (s["plan_stage"][walkers, leg] != PELVIS_DUE)) & (odd | (k_ms == k + 3))
        if np.any(ready):
            _lower_to_reach(s, walkers[ready], leg[ready], k_ms[ready], ground_rows(ground, ready))


def _lower_to_reach(s: dict[str, Array], w: Array, leg: Array, k_ms: Array, ground: Ground) -> None:
    """Lower mid-stance keys ``k_ms`` of walkers ``w`` by :func:`stance_reach_drop` of leg ``leg``."""
    rows = np.arange(w.size)
    ms_key, ms_prev = s["keys"][w, np.mod(k_ms, 8)], s["keys"][w, np.mod(k_ms - 2, 8)]
    hip_rel = s["rest_rel_ms"][w][rows, np.array(THIGHS)[leg]]
    angles = pelvis_angles(s["curves"][w], key_time(k_ms)[:, None], (s["curves_target"][w], s["tau"][w]))
    ms_hip = ms_key + hip_offsets(angles, hip_rel)[:, 0]
    ankle, _, _ = flat_foot(s["foothold_wf"][w, leg], s["foothold_yaw"][w, leg], s["heel_off_ms"][w, leg],
                            s["toe_off_ms"][w, leg], ground)
    reach = (s["thigh_len"][w, leg] + s["shin_len"][w, leg]) * REACH_MARGIN
    s["keys"][w, np.mod(k_ms, 8), 1] -= stance_reach_drop(ms_hip, ankle, reach, ms_key[:, 0] - ms_prev[:, 0])


RECOVERY_AMPLITUDES = 2.5
"""Most the pelvis rises from a double-support key to the next mid-stance key, in vertical amplitudes
(:func:`recovery_rise`). At 2 the deeper double support over rough ground (:data:`ROUGH_REACH_MARGIN`)
left walkers crouched on the stairs' 2 m landings (pelvis over the ground, normal 0.841 m, brisk 0.767;
0.875 / 0.819 before); at 2.5 0.861 / 0.803 with no joint step of 10 deg in 30 s; at 3 0.871 / 0.828
but the stairs' brisk knee 10.3 deg a frame at toe off."""

RECOVERY_CLIMB_SHARE = 0.5
"""Share of the ground's climb to the new foothold the pelvis may rise on top (stairs, slopes up)."""


def recovery_rise(vertical: Array, climb: Array) -> Array:
    """Most the pelvis may rise ``(N,)`` from the double-support key to the next mid-stance key, metres
    (ours, beyond the spec): :data:`RECOVERY_AMPLITUDES` times the ``vertical`` amplitude plus
    :data:`RECOVERY_CLIMB_SHARE` of a positive ``climb`` (new foothold's ground minus the stance
    foot's). Level walking rises one amplitude and is unchanged; after a long step on rough ground the
    pelvis crouches 15-25 cm to keep both legs in reach, and rising all of it in a quarter cycle
    (3-4 cm a frame) straightened the trailing knee 16 deg a frame at toe off; the capped mid-stance
    is lower (the stance knee stays bent) and the next steps recover the rest."""
    return RECOVERY_AMPLITUDES * vertical + RECOVERY_CLIMB_SHARE * np.maximum(climb, 0.0)


TRAIL_T = np.linspace(0.44, 0.6, 9)
"""Leg phase times at which the trailing leg's reach is checked in the double-support drop (the last is
toe off): from when the coming double-support key shows in the pelvis's height (earlier the heel rises
as the knee's course asks, and the key barely moves the hips). Long-lever feet (ankle high, ball far
ahead for their legs: the COLLADA-CTS boy, KayKit, the Godot robot) were out of reach before the
double-support key, so the pelvis dragged their pinned toes 18-34 mm (issue 7): toe off alone is not
the worst instant."""

TRAIL_U = (TRAIL_T - HEEL_OFF_START) / (SWING_START - HEEL_OFF_START)
"""Heel-off progress at :data:`TRAIL_T`."""

def trailing_heel_off(toe_wf: Array, yaw: Array, pitch: Array, knee0: Array, base: Array, cycle_s: Array,
                      toe_off_ms: Array, toe_len: Array, thigh_len: Array, shin_len: Array,
                      ds_margin: Array | float = DS_REACH_MARGIN) -> tuple[Array, Array]:
    """Trailing leg's ankles ``(N, M, 3)`` at :data:`TRAIL_T`, its heel raised as far as the legs can raise
    it by then (its least rise, :func:`gait_systems.kernels.heel_off.heel_off_floor_at` of ``base``, and from
    the first of those instants on as fast as the shape table's ``lift_rate`` allows in a
    cycle of ``cycle_s`` ``(N,)`` seconds), and the reach ``(N, M)`` its knee course asks there
    (:func:`gait_systems.kernels.heel_off.heel_off_knee_at`), at toe off up to ``ds_margin`` of thigh + shin
    (a long stride's trailing knee straightens there rather than the pelvis coming down for it: the
    double-support key shows only half in the pelvis's height at toe off).

    Args:
        toe_wf: ``(N, 3)`` pinned toes; yaw, pitch: ``(N,)`` the flat foot's; knee0: ``(N,)`` the knee's
            flexion as heel-off began; toe_off_ms: ``(N, 3)`` toe point from the ankle; toe_len: ``(N,)``
            the toes' length (:func:`gait_systems.kernels.heel_off.heel_off_ankle_into`); thigh_len,
            shin_len: ``(N,)``; ds_margin: share of thigh + shin allowed at toe off, ``(N,)`` or one for all
            (:func:`double_support_margins`).
    """
    lift = np.minimum(heel_off_floor(base[:, None], TRAIL_T)
                      + gait_shape.value(gait_shape.LIFT_RATE) * cycle_s[:, None] * (TRAIL_T - TRAIL_T[0]),
                      MAX_LIFT)
    ankle = heel_off_ankle(toe_wf[:, None], yaw[:, None], pitch[:, None], lift,
                           toe_off_ms[:, None], toe_len[:, None])
    reach = knee_reach(thigh_len[:, None], shin_len[:, None], heel_off_knee(knee0[:, None], TRAIL_U[None, :]))
    reach[:, -1] = np.maximum(reach[:, -1], np.reshape(ds_margin, -1) * (thigh_len + shin_len))
    return ankle, reach


def double_support_margins(toe_wf: Array, hold_wf: Array, rise: Array, ground: Ground,
                           landing: Array) -> tuple[Array, Array]:
    """Shares ``(N,)`` of thigh + shin the trailing leg and the landing leg may stretch to through a
    step's double support: :data:`DS_REACH_MARGIN` for the trailing leg and ``landing`` (``(N,)``, the
    share at the shape table's ``landing_knee``) for the landing one on even ground, both
    down to :data:`ROUGH_REACH_MARGIN` as the ground
    between the trailing toes ``toe_wf`` and the new foothold ``hold_wf`` (``(N, 3)`` each, on the
    ground) departs from their straight line by up to :data:`ROUGH_DEPTH` (9 samples); the landing leg's
    by :data:`STEP_UP_MARGIN` more on rough ground as the new foothold's ``rise`` reaches
    :data:`STEP_UP_FULL`."""
    f = np.linspace(0.0, 1.0, 11)[1:-1]
    along = toe_wf[:, None] + f[None, :, None] * (hold_wf - toe_wf)[:, None]
    depart = np.abs(ground(along[..., 0], along[..., 2]) - along[..., 1]).max(axis=1)
    rough = np.minimum(depart / ROUGH_DEPTH, 1.0)
    trailing = DS_REACH_MARGIN - (DS_REACH_MARGIN - ROUGH_REACH_MARGIN) * rough
    landing = landing - (landing - ROUGH_REACH_MARGIN) * rough
    return trailing, landing - STEP_UP_MARGIN * rough * np.clip(rise / STEP_UP_FULL, 0.0, 1.0)


def double_support_drop(keys: Array, k_ds: Array, periodic: Array, hip_rel_landing: Array,
                        hip_rel_trailing: Array, land_ankle_wf: Array, trail_ankle_wf: Array,
                        reach_landing: Array, reach_trailing: Array,
                        hip_offsets_at: Array | None = None) -> Array:
    """How far ``(N,)`` double-support keys ``k_ds`` must come down so both legs reach.

    The landing leg must reach its ankle at heel strike (just before the key)
    and the trailing leg its heel-off foot (toes pinned, heel rising) from
    early heel-off to toe off (0.1 cycles after heel strike), at
    :data:`TRAIL_T`; the vertical minimum comes down by what is missing at the
    worst of those instants, each divided by the share of the key's height
    the pelvis shows then (the spec lowers it for lower footholds; this also
    covers long steps on level ground and long-lever feet). Zero when both reach.

    Args:
        keys: ``(N, 8, 3)`` pelvis key rings.
        k_ds: ``(N,)`` double-support key numbers.
        periodic: ``(N, >=3, 13, 2)`` pelvis rotation curves.
        hip_rel_landing, hip_rel_trailing: ``(N, 3)`` rest hip offsets from the pelvis.
        land_ankle_wf: ``(N, 3)`` ankle at heel strike; trail_ankle_wf: ``(N, M, 3)`` trailing ankles
            (:func:`trailing_heel_off`).
        reach_landing: ``(N,)``, reach_trailing: ``(N, M)`` allowed hip-ankle distances.
        hip_offsets_at: ``(N, 1 + M, 3)`` :func:`ds_hip_offsets` of these rows, when already known.
    """
    times = _ds_times(k_ds)
    if hip_offsets_at is None:
        hip_offsets_at = ds_hip_offsets(k_ds, periodic, hip_rel_landing, hip_rel_trailing)
    hips_at = pelvis_position(times, keys[:, None]) + hip_offsets_at
    excess = np.concatenate([_excess(hips_at[:, :1], land_ankle_wf[:, None], reach_landing[:, None]),
                             _excess(hips_at[:, 1:], trail_ankle_wf, reach_trailing)], axis=1)
    return np.maximum(np.max(excess / _key_shares(), axis=1), 0.0)


def _ds_times(k_ds: Array) -> Array:
    """``(N, 1 + M)`` heel strike before double-support key ``k_ds``, then the trailing leg's
    :data:`TRAIL_T` instants of heel-off (the last is toe off)."""
    tau_land = key_time(k_ds) - KEY_START
    return tau_land[:, None] + np.concatenate([[0.0], TRAIL_T - 0.5])


def ds_hip_offsets(k_ds: Array, periodic: Array, hip_rel_landing: Array, hip_rel_trailing: Array,
                   later: tuple[Array, Array] | None = None) -> Array:
    """``(N, 1 + M, 3)`` landing hip at heel strike and trailing hip at its heel-off instants, minus the
    pelvis (:func:`double_support_drop`'s times; independent of the pelvis keys; ``later`` as
    :func:`pelvis_angles`)."""
    times = _ds_times(k_ds)
    angles = pelvis_angles(periodic, times, later)
    return np.concatenate([hip_offsets(angles[:, :1], hip_rel_landing),
                           hip_offsets(angles[:, 1:], hip_rel_trailing)], axis=1)


def stance_reach_drop(ms_hip_wf: Array, ankle_wf: Array, reach: Array, step: Array) -> Array:
    """How far ``(N,)`` a mid-stance key must come down so the stance leg reaches its flat foot, at the
    key and still at heel-off, when the pelvis has moved on (its travel bounded linearly): else the
    stretched leg pulls the planted foot along.

    Args:
        ms_hip_wf: ``(N, 3)`` stance hip at the key; ankle_wf: ``(N, 3)`` its flat-foot ankle.
        reach: ``(N,)`` allowed hip-ankle distance; step: ``(N,)`` step length, metres.
    """
    late = ms_hip_wf.copy()
    late[:, 0] += (HEEL_OFF_START - 0.25 - KEY_START) * 2.0 * step
    return np.maximum(np.maximum(_excess(ms_hip_wf, ankle_wf, reach), _excess(late, ankle_wf, reach)), 0.0)




def _key_shares() -> Array:
    """Share ``(1 + M,)`` of a change of the double-support key's height the pelvis shows at
    :func:`_ds_times` (in the segment into the key, then in the one out of it)."""
    rel = np.concatenate([[0.0], TRAIL_T - 0.5]) - KEY_START  # cycle time after the key
    rise, fall = height_ease()
    into = uniform_segment_y(fall, 1.0 + rel / 0.25)
    out_of = 1.0 - uniform_segment_y(rise, rel / 0.25)
    return np.where(rel < 0.0, into, out_of)


def _excess(hip_wf: Array, ankle_wf: Array, reach: Array) -> Array:
    """Height ``(N, ...)`` by which the hips must come down so ``ankle_wf`` is within ``reach`` of them."""
    d = ankle_wf - hip_wf
    horiz2 = d[..., 0] ** 2 + d[..., 2] ** 2
    return -d[..., 1] - np.sqrt(np.maximum(reach**2 - horiz2, 0.0))
