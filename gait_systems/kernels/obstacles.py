"""Walls, ledges and narrow gaps ahead (issue 17): where a walker's next steps can go.

Pure kernels batched over walkers; :class:`gait_systems.steering_stage.SteeringProcessor` is the glue.
When a foot lands (and when a standing walker's wish changes) the ground ahead of the walker's
foremost foothold is sampled on tracks side by side, the outer ones a little wider than the feet
and hips, along a fan of :data:`FAN` headings around the wished one. A heading is blocked at the
first place where a track crosses an edge higher than the gait takes in one step
(:func:`gait_systems.kernels.safety.edge_limits`: a wall face, a ledge's drop) or where such an
edge runs between two tracks (a ledge along the walking line, a gap too narrow for the body). The
steering then walks the wished heading while it is clear for a step, bends it along a wall to the
nearest clear heading of the fan when the wall is met at a slant, and otherwise stops the walker
with its feet side by side short of the edge (the step planner caps the coming step there, as at a
target), so it never marks time with its legs through a wall face. Positions are world ``(x, z)``;
headings as :mod:`gait_systems.kernels.steering`'s.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import as_rows, jit
from engine.terrain.base import Terrain
from gait_systems.kernels.safety import EDGE_RUN, edge_limits

Array = np.ndarray

FAN = np.radians([0.0, 20.0, -20.0, 40.0, -40.0, 60.0, -60.0])
"""Headings tried around the wished one (radians), nearest first: a wall met at a slant is followed
by the nearest clear one; met head on (the clear ones of both sides alike) the walker stops."""

TRACKS = 5
"""Tracks side by side (the outer ones :data:`TRACK_SHARE` from the walking line, 8.5 cm apart for the
adult): a ledge along the way shows as an edge across them, a side slope does not."""

SAMPLES = 24
"""Samples along each track, from the foremost foothold to :func:`look_distance` ahead (6-7 cm apart
for the adult): an edge is a rise or fall over at most the planner's ``EDGE_RUN``, as its own."""

TRACK_SHARE = 0.2
"""Half the tracks' spacing, as a share of thigh + shin (0.17 m for the adult: its feet at 0.06-0.1 m
from the walking line, its hips' sides at about 0.15 m)."""

STOP_MARGIN = 0.05
"""Room (m) kept between a stopped walker's toes and the edge it stopped at."""

RECHECK = np.radians(5.0)
"""A walker's wished heading moving this far from the one last checked is checked again at once."""

RECHECK_S = 0.5
"""A walker stopped short of an edge is checked again at least this often (seconds): standing, it does not
land a foot. Walkers that walk are checked at landings (checking them mid-step too stopped the walk along
a wall met at a slant, ``tests/gait/test_walls.py``)."""


def look_distance(step: Array, foot: Array) -> Array:
    """How far ahead ``(N,)`` (m) of the foremost foothold the tracks reach: one step of ``step``
    ``(N,)`` (the next foothold, planned after this check), a foot's length ``foot`` ``(N,)`` and the
    stop margin, with half a step to spare."""
    return 1.5 * step + foot + STOP_MARGIN


ALONG = np.linspace(0.0, 1.0, SAMPLES)
"""Where the samples lie along a track, as shares of its length (:func:`track_points`)."""

SIDE = np.linspace(1.0, -1.0, TRACKS)
"""Where the tracks lie across the walking line, left to right, as shares of the half width."""


def track_points(start_xz: Array, headings: Array, half_width: Array, reach: Array,
                 fan: Array = FAN) -> Array:
    """Sample points ``(N, F, T, S, 2)`` of the :data:`TRACKS` tracks (left to right) of each fan heading.

    Args:
        start_xz: ``(N, 2)`` where the tracks begin (the foremost foothold on the walking line).
        headings: ``(N,)`` wished headings; the fan (``F`` angles, default :data:`FAN`) is laid around them.
        half_width: ``(N,)`` lateral distance of the outer tracks from the line, metres.
        reach: ``(N,)`` length of the tracks, metres.
    """
    fan = as_rows(fan)
    out = np.empty((headings.shape[0], fan.size, TRACKS, SAMPLES, 2))
    _track_rows(as_rows(start_xz), as_rows(headings), as_rows(half_width), as_rows(reach), fan, out)
    return out


@jit
def _track_rows(start: Array, headings: Array, half_width: Array, reach: Array, fan: Array,
                out: Array) -> None:
    for i in range(headings.size):
        for f in range(fan.size):
            h = headings[i] + fan[f]
            ax, az = math.cos(h), -math.sin(h)  # ahead; the walker's left is (az, -ax) (-z at heading 0)
            for t in range(TRACKS):
                w = SIDE[t] * half_width[i]
                for k in range(SAMPLES):
                    a = ALONG[k] * reach[i]
                    out[i, f, t, k, 0] = start[i, 0] + a * ax + w * az
                    out[i, f, t, k, 1] = start[i, 1] + a * az + w * -ax


def clear_distances(heights: Array, reach: Array, half_width: Array, max_up: Array, max_down: Array) -> Array:
    """Distance ``(N, F)`` (m) along each fan heading to the first sample its tracks may not pass: an
    edge (a rise or fall over at most ``EDGE_RUN``) along a track or across them.

    Args:
        heights: ``(N, F, T, S)`` ground under :func:`track_points`.
        reach: ``(N,)`` length of the tracks (a heading clear all along gets it).
        half_width: ``(N,)`` lateral distance of the outer tracks from the walking line.
        max_up, max_down: ``(N,)`` highest edge up and down the walker's steps take.
    """
    out = np.empty(heights.shape[:2])
    _clear_rows(as_rows(heights), as_rows(reach), as_rows(half_width), as_rows(max_up), as_rows(max_down),
                out)
    return out


@jit
def _clear_rows(heights: Array, reach: Array, half_width: Array, max_up: Array, max_down: Array,
                out: Array) -> None:
    n, fan, tracks, samples = heights.shape
    for i in range(n):
        along = max(1, int(EDGE_RUN / (reach[i] / (samples - 1))))
        across = max(1, int(EDGE_RUN / (2.0 * half_width[i] / (tracks - 1))))
        apart = min(max_up[i], max_down[i])  # across the tracks a rise one way is a fall the other
        for f in range(fan):
            free = reach[i]
            for k in range(samples):
                blocked = False
                for t in range(tracks):
                    for j in range(max(0, k - along), k):
                        d = heights[i, f, t, k] - heights[i, f, t, j]
                        blocked = blocked or d > max_up[i] or -d > max_down[i]
                    for u in range(max(0, t - across), t):
                        blocked = blocked or abs(heights[i, f, t, k] - heights[i, f, u, k]) > apart
                if blocked:
                    free = max(k - 1, 0) * reach[i] / (samples - 1)
                    break
            out[i, f] = free


def choose(free: Array, need: Array) -> tuple[Array, Array]:
    """Fan index ``(N,)`` to walk and whether to stop ``(N,)`` instead, from :func:`clear_distances`.

    The wished heading (index 0) while it is clear for ``need`` ``(N,)`` metres; else the nearest clear
    fan heading where only one side of the fan has one at that angle (a wall met at a slant, walked
    along); else stop (a wall met head on, the fan's two sides alike; a dead end; a ledge all round).
    """
    clear = free >= need[:, None]
    pick = np.zeros(free.shape[0], dtype=np.int64)
    open_ = ~clear[:, 0]
    for k in range(1, FAN.size, 2):  # the pair of fan headings +a, -a, nearest first
        left, right = clear[:, k], clear[:, k + 1]
        pick = np.where(open_ & (left ^ right), np.where(left, k, k + 1), pick)
        open_ &= ~(left | right)
    return pick, ~clear[:, 0] & (pick == 0)


def look_ahead(start_xz: Array, wish: Array, leg: Array, step: Array, foot: Array,
               terrain: Terrain) -> tuple[Array, Array, Array]:
    """The whole check for ``N`` walkers: tracks, terrain queries, clear distances and the choice (the
    fan's other headings are sampled only for the walkers whose wished heading is blocked: on open
    ground a seventh of the terrain queries, the same results).

    Args:
        start_xz: ``(N, 2)`` foremost footholds on the walking lines, world.
        wish: ``(N,)`` wished headings.
        leg: ``(N,)`` thigh + shin; step: ``(N,)`` the coming step's length; foot: ``(N,)`` heel to toe.
        terrain: the ground (vectorised ``height(x, z)``).

    Returns:
        ``free`` ``(N,)`` clear distance along the wish (m), and :func:`choose`'s ``pick`` and ``stop``.
    """
    reach = look_distance(step, foot)
    half = TRACK_SHARE * leg
    up, down = edge_limits(leg)
    need = step + foot + STOP_MARGIN
    free = np.zeros((wish.size, FAN.size))  # the other headings matter only where the wish is blocked
    for rows, fan in ((np.arange(wish.size), slice(0, 1)), (None, slice(1, None))):
        if rows is None:
            rows = np.nonzero(free[:, 0] < need)[0]
            if rows.size == 0:
                break
        pts = track_points(start_xz[rows], wish[rows], half[rows], reach[rows], FAN[fan])
        free[rows, fan] = clear_distances(terrain.height(pts[..., 0], pts[..., 1]), reach[rows], half[rows],
                                          up[rows], down[rows])
    pick, stop = choose(free, need)
    return free[:, 0], pick, stop
