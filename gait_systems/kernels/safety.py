"""Footholds out of reach refused (ours, beyond the spec): cliffs, walls, too-steep slopes and edges.

The spec plans every step one step length ahead whatever the ground does
there. A 2 m cliff, a 1 m step or a 45 degree slope then asks a leg for more
than it has, and the feet end up floating or inside the ground. Here a
foothold whose ground lies more than :data:`MAX_RISE_SHARE` of the leg's
length above or below the stance foot's is refused, and so is one whose swing
(from where the foot stands now) or whose stance (from the other foot) crosses
an edge higher than the gait takes in one step (:func:`edge_limits`: a block
or a wall face, not an even slope); the step is shortened through
:data:`STEP_FRACTIONS` down to none at all: on a steep slope the walker takes
short steps, at a cliff edge or a wall it marks time with its feet side by side
until the game turns it (:mod:`gait_systems.kernels.obstacles` stops it
before). A foothold whose toes would hang over an edge (ground steeper than
:data:`MAX_FOOT_SLOPE` under the foot) is refused alike.

The run has no step fractions to try: a running step onto stairs goes to a tread the foot fits, one or
two ahead (:func:`tread_foothold`, :func:`run_stairs`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from engine.maths.compiled import as_rows, jit

Array = np.ndarray
Placement = Callable[[Array], tuple[Array, Array, Array]]
Ground = Callable[[Array, Array], Array]

MAX_RISE_SHARE = 0.5
"""Largest height change between the stance foot and the next foothold, as a share of thigh + shin
(0.46 m for the 1.75 m adult: a high stair, well under the 1 m step or 2 m cliff it must refuse)."""

MAX_FOOT_SLOPE = float(np.tan(np.radians(60.0)))
"""Steepest ground (rise over run) allowed between two points under a planted foot: a 45 degree slope
is walked, a cliff edge under the toes (a near-vertical face) is not."""

EDGE_SHARE = 0.28
"""Highest edge (ground rising or falling within :data:`EDGE_RUN`) a step may cross, as a share of thigh
+ shin: 0.24 m down for the adult (block steps down kept every joint under 10 deg a frame to 0.23 m, 10.4
at 0.25, 14 at 0.35) and, for short legs, up as well (0.157 m for the shipped child: the course's
0.15 m stairs). ``python -m benchmarks.block_steps`` gives the figures."""

MAX_EDGE_UP = 0.18
"""Highest edge (m) a step up may cross, whatever the leg: a building's highest risers (18 cm), which
people's legs climb a tread a step. At 0.17 (the highest lone block step every shipped character climbed
with every joint under 10 deg a frame: adult 10.0 deg at 0.17 m, 13.1 at 0.19, 43 at 0.23 with the heel
flung 0.73 m up; ``python -m benchmarks.block_steps``) every walker stopped at the foot of an 18 x 25 cm
flight. At 0.19 a walker met a wall at a slant and walked only 1.83 m along it
(``tests/gait/test_walls.py``: the wall's slanted foot measures between the limits). Longer legs do not
take more."""

EDGE_RUN = 0.15
"""Horizontal run (m) within which a change of the ground counts as an edge: a stair riser, a block or a
wall face, not a slope (a 20 degree ramp changes 5.5 cm over it, rough H = 0.1 ground 9 cm)."""

EDGE_SAMPLES = 32
"""Samples of the ground along each line a step's edges are looked for on."""

TREAD_FRACTIONS = np.linspace(0.95, 0.05, 19)
"""Shares of the step length tried on stairs, longest first, after the quarters 0.75, 0.5 and 0.25 of
:data:`STEP_FRACTIONS` were refused: on a building's stairs (17 x 28 cm) every quarter of a long step put
the toes over a riser, and brisk and normal walkers marked time on the flight with their feet side by side
(``python -m benchmarks.building_stairs``); a share in between finds the tread. Stairs here: the ground
from the stance foot to :data:`STAIRS_AHEAD` past the full step has no edge higher than the legs take (a
wall met at a slant keeps the quarters, and its walker turns along it: with the shares it walked 1.83 m
along it, not 2)."""

STAIRS_AHEAD = 0.3
"""How far (m) past the refused full step :data:`TREAD_FRACTIONS` look for an edge the legs do not take
(a wall's foot under the toes)."""

LONG_TREAD_FRACTIONS = np.array([1.25, 1.5, 1.75, 2.0])
"""Shares of the step length tried on stairs after :data:`TREAD_FRACTIONS`, before the foot goes beside
the other: a short step (the elderly's 17 cm on 18 x 25 cm stairs) whose toes hang over the next riser
reaches the next tread (it marked time at the foot of the flight)."""

STEP_FRACTIONS = np.array([0.75, 0.5, 0.25, *TREAD_FRACTIONS, *LONG_TREAD_FRACTIONS, 0.0, -0.25])
"""Shares of the step length tried, in order, after the full step was refused; when none fits, the foot
goes beside the other one."""

STAIRS_ONLY = np.isin(np.arange(STEP_FRACTIONS.size),
                      3 + np.arange(TREAD_FRACTIONS.size + LONG_TREAD_FRACTIONS.size))
"""Which of :data:`STEP_FRACTIONS` are tried on stairs only (:data:`TREAD_FRACTIONS` and
:data:`LONG_TREAD_FRACTIONS`)."""


STEP_RISE_SHARE = 0.23
"""Largest height change a step across a riser (:data:`RISER_HEIGHT`) takes, as a share of thigh +
shin (0.197 m for the adult), and never less than the riser itself: people climb and descend a
building's stairs (15-18 cm risers) a tread a step. Two 17 cm risers in one step had the stance knee at
131 deg (people's: under 100). Smooth slopes keep :data:`MAX_RISE_SHARE` (their steps shorten in
:mod:`gait_systems.kernels.slope`)."""

RISER_HEIGHT = 0.05
"""Least change of the ground (m) within :data:`RISER_RUN` that counts as a stair riser or a block's face
(a 45 degree slope changes 3 cm there)."""

RISER_RUN = 0.03
"""Horizontal run (m) within which a change of the ground counts as a riser."""


def within_reach(rise: Array, leg_length: Array, riser: Array | None = None) -> Array:
    """True ``(N,)`` where a foothold ``rise`` metres above (or below) the stance foot is allowed: within
    :data:`MAX_RISE_SHARE` of the leg, and where the feet stand either side of a riser, within
    :data:`STEP_RISE_SHARE` of it or the riser's height.

    Args:
        rise: ``(N,)`` foothold ground height minus stance foothold height, metres.
        leg_length: ``(N,)`` thigh + shin of the stepping leg, metres.
        riser: ``(N,)`` highest riser (m) between the two footholds (:func:`edge_heights` over
            :data:`RISER_RUN`); None: no riser.
    """
    leg_length = np.asarray(leg_length, dtype=float)
    most = MAX_RISE_SHARE * leg_length
    if riser is not None:
        stairs = np.minimum(np.maximum(STEP_RISE_SHARE * leg_length, riser), most)
        most = np.where(riser > RISER_HEIGHT, stairs, most)
    return np.abs(rise) <= most


EDGE_ROUNDING = 1e-9
"""Slack (m) on the edge limits for rounding: a flight's 17 cm risers, heights summed riser by riser,
measure up to 0.17000000000000004 m, and the walkers stopped at the fourth of them."""


def edge_limits(leg_length: Array) -> tuple[Array, Array]:
    """Highest edge up and down ``(N,)`` each (m) a step of legs ``leg_length`` ``(N,)`` may cross."""
    down = EDGE_SHARE * np.asarray(leg_length, dtype=float)
    return np.minimum(down, MAX_EDGE_UP) + EDGE_ROUNDING, down + EDGE_ROUNDING


def edge_heights(start_xz: Array, end_xz: Array, ground: Ground,
                 run: float = EDGE_RUN) -> tuple[Array, Array]:
    """Highest edge up and down ``(N,)`` each (m) on the straight lines ``start_xz`` -> ``end_xz`` ``(N, 2)``.

    The ground is sampled at :data:`EDGE_SAMPLES` points along each line; an edge is the largest rise
    (fall) between two of them at most ``run`` apart (at least neighbours), walking from start to end.
    """
    f = np.linspace(0.0, 1.0, EDGE_SAMPLES)
    pts = start_xz[:, None] + f[None, :, None] * (end_xz - start_xz)[:, None]
    heights = ground(pts[..., 0], pts[..., 1])
    spacing = np.hypot(*(end_xz - start_xz).T) / (EDGE_SAMPLES - 1)
    up, down = np.empty(start_xz.shape[0]), np.empty(start_xz.shape[0])
    _edge_rows(as_rows(heights), as_rows(spacing), run, up, down)
    return up, down


@jit
def _edge_rows(heights: Array, spacing: Array, run: float, up: Array, down: Array) -> None:
    n, m = heights.shape
    for i in range(n):
        window = m - 1 if spacing[i] * (m - 1) <= run else max(1, int(run / spacing[i]))
        rise, fall = 0.0, 0.0
        for a in range(m - 1):
            for b in range(a + 1, min(m, a + window + 1)):
                d = heights[i, b] - heights[i, a]
                rise, fall = max(rise, d), max(fall, -d)
        up[i], down[i] = rise, fall


def crosses_edge(start_xz: Array, end_xz: Array, leg_length: Array, ground: Ground) -> Array:
    """True ``(N,)`` where the line ``start_xz`` -> ``end_xz`` ``(N, 2)`` crosses an edge higher than legs
    ``leg_length`` ``(N,)`` take (:func:`edge_limits`)."""
    up, down = edge_heights(start_xz, end_xz, ground)
    max_up, max_down = edge_limits(leg_length)
    return (up > max_up) | (down > max_down)


BALL_ROOM = 0.02
"""Ground (m) beyond the ball that :func:`foot_slope` also looks at: a foot down a building's stairs (18 x
25 cm) with its ball 3 mm short of a nose passed the slope check and, rolled flat onto the nose's riser,
pushed the ball 49 mm into the stairs."""


def foot_slope(heel_x: Array, heel_z: Array, yaw: Array, heel_to_toe_ms: Array, ground: Ground) -> Array:
    """Steepest ground ``(N,)`` (|rise| / run) between 6 points from the heel to the toe of a flat foot and
    one :data:`BALL_ROOM` past the toe.

    Args:
        heel_x, heel_z: ``(N,)`` walker-frame heel position, metres.
        yaw: ``(N,)`` foot yaw about +Y, radians.
        heel_to_toe_ms: ``(N, 3)`` toe point minus heel point in the rest foot, metres.
        ground: terrain heights at walker-frame ``(x, z)`` arrays ``(N, ...)``.
    """
    dx = heel_to_toe_ms[:, 0] * np.cos(yaw) + heel_to_toe_ms[:, 2] * np.sin(yaw)
    dz = -heel_to_toe_ms[:, 0] * np.sin(yaw) + heel_to_toe_ms[:, 2] * np.cos(yaw)
    length = np.maximum(np.hypot(dx, dz), 1e-6)
    along = np.concatenate([np.broadcast_to(np.linspace(0.0, 1.0, 6), (dx.size, 6)),
                            (1.0 + BALL_ROOM / length)[:, None]], axis=1)
    heights = ground(heel_x[:, None] + dx[:, None] * along, heel_z[:, None] + dz[:, None] * along)
    run = np.maximum(length[:, None] * np.diff(along, axis=1), 1e-6)
    return np.max(np.abs(np.diff(heights, axis=1)) / run, axis=1)


def safe_foothold(nominal: Array, hold: Array, slope: Array, other_nominal: Array, other_hold: Array,
                  own_nominal: Array, own_hold: Array, step: Array, leg_length: Array, place: Placement,
                  ground: Ground) -> tuple[Array, Array]:
    """The planned foothold, shortened where its ground is out of reach or past an edge.

    Args:
        nominal: ``(N,)`` walker-frame x of the full step before edge shifts, metres.
        hold: ``(N, 3)`` walker-frame foothold of the full step (x, ground height, z).
        slope: ``(N,)`` its :func:`foot_slope`.
        other_nominal, other_hold: ``(N,)`` nominal x and ``(N, 3)`` foothold of the stance foot.
        own_nominal, own_hold: ``(N,)`` nominal x and ``(N, 3)`` foothold the stepping foot stands on now.
        step: ``(N,)`` step length, metres.
        leg_length: ``(N,)`` thigh + shin of the stepping leg.
        place: nominal x ``(N,)`` -> (foothold x, ground height, foot slope) ``(N,)`` each at the
            foothold's z, the planner's own placement (edge shifts included).
        ground: terrain heights at walker-frame ``(x, z)`` arrays ``(N, ...)``.

    Returns:
        ``(nominal (N,), hold (N, 3))``: unchanged where the full step is allowed, else those of
        the longest allowed shorter step (a quarter step back at worst; on stairs a longer one to the next
        tread before the foot goes beside the other); where none is allowed the
        foot steps where it stands (it never crosses an edge it cannot take, nor floats beside the
        other foot over lower ground).
    """
    def allowed(h: Array, foot_slope_: Array) -> Array:
        riser = np.max(edge_heights(other_hold[:, ::2], h[:, ::2], ground, RISER_RUN), axis=0)
        ok = within_reach(h[:, 1] - other_hold[:, 1], leg_length, riser) & (foot_slope_ <= MAX_FOOT_SLOPE)
        for start in (own_hold, other_hold):  # the swing's path, and the two feet apart
            ok &= ~crosses_edge(start[:, ::2], h[:, ::2], leg_length, ground)
        return ok

    bad = ~allowed(hold, slope)
    if not np.any(bad):
        return nominal, hold
    way = hold[:, ::2] - other_hold[:, ::2]
    ahead = hold[:, ::2] + STAIRS_AHEAD * way / np.maximum(np.hypot(*way.T), 1e-6)[:, None]
    stairs = ~crosses_edge(other_hold[:, ::2], ahead, leg_length, ground)
    nominal, hold = nominal.copy(), hold.copy()
    for fraction, stairs_only in zip(STEP_FRACTIONS, STAIRS_ONLY, strict=True):
        if stairs_only and not np.any(bad & stairs):
            continue
        trial_nominal = other_nominal + fraction * step
        trial_x, trial_y, trial_slope = place(trial_nominal)
        trial = np.stack([trial_x, trial_y, hold[:, 2]], axis=1)
        take = bad & allowed(trial, trial_slope) & (stairs | (not stairs_only))
        nominal[take], hold[take] = trial_nominal[take], trial[take]
        bad &= ~take
        if not np.any(bad):
            return nominal, hold
    nominal[bad], hold[bad] = own_nominal[bad], own_hold[bad]
    return nominal, hold


# The run's footholds on stairs (issue 22 item 4): a running step one or two treads long.

TREAD_SAMPLE = 0.005
"""Spacing (m) of the ground samples a running step's treads are found on: a tread then measures at most
a centimetre short (a building's 28 cm tread still takes the adult's 24 cm foot)."""

TREAD_LEVEL = 0.005
"""Most a tread's ground (m) departs from its first sample's height: stair treads are level, a 1 degree
slope changes 4 mm under a foot."""

TREAD_MARGIN = 0.01
"""Room (m) kept between the foot and a tread's edges (the heel and the tip up stairs, the ball down)."""

NOSE_ROOM = 0.10
"""Room (m) a running foot keeps, where its tread has it, from the tread's edge above it: on a tread down
its heel lands this far past the upper tread's nose (the ball still on the tread, the toes may reach over
its own nose: a heel landing 2.5 cm past a 17 cm nose had to fall past it in its swing's last frame), on a
tread up its tip stops this far short of the next riser (the tip pushing off 1 cm from it went 6 cm in)."""

RUN_TREADS = 2
"""Most treads a running step climbs or descends: people take a building's stairs at a run one or two
treads a step."""

RUN_STEP_RISE_SHARE = 0.28
"""Largest height change a running step onto stairs takes, as a share of thigh + shin (0.26 m for the
adult): two 12 cm risers a step, one of 17 cm (two, 34 cm, bent the swing knee to 146 deg, flung the thigh
to 88 and pushed the tips 6 cm into the riser ahead)."""

RUN_SHORTEST_TREAD_STEP = 0.2
"""Shortest running step (m) onto a tread."""


def run_stairs(stance_heel: Array, nominal_x: Array, span: Array, ground: Ground) -> Array:
    """True ``(N,)`` where the ground from the stance heel ``stance_heel`` ``(N, 3)`` to the toes' tips of a
    foot at the nominal heel ``nominal_x`` ``(N,)`` (heel to tip ``span`` ``(N,)``) has a stair riser: the
    ground changing more than :data:`RISER_HEIGHT` within :data:`RISER_RUN` (samples half that apart: a
    runner plans every step through it)."""
    xs, g = _tread_samples(stance_heel, nominal_x + span, ground, 0.5 * RISER_RUN)
    inside = xs[:, 2:] <= (nominal_x + span)[:, None]
    return np.any((np.abs(g[:, 2:] - g[:, :-2]) > RISER_HEIGHT) & inside, axis=1)


def _tread_samples(stance_heel: Array, end_x: Array, ground: Ground,
                   spacing: float = TREAD_SAMPLE) -> tuple[Array, Array]:
    """Walker-frame x ``(N, S)`` every ``spacing`` from the stance heel to the furthest of ``end_x``
    ``(N,)`` and the ground there, along the stance heel's z."""
    count = int(np.ceil(np.max(end_x - stance_heel[:, 0]) / spacing)) + 2
    xs = stance_heel[:, 0:1] + spacing * np.arange(max(count, 3))[None, :]
    return xs, ground(xs, np.broadcast_to(stance_heel[:, 2:3], xs.shape))


LONG_FOOT_TURN = float(np.radians(30.0))
"""Toe-out (rad) a foot too long for a tread up turns by to stand on it, as people's do on short treads: the
canonical test body's and the tall character's 28 cm feet on a building's 28 cm treads (their tips went
into the riser ahead)."""

TIP_ROOM = 0.04
"""Room (m) beyond its tip a foot needs on a tread up to stand on it straight (else it turns out by
:data:`LONG_FOOT_TURN`): the adult's 24 cm foot straight on a 28 cm tread pushed off 1.7 cm from the riser
ahead, and lifting its tips over it off the top of a flight turned the knee 16.1 deg in a frame (turned,
14.7)."""


def tread_foothold(stance_heel: Array, nominal_x: Array, span: Array, ball: Array, most_rise: Array,
                   ground: Ground) -> tuple[Array, Array]:
    """Heel x ``(N,)`` of a running step onto stairs: on the stance foot's own tread ahead of it or on one
    of the next :data:`RUN_TREADS` treads, at most ``most_rise`` ``(N,)`` above or below the stance heel
    ``stance_heel`` ``(N, 3)`` (the next tread up to :data:`MAX_EDGE_UP` too: the riser the walk takes
    whatever the leg), as near the nominal heel ``nominal_x`` ``(N,)`` as the tread lets it, within
    :data:`TREAD_MARGIN` of its edges and :data:`NOSE_ROOM` from the edge above it. On a tread up (or
    level) the whole foot (heel to tip ``span`` ``(N,)``) stands on it, on a tread down the heel to the
    ball (``ball`` ``(N,)``); a foot with less than :data:`TIP_ROOM` on the treads up turns its toes out by
    :data:`LONG_FOOT_TURN` to fit. Returns the heel x, NaN where no tread takes the foot, and the turn
    ``(N,)`` (rad, 0 or :data:`LONG_FOOT_TURN`)."""
    xs, g = _tread_samples(stance_heel, 2.0 * nominal_x - stance_heel[:, 0] + span, ground)
    out = np.empty(nominal_x.size)
    rows = [as_rows(a) for a in (g, stance_heel[:, 0], stance_heel[:, 1], nominal_x)]
    _tread_rows(*rows, as_rows(span + TIP_ROOM), as_rows(ball), as_rows(most_rise), TREAD_SAMPLE, out)
    long_foot = np.isnan(out)
    turn = np.zeros(nominal_x.size)
    if np.any(long_foot):
        turned = np.empty(nominal_x.size)
        _tread_rows(*rows, as_rows(span * np.cos(LONG_FOOT_TURN)), as_rows(ball), as_rows(most_rise),
                    TREAD_SAMPLE, turned)
        out[long_foot] = turned[long_foot]
        turn[long_foot & np.isfinite(turned)] = LONG_FOOT_TURN
    return out, turn


@jit
def _tread_rows(g: Array, x0: Array, y0: Array, nominal: Array, span: Array, ball: Array, most_rise: Array,
                d: float, out: Array) -> None:
    n, m = g.shape
    for i in range(n):
        best, cost = np.nan, np.inf
        treads, j = 0, 0
        one = max(most_rise[i], MAX_EDGE_UP + EDGE_ROUNDING)  # the next tread: a riser the walk climbs
        while j < m and treads <= RUN_TREADS:
            k = j
            while k + 1 < m and abs(g[i, k + 1] - g[i, j]) <= TREAD_LEVEL:
                k += 1
            lo, hi = x0[i] + j * d, x0[i] + k * d
            down = g[i, j] < y0[i] - RISER_HEIGHT
            foot = ball[i] if down else span[i]
            slack = hi - lo - foot - 2.0 * TREAD_MARGIN
            if slack >= 0.0:
                if j > 0:
                    treads += 1
                room = min(slack, NOSE_ROOM)
                back = lo + TREAD_MARGIN + (room if down else 0.0)
                heel = back if g[i, j] > y0[i] + RISER_HEIGHT else min(
                    max(nominal[i], back), hi - foot - TREAD_MARGIN - (0.0 if down else room))
                if (treads <= RUN_TREADS and heel - x0[i] >= RUN_SHORTEST_TREAD_STEP
                        and abs(g[i, j] - y0[i]) <= (most_rise[i] if treads > 1 else one)
                        and abs(heel - nominal[i]) < cost):
                    best, cost = heel, abs(heel - nominal[i])
            j = k + 1
        out[i] = best
