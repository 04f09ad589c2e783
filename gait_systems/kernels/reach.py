"""Reach constraints of the planned pelvis (GAIT_SPEC §8.3, and ours beyond it): how far the double-support
and mid-stance keys must come down so the landing, trailing and stance legs reach their feet, the margins
they may stretch to, and how far the pelvis may rise back."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.kernels import gait_shape
from gait_systems.kernels.curves import uniform_segment_y
from gait_systems.kernels.gaits import TABLES, TOE_PIVOT, WALK_GAIT, behaviour_start
from gait_systems.kernels.heel_off import MAX_LIFT, heel_off_ankle, heel_off_floor, heel_off_knee, knee_reach
from gait_systems.kernels.hip_geometry import hip_offsets, pelvis_angles
from gait_systems.kernels.pelvis import height_ease, key_spacing, key_start, key_time, pelvis_position

Array = np.ndarray
Ground = Callable[[Array, Array], Array]


REACH_MARGIN = 0.995
"""Share of thigh + shin the planned stance, landing and pushing-off legs may stretch to (the knee
stays about 11 deg off straight, where it would turn fast for small foot moves)."""


ROUGH_REACH_MARGIN = 0.91
"""The trailing leg's share of thigh + shin in the double-support drop over rough ground (knee about 49 deg
off straight; on even ground its shape row's ``trail_reach``): where the ground between
the trailing toes and the new foothold leaves their straight line by :data:`ROUGH_DEPTH` or more (a
stair's nose, a jag of H = 0.1 ground), the pelvis comes lower through double support, so neither the
landing knee nor the pushing-off knee meets full reach while the pelvis climbs or falls onto the new
level, a near-straight knee turning over 10 deg in a frame. Level ground and even ramps keep
``trail_reach``: a lower pelvis there deepens the stance knee and ankle beyond people's and
doubles the pelvis's vertical travel at slow speeds."""


STEP_UP_MARGIN, STEP_UP_FULL = 0.02, 0.1
"""Share of thigh + shin the landing leg's double-support margin drops by further over rough ground
when the new foothold is higher (in proportion up to :data:`STEP_UP_FULL` metres of rise): landing
onto a high jag of rough ground with the knee near its margin, the knee otherwise folds over 10 deg in
the first frame of loading response as the pelvis comes over it."""


ROUGH_DEPTH = 0.04
"""Departure (m) of the ground from the straight line between trailing toes and new foothold from which
the double support uses :data:`ROUGH_REACH_MARGIN` (between, in proportion)."""


RECOVERY_AMPLITUDES = 2.5
"""Most the pelvis rises from a double-support key to the next mid-stance key, in vertical amplitudes
(:func:`recovery_rise`): less leaves walkers crouched for steps after the deeper double support over
rough ground (:data:`ROUGH_REACH_MARGIN`), more lets a brisk knee straighten over 10 deg a frame at toe
off on the stairs."""


RECOVERY_CLIMB_SHARE = 0.5
"""Share of the ground's climb to the new foothold the pelvis may rise on top (stairs, slopes up)."""


RECOVERY_BACK_AMPLITUDES = 3.0
"""Vertical amplitudes more the pelvis may rise from a double-support key to the next mid-stance key
stepping backward (:func:`recovery_rise`; a share of them at a slant, all from 135 degrees off the
facing). A backward step's double support is deep for the trailing leg at toe off (the foot turned round,
:mod:`gait_systems.kernels.foot_turn`, heels up over a short lever) and the cap then held the next
mid-stance down: the adult's pelvis rode 0.718 m above the stairs at 1.0 m/s backward (0.892 walking
ahead), 0.840 now, 0.856 -> 0.883 up the 10-degree ramp, the joints as before
(``benchmarks.facing_posture``). At 4.5 the stairs' backward walker rose 34 mm a frame at toe off and
turned a shin 10.8 deg a frame."""


def backward_share(travel_yaw: Array) -> Array:
    """How much ``(N,)`` in [0, 1] steps travelling ``travel_yaw`` (rad) from the facing are backward steps
    for :func:`recovery_rise`: none from ahead to sideways (exactly 0: the walk ahead is bit for bit
    as before), all from 135 degrees off on."""
    return np.clip(-np.sqrt(2.0) * np.cos(travel_yaw), 0.0, 1.0)


def recovery_rise(vertical: Array, climb: Array, travel_yaw: Array | float = 0.0) -> Array:
    """Most the pelvis may rise ``(N,)`` from the double-support key to the next mid-stance key, metres
    (ours, beyond the spec): :data:`RECOVERY_AMPLITUDES` times the ``vertical`` amplitude (and
    :data:`RECOVERY_BACK_AMPLITUDES` more by the :func:`backward_share` of steps travelling
    ``travel_yaw`` from the facing) plus :data:`RECOVERY_CLIMB_SHARE` of a positive ``climb`` (new
    foothold's ground minus the stance foot's). Level walking rises one amplitude and is unchanged;
    after a long step on rough ground the pelvis crouches 15-25 cm to keep both legs in reach, and
    rising all of it in a quarter cycle (3-4 cm a frame) straightened the trailing knee 16 deg a frame
    at toe off; the capped mid-stance is lower (the stance knee stays bent) and the next steps recover
    the rest. Side steps keep the cap: looser (2.5 amplitudes more), the side-stepper up the
    10-degree ramp rose 23 mm a frame at toe off and turned a shin 14 deg a frame."""
    amplitudes = RECOVERY_AMPLITUDES + RECOVERY_BACK_AMPLITUDES * backward_share(np.asarray(travel_yaw))
    return amplitudes * vertical + RECOVERY_CLIMB_SHARE * np.maximum(climb, 0.0)


TRAIL_FIRST, TRAIL_COUNT = 0.44, 9
"""First leg phase time at which the trailing leg's reach is checked in the double-support drop, and how
many evenly spaced times from there to toe off (:func:`trail_times`): from when the coming double-support
key shows in the pelvis's height (earlier the heel rises as the knee's course asks, and the key barely
moves the hips). Long-lever feet (ankle high, ball far ahead for their legs: the COLLADA-CTS boy,
KayKit, the Godot robot) were out of reach before the double-support key, so the pelvis dragged their
pinned toes 18-34 mm (issue 7): toe off alone is not the worst instant."""


def trail_times(toe_off: Array) -> Array:
    """``(N, TRAIL_COUNT)`` leg phase times of the trailing leg's reach checks of steps whose toe off is
    ``toe_off`` ``(N,)`` (a shape row's ``heel_off_end``; the last is toe off): evenly spaced from
    :data:`TRAIL_FIRST`, as ``np.linspace`` spaces them."""
    toe_off = np.asarray(toe_off, dtype=float).reshape(-1, 1)
    times = np.arange(TRAIL_COUNT) * ((toe_off - TRAIL_FIRST) / (TRAIL_COUNT - 1)) + TRAIL_FIRST
    times[:, -1] = toe_off[:, 0]
    return times


def trailing_heel_off(toe_wf: Array, yaw: Array, pitch: Array, knee0: Array, base: Array, cycle_s: Array,
                      toe_off_ms: Array, toe_len: Array, thigh_len: Array, shin_len: Array,
                      ds_margin: Array | float | None = None,
                      shape: Array = gait_shape.TABLE) -> tuple[Array, Array]:
    """Trailing leg's ankles ``(N, M, 3)`` at :func:`trail_times`, its heel raised as far as the legs can
    raise it by then (its least rise, :func:`gait_systems.kernels.heel_off.heel_off_floor_at` of ``base``,
    and from the first of those instants on as fast as the shape table's ``lift_rate`` allows in a
    cycle of ``cycle_s`` ``(N,)`` seconds), and the reach ``(N, M)`` its knee course asks there
    (:func:`gait_systems.kernels.heel_off.heel_off_knee_at`), at toe off up to ``ds_margin`` of thigh + shin
    (a long stride's trailing knee straightens there rather than the pelvis coming down for it: the
    double-support key shows only half in the pelvis's height at toe off); unbounded at the instants
    before the row's ``trail_from`` (the heel rises there as the knee's course asks for the hips).

    Args:
        toe_wf: ``(N, 3)`` pinned toes; yaw, pitch: ``(N,)`` the flat foot's; knee0: ``(N,)`` the knee's
            flexion as heel-off began; toe_off_ms: ``(N, 3)`` toe point from the ankle; toe_len: ``(N,)``
            the toes' length (:func:`gait_systems.kernels.heel_off.heel_off_ankle_into`); thigh_len,
            shin_len: ``(N,)``; ds_margin: share of thigh + shin allowed at toe off, ``(N,)`` or one for all
            (:func:`double_support_margins`; None: the row's ``trail_reach``); shape: the leg's heel-off
            shape row ``(K,)`` or rows ``(N, K)`` (:func:`gait_systems.kernels.gait_shape.blend_rows`;
            default the walk's).
    """
    rows = gait_shape.rows_of(shape, base.shape[0])[:, None]
    times = trail_times(rows[:, 0, gait_shape.HEEL_OFF_END])
    lift = np.minimum(heel_off_floor(base[:, None], times, rows)
                      + rows[..., gait_shape.LIFT_RATE] * cycle_s[:, None] * (times - TRAIL_FIRST),
                      MAX_LIFT)
    ankle = heel_off_ankle(toe_wf[:, None], yaw[:, None], pitch[:, None], lift,
                           toe_off_ms[:, None], toe_len[:, None])
    start = rows[:, :, gait_shape.HEEL_OFF_START]
    reach = knee_reach(thigh_len[:, None], shin_len[:, None],
                       heel_off_knee(knee0[:, None], (times - start) / (times[:, -1:] - start), rows))
    margin = rows[:, 0, gait_shape.TRAIL_REACH] if ds_margin is None else np.reshape(ds_margin, -1)
    reach[:, -1] = np.maximum(reach[:, -1], margin * (thigh_len + shin_len))
    return ankle, np.where(times < rows[:, :, gait_shape.TRAIL_FROM] - 1e-9, np.inf, reach)


def ground_roughness(toe_wf: Array, hold_wf: Array, ground: Ground) -> Array:
    """How rough ``(N,)`` in [0, 1] the ground of a step's double support is: its largest departure from
    the straight line between the trailing toes ``toe_wf`` and the new foothold ``hold_wf`` (``(N, 3)``
    each, on the ground; 9 samples) over :data:`ROUGH_DEPTH` (1 from there on; 0 on level ground and
    even ramps)."""
    f = np.linspace(0.0, 1.0, 11)[1:-1]
    along = toe_wf[:, None] + f[None, :, None] * (hold_wf - toe_wf)[:, None]
    depart = np.abs(ground(along[..., 0], along[..., 2]) - along[..., 1]).max(axis=1)
    return np.minimum(depart / ROUGH_DEPTH, 1.0)


LEVEL_DEPTH, LEVEL_RISE = 0.015, 0.03
"""Departure of the ground from the line between a step's trailing toes and new foothold, and height
difference between its footholds (m), at which its ground counts as uneven for the shape rows
(:func:`ground_level`; a 10-degree ramp's step rises 12 cm, the tests' stairs 12 cm)."""


def ground_level(rough: Array, rise: Array) -> Array:
    """How even ``(N,)`` in [0, 1] a step's ground is for its shape rows
    (:data:`gait_systems.kernels.gait_shape.ROUGH_SHAPES`): 1 on level, even ground, 0 where the ground
    departs from the feet's line by :data:`LEVEL_DEPTH` (``rough``: :func:`ground_roughness`) or the
    footholds differ by :data:`LEVEL_RISE` or more."""
    return np.clip(1.0 - rough * (ROUGH_DEPTH / LEVEL_DEPTH), 0.0, 1.0) \
        * np.clip(1.0 - np.abs(rise) / LEVEL_RISE, 0.0, 1.0)


LEVEL_FOOT_POWER = 4.0
"""Power of a foot's people-likeness (1 for feet of people's length for their legs, less for longer ones:
:data:`gait_systems.kernels.heel_off.BASE_BALL`) a step's level share goes with (:func:`step_level`):
the shared robots' long feet walked the level walk's late heel rise turning a joint 10.4 deg a frame."""


def step_level(rough: Array, rise: Array, scale: Array, travel_yaw: Array, foot: Array) -> Array:
    """How much ``(N,)`` in [0, 1] of the level walk's shape a step takes: :func:`ground_level` of its
    ground, for steps of the walk's own length (the steering's share ``scale`` from
    :data:`STRIKE_SHARES` on: stops, starts and steered steps keep the rough row), walked ahead
    (``travel_yaw`` 0; none from 45 deg off the facing: side and back steps keep the rough row) by feet
    of people's proportions (``foot`` ``(N,)`` in [0, 1], :data:`LEVEL_FOOT_POWER`). The level walk is
    fitted to people's level walking at their own pace; what it was not fitted to walks as before."""
    ahead = np.clip(1.0 - np.abs(travel_yaw) / (0.25 * np.pi), 0.0, 1.0)
    people = np.asarray(foot, dtype=float) ** LEVEL_FOOT_POWER
    return ground_level(rough, rise) * own_steps(scale) * ahead * people


def double_support_margins(rough: Array, rise: Array, landing: Array, trailing: Array) -> tuple[Array, Array]:
    """Shares ``(N,)`` of thigh + shin the trailing leg and the landing leg may stretch to through a
    step's double support: ``trailing`` (``(N,)``, its heel-off row's ``trail_reach``) for the trailing
    leg and ``landing`` (``(N,)``, the share at the shape table's ``landing_knee``) for the landing one
    on even ground, both
    down to :data:`ROUGH_REACH_MARGIN` as the ground's ``rough`` (:func:`ground_roughness`) reaches 1;
    the landing leg's by :data:`STEP_UP_MARGIN` more on rough ground as the new foothold's ``rise``
    reaches :data:`STEP_UP_FULL`."""
    trailing = trailing - (trailing - ROUGH_REACH_MARGIN) * rough
    landing = landing - (landing - ROUGH_REACH_MARGIN) * rough
    return trailing, landing - STEP_UP_MARGIN * rough * np.clip(rise / STEP_UP_FULL, 0.0, 1.0)


STRIKE_SHARES = (0.97, 1.0)
"""The steering's step shares (``steer_scale``: the step's length over the walk's own) over which
:func:`strike_share` grows from 0 to 1: only a walk's own steps move their keys back. Shorter steps
(slowing, a stop, turning on the spot, a crowd's steps round each other) keep the search's key: pulled
back, the stop and turn on the spot of ``tests/gait/test_walk_2d.py`` moved the pelvis 4 cm further
(0.50 m against 0.46). The head-on corridor (``tests/gait/test_crowd_avoidance.py``, seed 0) is chaotic
under any change of the walk: from 0.9 two of its walkers were late (14 of 16 arrived), from 0.97 and
0.999 all arrive; of seeds 0-5, four keep every bound with the pull-back from 0.9 (1, 2, 4, 5) and four
without it (0, 1, 4, 5)."""


def own_steps(scale: Array) -> Array:
    """How much ``(N,)`` in [0, 1] a step of the steering's share ``scale`` ``(N,)`` (its length over the
    walk's own) is one of the walk's own: 0 to 1 over :data:`STRIKE_SHARES`."""
    lo, hi = STRIKE_SHARES
    return np.clip((np.asarray(scale, dtype=float) - lo) / (hi - lo), 0.0, 1.0)


STRIKE_SLOPE = 0.03
"""Rise of the new foothold over the other, per metre of step, at which :func:`strike_share` is 0 (1 on
level steps): people land with the knee bent on slopes, and pulled back there KayKit's swing knee
straightened 12-13 deg in the frame before heel strike on H = 0.3 hills."""


def strike_share(rough: Array, scale: Array, rise: Array, step: Array) -> Array:
    """How much ``(N,)`` in [0, 1] of :func:`strike_limit_x`'s pull-back a step takes: all of it on even
    (``rough`` 0, :func:`ground_roughness`), level ground for steps of the walk's own length (the
    steering's step share ``scale`` ``(N,)`` from :data:`STRIKE_SHARES` on), none as the ground gets
    rough, the step shorter or its ``rise`` ``(N,)`` over its length ``step`` ``(N,)`` (metres) steep
    (:data:`STRIKE_SLOPE`)."""
    level = np.clip(1.0 - np.abs(rise) / (STRIKE_SLOPE * np.maximum(step, 1e-6)), 0.0, 1.0)
    return (1.0 - rough) * own_steps(scale) * level


def strike_limit_x(hip_wf: Array, ankle_wf: Array, reach: Array) -> Array:
    """Most forward position ``(N,)`` along the walker frame's x of a hip at ``hip_wf``'s height and side
    offset (``(N, 3)``) from which the landing ankle ``ankle_wf`` is ``reach`` ``(N,)`` or more away
    (the ankle's own x where even straight above it the hip is nearer).

    The planning moves a double-support key no further forward than this, with ``reach`` the landing
    leg's at the shape table's ``landing_knee``: the search's smoothest key put slow walks' hips over
    their short steps' lead foot, 0.2 m behind it on a 0.56 m step (people's: 0.27), and the leg
    struck at 26 deg (0.8-1.1 m/s; people's: at most 8), and an asymmetric 2-cycle settled at
    ``normal`` (left 9, right 18 deg). A limit looser than the landing knee (10 deg against 7) let
    the swing's trim stretch the leg the last 3 deg in the frames before heel strike: KayKit's knee
    turned 13 deg in a frame (7.5 without the limit, 6.7 with it at the landing knee)."""
    d = ankle_wf - hip_wf
    return ankle_wf[:, 0] - np.sqrt(np.maximum(reach**2 - d[:, 1] ** 2 - d[:, 2] ** 2, 0.0))


def double_support_drop(keys: Array, k_ds: Array, periodic: Array, hip_rel_landing: Array,
                        hip_rel_trailing: Array, land_ankle_wf: Array, trail_ankle_wf: Array,
                        reach_landing: Array, reach_trailing: Array, toe_off: Array,
                        hip_offsets_at: Array | None = None, gait: Array | None = None) -> Array:
    """How far ``(N,)`` double-support keys ``k_ds`` must come down so both legs reach.

    The landing leg must reach its ankle at heel strike (just before the key)
    and the trailing leg its heel-off foot (toes pinned, heel rising) from
    early heel-off to toe off (0.1 cycles after heel strike), at
    :func:`trail_times`; the vertical minimum comes down by what is missing at the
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
        toe_off: ``(N,)`` the trailing leg's toe off (its shape row's ``heel_off_end``).
        hip_offsets_at: ``(N, 1 + M, 3)`` :func:`ds_hip_offsets` of these rows, when already known.
        gait: ``(N,)`` each row's gait, whose pelvis keys and leg offsets time these instants (None: the
            walk's); the pelvis's height eases are the level walk's shape row's, as the key shares'.
    """
    times = _ds_times(k_ds, toe_off, gait)
    if hip_offsets_at is None:
        hip_offsets_at = ds_hip_offsets(k_ds, periodic, hip_rel_landing, hip_rel_trailing, toe_off, gait=gait)
    hips_at = pelvis_position(times, keys[:, None], shape=gait_shape.TABLE,
                              gait=None if gait is None else gait[:, None]) + hip_offsets_at
    excess = np.concatenate([_excess(hips_at[:, :1], land_ankle_wf[:, None], reach_landing[:, None]),
                             _excess(hips_at[:, 1:], trail_ankle_wf, reach_trailing)], axis=1)
    return np.maximum(np.max(excess / _key_shares(toe_off, gait), axis=1), 0.0)


def _after_landing(toe_off: Array, gait: Array | None) -> Array:
    """``(N, 1 + M)`` cycle times after the heel strike: the strike, then the trailing leg's
    :func:`trail_times` instants of heel-off (the last is toe off), the legs ``gait``'s offsets apart."""
    times = trail_times(toe_off)
    g = WALK_GAIT if gait is None else np.asarray(gait)[:, None]
    apart = TABLES.leg_offsets[g, 1] - TABLES.leg_offsets[g, 0]
    return np.concatenate([np.zeros((times.shape[0], 1)), times - apart], axis=1)


def _ds_times(k_ds: Array, toe_off: Array, gait: Array | None) -> Array:
    """``(N, 1 + M)`` heel strike before double-support key ``k_ds``, then the trailing leg's
    :func:`trail_times` instants of heel-off (the last is toe off)."""
    tau_land = key_time(k_ds, gait) - key_start(gait)
    return tau_land[:, None] + _after_landing(toe_off, gait)


def ds_hip_offsets(k_ds: Array, periodic: Array, hip_rel_landing: Array, hip_rel_trailing: Array,
                   toe_off: Array, later: tuple[Array, Array] | None = None,
                   gait: Array | None = None) -> Array:
    """``(N, 1 + M, 3)`` landing hip at heel strike and trailing hip at its heel-off instants, minus the
    pelvis (:func:`double_support_drop`'s times, ``toe_off`` ``(N,)`` the trailing leg's; independent of
    the pelvis keys; ``later`` as :func:`gait_systems.kernels.hip_geometry.pelvis_angles`; ``gait`` as
    :func:`double_support_drop`'s)."""
    times = _ds_times(k_ds, toe_off, gait)
    angles = pelvis_angles(periodic, times, later)
    return np.concatenate([hip_offsets(angles[:, :1], hip_rel_landing),
                           hip_offsets(angles[:, 1:], hip_rel_trailing)], axis=1)


def stance_reach_drop(ms_hip_wf: Array, ankle_wf: Array, reach: Array, step: Array,
                      gait: Array | None = None) -> Array:
    """How far ``(N,)`` a mid-stance key must come down so the stance leg reaches its flat foot, at the
    key and still at heel-off, when the pelvis has moved on (its travel bounded linearly): else the
    stretched leg pulls the planted foot along.

    Args:
        ms_hip_wf: ``(N, 3)`` stance hip at the key; ankle_wf: ``(N, 3)`` its flat-foot ankle.
        reach: ``(N,)`` allowed hip-ankle distance; step: ``(N,)`` step length, metres.
        gait: ``(N,)`` each row's gait, whose heel-off start and mid-stance key (the key after the
            landing) are read (None: the walk's).
    """
    g = np.asarray(WALK_GAIT if gait is None else gait)
    late = ms_hip_wf.copy()
    late[:, 0] += (behaviour_start(g, TOE_PIVOT) - key_start(g) - key_spacing(g)) * 2.0 * step
    return np.maximum(np.maximum(_excess(ms_hip_wf, ankle_wf, reach), _excess(late, ankle_wf, reach)), 0.0)


def _key_shares(toe_off: Array, gait: Array | None) -> Array:
    """Share ``(N, 1 + M)`` of a change of the double-support key's height the pelvis shows at
    :func:`_ds_times` (in the segment into the key, then in the one out of it)."""
    g = None if gait is None else np.asarray(gait)[:, None]
    rel = _after_landing(toe_off, gait) - key_start(g)  # cycle time after the key
    rise, fall = height_ease()
    into = uniform_segment_y(fall, 1.0 + rel / key_spacing(g))
    out_of = 1.0 - uniform_segment_y(rise, rel / key_spacing(g))
    return np.where(rel < 0.0, into, out_of)


def _excess(hip_wf: Array, ankle_wf: Array, reach: Array) -> Array:
    """Height ``(N, ...)`` by which the hips must come down so ``ankle_wf`` is within ``reach`` of them."""
    d = ankle_wf - hip_wf
    horiz2 = d[..., 0] ** 2 + d[..., 2] ** 2
    return -d[..., 1] - np.sqrt(np.maximum(reach**2 - horiz2, 0.0))
