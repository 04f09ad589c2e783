"""Walk-run transitions (issue 22): a row changes its gait table when every foot does the same in both.

A walker whose parameters ask for another gait (``gait_wanted``) keeps its own until the first sub-step
at which each foot's behaviour (:data:`gait_systems.kernels.gaits.FOOT_BEHAVIOURS`) read in the new
table at its phase time is the one it has in the old, a standing foot flat (no roll under way): for the
walk and the run, while one foot stands flat and the other is in the air, within a stride of the wish.
Then the clock takes
the new table (:func:`switch_gaits`) and the planning stage joins the two gaits
(:func:`plan_switch`): the pelvis keys around now are the new gait's, the one the pelvis is leaving
chosen so that the pelvis does not move in the switch, the swing in flight keeps its curves and goes on
from where it is to its planned landing at the new gait's pace (a step into a run across stairs lands on
the run's tread, its swing replanned by the run's planner), and the standing leg plans its next step
with the new gait's planner. Nothing changes for a row that keeps its gait.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.kernels import curves
from gait_systems.kernels.clock import SWING, phase_of
from gait_systems.kernels.footholds import flat_foot
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.gaits import AIRBORNE, FLAT, RUN_PLANNER, TABLES, nearest_key
from gait_systems.kernels.heel_off import knee_reach
from gait_systems.kernels.pelvis import RING, key_number, pelvis_position
from gait_systems.kernels.reach import REACH_MARGIN, stance_reach_drop
from gait_systems.kernels.run_planning import (
    SIDE,
    hip_offset_at,
    landing_drop,
    landing_knee,
    low_key_height,
    plan_run_swings,
    run_foothold,
)
from gait_systems.kernels.safety import RISER_HEIGHT, run_stairs
from gait_systems.kernels.slope import double_support_height
from gait_systems.kernels.swing import LANDING_PITCH, ground_rows
from gait_systems.kernels.swing_timing import KNOTS

Array = np.ndarray
Ground = Callable[[Array, Array], Array]

NO_SWITCH = -1
"""``gait_from`` of a row that did not change its gait this sub-step."""

PELVIS_DUE = 2
"""``plan_stage`` of a leg with nothing planned (:data:`gait_systems.kernels.planning.PELVIS_DUE`)."""

PACE_SPAN = 0.01
"""Cycles over which the pelvis's forward pace at a switch is measured."""

PACE_ROOM = 0.3
"""Share of thigh + shin a key the new gait paces (past the standing foot's) may lie further on than over
the feet: a run slower than the pelvis's pace (a fast walk's or a sprint's into a run's shorter steps) ran
the pelvis 0.5-1.5 m past its feet, its knees straightened and planted feet slid 50-190 mm a frame (the
random-parameter soak); walking up 12 x 35 cm stairs into the run's two-tread steps it lies 0.19 m on, and
the pelvis held back to the feet there turned a foot 16.1 deg a frame (15 the bound)."""

EASE_HEIGHT = 0.01
"""Most (m) the standing leg's own pelvis key moves from the pelvis's height at the switch: the new gait's
height comes a step later (the run's mid-stance is about 7 cm under the walk's)."""

WALK_DOWN_LANDING_KNEE = np.radians(20.0)
"""Least knee flexion (rad) the pelvis keys leave a leg landing a tread down as a runner walks again: from
the run's high pelvis the walk's straight landing leg ran out of reach, and the swing knee, kicked to 144
deg, straightened 15.6 deg a frame onto the tread (11.7 now; people land on a stair down at 10-20 deg)."""

_S = np.linspace(0.0, 1.0, KNOTS + 1)


def switch_gaits(t: Array, phase: Array, gait: Array, wanted: Array, plan_gait: Array,
                 in_envelope: Array) -> tuple[Array, Array, Array]:
    """The rows' gaits and phases after the switches this sub-step allows: where every foot does the same
    in the wished table, one of them standing flat, and the foot in the air was planned for it (its step's
    length is the new gait's: a run's first walking landing a running step ahead needed a double support
    too deep to recover).

    Args:
        t: ``(W, 2)`` leg phase times; phase: ``(W, 2)`` their phases in ``gait`` ``(W,)``.
        wanted: ``(W,)`` each row's wished gait; plan_gait: ``(W, 2)`` the gait wished when each leg's
            step was planned; in_envelope: ``(W,)`` whether the row's cycle lies within the wished gait's
            envelope: between two running tables a switch waits for it (a sprint coming down from a 1.9 s
            cycle took the dash's at 1.65 s and landed its leg straight, 15 mm short, and slid; in the
            random-parameter soak, seeds 1-40, 8 of 40 failed without the wait, 4 with it).

    Returns:
        ``(gait, phase, gait_from)``: the new gait ``(W,)``, the phases in it ``(W, 2)``, and ``(W,)`` the
        gait a row left this sub-step (:data:`NO_SWITCH` where it kept its own).
    """
    gait_from = np.full(gait.shape, NO_SWITCH, dtype=np.int8)
    due = wanted != gait
    if not np.any(due):
        return gait, phase, gait_from
    rows = np.nonzero(due)[0]
    new_phase = phase_of(t[rows], wanted[rows])
    feet_new = TABLES.foot[wanted[rows][:, None], new_phase]
    feet_old = TABLES.foot[gait[rows][:, None], phase[rows]]
    planned = (feet_old != AIRBORNE) | (plan_gait[rows] == wanted[rows][:, None]) \
        | ~TABLES.lands_own_plan[wanted[rows]][:, None]
    held = (feet_old == FLAT) | (feet_old == AIRBORNE)  # a standing foot flat: held by its anchor alone
    # one foot stands: between the run and the sprint both feet are in the air in each flight too, and a
    # switch there took a swinging leg for the standing one (:func:`plan_switch`) and planned its step anew
    # in flight (the random-parameter soak's heels jumped 1.3 m in a frame, toes 107-235 mm into the ground)
    standing = np.any(feet_old == FLAT, axis=1)
    runs = (TABLES.planner[gait[rows]] == RUN_PLANNER) & (TABLES.planner[wanted[rows]] == RUN_PLANNER)
    same = np.all((feet_new == feet_old) & planned & held, axis=1) & standing & (in_envelope[rows] | ~runs)
    rows, new_phase = rows[same], new_phase[same]
    gait, phase = gait.copy(), phase.copy()
    gait_from[rows] = gait[rows]
    gait[rows] = wanted[rows]
    phase[rows] = new_phase
    return gait, phase, gait_from


STEP_GROWTH = 1.15
"""Most a step planned while a walker waits to switch gait outgrows the last (a walk step planned at a
run's length, 1.1 m from 0.7, put the first running landing so far ahead that the flight before it
crouched 25 cm; the run lengthens its steps from there)."""


def switching_step(step: Array, gait: Array, wanted: Array, last: Array) -> Array:
    """Step lengths ``(N,)`` to plan: ``step``, but for rows waiting to switch gait (``gait`` ``(N,)`` not
    ``wanted``) at most :data:`STEP_GROWTH` times the ``last`` step ``(N,)`` (metres forward)."""
    return np.where(gait != wanted, np.minimum(step, STEP_GROWTH * np.maximum(last, 0.0)), step)


def _hold_key(keys: Array, tau: Array, turn: Array, gait: Array, k: Array, target: Array) -> None:
    """Move the keys the pelvis is leaving (in place on ``keys`` ``(N, 8, 3)``) so the pelvis at ``tau``
    ``(N,)`` (turned ``turn``, read in ``gait``) is at ``target`` ``(N, 3)``: key ``k`` ``(N,)``'s forward
    position and height, and the lateral position of the last odd key (the lateral path runs between
    those, :func:`gait_systems.kernels.pelvis.pelvis_position`). The position is affine in them."""
    rows = np.arange(k.size)
    slots = np.stack([np.mod(k, RING), np.mod(k, RING), np.mod(k - (k % 2 == 0), RING)], 1)  # per axis
    trial = np.repeat(keys[:, None], 4, axis=1)  # (N, 4, 8, 3): as they are, then each axis moved by 1
    for axis in range(3):
        trial[rows, axis + 1, slots[:, axis], axis] += 1.0
    pos = pelvis_position(np.repeat(tau[:, None], 4, 1), trial, np.repeat(turn[:, None], 4, 1),
                          gait=np.repeat(gait[:, None], 4, 1))
    basis = np.transpose(pos[:, 1:] - pos[:, :1], (0, 2, 1))  # (N, 3 position axes, 3 moves)
    move = np.linalg.solve(basis, (target - pos[:, 0])[..., None])[..., 0]
    for axis in range(3):
        keys[rows, slots[:, axis], axis] += move[:, axis]


def _swing_on(table: Array, t: Array, start_old: Array, start_new: Array) -> Array:
    """Swing timing tables ``(N, KNOTS + 1)`` that go on from the progress the table ``table`` gives at leg
    phase time ``t`` ``(N,)`` (a swing from ``start_old``) to the landing, evenly, in a swing from
    ``start_new`` (``(N,)`` each)."""
    s_old = np.clip((t - start_old) / (1.0 - start_old), 0.0, 1.0)
    s_new = np.clip((t - start_new) / (1.0 - start_new), 0.0, 0.999)
    p0 = np.array([curves.timed_progress(table[i], s_old[i]) for i in range(t.size)])
    after = p0[:, None] + (_S[None] - s_new[:, None]) * (1.0 - p0[:, None]) / (1.0 - s_new[:, None])
    before = p0[:, None] * _S[None] / np.maximum(s_new[:, None], 1e-9)
    out = np.where(_S[None] >= s_new[:, None], after, before) - _S[None]
    out[:, 0] = out[:, -1] = 0.0
    return out


def _onto_treads(s: dict[str, Array], w: Array, air: Array, run: Array, eff: dict[str, Array],
                 ground: Ground) -> Array:
    """Move the footholds of legs ``air`` in flight of walkers ``w`` that start to run (``run`` ``(N,)``)
    onto the tread the run's planner picks where its step crosses stairs (in place on ``s``), and return
    ``(N,)`` True where it did: a walking foothold 2.5 cm past a 17 cm riser's nose dropped the heel 11 cm
    a frame onto it as the run's pace came in (the knee 44 deg a frame). The run's step up (two treads of
    12 x 35 cm stairs: from the walk's one the run kept one a step and reached 11.4 m in 12 s, not 17.0),
    the walk's down (two treads down from the walk's pelvis folded the standing knee to 171 deg)."""
    treads = np.zeros(w.size, dtype=bool)
    if not np.any(run):
        return treads
    r = np.nonzero(run)[0]
    hold, other = s["foothold_wf"][w[r], air[r]], s["foothold_wf"][w[r], 1 - air[r]]
    walk_step = hold[:, 0] - s["foothold_nominal_x"][w[r], 1 - air[r]]
    step = np.where(hold[:, 1] < other[:, 1] - RISER_HEIGHT, walk_step, eff["step"][r])
    hold, nominal, yaw, _, on_treads = run_foothold(s, w[r], air[r], {k: v[r] for k, v in eff.items()}, step,
                                                    s["heel_anchor_wf"][w[r], air[r]],
                                                    ground_rows(ground, run))
    treads[r] = on_treads
    r = r[on_treads]
    s["foothold_wf"][w[r], air[r]] = hold[on_treads]
    s["foothold_nominal_x"][w[r], air[r]] = nominal[on_treads]
    s["foothold_yaw"][w[r], air[r]] = yaw[on_treads]
    return treads


def plan_switch(s: dict[str, Array], walkers: Array, eff: dict[str, Array], ground: Ground) -> None:
    """Join the old and the new gait of walkers ``walkers`` ``(N,)`` that switched this sub-step (in place
    on ``s``, the planning stage's view; see the module docstring). ``eff``: their effective parameters
    (:meth:`gait_systems.state.GaitWorld.effective_params`), ``ground``: walker-frame heights."""
    n = walkers.size
    w, rows = walkers, np.arange(walkers.size)
    gait, old = s["gait"][w].astype(np.int64), s["gait_from"][w].astype(np.int64)
    tau, t = s["tau"][w], s["t"][w]
    turn = s["steer_yaw_offset"][w]
    now = pelvis_position(tau, s["keys"][w], turn, gait=old)
    pace = (now[:, 0] - pelvis_position(tau - PACE_SPAN, s["keys"][w], turn, gait=old)[:, 0]) / PACE_SPAN
    contact = TABLES.foot[gait[:, None], s["phase"][w]] != AIRBORNE
    stance = np.argmax(contact, axis=1)  # the standing leg (one foot is in the air)
    air = 1 - stance
    t_s, t_a = t[rows, stance], t[rows, air]
    land_s, land_a = tau - t_s, tau + (1.0 - t_a)
    run = TABLES.planner[gait] == RUN_PLANNER
    treads = _onto_treads(s, w, air, run, eff, ground)
    hold_s, hold_a = s["foothold_wf"][w, stance], s["foothold_wf"][w, air]
    heel_off, toe_off = s["heel_off_ms"][w], s["toe_off_ms"][w]
    thigh, shin = s["thigh_len"][w], s["shin_len"][w]
    keys = s["keys"][w].copy()
    # the new gait's keys from the standing foot's stance on
    ankle_s = flat_foot(hold_s, s["foothold_yaw"][w, stance], heel_off[rows, stance], toe_off[rows, stance],
                        ground)[0]
    ankle_a = flat_foot(hold_a, s["foothold_yaw"][w, air], heel_off[rows, air], toe_off[rows, air], ground)[0]
    k_run = key_number(land_s, gait) + 1  # the run's low key at the standing foot's mid-stance
    k_walk = nearest_key(land_s, gait)  # the walk's double support at its landing
    k = np.where(run, k_run, k_walk + 1)  # the key the pelvis heads for: mid-stance of the standing leg
    slot = np.mod(k, RING)
    reach_s = np.where(run, knee_reach(thigh[rows, stance], shin[rows, stance], eff["stance_knee"]), 0.0)
    lat_s, lat_a = SIDE[stance] * 0.5 * eff["lateral"], SIDE[air] * 0.5 * eff["lateral"]
    tk = TABLES.key_times[gait, 0] + 0.25 * k

    room = PACE_ROOM * (thigh + shin)[rows, air]

    def at_pace(j: int, x: Array) -> Array:
        """Key ``k + j``'s forward position: at the pelvis's pace where the new gait's table paces it, the
        keys past the standing foot's at most ``room`` further on than over the feet, ``x``."""
        paced = now[:, 0] + pace * (tk + 0.25 * j - tau)
        return np.where(j < TABLES.pace_keys[gait], paced if j == 0 else np.minimum(paced, x + room), x)

    # the mid-stance keys' heights where the pace puts them (a run's low key reckoned over its foot left the
    # pelvis too high for the first running stance up 17 x 28 cm stairs: its knee straightened to 4 deg
    # and snapped to 22 at push-off)
    low_xz_s = np.stack([at_pace(0, hold_s[:, 0] + eff["offset"]), lat_s], 1)
    low_xz_a = np.stack([at_pace(2, hold_a[:, 0] + eff["offset"]), lat_a], 1)
    low_s = low_key_height(low_xz_s, hip_offset_at(s, w, stance, tk), ankle_s, reach_s)
    low_a = low_key_height(low_xz_a, hip_offset_at(s, w, air, tk + 0.5), ankle_a, reach_s)
    high_s = np.where(run, low_s, hold_s[:, 1] + eff["height"])  # walk: mid-stance keys over the feet
    high_a = np.where(run, low_a, hold_a[:, 1] + eff["height"])
    ms_s = np.stack([low_xz_s[:, 0], high_s, lat_s], 1)
    ms_a = np.stack([low_xz_a[:, 0], high_a, lat_a], 1)
    ds_y = double_support_height(ms_s[:, 1], hold_a[:, 1] - hold_s[:, 1], hold_a[:, 0] - hold_s[:, 0],
                                 eff["vertical"])
    between = np.where(run, 0.5 * (ms_s[:, 1] + ms_a[:, 1]) + eff["vertical"], ds_y)
    # the standing leg's own key eases toward the new gait's height: at most EASE_HEIGHT from now
    ms_s[:, 1] = np.clip(ms_s[:, 1], now[:, 1] - EASE_HEIGHT, now[:, 1] + EASE_HEIGHT)
    keys[rows, slot] = ms_s
    keys[rows, np.mod(k + 1, RING)] = np.stack([0.5 * (ms_s[:, 0] + ms_a[:, 0]), between, np.zeros(n)], 1)
    keys[rows, np.mod(k + 2, RING)] = ms_a
    keys[rows, np.mod(k + 3, RING)] = np.stack(
        [ms_a[:, 0] + 0.5 * eff["step"], np.where(run, ms_a[:, 1] + eff["vertical"], ds_y), np.zeros(n)], 1)
    for j in (1, 3):  # forward, the new gait's first keys at the pelvis's pace (its table's pace_keys)
        keys[rows, np.mod(k + j, RING), 0] = at_pace(j, keys[rows, np.mod(k + j, RING), 0])
    between = 0.5 * (keys[rows, slot, 0] + keys[rows, np.mod(k + 2, RING), 0])
    second = np.mod(k + 1, RING)
    keys[rows, second, 0] = np.where(TABLES.pace_keys[gait] > 1, keys[rows, second, 0], between)
    # walk: the mid-stance keys keep the standing legs in reach; run: the landing leg reaches its landing
    reach = (thigh + shin) * REACH_MARGIN
    hip_ms = ms_s + hip_offset_at(s, w, stance, tk)
    keys[rows, slot, 1] -= np.where(run, 0.0, stance_reach_drop(hip_ms, ankle_s, reach[rows, stance],
                                                                eff["step"]))
    land_ankle = hold_a - apply(yaw_pitch_matrix(s["foothold_yaw"][w, air], np.full(n, LANDING_PITCH)),
                                heel_off[rows, air])
    down = (hold_a[:, 1] < hold_s[:, 1] - RISER_HEIGHT) \
        & run_stairs(hold_s, hold_a[:, 0], np.zeros(n), ground)
    land_reach = knee_reach(thigh[rows, air], shin[rows, air],
                            np.where(run, landing_knee(gait, down), WALK_DOWN_LANDING_KNEE))
    drop = landing_drop(keys, land_a, gait, hip_offset_at(s, w, air, land_a), land_ankle, land_reach,
                        np.mod(k + 1, RING))
    keys[rows, np.mod(k + 1, RING), 1] -= np.where(run | down, drop, 0.0)
    # the key the pelvis leaves (before the standing leg's, or that one past it), so it does not move now
    _hold_key(keys, tau, turn, gait, key_number(tau, gait), now)
    s["keys"][w] = keys
    # the swing in flight goes on from where it is (replanned onto its tread); the standing leg plans its
    # next step anew
    start_old, start_new = TABLES.phase_starts[old, SWING], TABLES.phase_starts[gait, SWING]
    timing = s["swing_timing"][w, air].copy()
    if np.any(treads):
        plan_run_swings(s, w[treads], air[treads], {k: v[treads] for k, v in eff.items()},
                        ground_rows(ground, treads))
    s["swing_timing"][w, air] = _swing_on(timing, t_a, start_old, start_new)
    s["plan_stage"][w, stance] = PELVIS_DUE
