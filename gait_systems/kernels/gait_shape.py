"""The gaits' shapes: the curve constants the compiled kernels read at run time, one row per gait.

The kernels take a row as an argument (``shape``, ``(K,)`` float64, :data:`TABLE` the walk's) or the
rows (``shapes``, ``(G, K)``, :data:`SHAPES`, indexed by each walker row's ``gait`` column like
:data:`gait_systems.kernels.gaits.TABLES`) instead of freezing module constants into their machine
code, so a gait is data: the walk's values were fitted to people's joint angles
(:mod:`gait_systems.gait_lab`), the run's to people's running (:data:`RUN`), and a changed table takes
effect at once, with no recompilation. Indices are module-level ``int`` constants, compile-time constants
in the kernels. Angles are radians, times are leg phase times (fractions of a cycle) or swing progress;
the heel-off times (``knee_rise``, ``knee_entry``, ``floor_from``) are on a row's heel-off scale (its
``heel_off_start`` to ``heel_off_end``: a walk's own heel-off and toe off, 0.22 to 0.60 for the walk and
the runs, whose own toe-pivot phase is mapped onto the walk's).
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass, fields, replace

import numpy as np

from engine.maths.compiled import jit_inline
from gait_systems.kernels import curves, gaits

Array = np.ndarray


def _toe_off(gait: int, behaviour: int = gaits.AIRBORNE) -> float:
    """Leg phase time at which a foot of gait table ``gait`` leaves the ground (or begins ``behaviour``)."""
    return gaits.behaviour_start(np.array(gait), behaviour).item()


WALK_TOE_OFF = _toe_off(gaits.WALK_GAIT)
"""The walk's toe off (:data:`gait_systems.kernels.gaits.WALK`): the ``heel_off_end`` of its rows and of
the runs', whose toe-pivot phase is mapped onto the walk's heel-off scale."""

WALK_HEEL_OFF = _toe_off(gaits.WALK_GAIT, gaits.TOE_PIVOT)
"""The walk's heel-off start (its toe-pivot phase's): every row's ``heel_off_start``."""


@dataclass(frozen=True)
class WalkShape:
    """The walk's curve constants (see the module docstring).

    Attributes:
        pelvis_fall: second handle of the pelvis's height from a mid-stance key down to the next
            double-support key, as a share of the fall (thirds-spaced ``[0, 0, h, 1]``): people's hips
            stay up while the stance leg vaults over its foot and come down fastest just before heel
            strike (rebuilt from normative joint angles at free speed: 7 % of the fall 7.5 % of the cycle
            after the mid-stance key, 37 % at 15.5 %, 81 % at 23.5 %). The spec eases both ways, which
            lowered the hips through terminal stance and bent the knee there.
        pelvis_rise: first handle of the height from a double-support key up to the next mid-stance
            key (``[0, h, 1, 1]``): the hips rise at once after heel strike, as fast as the landing leg,
            nearly straight, allows its knee to flex (people's: 26 % of the rise 6.5 % of the cycle
            after the key, 70 % at 14.5 %).
        knee_terminal: knee flexion the heel-off leg holds through terminal stance while its heel rises
            (people's: 6-7 deg at 40-45 % of the cycle, Schwartz et al. 2008).
        knee_toe_off: knee flexion of the heel-off leg at toe off (people's: 35-40 deg).
        knee_rise: leg phase time from which that knee flexes from ``knee_terminal`` toward toe off.
        knee_shape: third thirds-spaced handle of that flexion (``[0, 0, h, 1]``: slow, then fast, as
            people's pre-swing knee doubles its flexion in the last 5 % of stance).
        knee_entry: leg phase time over which the knee eases from its flexion at heel-off's start into
            the course above.
        floor_from: leg phase time from which the least heel rise grows to toe off (from 0.32 it is
            people's 8 / 20 deg at 44 / 50 %; from 0.3 it was 10 / 24, and since the landing leg strikes
            straighter, with the hips further back, that lift bent the trailing knee 5-13 deg more than
            people's through double support).
        floor_power: power of the time since ``floor_from`` it grows as (people's heel: 2.5-2.9, 8 / 20 /
            39 deg at 44 / 50 / 56 % of 60 at toe off).
        floor_from_slow: added to ``floor_from`` per unit of ``1 - base / BASE_LIFT`` (the least rise at toe
            off, :func:`gait_systems.kernels.heel_off.heel_off_base`, under
            :data:`gait_systems.kernels.heel_off.BASE_LIFT`: 0 for strides of 1.3 m/s and over, 0.38 for
            ``stroll``'s): a short stride's least rise starts later, as people's slow walks raise the heel
            later (Schwartz et al. 2008: their trailing knee 10 deg or less to 48 % of the cycle at 0.8
            m/s; ours, from 0.32 at every stride, bent 17-22 deg more than people's from 44 to 56 %).
            0.1: ``stroll`` knee / ankle / thigh 8.4 / 4.8 / 4.5 -> 7.4 / 4.8 / 4.0, ``for_speed(1.1)``
            7.2 / 3.9 / 3.9 -> 6.7 / 3.9 / 3.7. At 0.2 (``stroll`` 6.5 / 5.0 / 3.6) two crowd tests and
            a far walker's 5 mm bound (``tests/gait/test_lod_update.py``) failed.
        forward_1, forward_2: handles of the swing heel's forward travel (``[0, a, b, 1]`` of the way),
            fitted to people's heel (25 / 48 / 76 / 93 % of the way at 32 / 51 / 71 / 85 % of the swing):
            it lands still moving forward at about the pelvis's speed. The spec's curve (0.15, 0.95) ran
            ahead in mid-swing and crept onto the foothold.
        landing_knee: knee flexion of the landing leg at heel strike on even ground (people's: 5-8 deg):
            the double-support pelvis comes only as low as this leg needs.
        trim_from: swing progress from which the swing planning leaves the leg's reach to the legs'
            least knee flexion (:func:`gait_systems.kernels.legs.trim_swing_ankle_into`) instead of
            raising the path (people's leg swings out to its full length over the last tenth of the
            swing).
        trim_slope: the swing leg's least knee flexion is at most ``landing_knee`` + ``trim_slope``
            (1 - u), radians per unit of swing progress before the landing.
        early_knee: least knee flexion of the swing leg from ``early_full`` of the swing on (eased in
            from none at toe off; a long stride's pushed-off foot trailed out of reach as the pelvis
            rose), under the ``trim_slope`` line.
        early_full: see ``early_knee``.
        lift_rate: fastest heel rise, rad/s (people's foot turns up to 9 deg a 60 Hz frame at toe off).
        lower_share: share of ``lift_rate`` at which a raised heel may come back down within heel-off.
        toe_return: share of the swing over which the bent toes return to rest (the spec's fifth turned
            the toes over 10 deg a frame for brisk strides).
        low_key_speed: forward speed of the pelvis at a low key (the walk's double support), in units of
            the mean over its two quarters (the split progression curve, fig. 6.15: 1.12).
        high_key_speed: the same at a high key (the walk's mid-stance: 0.88).
        floor_share: share of the least heel rise at toe off
            (:func:`gait_systems.kernels.heel_off.heel_off_base`)
            the gait's heel-off floor grows to (the walk: all of it).
        pelvis_fall_deep: ``pelvis_fall`` of a fall deeper than ``deep_fall_full`` metres (a step down):
            the level walk's late fall, two to three times as fast there, bent the trailing knee of
            brisk walkers over 10 deg a 60 Hz frame as they stepped off a stair landing.
        deep_fall_from, deep_fall_full: falls (metres, mid-stance key above the double-support key) over
            which the handle goes from ``pelvis_fall`` to ``pelvis_fall_deep`` (a level walk's fall is
            2-6 cm; 12 cm stairs add their riser).
        floor_from_long, floor_power_long: added to ``floor_from`` and ``floor_power`` per unit of
            ``base / BASE_LIFT - 1`` (up to 1) for long strides
            (:func:`gait_systems.kernels.heel_off.heel_off_floor_at`).
        swing_glide: the swing heel's height at 55 % of the swing, in push-off heel heights
            (:func:`gait_systems.kernels.curves.heel_height_curve`; the run's 0.495).
        swing_settle: the heel-height curve's last handle (at 85 % of the swing), the same units: how
            the heel comes down onto the landing (the run's 0.2).
        swing_pitch_early, swing_pitch_late: the swing foot pitch curve's handles, as shares of the way
            from push-off to landing (:func:`gait_systems.kernels.curves.swing_rotation_curve`; the
            run's -0.3 and 1.0: the foot pitches on down after toe off and comes up late).
        swing_pitch_long: added to ``swing_pitch_early`` per unit of ``base / BASE_LIFT - 1`` (from -1 to 1)
            of the swinging leg's heel-off (:func:`gait_systems.kernels.heel_off.stride_excess`): a long
            stride's foot leaves the ground more plantar flexed, and the early handle's share of its
            longer way held it down through mid-swing (``brisk``'s swing ankle 5-8 deg under people's at
            64-84 % of the cycle); a short stride's came up too soon (``stroll``'s 7-12 deg over at 64-72 %).
        trail_from: leg phase time from which the double-support drop checks the trailing leg's reach
            (:func:`gait_systems.kernels.reach.trailing_heel_off`; its
            :func:`~gait_systems.kernels.reach.trail_times` instants before it leave the pelvis's height
            alone). Long-lever feet need 0.44 (before it the pelvis dragged their pinned toes 18-34 mm,
            issue 7); on level ground a people-like foot's heel
            rises above its floor there as the knee's course asks, and checking it at the floor's rise
            held the pelvis 2-3 cm low through double support (the trailing knee 10-17 deg over people's
            at 44-52 % of the cycle, normal to ``for_speed(1.4)``).
        trail_reach: share of thigh + shin the trailing leg may stretch to at toe off in the
            double-support drop (:func:`gait_systems.kernels.reach.double_support_margins`; 0.97: the knee
            about 28 deg off straight). At :data:`~gait_systems.kernels.reach.REACH_MARGIN` a leg met full
            reach there on rough ground and stairs, and its knee, near straight, turned 10-37 deg in a
            frame as the pelvis kept moving (issue 4's joint-jump measure).
        heel_off_end: the leg phase time the heel-off times above count toward as toe off: a walk's own
            toe off (its table's swing start, :data:`gait_systems.kernels.gaits.WALK_FAST`'s earlier), so
            they are its leg phase times; 0.60 for the runs, whose toe-pivot phase is mapped onto the
            walk's heel-off scale.
        heel_off_start: the leg phase time that scale starts at (the knee's course from heel-off's start,
            the least rise's progress): a walk's own heel-off start; the runs' is mapped onto the walk's.
    """

    pelvis_fall: float = 0.28
    pelvis_rise: float = 0.5
    knee_terminal: float = math.radians(8.0)
    knee_toe_off: float = math.radians(36.0)
    knee_rise: float = 0.42
    knee_shape: float = 0.2
    knee_entry: float = 0.12
    floor_from: float = 0.32
    floor_power: float = 2.5
    floor_from_slow: float = 0.1
    forward_1: float = 0.08
    forward_2: float = 0.89
    landing_knee: float = math.radians(7.0)
    trim_from: float = 0.8
    trim_slope: float = math.radians(30.0)
    early_knee: float = math.radians(20.0)
    early_full: float = 0.2
    lift_rate: float = math.radians(450.0)
    lower_share: float = 0.25
    toe_return: float = 0.3
    low_key_speed: float = float(3.0 * curves.pelvis_progression_y()[0][1])
    high_key_speed: float = float(3.0 * curves.pelvis_progression_y()[1][1])
    floor_share: float = 1.0
    pelvis_fall_deep: float = 0.28
    deep_fall_from: float = 0.07
    deep_fall_full: float = 0.11
    swing_glide: float = float(curves.HEEL_HEIGHT_Y[6])
    swing_settle: float = float(curves.HEEL_HEIGHT_Y[8])
    swing_pitch_early: float = curves.SWING_ROTATION_HANDLES[0]
    swing_pitch_late: float = curves.SWING_ROTATION_HANDLES[1]
    floor_from_long: float = 0.0
    floor_power_long: float = 0.0
    swing_pitch_long: float = 0.0
    trail_from: float = 0.44
    trail_reach: float = 0.97
    heel_off_end: float = WALK_TOE_OFF
    heel_off_start: float = WALK_HEEL_OFF

    def as_array(self) -> Array:
        """The table ``(K,)`` the kernels read, in field order."""
        return np.array(astuple(self), dtype=np.float64)


NAMES: tuple[str, ...] = tuple(f.name for f in fields(WalkShape))
"""Field names in table order."""

(PELVIS_FALL, PELVIS_RISE, KNEE_TERMINAL, KNEE_TOE_OFF, KNEE_RISE, KNEE_SHAPE, KNEE_ENTRY, FLOOR_FROM,
 FLOOR_POWER, FLOOR_FROM_SLOW, FORWARD_1, FORWARD_2, LANDING_KNEE, TRIM_FROM, TRIM_SLOPE, EARLY_KNEE,
 EARLY_FULL, LIFT_RATE, LOWER_SHARE, TOE_RETURN, LOW_KEY_SPEED, HIGH_KEY_SPEED,
 FLOOR_SHARE, PELVIS_FALL_DEEP, DEEP_FALL_FROM, DEEP_FALL_FULL, SWING_GLIDE, SWING_SETTLE,
 SWING_PITCH_EARLY, SWING_PITCH_LATE, FLOOR_FROM_LONG, FLOOR_POWER_LONG, SWING_PITCH_LONG, TRAIL_FROM,
 TRAIL_REACH, HEEL_OFF_END, HEEL_OFF_START) = range(len(NAMES))
"""Table indices, one per :class:`WalkShape` field."""

BLENDED = ("knee_terminal", "knee_toe_off", "knee_rise", "knee_shape", "knee_entry", "floor_from",
           "floor_power", "floor_from_slow", "floor_share", "floor_from_long", "floor_power_long",
           "lift_rate", "lower_share", "swing_glide", "swing_settle", "swing_pitch_early", "swing_pitch_late",
           "forward_1", "forward_2", "landing_knee", "swing_pitch_long", "trail_from", "trail_reach")
"""The fields a step reads from its own shape row, blended by how even its ground is
(:func:`blend_rows`): the heel-off's (its floor, knee course and rate, read by the legs stage through the
leg's ``ho_level``) and the swing's (its curves, built at planning, and its forward travel, read by the
legs stage: ``swing_level``; and the knee it lands with). Every other field is the gait's (the pelvis, the
swing's reach)."""

LEVEL_FIT: dict[str, float] = {
    "floor_power": 3.85,
    "floor_share": 0.99,
    "floor_from_long": -0.3,
    "knee_terminal": math.radians(3.84),
    "knee_rise": 0.4914,
    "lift_rate": math.radians(510.0),
    "forward_2": 0.979,
    "swing_glide": 0.396,
    "swing_settle": 0.29,
    "swing_pitch_early": -0.363,
    "swing_pitch_late": 1.2,
    "pelvis_fall": 0.19,
    "pelvis_rise": 0.45,
    "high_key_speed": 0.968,
    "landing_knee": math.radians(4.2),
    "swing_pitch_long": 0.3,
    "trail_from": 0.52,
    "trail_reach": 0.99,
}
"""The level walk's departures from the field defaults, fitted to people's joint angles at their own pace
on level ground (``python -m benchmarks.walk_fit``; knee / ankle / thigh Gait Variable Scores of the worse
leg, 14 s, defaults -> these: normal 7.1 / 3.6 / 4.0 -> 2.9 / 3.3 / 3.0, stroll 7.4 / 4.9 / 4.1 -> 4.1 /
4.2 / 3.4, brisk 8.2 / 5.1 / 5.5 -> 4.9 / 4.4 / 4.3). Its :data:`BLENDED` fields: the trailing heel held
down later and rising faster (``floor_power``, ``lift_rate``) so the knee stays nearly straight to 48 % of
the cycle, the double support's pelvis as high as the trailing leg's reach allows once its heel rises
as the knee's course asks (``trail_from``, ``trail_reach``), a straighter stance and landing knee, the
swing foot lower and level later in terminal swing (``forward_2``, the glide and pitch handles, the early
one going with the stride); the pelvis's (read by every walk): it falls later into double support and
leaves it slower."""

WALK = replace(WalkShape(), **LEVEL_FIT)
"""The walk on level, even ground."""

WALK_ROUGH = replace(WALK, **{name: getattr(WalkShape(), name) for name in BLENDED})
"""The walk on uneven ground: the level walk but for the :data:`BLENDED` fields, which keep the defaults
(those that hold every rough, stairs and hill lane of ``tests/gait/test_measures.py`` under its joint-step
bound; a level fit of them turned joints 1-5 deg a frame more on the H = 0.1 lanes)."""

RUN = WalkShape(
    pelvis_fall=1.0,  # the pelvis eases out of each key and into the next: still at mid-stance and apex
    pelvis_fall_deep=1.0,
    forward_1=0.08,
    swing_glide=float(curves.HEEL_HEIGHT_Y[6]),  # the curves' own heel height
    swing_settle=float(curves.HEEL_HEIGHT_Y[8]),
    # the swing foot pitches on down after toe off, as people's plantarflexes 15 deg then, where the walk's
    # (-0.3, 1.0) left the toes hanging up through mid-swing (the swing ankle's peak 37 deg on the run
    # preset, people's 10-20); the swing's terrain check holds the toes' tips out of the ground
    # (run_planning.plan_run_swings; at -0.5 / 0.5 they went 1.6 mm into it just after toe off at the jog)
    swing_pitch_early=-0.85,
    swing_pitch_late=0.8,
    pelvis_rise=0.0,
    knee_terminal=math.radians(26.0),  # from the stance peak (~40 deg) the knee extends through push-off
    knee_toe_off=math.radians(22.0),  # people's at toe off: 15-25 deg (Novacheck 1998)
    knee_rise=0.5,
    knee_entry=0.3,
    floor_from_slow=0.0,
    # the heel rises evenly from the push-off's start (the late rise of the stairs row, from 0.32 on the
    # walk's heel-off scale to the 2.5th power, left the foot flat while the hips passed 13 cm beyond the
    # ankle: its dorsiflexion peaked at 32 deg at 3.5 m/s, people's 15-30), to 45 % of the least rise (the
    # foot about 40 deg at toe off; at 30 % the 2.5 m/s ankle's score went 9.0 -> 11.5, people's
    # plantarflex 15 deg after toe off)
    floor_from=0.22,
    floor_power=1.0,
    floor_share=0.45,
    landing_knee=math.radians(12.0),  # people's at contact: 10-25 deg (it flexes on as the foot comes down)
    trim_slope=math.radians(60.0),
    early_knee=math.radians(35.0),
    lift_rate=math.radians(700.0),  # a push-off of 0.12 s (12 deg a 60 Hz frame at most)
    low_key_speed=0.96,  # braking into mid-stance, pushing off out of it; a steady flight
    high_key_speed=1.04,
)
"""The run (:data:`gait_systems.kernels.gaits.RUN`) on even ground."""

RUN_ROUGH = replace(RUN, floor_from=WalkShape.floor_from, floor_power=WalkShape.floor_power, floor_share=0.55)
"""The run's push-off across stairs and up steep ground (the run's planner gives those steps a ``ho_level``
of 0): the heel held down later, rising to 55 % of the least rise (the foot about 45 deg at toe off). With
the even ground's early rise the swings off the flights' treads turned the knee 16-17 deg a 60 Hz frame."""

SPRINT = replace(
    RUN,
    # the heel rises from the push-off's start, evenly: at 4.5 m/s the run's late rise (from 0.32 on the
    # walk's heel-off scale, to the 2.5th power) left the knee snapping straight at toe off (17 deg a 60 Hz
    # frame) and the pelvis dipping 3 mm to keep the pushing foot in reach
    floor_from=0.22,
    floor_power=1.0,
    floor_share=0.8,
    # the pelvis holds a little higher through the flight and comes down into mid-stance later, so the
    # knee lands less bent (the fall no longer eases into mid-stance: a turn of 4-7 mm a frame^2 there,
    # people's 4-5 at 2.5-3 body weights)
    pelvis_fall=0.7,
    pelvis_fall_deep=0.7,
    landing_knee=math.radians(14.0),  # the swing leg a little less straight as it lands: the knee turns
    # less in the frame after the landing, as the pelvis comes down onto it (at 12 deg: 15 deg a frame)
    swing_pitch_early=-0.7,  # (the run's -0.85 left the sprint's swing ankle at 5 deg, people's 10-20; -0.5
    # with the foot rolling from 13 %: 18.2 deg, the ankle's score 20.2, -0.7: 11.9 and 19.1)
    swing_pitch_late=0.2,  # the swing ankle's peak 26 deg at 0.5 (people's 10-20): 18.5
)
"""The fast run (:data:`gait_systems.kernels.gaits.SPRINT`): the run's row, but for the push-off, the
pelvis's fall into mid-stance, the landing knee and the swing foot's pitch handles. The sprint preset
at 4.5 m/s (with its stance knee of 40.5 deg, the hips 20 cm past the heel at mid-stance) lands with the
knee at 21.6 deg, dorsiflexes the ankle 28.5 deg in stance, travels 5.2 cm and turns no joint more than
13.3 deg a frame (``tests/gait/test_run_scores.py``; the run's row with the derived stance knee of 46 deg:
27.6, 33.0 and 17.2)."""

FAST_TOE_OFF = _toe_off(gaits.WALK_FAST_GAIT)
"""The fast walk's toe off (:data:`gait_systems.kernels.gaits.WALK_FAST`), its rows' ``heel_off_end``."""

FAST_GAIT_FIT: dict[str, float] = {"heel_off_end": FAST_TOE_OFF, "pelvis_fall_deep": 0.35,
                                   "deep_fall_from": 0.05}
"""The fast walk's own fields on any ground: its heel-off counted to its toe off, and a step down's fall
eased from 5 cm (brisk's knees, rising off a 12 cm stair's tread 2 % of the cycle sooner, turned 10-10.6
deg a 60 Hz frame on the measures' rough lanes with the walk's)."""

FAST_LEVEL_FIT: dict[str, float] = {"floor_power": 4.4, "lift_rate": math.radians(560.0), "forward_1": 0.04,
                                    "forward_2": 0.93}
"""The fast walk's level departures from :data:`WALK`, fitted by hand to people's angles over ``brisk`` and
``for_speed(1.7)``, both legs, under the measures' lanes' 10 deg a frame: the trailing heel held down
later and rising faster to the earlier toe off (with the walk's floor, counted to 58 %, the knee bent 8-9
deg over people's from 44 to 56 % of the cycle: knee score 6.3), no faster than 9.3 deg a frame (the toes
turn with it: at 700 deg/s 11.7 deg a frame), and the swing heel coming forward sooner and slower onto
the landing (the swing knee peaked at 66 deg, people's 55-65)."""

FAST_ROUGH_FIT: dict[str, float] = {"floor_from": 0.30, "knee_rise": 0.40, "lift_rate": math.radians(400.0)}
"""The fast walk's heel-off on uneven ground: :data:`WALK_ROUGH`'s floor and knee course 2 % of the cycle
sooner, as its toe off, and its heel rising at most 6.7 deg a frame (with the walk's rough row the
measures' H = 0.1 lanes turned brisk's knee and ankle 10.3-10.6 deg a 60 Hz frame at the end of
heel-off)."""

WALK_FAST = replace(WALK, **FAST_GAIT_FIT, **FAST_LEVEL_FIT)
"""The fast walk (:data:`gait_systems.kernels.gaits.WALK_FAST`) on level, even ground."""

WALK_FAST_ROUGH = replace(WALK_ROUGH, **FAST_GAIT_FIT, **FAST_ROUGH_FIT)
"""The fast walk on uneven ground."""

SHAPES: Array = np.stack([WALK.as_array(), RUN.as_array(), SPRINT.as_array(), SPRINT.as_array(),
                          WALK_FAST.as_array()])
"""One row per gait of :data:`gait_systems.kernels.gaits.GAITS`, in their order (the dash's: the sprint's)."""

ROUGH_SHAPES: Array = np.stack([WALK_ROUGH.as_array(), RUN_ROUGH.as_array(), SPRINT.as_array(),
                                SPRINT.as_array(), WALK_FAST_ROUGH.as_array()])
"""Each gait's row on uneven ground, as :data:`SHAPES` (the sprint's and the dash's: the sprint's): a step's
heel-off and swing read ``ROUGH + level (SHAPES - ROUGH)`` of its gait, ``level`` its ground's evenness
(:func:`gait_systems.kernels.reach.step_level`)."""

TABLE: Array = SHAPES[0]
"""The walk's row the kernels are handed (the walk's, unless :func:`use_shape` set another; a view)."""


def use_shape(shape: WalkShape, fast: WalkShape | None = None) -> None:
    """Make ``shape`` the walk's row every kernel reads from now on, and ``fast`` the fast walk's (None:
    ``shape`` with the fast walk's own fields, :data:`FAST_GAIT_FIT` and :data:`FAST_LEVEL_FIT`); in place:
    the kernels hold :data:`TABLE` and :data:`SHAPES`."""
    TABLE[:] = shape.as_array()
    SHAPES[gaits.WALK_FAST_GAIT] = (fast or replace(shape, **FAST_GAIT_FIT, **FAST_LEVEL_FIT)).as_array()


def rows_of(shape: Array, n: int) -> Array:
    """``shape`` (one row ``(K,)`` for every step, or each step's ``(n, K)``) as ``n`` C-contiguous rows."""
    return np.ascontiguousarray(np.broadcast_to(np.asarray(shape, dtype=float), (n, len(NAMES))))


def blend_rows(gait: Array, level: Array) -> Array:
    """The shape rows ``(N, K)`` of steps of gaits ``gait`` ``(N,)`` on ground of evenness ``level``
    ``(N,)`` in [0, 1] (:data:`ROUGH_SHAPES`)."""
    g = np.asarray(gait, dtype=np.int64)
    rough = ROUGH_SHAPES[g]
    return rough + np.asarray(level, dtype=float)[..., None] * (SHAPES[g] - rough)


@jit_inline
def blend_into(shapes: Array, rough: Array, gait: int, level: float, out: Array) -> None:
    """:func:`blend_rows` of one step into ``out`` ``(K,)`` (for compiled kernels; ``shapes``, ``rough``:
    :data:`SHAPES`, :data:`ROUGH_SHAPES`)."""
    for i in range(out.size):
        out[i] = rough[gait, i] + level * (shapes[gait, i] - rough[gait, i])


def value(index: int, gait: int = 0) -> float:
    """Gait ``gait``'s entry ``index`` (for the numpy-side planning)."""
    return float(SHAPES[gait, index])
