"""The avoidance's choice of a step (issue 18): the heading and speed among detours round the asked one.

A walker turns only where a foot lands, at most a step's turn, and a planned step always lands, so
it cannot dodge at once as a disc agent does: its next step takes the detour of :data:`DETOURS`
(DetourCrowd samples its candidate velocities the same way) whose step goes furthest along the
heading the force asks at the speed the velocity tests allow (:func:`way_through`,
:func:`gait_systems.kernels.safe_speed.safe_speed`); a walker blocked every way stands, and turns on
the spot only toward a way that is clear (:func:`turn_on_the_spot`). Headings as
:mod:`gait_systems.kernels.avoid_force`'s.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import jit_inline, wrap_value
from gait_systems.kernels.safe_speed import safe_speed

Array = np.ndarray

DETOURS = np.radians(np.array([0.0, -20.0, 20.0, -40.0, 40.0, -60.0, 60.0, -80.0, 80.0]))
"""Headings (rad, from the asked one; negative: to the right) a walker whose way is taken may detour by
(DetourCrowd samples its candidate velocities the same way)."""

KEEP_HEADING = 0.05
"""Score lost per radian a detour turns from the present heading (shares of the free speed)."""

RIGHT_DETOUR = 0.02
"""Score lost per radian of detour to the left (shares of the free speed): ties go right, and a walker
turned as far as a step turns keeps asking for the right's widest detour, so a blocked crowd forms lanes."""


@jit_inline
def way_through(asked: float, free: float, now: float, max_turn: float, near: Array,
                count: int) -> tuple[float, float]:
    """Heading and speed of a walker's next step among :data:`DETOURS` around the ``asked``
    heading. The step walks at most ``max_turn`` from the present heading ``now`` (the frame turns
    where a foot lands), at the speed its way allows (:func:`safe_speed`, at most ``free``). A walker
    whose asked step is clear at full speed takes it; else the detour whose step goes furthest along
    the asked heading wins, a little in favour of ``now`` (no flipping) and of the right (no standoff);
    ``now`` itself is one of the detours (a walker that stepped aside walks on beside the one it passes
    instead of turning back toward it every other step). ``near``, ``count``: its neighbours
    (:func:`neighbour_table`). Detours past the step's largest turn all walk that turn, so its speed
    is found once for each side."""
    best_h, best_v, best = asked, 0.0, -np.inf
    v_left, v_right = -1.0, -1.0
    for m in range(DETOURS.size):
        turn = min(max(wrap_value(asked + DETOURS[m] - now), -max_turn), max_turn)
        if turn == max_turn and v_left >= 0.0:
            v = v_left
        elif turn == -max_turn and v_right >= 0.0:
            v = v_right
        else:
            v = safe_speed(now + turn, free, near, count)
            if turn == max_turn:
                v_left = v
            elif turn == -max_turn:
                v_right = v
        if m == 0 and v >= free:
            return asked, v  # the way asked is clear (as far as this step turns)
        off = wrap_value(now + turn - asked)
        score = v * math.cos(off) - free * (KEEP_HEADING * abs(turn) + RIGHT_DETOUR * DETOURS[m])
        if score > best:
            best_h, best_v, best = asked + DETOURS[m], v, score
    off = wrap_value(now - asked)  # the present heading, a detour of its own (no turn)
    v = safe_speed(now, free, near, count)
    if v * math.cos(off) - free * RIGHT_DETOUR * off > best:
        best_h, best_v = now, v
    return best_h, best_v


@jit_inline
def turn_on_the_spot(asked: float, free: float, now: float, max_turn: float, near: Array,
                     count: int) -> float:
    """Heading to stand and turn toward for a walker whose every step within a step's turn is blocked
    (:func:`way_through` gave speed 0): the detour of :data:`DETOURS` whose own heading is clear at the
    full ``free`` speed and goes furthest along ``asked``, turning least from ``now``; ``now`` (standing
    as it is) when none is. Two walkers stopped face to face would otherwise each keep facing the other
    for good. In a jam, turning toward a heading clear only at a slower share, or toward the blocked
    asked heading, kept walkers stepping in place (29 % of the walker-frames of the 200 + 200 crossing of
    ``benchmarks.crowd_scenarios``; one of the pair did so in 77 % of its pair-frames under 0.35 m): each
    such step turns the frame about the foremost foothold, which carried the hips into the neighbours'
    (0.01-0.10 m apart at the closest). (Detours within ``max_turn`` of ``now`` were tried as steps,
    and blocked.)"""
    best_h, best = now, -np.inf
    for m in range(DETOURS.size):
        h = asked + DETOURS[m]
        if abs(wrap_value(h - now)) <= max_turn:
            continue
        v = safe_speed(h, free, near, count)
        if v < free:  # (clear only at a slower share: it stands instead)
            continue
        score = v * math.cos(DETOURS[m]) - free * (KEEP_HEADING * abs(wrap_value(h - now))
                                                    + RIGHT_DETOUR * DETOURS[m])
        if score > best:
            best_h, best = h, score
    return best_h
