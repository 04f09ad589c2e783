"""Per-step planning (GAIT_SPEC §8, §10), batched over the legs that plan this frame.

Before a leg pushes off, its step is planned once: the next foothold (one
step length ahead of the other foot, at the step width, toes out by the
progression angle), the pelvis keys around the landing (mid-stance above the
new foothold, double support by the search of
:mod:`gait_systems.kernels.pelvis_search`), then the swing's curves with the
uphill landing try and the terrain adaptation of
:mod:`gait_systems.kernels.swing`. Legs plan during heel-off, each walker at
its own offset in that window (its gait table's ``plan_window``), so a crowd spreads the cost over frames.

The planners' parts live apart: the foothold choice in :mod:`gait_systems.kernels.footholds`, the hips
for planned pelvis angles in :mod:`gait_systems.kernels.hip_geometry`, and how low the keys must come so
the legs reach in :mod:`gait_systems.kernels.reach`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX
from gait_systems.kernels import gait_shape
from gait_systems.kernels.foot_turn import foot_geometry, hold_shift
from gait_systems.kernels.footholds import flat_foot, foothold_shift
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.gaits import (
    AIRBORNE,
    HIGH,
    TABLES,
    TOE_PIVOT,
    behaviour_start,
    key_spacing,
    nearest_key,
)
from gait_systems.kernels.heel_off import (
    BALL_LIFT,
    heel_off_ankle,
    heel_off_base,
    heel_off_foot,
    knee_reach,
    lift_at_toe_off,
    people_foot,
    stride_excess,
)
from gait_systems.kernels.hip_geometry import hip_offsets, pelvis_angles
from gait_systems.kernels.pelvis import (
    RING,
    key_number,
    key_start,
    key_time,
    pelvis_position,
)
from gait_systems.kernels.pelvis_search import FEASIBLE, HALF_SAMPLES, choose_double_support
from gait_systems.kernels.reach import (
    REACH_MARGIN,
    double_support_drop,
    double_support_margins,
    ds_hip_offsets,
    ground_level,
    ground_roughness,
    recovery_rise,
    stance_reach_drop,
    step_level,
    strike_limit_x,
    strike_share,
    trailing_heel_off,
)
from gait_systems.kernels.safety import foot_slope, safe_foothold
from gait_systems.kernels.slope import (
    double_support_height,
    downhill_landing,
    slope_step_share,
)
from gait_systems.kernels.stance_room import foot_length, room_from_stance, turned_since
from gait_systems.kernels.steering import body_yaw_ahead
from gait_systems.kernels.swing import (
    LANDING_PITCH,
    SAMPLES,
    adapt_swing_to_terrain,
    build_swing_curves,
    correct_uphill_landing,
    downhill_ramp_end,
    ground_rows,
)
from gait_systems.kernels.swing_timing import swing_pace, timing_table
from gait_systems.kernels.travel import clear_of_stance, lift_share, swing_bulge, turning_swing

Array = np.ndarray
Ground = Callable[[Array, Array], Array]

SWING_PLAN_DELAY = 0.03
"""Leg phase time between the pelvis planning of a step and its swing planning."""

PLANNED, SWING_DUE, PELVIS_DUE = 0, 1, 2
"""``plan_stage`` values of a leg: step fully planned, swing still to plan, nothing planned yet."""


DS_SPAN = FEASIBLE
"""Shares of the way between the two mid-stance keys the double-support key's forward position is
kept within (the search's first-round span): the pelvis's forward speed into and out of double support
then differs at most 3:1, so a trailing knee with its toes pinned does not snap straight at heel
strike."""


THIGHS = [CANONICAL_INDEX["thigh.L"], CANONICAL_INDEX["thigh.R"]]
SIDE = np.array([-1.0, 1.0])
"""Lateral sign of the left and right leg (left is -Z)."""


def plan_steps(s: dict[str, Array], walkers: Array, legs: Array, eff: dict[str, Array],
               ground: Ground, body_yaw: Array | None = None) -> None:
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
        body_yaw: ``(N,)`` the body's facing in the frame (rad; default 0, along +x, where the steps
            go): the feet are set out across the body and turned with it, the step's progression along
            +x (:mod:`gait_systems.kernels.travel` plans sideways and backward steps so).

    ``eff["turn_next"]`` ``(N,)`` (optional, 1 where the step lands on the foot turned round,
    :mod:`gait_systems.kernels.foot_turn`) with that foot's working ``eff["heel_off"]``, ``eff["toe_off"]``
    ``(N, 3)`` and ``eff["toe_len"]``: the stepping leg's new foothold is planned for that foot (its yaw
    turned by pi); without them, for the foot the leg walks on now.
    """
    n = walkers.size
    across, along = (np.zeros(n), np.ones(n)) if body_yaw is None else (np.sin(body_yaw), np.cos(body_yaw))
    w, leg, other = walkers, legs, 1 - legs
    side = SIDE[leg]
    tau = s["tau"][w]
    gait = s["gait"][w]
    t_leg = np.mod(tau + TABLES.leg_offsets[gait, leg], 1.0)
    tau_land = tau + (1.0 - t_leg)
    k_ds = nearest_key(tau_land, gait)  # the double support at the landing
    spacing = key_spacing(gait)
    ho_start, sw_start = behaviour_start(gait, TOE_PIVOT), behaviour_start(gait, AIRBORNE)
    turn_next = eff.get("turn_next", s["foot_turned"][w, leg])
    heel_off = eff.get("heel_off", s["heel_off_ms"][w, leg])
    toe_off = eff.get("toe_off", s["toe_off_ms"][w, leg])
    toe_len = eff.get("toe_len", s["toe_len"][w, leg])
    heel_off_o, toe_off_o = s["heel_off_ms"][w, other], s["toe_off_ms"][w, other]
    thigh, shin = s["thigh_len"][w, leg], s["shin_len"][w, leg]

    # 1. Next foothold and its pelvis keys.
    hold_other = s["foothold_wf"][w, other]
    new_z = side * 0.5 * eff["width"] * along
    yaw_new = (-side * eff["fpa"] if body_yaw is None else body_yaw - side * eff["fpa"]) + np.pi * turn_next
    # feet turned round (kernels/foot_turn.py) stand where real ones would: their footholds move by the run
    shift_o = hold_shift(heel_off_o, toe_off_o, s["foothold_yaw"][w, other], s["foot_turned"][w, other])
    shift = hold_shift(heel_off, toe_off, yaw_new, turn_next)
    lateral_x = side * eff["width"] * across + shift[:, 0] - shift_o[:, 0]  # the feet apart across the body
    line_z = np.zeros(n)  # the walking line: z = 0, the frame's own, or beside the stance foot
    if body_yaw is not None:
        line_z = hold_other[:, 2] - shift_o[:, 1] + new_z
        new_z = line_z + new_z
    new_z = new_z + shift[:, 1]
    # (kept off the stance foot where the frame turned since it landed: kernels/stance_room.py)
    yaw_o = s["foothold_yaw"][w, other]
    turned = turned_since(yaw_new, yaw_o, side, eff["fpa"], turn_next, s["foot_turned"][w, other])
    nominal = s["foothold_nominal_x"][w, other] + eff["step"] + lateral_x
    new_z = room_from_stance(nominal, new_z, yaw_new,
                             foot_length(heel_off, toe_off, toe_len), hold_other, yaw_o,
                             foot_length(heel_off_o, toe_off_o, s["toe_len"][w, other]),
                             side * np.sign(along), along, eff["width"], turned)

    prev_shift = hold_other[:, 0] - s["foothold_nominal_x"][w, other]

    def place(nominal_x: Array) -> tuple[Array, Array, Array]:
        x = nominal_x + foothold_shift(nominal_x, new_z, yaw_new, toe_off - heel_off, toe_len, ground,
                                         prev_shift)
        return x, ground(x[:, None], new_z[:, None])[:, 0], foot_slope(x, new_z, yaw_new, toe_off - heel_off,
                                                                       ground)

    new_x, new_y, slope = place(nominal)
    share = slope_step_share(flat_foot(np.stack([new_x, new_y, new_z], 1), yaw_new, heel_off, toe_off,
                                       ground)[2])
    if np.any(share < 1.0):
        nominal = s["foothold_nominal_x"][w, other] + share * eff["step"] + lateral_x
        new_x, new_y, slope = place(nominal)
    nominal, hold_new = safe_foothold(nominal, np.stack([new_x, new_y, new_z], axis=1), slope,
                                      s["foothold_nominal_x"][w, other] + lateral_x, hold_other,
                                      s["foothold_nominal_x"][w, leg], s["foothold_wf"][w, leg],
                                      share * eff["step"], thigh + shin, place, ground)
    new_x, new_y = hold_new[:, 0], hold_new[:, 1]
    keys = s["keys"][w].copy()
    rows = np.arange(n)
    ms_other = keys[rows, np.mod(k_ds - 1, RING)]
    ms_new = np.stack([new_x + eff["offset"] + side * 0.5 * (eff["lateral"] - eff["width"]) * across,
                       new_y + eff["height"], line_z + side * 0.5 * eff["lateral"] * along], 1)
    ds_y = double_support_height(ms_other[:, 1], new_y - hold_other[:, 1], new_x - hold_other[:, 0],
                                 eff["vertical"])
    keys[rows, np.mod(k_ds, RING)] = np.stack([0.5 * (ms_other[:, 0] + ms_new[:, 0]), ds_y, line_z], 1)
    keys[rows, np.mod(k_ds + 1, RING)] = ms_new

    # 2. Double-support search: stance foot of both halves at 25 + 25 samples.
    half = np.linspace(0.0, 1.0, HALF_SAMPLES, endpoint=False)
    tau_s = key_time(k_ds - 1, gait)[:, None] \
        + spacing[:, None] * np.concatenate([half, 1.0 + np.linspace(0, 1, HALF_SAMPLES)])
    ankle_o, toe_o, pitch_o = flat_foot(hold_other, yaw_o, heel_off_o, toe_off_o, ground)
    # the trailing leg's heel-off, about to begin, reads its shape row for the ground of this double support
    # (a heel-off under way keeps its own)
    rough = ground_roughness(toe_o, hold_new, ground)
    level = step_level(rough, new_y - hold_other[:, 1], s["steer_scale"][w], s["travel_yaw"][w],
                       people_foot(thigh + shin, np.linalg.norm(toe_off, axis=-1)))
    # a heel-off is as level as the climb of the step that put its foot down too, and a swing as its own
    # climb (a brisk walker off a flight of stairs onto its landing turned a knee or ankle 10.4-10.6 deg a
    # frame on the level rows; that step's whole level, its steered step share too, changed steered
    # crowds' heel-offs on flat ground: the test corridor's hips came 0.307 m apart)
    level_o = np.where(TABLES.foot[gait, s["phase"][w, other]] == TOE_PIVOT, s["ho_level"][w, other],
                       level * ground_level(np.zeros(n), hold_other[:, 1] - s["foothold_wf"][w, leg, 1]))
    level_sw = level * ground_level(np.zeros(n), new_y - s["foothold_wf"][w, leg, 1])
    rows_o = gait_shape.blend_rows(gait, level_o)
    curves_now = s["curves"][w]
    later = (s["curves_target"][w], tau)
    angles = pelvis_angles(curves_now, tau_s, later)
    hip_rel = s["rest_rel_ms"][w][:, THIGHS]
    offs = np.concatenate([hip_offsets(angles[:, :HALF_SAMPLES], hip_rel[rows, other]),
                           hip_offsets(angles[:, HALF_SAMPLES:], hip_rel[rows, leg])], 1)
    # the old stance foot in heel-off under the hips of the keys as they stand (the double-support key
    # at its first guess), as the legs will raise its heel
    u_ho = (key_start(gait)[:, None] + spacing[:, None] * (1.0 + half) - ho_start[:, None]) \
        / (sw_start - ho_start)[:, None]
    hip_first = pelvis_position(tau_s[:, :HALF_SAMPLES], keys[:, None], shape=gait_shape.TABLE,
                                gait=gait[:, None]) + offs[:, :HALF_SAMPLES]
    ankle1, pitch1, _ = heel_off_foot(toe_o[:, None], yaw_o[:, None], pitch_o[:, None],
                                      s["ho_knee0"][w, other][:, None], s["ho_base"][w, other][:, None],
                                      np.broadcast_to(u_ho, hip_first.shape[:2]),
                                      toe_off_o[:, None], s["toe_len"][w, other][:, None], hip_first,
                                      s["thigh_len"][w, other][:, None], s["shin_len"][w, other][:, None],
                                      rows_o[:, None])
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
    ms_hip = ms_new + hip_offsets(pelvis_angles(curves_now, key_time(k_ds + 1, gait)[:, None], later),
                                  hip_rel[rows, leg])[:, 0]
    keys[rows, np.mod(k_ds + 1, RING), 1] -= stance_reach_drop(ms_hip, ankle_n, reach_l, eff["step"], gait)
    land_ankle = hold_new - apply(yaw_pitch_matrix(yaw_new, np.full(n, LANDING_PITCH)), heel_off)
    land_reach = knee_reach(thigh, shin, gait_shape.blend_rows(gait, level)[:, gait_shape.LANDING_KNEE])
    margin, land_margin = double_support_margins(rough, new_y - hold_other[:, 1], land_reach / (thigh + shin),
                                                 rows_o[:, gait_shape.TRAIL_REACH])
    base_o = heel_off_base(eff["step"], thigh + shin, np.linalg.norm(toe_off_o, axis=-1))
    # (the heel's rate: a share of it stepping across the facing, kernels/travel.py's lift_share)
    lift_cycle = s["cycle_s"][w] * lift_share(s["travel_yaw"][w])
    trail_ankle, reach_o = trailing_heel_off(toe_o, yaw_o, pitch_o, s["ho_knee0"][w, other], base_o,
                                             lift_cycle, toe_off_o,
                                             s["toe_len"][w, other], s["thigh_len"][w, other],
                                             s["shin_len"][w, other], margin, rows_o)

    # The hip offsets at heel strike and through heel-off do not depend on the keys: once per walker.
    toe_off_t = rows_o[:, gait_shape.HEEL_OFF_END]  # the trailing leg's toe off (its gait's)
    offs_at = ds_hip_offsets(k_ds, curves_now, hip_rel[rows, leg], hip_rel[rows, other], toe_off_t, later,
                             gait)

    def drop_for(trial_keys: Array, idx: Array) -> Array:
        return double_support_drop(trial_keys, k_ds[idx], curves_now[idx], hip_rel[idx, leg[idx]],
                                   hip_rel[idx, other[idx]], land_ankle[idx], trail_ankle[idx],
                                   reach_l[idx] * (land_margin[idx] / REACH_MARGIN), reach_o[idx],
                                   toe_off_t[idx], offs_at[idx], gait[idx])

    keys[rows, np.mod(k_ds, RING), 0] = choose_double_support(keys, k_ds, stance, offs, eff["weights"],
                                                              drop_for, gait)
    x_ms, span = ms_other[:, 0], keys[rows, np.mod(k_ds + 1, RING), 0] - ms_other[:, 0]
    keys[rows, np.mod(k_ds, RING), 0] = np.clip(keys[rows, np.mod(k_ds, RING), 0], x_ms + DS_SPAN[0] * span,
                                             x_ms + DS_SPAN[1] * span)

    # 2b. On even, level ground the key moves back toward the trailing foot until the landing leg strikes
    # with no more than the shape table's landing knee, the knee the drop (3.) and the swing's trim keep
    # too (reach.strike_limit_x; not for short steps: reach.strike_share).
    ds_key = keys[rows, np.mod(k_ds, RING)]
    limit = strike_limit_x(ds_key + offs_at[:, 0], land_ankle, land_reach)
    back = strike_share(rough, s["steer_scale"][w], new_y - hold_other[:, 1], new_x - hold_other[:, 0]) \
        * np.maximum(ds_key[:, 0] + offs_at[:, 0, 0] - limit, 0.0)
    keys[rows, np.mod(k_ds, RING), 0] = np.maximum(ds_key[:, 0] - back, x_ms + DS_SPAN[0] * span)

    # 3. Keep both legs in reach around the landing: lower the minimum if still needed.
    keys[rows, np.mod(k_ds, RING), 1] -= drop_for(keys, np.arange(n))

    # 4. A deep double support recovers over the next steps, not in one quarter cycle.
    top = keys[rows, np.mod(k_ds, RING), 1] + recovery_rise(eff["vertical"], new_y - hold_other[:, 1],
                                                                s["travel_yaw"][w])
    keys[rows, np.mod(k_ds + 1, RING), 1] = np.minimum(keys[rows, np.mod(k_ds + 1, RING), 1], top)

    s["keys"][w] = keys
    s["foothold_wf"][w, leg] = hold_new
    s["foothold_nominal_x"][w, leg] = nominal
    s["foothold_yaw"][w, leg] = yaw_new
    s["foot_turn_next"][w, leg] = turn_next
    s["ho_level"][w, other], s["swing_level"][w, leg] = level_o, level_sw
    s["plan_stage"][w, leg] = SWING_DUE
    s["plan_gait"][w, leg] = s["gait_wanted"][w]  # (a switch of gait waits for a step planned for it)
    # the least heel rise of this leg's next heel-off, from this step; a heel-off under way keeps its own
    # (a stop replanned mid heel-off shortened it: the heel stopped rising for a frame as the hips went on,
    # and the knee straightened 10 deg)
    rising = TABLES.foot[gait, s["phase"][w, leg]] == TOE_PIVOT
    s["ho_base"][w, leg] = np.where(rising, s["ho_base"][w, leg],
                                    heel_off_base(eff["step"], thigh + shin,
                                                  np.linalg.norm(toe_off, axis=-1)))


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
    gait = s["gait"][w]
    ho_start, sw_start = behaviour_start(gait, TOE_PIVOT), behaviour_start(gait, AIRBORNE)
    tau_land = tau + (1.0 - np.mod(tau + TABLES.leg_offsets[gait, leg], 1.0))
    heel_off, toe_off = s["heel_off_ms"][w, leg], s["toe_off_ms"][w, leg]
    thigh, shin = s["thigh_len"][w, leg], s["shin_len"][w, leg]
    hold_new, yaw_new = s["foothold_wf"][w, leg], s["foothold_yaw"][w, leg]
    new_y = hold_new[:, 1]
    hip_rel = s["rest_rel_ms"][w][:, THIGHS]
    u = np.linspace(0.0, 1.0, samples + 1)  # the push-off (u = 0) is simulated for the timing only
    hip_sw = _swing_hips(s, w, leg, tau, tau_land, sw_start, u)
    # the foot at toe off, its heel raised as the legs will raise it for the hips of heel-off, followed
    # from heel-off's start whenever the planning runs (from the lift at the planning, the swing
    # depended on the walker's planning offset and on its planning turn: a crowd, a lone walker and
    # two walkers of one model then walked millimetres apart); a leg already in swing has its own, but
    # not one that entered it this sub-step: its lift is still the last update's (the legs stage carries
    # it on to toe off after the planning), which planned a far walker's swing from a heel 4-8 frames
    # short and dipped its toes 6 mm into the ground
    t_now = np.mod(tau + TABLES.leg_offsets[gait, leg], 1.0)
    t_ho = ho_start[:, None] + (sw_start - ho_start)[:, None] * np.arange(1, TOE_OFF_STEPS + 1)[None, :] \
        / TOE_OFF_STEPS
    yaw, anchor_pitch = s["foot_yaw"][w, leg], s["anchor_pitch"][w, leg]
    toe_anchor, toe_len = s["toe_anchor_wf"][w, leg], s["toe_len"][w, leg]
    swinging = (TABLES.foot[gait, s["phase"][w, leg]] == AIRBORNE) & ~s["crossed"][w, leg]
    lift = lift_at_toe_off(np.where(swinging, s["ho_lift"][w, leg], 0.0),
                           np.where(swinging, sw_start, ho_start),
                           _hips_at(s, w, leg, tau, tau[:, None] + t_ho - t_now[:, None]),
                           s["cycle_s"][w] * lift_share(s["travel_yaw"][w]), toe_anchor, yaw, anchor_pitch,
                           s["ho_knee0"][w, leg],
                           s["ho_base"][w, leg], toe_off, toe_len, thigh, shin,
                           gait_shape.blend_rows(gait, s["ho_level"][w, leg]))
    ankle_end = heel_off_ankle(toe_anchor, yaw, anchor_pitch, lift, toe_off, toe_len)
    pitch_start = anchor_pitch - lift
    bend = np.where(toe_len > 0.0, np.minimum(lift, BALL_LIFT), 0.0)
    # a step onto the foot turned round (or back, kernels/foot_turn.py): the swing is that foot's from toe off
    cur, nxt = s["foot_turned"][w, leg], s["foot_turn_next"][w, leg]
    if np.any(cur != nxt):
        heel_off, toe_off, _ = foot_geometry(s["heel_rest_ms"][w, leg], s["toe_rest_ms"][w, leg],
                                             s["toe_len_rest"][w, leg], nxt != 0.0)
        yaw = yaw + np.pi * (nxt - cur)
        pitch_start = np.where(cur != nxt, -pitch_start, pitch_start)
    start_heel = ankle_end + apply(yaw_pitch_matrix(yaw, pitch_start), heel_off)
    ground_start = s["heel_anchor_wf"][w, leg, 1]
    swing_rows_shape = gait_shape.blend_rows(gait, s["swing_level"][w, leg])
    swing_rows_shape[:, gait_shape.SWING_PITCH_EARLY] += swing_rows_shape[:, gait_shape.SWING_PITCH_LONG] \
        * stride_excess(s["ho_base"][w, leg])
    height, rotation = build_swing_curves(start_heel[:, 1], ground_start, new_y, pitch_start,
                                          eff["knee_lift"], swing_rows_shape,
                                          downhill_ramp_end(start_heel, hold_new, ground))
    rotation = downhill_landing(rotation, flat_foot(hold_new, yaw_new, heel_off, toe_off, ground)[2])
    raw = height.copy()
    rotation = correct_uphill_landing(rotation, hip_sw[:, -1], hold_new, yaw_new, thigh, shin,
                                      heel_off, toe_off, ground)
    swing_rows = {
        "swing_start_wf": start_heel, "foothold_wf": hold_new, "swing_ground_y": ground_start,
        "swing_height": height, "swing_rotation": rotation,
        "swing_start_yaw": yaw, "foothold_yaw": yaw_new, "swing_toe_bend": bend,
        "swing_shape": swing_rows_shape,
    }
    hip_z = hip_rel[rows, leg, 2]  # the hip line the swing bulges toward
    bulge = np.zeros(n)
    # a step along a travel direction, or one turning its foot (a turn's steps: kernels/travel.py), bulges
    # toward its mid-swing hip, across its path
    along = (s["travel_yaw"][w] != 0.0) | turning_swing(yaw, yaw_new)
    if np.any(along):
        bulge = np.where(along, swing_bulge(start_heel, hold_new, hip_sw[:, samples // 2]), 0.0)
        o = 1 - leg  # a turning swing passes the stance foot at least travel.TURN_CLEAR off
        foot = s["toe_off_ms"][w, o, 0] - s["heel_off_ms"][w, o, 0] + s["toe_len"][w, o]  # heel to tip
        bulge = clear_of_stance(bulge, start_heel, hold_new, s["foothold_wf"][w, o], s["foothold_yaw"][w, o],
                                foot, yaw, yaw_new)
        hip_z = np.where(along, hold_new[:, 2] + bulge, hip_z)
    height = adapt_swing_to_terrain(swing_rows, hip_sw[:, 1:], u[1:], hip_z, thigh, shin,
                                    heel_off, toe_off, ground)
    # the pace on the full samples whatever the terrain check's (a far walker's ten found a brisk swing
    # slow enough for the even pace that the fifty retimed: its foot 23 cm from where it walks near)
    hip_pace = hip_sw if samples == SAMPLES else _swing_hips(s, w, leg, tau, tau_land, sw_start,
                                                             np.linspace(0.0, 1.0, SAMPLES + 1))
    progress = swing_pace({**swing_rows, "swing_height": height}, hip_pace, hip_z, thigh, shin,
                          heel_off, toe_off, (1.0 - sw_start) * s["cycle_s"][w])
    s["swing_timing"][w, leg] = timing_table(progress)
    s["swing_height"][w, leg] = height
    s["swing_height_raw"][w, leg] = raw
    s["swing_rotation"][w, leg] = rotation
    s["swing_bulge"][w, leg], s["swing_along"][w, leg] = bulge, along
    s["plan_stage"][w, leg] = PLANNED


def start_swings_from_feet(s: dict[str, Array]) -> None:
    """Move the planned curves of the swings the legs began since (``swings`` past ``swings_started``) to
    start from the foot as it was: the height curve's first point and handle by ``swing_rise``, the pitch
    curve's first point by ``swing_turn`` (:func:`gait_systems.kernels.legs.enter_phases`; the legs fly the
    curves so moved meanwhile). The planning stage runs it first, so its planners read them moved."""
    w, leg = np.nonzero(s["swings"] != s["swings_started"])
    if w.size:
        s["swing_height"][w, leg, :2, 1] += s["swing_rise"][w, leg][:, None]
        s["swing_rotation"][w, leg, 0, 1] += s["swing_turn"][w, leg]
        s["swings_started"][w, leg] = s["swings"][w, leg]


TOE_OFF_STEPS = 20
"""Evenly spaced instants of heel-off, the last at toe off, at which :func:`plan_swings` follows the
heel's rise (about 0.02 cycles apart)."""


def _swing_hips(s: dict[str, Array], w: Array, leg: Array, tau: Array, tau_land: Array, sw_start: Array,
                u: Array) -> Array:
    """Hips ``(N, S, 3)`` of the swings starting at leg phase time ``sw_start`` ``(N,)`` and landing at cycle
    times ``tau_land`` ``(N,)``, at their progress ``u`` ``(S,)`` from push-off (0) to landing (1), as
    :func:`_hips_at`."""
    return _hips_at(s, w, leg, tau, tau_land[:, None] - (1.0 - sw_start)[:, None] * (1.0 - u)[None, :])


def _hips_at(s: dict[str, Array], w: Array, leg: Array, tau: Array, tau_at: Array) -> Array:
    """Hips ``(N, M, 3)`` of legs ``leg`` of walkers ``w`` (walker frame) at cycle times ``tau_at``
    ``(N, M)`` as the pelvis keys and curves now plan them (``tau``: ``(N,)`` the walkers' cycle time), the
    body turned as far as it will still be catching up with its frame."""
    yaw_ahead = body_yaw_ahead(s, w, tau_at)
    angles = pelvis_angles(s["curves"][w], tau_at, (s["curves_target"][w], tau))
    angles[..., 0] += yaw_ahead
    keys = np.broadcast_to(s["keys"][w][:, None], (*tau_at.shape, RING, 3))
    hip_rel = s["rest_rel_ms"][w, np.asarray(THIGHS)[leg]]
    path_yaw = yaw_ahead + s["travel_yaw"][w][:, None]  # the keys' frame: kernels/travel.py
    return pelvis_position(tau_at, keys, path_yaw, gait_shape.TABLE, s["gait"][w][:, None]) \
        + hip_offsets(angles, hip_rel)


def keep_planned_stance_in_reach(s: dict[str, Array], walkers: Array, ground: Ground) -> None:
    """Lower the planned mid-stance keys of walkers ``walkers`` that the pelvis is not yet heading
    for, so their stance legs still reach the flat feet with the rotation curves as they are now.

    A parameter change blends the pelvis rotation, list and tilt in from the next curve segment, which
    moves the hips of steps planned before it, and the stance leg of a coming mid-stance would lose reach.
    Run after a parameter change (in place on ``s``). A key is only moved while the pelvis is before the
    segment that ends on it, so the pelvis path does not jump: in a mid-stance -> double-support segment
    (key ``k`` a high one in the row's gait table, odd in the walk's) the mid-stance keys ``k + 2``
    (planned) and ``k + 4`` (when planned), else ``k + 3`` (when planned).

    Args:
        s: pool arrays (full rows); walkers: ``(N,)`` rows; ground: terrain heights as in :func:`plan_steps`.
    """
    gait = s["gait"][walkers]
    k = key_number(s["tau"][walkers], gait)
    odd = TABLES.key_kinds[gait, np.mod(k, TABLES.key_kinds.shape[1])] == HIGH
    for k_ms, always in ((k + np.where(odd, 2, 3), odd), (k + 4, np.zeros_like(odd))):
        leg = np.mod((k_ms - 1) // 2, 2)  # the leg landing at the double-support key before k_ms
        ready = (always | (s["plan_stage"][walkers, leg] != PELVIS_DUE)) & (odd | (k_ms == k + 3))
        if np.any(ready):
            _lower_to_reach(s, walkers[ready], leg[ready], k_ms[ready], ground_rows(ground, ready))


def _lower_to_reach(s: dict[str, Array], w: Array, leg: Array, k_ms: Array, ground: Ground) -> None:
    """Lower mid-stance keys ``k_ms`` of walkers ``w`` by
    :func:`gait_systems.kernels.reach.stance_reach_drop` of leg ``leg``."""
    rows = np.arange(w.size)
    ms_key, ms_prev = s["keys"][w, np.mod(k_ms, RING)], s["keys"][w, np.mod(k_ms - 2, RING)]
    hip_rel = s["rest_rel_ms"][w][rows, np.array(THIGHS)[leg]]
    angles = pelvis_angles(s["curves"][w], key_time(k_ms, s["gait"][w])[:, None],
                           (s["curves_target"][w], s["tau"][w]))
    ms_hip = ms_key + hip_offsets(angles, hip_rel)[:, 0]
    ankle, _, _ = flat_foot(s["foothold_wf"][w, leg], s["foothold_yaw"][w, leg], s["heel_off_ms"][w, leg],
                            s["toe_off_ms"][w, leg], ground)
    reach = (s["thigh_len"][w, leg] + s["shin_len"][w, leg]) * REACH_MARGIN
    s["keys"][w, np.mod(k_ms, RING), 1] -= stance_reach_drop(ms_hip, ankle, reach,
                                                             ms_key[:, 0] - ms_prev[:, 0], s["gait"][w])


