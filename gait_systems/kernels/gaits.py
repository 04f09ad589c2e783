"""Gaits as data (issue 21 item 1): one validated, frozen :class:`GaitTable` per gait, stacked into
arrays (:data:`TABLES`) that the kernels index by each walker row's ``gait`` column.

A table gives a leg's phases over its cycle (where each starts and what the foot does in it: pivot on
the heel, stand flat, pivot on the toes, or swing in the air), the legs' offsets in the walker's cycle,
and the pelvis keys of a cycle (their times and whether each is a low or a high point). The walk of
today is the first table, :data:`WALK`; a run or a side step is another table read by the same kernels,
not a branch in each of them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

Array = np.ndarray

HEEL_PIVOT, FLAT, TOE_PIVOT, AIRBORNE = 0, 1, 2, 3
"""What a foot does in a phase: turns down about its landed heel, stands flat, rolls up about its
ball with the toes pinned, or swings through the air."""

FOOT_BEHAVIOURS = ("heel_pivot", "flat", "toe_pivot", "airborne")

LOW, HIGH = 0, 1
"""Kinds of pelvis key: a low point (the walk's double support, the run's mid-stance) or a high one (the
walk's mid-stance, the run's flight)."""

PLANNERS = ("walk", "run")
"""The step planners a table can name (:data:`WALK_PLANNER`, :data:`RUN_PLANNER`): the walk's plans a
double support (:mod:`gait_systems.kernels.planning`), the run's a flight
(:mod:`gait_systems.kernels.run_planning`)."""

WALK_PLANNER, RUN_PLANNER = 0, 1


class GaitTableError(ValueError):
    """A gait table that cannot drive the kernels (the message names the gait and the field)."""


@dataclass(frozen=True)
class GaitTable:
    """One gait's shape.

    Attributes:
        name: the table's name.
        reports_as: the gait :func:`gait_systems.probe` names for rows of this table (empty: ``name``):
            a table that only retimes a gait the public API already names (the fast walk, the dash)
            reports that gait, so a game's ``probe(e).gait == "walk"`` holds for a brisk walker as before.
        phase_names: one name per phase of a leg's cycle.
        phase_starts: leg phase time (fraction of a cycle) at which each phase starts: 0 first,
            ascending, each below 1; a phase ends where the next starts, the last at 1.
        foot: the foot's behaviour in each phase (:data:`HEEL_PIVOT`, :data:`FLAT`,
            :data:`TOE_PIVOT`, :data:`AIRBORNE`); contact is every behaviour but airborne.
        leg_offsets: phase time of the left and the right leg relative to the walker's cycle time.
        key_times: cycle times of the pelvis keys in one cycle, ascending in [0, 1), evenly spaced from
            the first (a run's low key comes at mid-stance, after the landing).
        key_kinds: :data:`LOW` or :data:`HIGH` per key.
        planner: index into :data:`PLANNERS` of the step planner the gait's rows use.
        plan_window: leg phase times, before the foot lifts, between which a leg plans its next step
            (each walker at its own offset inside; the planning stage plans while the foot pivots on its
            toes, else as it lifts).
        lands_own_plan: a switch into this gait waits until the foot in the air was planned for it (the
            walk's double support cannot span a running step); else it lands where the old gait planned.
        pace_keys: pelvis keys after a switch into this gait placed at the pelvis's pace at the switch
            rather than over the feet (a run starts at the walk's pace and speeds up step by step; a walk
            slows down at once to its feet's).
        longest_step, shortest_cycle, shortest_step, longest_cycle: the gait's envelope: a row takes its
            step (m, reference leg) and cycle (s) from its parameters within these, whose ranges span every
            gait's (a run takes no walking cycle of 2 s; the walk keeps the ranges it had before running
            widened them, which its planning is known to hold on rough ground).
    """

    name: str
    phase_names: tuple[str, ...]
    phase_starts: tuple[float, ...]
    foot: tuple[int, ...]
    leg_offsets: tuple[float, float]
    key_times: tuple[float, ...]
    key_kinds: tuple[int, ...]
    planner: int = WALK_PLANNER
    plan_window: tuple[float, float] = (0.35, 0.55)
    lands_own_plan: bool = True
    pace_keys: int = 0
    longest_step: float = 2.0
    shortest_cycle: float = 0.55
    shortest_step: float = 0.15
    longest_cycle: float = 2.5
    reports_as: str = ""

    def __post_init__(self) -> None:
        self.validate()

    @property
    def gait_name(self) -> str:
        """The gait :func:`gait_systems.probe` reports for this table's rows (``reports_as`` or ``name``)."""
        return self.reports_as or self.name

    @property
    def phase_ends(self) -> tuple[float, ...]:
        """Where each phase ends: the next one's start, the last at 1."""
        return (*self.phase_starts[1:], 1.0)

    @property
    def contact(self) -> tuple[bool, ...]:
        """Whether the foot is on the ground in each phase."""
        return tuple(f != AIRBORNE for f in self.foot)

    def validate(self) -> None:
        """Raise :class:`GaitTableError` naming the gait and the field where the table is unusable."""
        def bad(field: str, why: str) -> GaitTableError:
            return GaitTableError(f"gait table {self.name!r}: {field} {why}")

        n = len(self.phase_starts)
        if n < 2:
            raise bad("phase_starts", f"must give at least 2 phases, got {n}")
        for field in ("phase_names", "foot"):
            if len(getattr(self, field)) != n:
                raise bad(field, f"must have one entry per phase ({n}), got {len(getattr(self, field))}")
        starts = np.asarray(self.phase_starts, dtype=float)
        if not np.all(np.isfinite(starts)) or starts[0] != 0.0 or np.any(np.diff(starts) <= 0) \
                or starts[-1] >= 1:
            raise bad("phase_starts", f"must start at 0 and ascend strictly below 1, got {self.phase_starts}")
        if any(f not in (HEEL_PIVOT, FLAT, TOE_PIVOT, AIRBORNE) for f in self.foot):
            raise bad("foot", f"must be behaviours 0-3 {FOOT_BEHAVIOURS}, got {self.foot}")
        if all(self.contact) or not any(self.contact):
            raise bad("foot", "must have a foot on the ground in some phases and in the air in others")
        offsets = np.asarray(self.leg_offsets, dtype=float)
        if offsets.shape != (2,) or not np.all((offsets >= 0) & (offsets < 1)):
            raise bad("leg_offsets", f"must be two phase times in [0, 1), got {self.leg_offsets}")
        k = len(self.key_times)
        times = np.asarray(self.key_times, dtype=float)
        if k < 2 or len(self.key_kinds) != k:
            raise bad("key_times", f"and key_kinds must give the same 2 or more keys, got {k} and "
                      f"{len(self.key_kinds)}")
        if not 0.0 <= times[0] < 1.0 / k or not np.allclose(np.diff(times), 1.0 / k):
            raise bad("key_times", f"must be {k} evenly spaced cycle times from one in [0, {1.0 / k:g}), "
                      f"got {self.key_times}")
        if any(kind not in (LOW, HIGH) for kind in self.key_kinds):
            raise bad("key_kinds", f"must be LOW (0) or HIGH (1), got {self.key_kinds}")
        if self.planner == WALK_PLANNER and self.key_kinds != tuple((LOW, HIGH)[i % 2] for i in range(k)):
            raise bad("key_kinds", f"of a walk-planner gait must alternate from a LOW key (a double support "
                      f"from each heel strike, mid-stance between), got {self.key_kinds}")
        if not 0 <= self.pace_keys <= 4:
            raise bad("pace_keys", f"must be 0-4, got {self.pace_keys}")
        if self.planner not in range(len(PLANNERS)):
            raise bad("planner", f"must index {PLANNERS}, got {self.planner}")
        lo, hi = (float(v) for v in self.plan_window)
        lift = self.phase_starts[self.foot.index(AIRBORNE)]
        if not 0.0 <= lo <= hi < lift:
            raise bad("plan_window", f"must be two ascending leg phase times before the foot lifts at "
                      f"{lift}, "
                      f"got {self.plan_window}")


WALK = GaitTable(
    name="walk",
    phase_names=("loading_response", "mid_stance", "heel_off", "swing"),
    # Toe off at 0.60, not the spec's 0.62 (ours): stance 64.2 - 3.5 v % is 59.7 % at 1.3 m/s (Kirtley
    # et al.), and a shorter double support lets the trailing leg reach its toes without the pelvis
    # dropping. Heel-off from 0.22, not the spec's 0.31 (ours): the heel rises only as far as the leg
    # needs (:func:`gait_systems.kernels.heel_off.heel_lift_at`), from when people's first does.
    phase_starts=(0.0, 0.12, 0.22, 0.60),
    foot=(HEEL_PIVOT, FLAT, TOE_PIVOT, AIRBORNE),
    leg_offsets=(0.0, 0.5),
    # double support from each heel strike, mid-stance between; the low key at the strike itself (the
    # spec's is in double support): the pelvis stops falling as the heel strikes and rises at once, as the
    # hips vault over the planted leg (at 0.015 it still fell 6 mm after the strike and the landing knee,
    # near straight, turned 14 deg in that frame)
    key_times=(0.0, 0.25, 0.5, 0.75),
    key_kinds=(LOW, HIGH, LOW, HIGH),
    planner=WALK_PLANNER,
    plan_window=(0.35, 0.55),
    lands_own_plan=True,
    pace_keys=1,
    longest_step=1.0,
    shortest_cycle=0.7,
)
"""The walk (GAIT_SPEC §7, §8, with the departures noted) at its free and slow speeds."""

WALK_FAST = replace(
    WALK,
    name="walk_fast",
    reports_as="walk",
    # toe off at 58 % of the cycle, people's at fast speeds (Schwartz et al. 2008: 58 % at dimensionless
    # speed 0.56, 56 % at 0.69; brisk's 0.58): at the walk's 60 % brisk's hips were 3.6 cm further on
    # over the trailing foot at toe off, its knee still straight there (23 deg, people's 35-45) and its
    # ankle plantar flexed 32 deg (people's 12-22). At 57.5 % the knee's course is people's only with the
    # heel rising over 10 deg a 60 Hz frame (its toes turning as fast), and the rough lanes' knees past
    # 10 deg a frame.
    phase_starts=(0.0, 0.12, 0.22, 0.58),
)
"""The walk at fast speeds (:func:`gait_systems.params.walk_table`): its toe off earlier, all else the
walk's."""

RUN = GaitTable(
    name="run",
    phase_names=("foot_strike", "mid_stance", "push_off", "swing"),
    # Stance 36 % of the cycle, a flight of 14 % after each toe off (people's at 3.5 m/s: stance 35-40 %,
    # Novacheck 1998; Fukuchi et al. 2017): the heel lands, the foot is flat by 6 % and rolls onto its
    # ball from 14 %, at mid-stance (from 17 % the hips passed 13 cm beyond the flat foot's ankle, which
    # dorsiflexed 32 deg at 3.5 m/s, people's 15-30).
    phase_starts=(0.0, 0.06, 0.14, 0.36),
    foot=(HEEL_PIVOT, FLAT, TOE_PIVOT, AIRBORNE),
    leg_offsets=(0.0, 0.5),
    # the pelvis lowest at each mid-stance (the knee's stance flexion), highest in each flight (the low key
    # at 16 % turned the knee 15 deg a frame off the 17 x 28 cm flights' treads at 3 m/s; at 18 %, with the
    # earlier roll, the run's knee peaked at 51 deg in stance, people's 35-50)
    key_times=(0.17, 0.42, 0.67, 0.92),
    key_kinds=(LOW, HIGH, LOW, HIGH),
    planner=RUN_PLANNER,
    plan_window=(0.19, 0.27),
    lands_own_plan=False,
    pace_keys=4,
    shortest_step=0.6,
    longest_cycle=0.9,
)
"""The run: two flights a cycle, no double support, the same feet behaviours and legs as the walk."""

SPRINT = GaitTable(
    name="sprint",
    phase_names=RUN.phase_names,
    # stance 30 % of the cycle (people's at 4.5-5 m/s: 28-33 %, Novacheck 1998): at the run's 36 % a 4.5 m/s
    # stride carried the hips so far past the pushing foot that the pelvis sank 7 cm to keep it in reach
    # rolling onto the ball from 13 %: the sprint preset's hips, 20 cm past the heel at mid-stance for a
    # higher flight (``pelvis_midstance_offset``), dorsiflexed the ankle 30.6 deg with its foot flat to 14 %
    phase_starts=(0.0, 0.05, 0.13, 0.30),
    foot=RUN.foot,
    leg_offsets=RUN.leg_offsets,
    key_times=(0.15, 0.40, 0.65, 0.90),
    key_kinds=RUN.key_kinds,
    planner=RUN_PLANNER,
    plan_window=(0.16, 0.22),
    lands_own_plan=False,
    pace_keys=4,
    shortest_step=0.6,
    longest_cycle=0.9,
)
"""The fast run: a shorter stance, longer flights."""

DASH = replace(
    SPRINT,
    name="dash",
    reports_as="sprint",
    # stance 26 % of the cycle (people's at 5-6 m/s: about 26 %): at the sprint's 30 % a 5.5 m/s contact spans
    # 2 x 1.1 m steps x 0.30 = 0.66 m of travel, the pushing knee straightened to 5 deg in its last frames
    # and folded 21-27 deg a 60 Hz frame into the swing; the low key at 58 % of the stance (at 0.13, 50 %,
    # 15.3 deg a frame), rolling onto the ball from 11.5 %
    phase_starts=(0.0, 0.05, 0.115, 0.26),
    plan_window=(0.14, 0.19),
)
"""The fastest run (from :data:`gait_systems.params.DASH_SPEED`): the sprint's shape row, a stance of 26 %."""

GAITS: tuple[GaitTable, ...] = (WALK, RUN, SPRINT, DASH, WALK_FAST)
"""Every gait, in the order of the ``gait`` column's values."""

GAIT_INDEX = {g.name: i for i, g in enumerate(GAITS)}
"""Gait name -> its ``gait`` column value."""

WALK_GAIT, RUN_GAIT, SPRINT_GAIT, DASH_GAIT = (GAIT_INDEX[name] for name in ("walk", "run", "sprint", "dash"))
WALK_FAST_GAIT = GAIT_INDEX["walk_fast"]


@dataclass(frozen=True)
class StackedTables:
    """:data:`GAITS` stacked for the kernels: arrays with the gait first (rows index them by ``gait``).

    Attributes:
        phase_starts, phase_ends: ``(G, P)`` leg phase times.
        foot: ``(G, P)`` int64 foot behaviours; contact: ``(G, P)`` bool.
        leg_offsets: ``(G, 2)``.
        key_times: ``(G, K)``; key_kinds: ``(G, K)`` int64; key_spacing: ``(G,)`` cycle time between keys
        (``1 / K``).
        behaviour_starts: ``(G, 4)`` leg phase time at which each foot behaviour's first phase starts (NaN
        where a gait has none).
        planner: ``(G,)`` int64; plan_window: ``(G, 2)``; lands_own_plan: ``(G,)`` bool; pace_keys:
        ``(G,)`` int64; longest_step, shortest_cycle, shortest_step, longest_cycle: ``(G,)``.
    """

    phase_starts: Array
    phase_ends: Array
    foot: Array
    contact: Array
    leg_offsets: Array
    key_times: Array
    key_kinds: Array
    key_spacing: Array
    behaviour_starts: Array
    planner: Array
    plan_window: Array
    lands_own_plan: Array
    pace_keys: Array
    longest_step: Array
    shortest_cycle: Array
    shortest_step: Array
    longest_cycle: Array


def stack(gaits: tuple[GaitTable, ...]) -> StackedTables:
    """The tables ``gaits`` as arrays (:class:`StackedTables`); GaitTableError where their phase or key
    counts differ (the kernels index one shape)."""
    for field in ("phase_starts", "key_times"):
        counts = {len(getattr(g, field)) for g in gaits}
        if len(counts) > 1:
            raise GaitTableError(f"gait tables {[g.name for g in gaits]}: {field} counts differ ({counts})")

    def arr(field: str, dtype: type = float) -> Array:
        return np.array([getattr(g, field) for g in gaits], dtype=dtype)

    spacing = np.array([1.0 / len(g.key_times) for g in gaits])
    starts = np.array([[g.phase_starts[g.foot.index(b)] if b in g.foot else np.nan
                        for b in range(len(FOOT_BEHAVIOURS))] for g in gaits])
    return StackedTables(arr("phase_starts"), arr("phase_ends"), arr("foot", np.int64), arr("contact", bool),
                         arr("leg_offsets"), arr("key_times"), arr("key_kinds", np.int64), spacing, starts,
                         arr("planner", np.int64), arr("plan_window"), arr("lands_own_plan", bool),
                         arr("pace_keys", np.int64), arr("longest_step"), arr("shortest_cycle"),
                         arr("shortest_step"), arr("longest_cycle"))


TABLES = stack(GAITS)
"""The stacked :data:`GAITS` the kernels read."""


def foot_modes(phase: Array, gait: Array) -> Array:
    """``(W, 2)`` what each leg's foot does now (:data:`HEEL_PIVOT` ... :data:`AIRBORNE`): its phase
    ``(W, 2)`` read in its row's ``gait`` table ``(W,)``. Stages ask this, not for phase numbers."""
    return TABLES.foot[gait[:, None], phase]


def entered(crossed: Array, phase: Array, gait: Array, behaviour: int) -> Array:
    """``(W, 2)`` legs that crossed (``crossed``) into a phase whose foot ``behaviour`` is the given one
    in their row's ``gait`` table (:data:`HEEL_PIVOT`: a landing, :data:`AIRBORNE`: a push-off)."""
    return crossed & (foot_modes(phase, gait) == behaviour)


def key_spacing(gait: Array) -> Array:
    """Cycle time between pelvis keys ``(...)`` in each row's ``gait`` table."""
    return TABLES.key_spacing[gait]


def nearest_key(tau: Array, gait: Array) -> Array:
    """Number ``(...)`` of the pelvis key nearest cycle time ``tau`` in each row's ``gait`` table (its first
    key time and its keys a cycle; key ``k`` at ``key_times[0] + k * key_spacing``)."""
    return np.rint((tau - TABLES.key_times[gait, 0]) / TABLES.key_spacing[gait]).astype(np.int64)


def behaviour_start(gait: Array, behaviour: int) -> Array:
    """Leg phase time ``(...)`` at which the first phase of foot ``behaviour`` starts in each row's ``gait``
    table (the walk's heel-off: :data:`TOE_PIVOT`, its swing: :data:`AIRBORNE`)."""
    return TABLES.behaviour_starts[gait, behaviour]
