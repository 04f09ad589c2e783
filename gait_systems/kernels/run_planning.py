"""The run's step planner (issue 22), batched over the legs that plan this frame: the planner a gait
table names with :data:`gait_systems.kernels.gaits.RUN_PLANNER`.

A running step has no double support to search: the foot lands one step ahead of the other's
foothold, the pelvis is lowest at the new foot's mid-stance, as low as the stance knee's flexion puts it
(``stance_knee``), and highest in the flight that follows (``pelvis_vertical`` higher, half a step on).
The swing kicks the heel up behind (``swing_heel``) and lands it ahead; it is checked against the terrain
and the leg's reach as the walk's is (:func:`gait_systems.kernels.swing.adapt_swing_to_terrain`), the toes'
tips too (the run's foot pitches on down after toe off). Phases,
pelvis, legs, IK and the terrain queries are the walk's stages, reading the run's table
(:data:`gait_systems.kernels.gaits.RUN`) and shape row (:data:`gait_systems.kernels.gait_shape.RUN`).

On stairs (a riser between the foot and its nominal foothold) the step lands on a tread or two ahead
(:func:`gait_systems.kernels.safety.tread_foothold`), the flight's pelvis key leaves the pushing knee bent
and the landing one bent more going down, and the swing lifts the toes' tips over the risers
(:func:`clear_tips`); ``python -m benchmarks.run_stairs`` gives the figures.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.canonical import CANONICAL_INDEX
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.clock import SWING
from gait_systems.kernels.curves import raise_curve_at
from gait_systems.kernels.footholds import flat_foot, foothold_shift
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.gaits import AIRBORNE, RUN_PLANNER, TABLES, TOE_PIVOT
from gait_systems.kernels.heel_off import BALL_LIFT, heel_off_ankle, heel_off_base, knee_reach
from gait_systems.kernels.hip_geometry import hip_offsets, pelvis_angles
from gait_systems.kernels.legs import swing_heel
from gait_systems.kernels.pelvis import RING, key_number, key_time, pelvis_position
from gait_systems.kernels.safety import (
    NOSE_ROOM,
    RISER_HEIGHT,
    RUN_SHORTEST_TREAD_STEP,
    RUN_STEP_RISE_SHARE,
    STEP_RISE_SHARE,
    run_stairs,
    tread_foothold,
)
from gait_systems.kernels.steering import body_yaw_ahead
from gait_systems.kernels.swing import (
    CLEARANCE,
    LANDING_PITCH,
    MAX_LIFT,
    SAMPLES,
    adapt_swing_to_terrain,
    build_swing_curves,
    correct_uphill_landing,
    ground_rows,
)

Array = np.ndarray
Ground = Callable[[Array, Array], Array]

THIGHS = np.array([CANONICAL_INDEX["thigh.L"], CANONICAL_INDEX["thigh.R"]])
SIDE = np.array([-1.0, 1.0])
"""Lateral sign of the left and right leg (left is -Z)."""

PLANNED, SWING_DUE = 0, 1
"""``plan_stage`` values (as :mod:`gait_systems.kernels.planning`'s)."""

KICK_AT = 0.45
"""Swing progress at which the swing heel is raised by ``swing_heel`` (people's running heel is highest,
near the buttock, 35-45 % into the swing; the knee's swing peak)."""

PUSH_OFF_LIFT = np.radians(50.0)
"""Heel rise at toe off the swing is first planned from (a leg still pushing off); the swing starts from
the foot as it is (:func:`gait_systems.kernels.legs.enter_phases` moves the curves' first points)."""


def _swing_start(gait: Array) -> Array:
    return TABLES.phase_starts[gait, SWING]


def low_key_height(key_xz: Array, hip_offset: Array, ankle_wf: Array, reach: Array) -> Array:
    """Height ``(N,)`` of a pelvis key at walker-frame ``key_xz`` ``(N, 2)`` (x, z) whose hip (the key plus
    ``hip_offset`` ``(N, 3)``) stands ``reach`` ``(N,)`` from the flat stance foot's ankle ``ankle_wf``
    ``(N, 3)``: the hip above the ankle by what is left of the reach after the horizontal distance (the
    hip at the ankle's height where even that is out of reach)."""
    dx = key_xz[:, 0] + hip_offset[:, 0] - ankle_wf[:, 0]
    dz = key_xz[:, 1] + hip_offset[:, 2] - ankle_wf[:, 2]
    return ankle_wf[:, 1] + np.sqrt(np.maximum(reach**2 - dx**2 - dz**2, 0.0)) - hip_offset[:, 1]


def hip_offset_at(s: dict[str, Array], w: Array, leg: Array, tau_at: Array) -> Array:
    """Hip offsets ``(N, 3)`` from the pelvis of legs ``leg`` of walkers ``w`` at cycle times ``tau_at``
    ``(N,)`` as the pelvis curves plan them."""
    angles = pelvis_angles(s["curves"][w], tau_at[:, None], (s["curves_target"][w], s["tau"][w]))
    return hip_offsets(angles, s["rest_rel_ms"][w, THIGHS[leg]])[:, 0]


def landing_drop(keys: Array, tau_land: Array, gait: Array, hip_offset: Array, ankle_wf: Array, reach: Array,
                 slot: Array) -> Array:
    """How far ``(N,)`` to lower key ``slot`` ``(N,)`` of the key rings ``keys`` ``(N, 8, 3)`` so the hip at
    the landing (cycle time ``tau_land``, the pelvis there plus ``hip_offset`` ``(N, 3)``) is no further
    than ``reach`` from the landing ankle ``ankle_wf`` ``(N, 3)`` (0 where it is): the pelvis's height there
    is affine in the key's, its share measured by lowering the key a centimetre."""
    at = pelvis_position(tau_land, keys, gait=gait) + hip_offset
    lowered = keys.copy()
    lowered[np.arange(slot.size), slot, 1] -= 0.01
    share = np.maximum((at[:, 1] - (pelvis_position(tau_land, lowered, gait=gait) + hip_offset)[:, 1]) / 0.01,
                       1e-3)
    most = low_key_height(at[:, ::2] - hip_offset[:, ::2], hip_offset, ankle_wf, reach) + hip_offset[:, 1]
    return np.maximum(at[:, 1] - most, 0.0) / share


TOE_OFF_KNEE = np.radians(40.0)
"""Least knee flexion (rad) the flight's pelvis key leaves the leg pushing off a tread at toe off (the flat
run's is 23-25 deg at 3 m/s, people's about 20): up stairs the flight rose so steeply that the pushing leg
straightened to 5 deg, and its swing flung out (the knee 30 deg in a frame). At 30 deg the knee still
straightened to 22-24 pushing off the last tread of a 17 x 28 cm flight and folded 11-15 deg a frame in
the swing onto the top (15.3 after a switch from the walk, 15.3 at 3.5 m/s; 14.0 and 14.1 now)."""


STAIRS_DOWN_LANDING_KNEE = np.radians(55.0)
"""Least knee flexion (rad) the flight's pelvis key gives a leg landing a tread or two down: its heel
drops past the upper tread's nose just before it lands, and from a straighter knee that drop turned the
knee 28 deg in a frame (12 cm risers; 57 on 17 cm)."""


def landing_knee(gait: Array, stairs_down: Array) -> Array:
    """Knee flexion (rad) ``(N,)`` the pelvis keys leave a running leg landing: its gait's shape row's
    landing knee, at least :data:`STAIRS_DOWN_LANDING_KNEE` where ``stairs_down`` ``(N,)`` (a tread down
    from the stance foot)."""
    table = gs.SHAPES[gait, gs.LANDING_KNEE]
    return np.where(stairs_down, np.maximum(table, STAIRS_DOWN_LANDING_KNEE), table)


def toe_off_ankle(s: dict[str, Array], w: Array, leg: Array, ground: Ground) -> Array:
    """Ankles ``(N, 3)`` of legs ``leg`` of walkers ``w`` at the toe off of the step they stand (or will
    stand) on at ``foothold_wf``: the flat foot's heel raised :data:`PUSH_OFF_LIFT` about its ball."""
    yaw, toe_off = s["foothold_yaw"][w, leg], s["toe_off_ms"][w, leg]
    _, toe, pitch = flat_foot(s["foothold_wf"][w, leg], yaw, s["heel_off_ms"][w, leg], toe_off, ground)
    return heel_off_ankle(toe, yaw, pitch, np.full(w.size, PUSH_OFF_LIFT), toe_off, s["toe_len"][w, leg])


STAIR_STEP_GROWTH = 1.25
"""Most a running step near stairs grows over the one before it: off the top of a flight of 28 cm treads
a full step left the last tread's foot a 2.2 m stride, and its tip, 1.3 cm from the riser ahead, went 5 cm
into it as the knee turned 28 deg in a frame."""


APPROACH_STEP_SHARE = 1.3
"""Longest running step (a share of thigh + shin: 1.12 m for the adult, a 3 m/s step) taken while stairs
lie a step ahead: at 5.5 m/s the swing onto the first treads (a 2.55 m stride) flung the heel 0.9 m up and
turned the thigh 83-121 deg in a frame (now 14-17)."""


def stair_heel(s: dict[str, Array], w: Array, leg: Array, nominal: Array, own: Array,
               ground: Ground) -> tuple[Array, Array]:
    """Heel x ``(N,)`` of leg ``leg``'s step of walkers ``w`` onto stairs
    (:func:`gait_systems.kernels.safety.tread_foothold`, the nominal heel ``nominal`` ``(N,)`` at most
    :data:`STAIR_STEP_GROWTH` times the step before) where the ground from the foot's own foothold ``own``
    ``(N, 3)`` (the one it leaves) to the nominal one has a riser, or a step at most
    :data:`APPROACH_STEP_SHARE` of the leg where the next one would, NaN elsewhere (and where no tread takes
    the foot); and the foot's extra toe-out ``(N,)`` (rad) to fit its tread. A step the walk lands after (a
    runner waiting to walk) rises at most the walk's :data:`gait_systems.kernels.safety.STEP_RISE_SHARE`:
    two 12 cm risers left the first walking double support so long that the trailing knee snapped from
    straight to 59 deg at its toe off."""
    heel_to_toe = s["toe_off_ms"][w, leg] - s["heel_off_ms"][w, leg]
    ball = np.hypot(heel_to_toe[:, 0], heel_to_toe[:, 2])
    span = ball + s["toe_len"][w, leg]
    stance = s["foothold_wf"][w, 1 - leg]
    out, turn = np.full(nominal.size, np.nan), np.zeros(nominal.size)
    stairs = run_stairs(own, nominal + NOSE_ROOM, span, ground)  # (a riser just past the tip counts)
    if np.any(stairs):
        before = np.maximum(stance[:, 0] - own[:, 0], RUN_SHORTEST_TREAD_STEP)
        wanted = np.minimum(nominal, stance[:, 0] + STAIR_STEP_GROWTH * before)
        walk_next = TABLES.planner[s["gait_wanted"][w]] != RUN_PLANNER  # the walk lands next: its own rise
        most = np.where(walk_next, STEP_RISE_SHARE, RUN_STEP_RISE_SHARE) \
            * (s["thigh_len"][w, leg] + s["shin_len"][w, leg])
        out[stairs], turn[stairs] = tread_foothold(stance[stairs], wanted[stairs], span[stairs], ball[stairs],
                                                   most[stairs], ground_rows(ground, stairs))
    step = nominal - stance[:, 0]
    longest = APPROACH_STEP_SHARE * (s["thigh_len"][w, leg] + s["shin_len"][w, leg])
    ahead = ~stairs & (step > longest)  # a longer step with stairs a step on is shortened, on flat ground
    if np.any(ahead):
        ahead[ahead] = run_stairs(own[ahead], (nominal + step + NOSE_ROOM)[ahead], span[ahead],
                                  ground_rows(ground, ahead))
        out[ahead] = stance[ahead, 0] + longest[ahead]
    return out, turn


def run_foothold(s: dict[str, Array], w: Array, leg: Array, eff: dict[str, Array], step: Array, own: Array,
                 ground: Ground) -> tuple[Array, Array, Array, Array, Array]:
    """The running foothold of leg ``leg``'s next step of walkers ``w`` (its foot leaving ``own``
    ``(N, 3)``): ``step`` ``(N,)`` on from the other foot's nominal foothold, shifted off edges, or on
    stairs a tread or two ahead (:func:`stair_heel`). Returns the heel ``(N, 3)``, the nominal heel x, the
    foot's yaw, the step length (``(N,)`` each) and ``(N,)`` True where it stands on a tread the stairs
    chose."""
    side, other = SIDE[leg], 1 - leg
    # a running step lands on the real foot (a backward walker's turned foot turns back in the air)
    heel_off, toe_off = s["heel_rest_ms"][w, leg], s["toe_rest_ms"][w, leg]
    new_z = side * 0.5 * eff["width"]
    yaw_new = -side * eff["fpa"]
    prev_shift = s["foothold_wf"][w, other, 0] - s["foothold_nominal_x"][w, other]
    nominal = s["foothold_nominal_x"][w, other] + step
    new_x = nominal + foothold_shift(nominal, new_z, yaw_new, toe_off - heel_off, s["toe_len_rest"][w, leg],
                                     ground, prev_shift)
    tread_x, turn = stair_heel(s, w, leg, nominal, own, ground)
    stairs = np.isfinite(tread_x)
    if np.any(stairs):  # a tread or two ahead, the whole foot on it (the nominal step moves with it)
        nominal, new_x = np.where(stairs, tread_x, nominal), np.where(stairs, tread_x, new_x)
        step = np.where(stairs, tread_x - s["foothold_wf"][w, other, 0], step)
        yaw_new = yaw_new - side * turn
    new_y = ground(new_x[:, None], new_z[:, None])[:, 0]
    return np.stack([new_x, new_y, new_z], axis=1), nominal, yaw_new, step, stairs


def plan_run_steps(s: dict[str, Array], walkers: Array, legs: Array, eff: dict[str, Array],
                   ground: Ground) -> None:
    """Plan running leg ``legs[i]`` of walker ``walkers[i]``'s next step (in place on ``s``): the foothold
    and the two pelvis keys after it, the low one at its mid-stance and the high one in the flight after
    (:func:`plan_run_swings` follows). The high key before the landing moves to halfway between the two
    low keys around it (the pelvis has not reached the segment that key shapes yet).

    Args:
        s: pool arrays (full rows, indexed by walker).
        walkers: ``(N,)`` walker rows; legs: ``(N,)`` 0 (left) or 1 (right).
        eff: effective parameters ``(N,)`` each (:meth:`gait_systems.state.GaitWorld.effective_params`):
            ``step``, ``width``, ``fpa``, ``offset``, ``lateral``, ``vertical``, ``stance_knee`` (rad).
        ground: terrain heights at walker-frame ``(x, z)`` of shape ``(N, ...)``.
    """
    n = walkers.size
    w, leg, other = walkers, legs, 1 - legs
    rows = np.arange(n)
    gait = s["gait"][w].astype(np.int64)
    side = SIDE[leg]
    tau = s["tau"][w]
    tau_land = tau + (1.0 - np.mod(tau + TABLES.leg_offsets[gait, leg], 1.0))
    k_low = key_number(tau_land, gait) + 1  # the first key after the landing: the new mid-stance
    heel_off, toe_off = s["heel_rest_ms"][w, leg], s["toe_rest_ms"][w, leg]
    thigh, shin = s["thigh_len"][w, leg], s["shin_len"][w, leg]
    hold_new, nominal, yaw_new, step, stairs = run_foothold(s, w, leg, eff, eff["step"],
                                                           s["foothold_wf"][w, leg], ground)
    new_x, new_y = hold_new[:, 0], hold_new[:, 1]
    ankle_n, _, _ = flat_foot(hold_new, yaw_new, heel_off, toe_off, ground)

    keys = s["keys"][w].copy()
    low_xz = np.stack([new_x + eff["offset"], side * 0.5 * eff["lateral"]], axis=1)
    offset = hip_offset_at(s, w, leg, key_time(k_low, gait))
    low_y = low_key_height(low_xz, offset, ankle_n, knee_reach(thigh, shin, eff["stance_knee"]))
    low = np.stack([low_xz[:, 0], low_y, low_xz[:, 1]], axis=1)
    before = keys[rows, np.mod(k_low - 2, RING)]
    keys[rows, np.mod(k_low - 1, RING)] = np.stack(
        [0.5 * (before[:, 0] + low[:, 0]), 0.5 * (before[:, 1] + low[:, 1]) + eff["vertical"], np.zeros(n)],
        1)
    keys[rows, np.mod(k_low, RING)] = low
    keys[rows, np.mod(k_low + 1, RING)] = np.stack(
        [low[:, 0] + 0.5 * step, low[:, 1] + eff["vertical"], np.zeros(n)], 1)
    # the landing leg reaches its heel strike with the table's landing knee: lower the flight before it
    land_ankle = hold_new - apply(yaw_pitch_matrix(yaw_new, np.full(n, LANDING_PITCH)), heel_off)
    land_reach = knee_reach(thigh, shin, landing_knee(gait, stairs & (new_y < s["foothold_wf"][w, other, 1]
                                                                     - RISER_HEIGHT)))
    flight = np.mod(k_low - 1, RING)
    land_offset = hip_offset_at(s, w, leg, tau_land)
    keys[rows, flight, 1] -= landing_drop(keys, tau_land, gait, land_offset, land_ankle, land_reach, flight)
    # on stairs and up slopes (the step rising over two risers' worth) the other leg leaves the ground
    # before it no straighter than TOE_OFF_KNEE (up a 10-degree ramp the run preset's pushing knee
    # straightened from 47 to 5 deg in three frames and folded back to 30 at toe off: a shin 21-27 deg a
    # frame, every stride; from one riser's worth on, the random-parameter soak's feet went 21 mm under)
    climbing = stairs | (new_y - s["foothold_wf"][w, other, 1] > 2.0 * RISER_HEIGHT)
    if np.any(climbing):
        tau_off = tau_land - (TABLES.leg_offsets[gait, leg] - TABLES.leg_offsets[gait, other]) % 1.0 \
            + _swing_start(gait)
        off_reach = knee_reach(s["thigh_len"][w, other], s["shin_len"][w, other], np.full(n, TOE_OFF_KNEE))
        drop = landing_drop(keys, tau_off, gait, hip_offset_at(s, w, other, tau_off),
                            toe_off_ankle(s, w, other, ground), off_reach, flight)
        keys[rows, flight, 1] -= np.where(climbing, drop, 0.0)
    # the other leg pushes off toward this step: with the gait's rough row across stairs and up steep
    # ground, its level row elsewhere (a push-off under way keeps its own)
    other_rising = TABLES.foot[gait, s["phase"][w, other]] == TOE_PIVOT
    s["ho_level"][w, other] = np.where(other_rising, s["ho_level"][w, other], np.where(climbing, 0.0, 1.0))
    s["keys"][w] = keys
    s["foothold_wf"][w, leg] = hold_new
    s["foothold_nominal_x"][w, leg] = nominal
    s["foothold_yaw"][w, leg] = yaw_new
    s["foot_turn_next"][w, leg] = 0.0
    s["plan_stage"][w, leg] = SWING_DUE
    s["plan_gait"][w, leg] = s["gait_wanted"][w]  # (a switch of gait waits for a step planned for it)
    rising = TABLES.foot[gait, s["phase"][w, leg]] == TOE_PIVOT
    s["ho_base"][w, leg] = np.where(rising, s["ho_base"][w, leg],
                                    heel_off_base(step, thigh + shin,
                                                  np.linalg.norm(toe_off, axis=-1)))


def _hips_at(s: dict[str, Array], w: Array, leg: Array, tau: Array, tau_at: Array) -> Array:
    """Hips ``(N, M, 3)`` of legs ``leg`` of walkers ``w`` at cycle times ``tau_at`` ``(N, M)`` as the keys
    and curves now plan them (the body turned as far as it will still be catching up with its frame)."""
    yaw_ahead = body_yaw_ahead(s, w, tau_at)
    angles = pelvis_angles(s["curves"][w], tau_at, (s["curves_target"][w], tau))
    angles[..., 0] += yaw_ahead
    keys = np.broadcast_to(s["keys"][w][:, None], (*tau_at.shape, RING, 3))
    gait = np.broadcast_to(s["gait"][w].astype(np.int64)[:, None], tau_at.shape)
    hip_rel = s["rest_rel_ms"][w, THIGHS[leg]]
    return pelvis_position(tau_at, keys, yaw_ahead, gait=gait) + hip_offsets(angles, hip_rel)


STAIRS_KICK_SHARE = 0.3
"""Share of a swing's rise up stairs its heel kick (``swing_heel``) gives up: the curve's uphill ramp lifts
the heel already, and with both the knee flexed 16.7 deg a frame in the swing off the floor onto the
fourth riser at 3.5 m/s (13.8 now; the swing knee's peak 135 -> 123 deg up 12 x 35 cm at 3 m/s)."""

STAIRS_PITCH_HANDLES = (-0.3, 1.0)
"""The swing foot pitch handles (``swing_pitch_early``, ``swing_pitch_late``) of a swing across stairs: the
walk's, the toes up as they pass the risers. With the run's toes-down pitch the tips' clearance fell to the
heel's height curve (:func:`clear_tips`), and the knee folded up to 15.7 deg a frame off a tread of the 12 x
35 cm flights (14.7 with these)."""

TIP_U = np.linspace(0.04, 0.9, 44)
"""Swing progress at which :func:`clear_tips` looks at the toes' tips."""

TIP_PASSES = 6
"""Raises :func:`clear_tips` makes at most, each where a tip misses most."""


def clear_tips(rows: dict[str, Array], height: Array, hip_z: Array, heel_off: Array, tip_off: Array,
               ground: Ground) -> Array:
    """The height curves ``(N, 10, 2)`` raised (as the terrain adaptation raises them) where the toes'
    tips (``tip_off`` ``(N, 3)`` from the ankle in the rest foot) pass under :data:`CLEARANCE` above a tread
    higher than the one the foot left: across stairs the adaptation follows heel and ball only, and up
    stairs the tips, 1-2 cm from the next riser at toe off, went 6 cm into it. Arguments as
    :func:`gait_systems.kernels.swing.adapt_swing_to_terrain`'s."""
    n = height.shape[0]
    u = np.broadcast_to(TIP_U, (n, TIP_U.size))
    rows_n = np.arange(n)
    for _ in range(TIP_PASSES):
        heel, pitch, yaw, _ = swing_heel({**rows, "swing_height": height}, u, hip_z,
                                         rows.get("swing_shape", gs.TABLE))
        rot = yaw_pitch_matrix(yaw, pitch)
        tip = heel + apply(rot, (tip_off - heel_off)[:, None])
        g = ground(tip[..., 0], tip[..., 2])
        short = np.where(g > rows["swing_ground_y"][:, None] + RISER_HEIGHT, g + CLEARANCE - tip[..., 1], 0.0)
        worst = np.argmax(short, axis=1)
        lift = np.clip(short[rows_n, worst], 0.0, MAX_LIFT)
        if not np.any(lift > 1e-4):
            break
        height = raise_curve_at(height, TIP_U[worst], lift)
    return height


def plan_run_swings(s: dict[str, Array], walkers: Array, legs: Array, eff: dict[str, Array],
                    ground: Ground, samples: int = SAMPLES) -> None:
    """Second planning stage of a running step: the swing's heel height (kicked up by ``swing_heel`` at
    :data:`KICK_AT`) and pitch curves from the foot at toe off to the foothold, the uphill landing try
    and the adaptation to terrain and reach; the swing keeps an even pace. Arguments as
    :func:`plan_run_steps` (and ``eff["swing_heel"]``, metres); writes ``swing_height``,
    ``swing_height_raw``, ``swing_rotation``, ``swing_timing`` and ``plan_stage``."""
    n = walkers.size
    w, leg = walkers, legs
    gait = s["gait"][w].astype(np.int64)
    tau = s["tau"][w]
    tau_land = tau + (1.0 - np.mod(tau + TABLES.leg_offsets[gait, leg], 1.0))
    heel_off, toe_off = s["heel_off_ms"][w, leg], s["toe_off_ms"][w, leg]
    thigh, shin = s["thigh_len"][w, leg], s["shin_len"][w, leg]
    hold_new, yaw_new = s["foothold_wf"][w, leg], s["foothold_yaw"][w, leg]
    swinging = np.asarray(TABLES.foot[gait, s["phase"][w, leg]] == AIRBORNE)
    # the heel at toe off: the foot as it left the ground, or, still pushing off, raised as it will be
    yaw, pitch0 = s["foot_yaw"][w, leg], s["anchor_pitch"][w, leg]
    # on stairs as high as the last toe off raised it, where that was higher: a sprint's heel rose to 71
    # deg, and the swing planned from 50 left its tips to go 45 mm into the riser ahead
    stairs = run_stairs(s["heel_anchor_wf"][w, leg], hold_new[:, 0], np.zeros(n), ground)
    last = pitch0 - s["swing_rotation"][w, leg, 0, 1]
    lift = np.where(stairs, np.maximum(PUSH_OFF_LIFT, last), PUSH_OFF_LIFT)
    ankle_end = heel_off_ankle(s["toe_anchor_wf"][w, leg], yaw, pitch0, lift, toe_off, s["toe_len"][w, leg])
    planned_heel = ankle_end + apply(yaw_pitch_matrix(yaw, pitch0 - lift), heel_off)
    start_heel = np.where(swinging[:, None], s["swing_start_wf"][w, leg], planned_heel)
    pitch_start = np.where(swinging, s["swing_rotation"][w, leg, 0, 1], pitch0 - lift)
    ground_start = s["heel_anchor_wf"][w, leg, 1]
    shape = gs.SHAPES[gait]
    if np.any(stairs):
        shape = shape.copy()
        shape[stairs, gs.SWING_PITCH_EARLY], shape[stairs, gs.SWING_PITCH_LATE] = STAIRS_PITCH_HANDLES
    height, rotation = build_swing_curves(start_heel[:, 1], ground_start, hold_new[:, 1], pitch_start,
                                          np.zeros(n), shape)
    rise = np.where(stairs, np.maximum(hold_new[:, 1] - ground_start, 0.0), 0.0)
    height = raise_curve_at(height, np.full(n, KICK_AT),
                            np.maximum(eff["swing_heel"] - STAIRS_KICK_SHARE * rise, 0.0))
    rotation[:, 0, 1] = pitch_start
    raw = height.copy()
    swing_share = 1.0 - _swing_start(gait)
    u = np.linspace(0.0, 1.0, samples + 1)
    tau_sw = tau_land[:, None] - swing_share[:, None] * (1.0 - u)[None, :]
    hip_sw = _hips_at(s, w, leg, tau, tau_sw)
    rotation = correct_uphill_landing(rotation, hip_sw[:, -1], hold_new, yaw_new, thigh, shin, heel_off,
                                      toe_off, ground)
    swing_rows = {
        "swing_start_wf": start_heel, "foothold_wf": hold_new, "swing_ground_y": ground_start,
        "swing_height": height, "swing_rotation": rotation,
        "swing_start_yaw": yaw, "foothold_yaw": yaw_new,
        # the toes bent flat as far as the push-off bends them (the walk's planning's)
        "swing_toe_bend": np.where(swinging, s["swing_toe_bend"][w, leg],
                                   np.where(s["toe_len"][w, leg] > 0.0, np.minimum(lift, BALL_LIFT), 0.0)),
        "swing_shape": gs.SHAPES[gait],
    }
    hip_z = s["rest_rel_ms"][w, THIGHS[leg], 2]
    # the toes' tips followed too but across stairs, where clear_tips lifts them over the risers (with both,
    # the swings off the treads of the flights of 12 x 35 cm turned the knee 15.1 deg a frame, 14.7 now)
    height = adapt_swing_to_terrain(swing_rows, hip_sw[:, 1:], u[1:], hip_z, thigh, shin, heel_off, toe_off,
                                    ground, np.where(stairs, 0.0, s["toe_len"][w, leg]))
    tip_off = toe_off + s["toe_len"][w, leg][:, None] * np.array([1.0, 0.0, 0.0])
    if np.any(stairs):
        height[stairs] = clear_tips({k: v[stairs] for k, v in swing_rows.items()}, height[stairs],
                                    hip_z[stairs], heel_off[stairs], tip_off[stairs],
                                    ground_rows(ground, stairs))
    s["swing_timing"][w, leg] = 0.0  # an even pace
    s["swing_height"][w, leg] = height
    s["swing_height_raw"][w, leg] = raw
    s["swing_rotation"][w, leg] = rotation
    s["plan_stage"][w, leg] = PLANNED
