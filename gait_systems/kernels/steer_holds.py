"""The steering's per-row decisions after the pace (issue 18; issue 21: policy out of the processor):
which steered walkers turn their frames now, turn on the spot, plan a braked step again or stand with
their clock held. One compiled pass each side of the frame turns
(:meth:`gait_systems.steering_stage.SteeringProcessor._turn`), which the numpy glue took about 35
operations a frame over the crowd to decide.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import as_rows, jit
from gait_systems.kernels.clock import HEEL_OFF, LOADING
from gait_systems.kernels.steering import HEADING_TOLERANCE, HOLD_T, STOP_SPEED

Array = np.ndarray

TURN_COLUMNS = ("steer_speed", "steer_hold", "phase", "steer_closing", "steer_spot", "steer_replan")
"""The pool columns :func:`turning` reads (and ``steer_spot``, ``steer_replan`` writes)."""

HOLD_COLUMNS = ("steer_speed", "steer_yaw_rate", "steer_yaw_offset", "phase", "t", "tau", "steer_closing",
                "steer_hold", "steer_hold_tau", "gait")
"""The pool columns :func:`hold` reads (and ``steer_yaw_offset``, ``steer_hold``, ``steer_hold_tau``
writes)."""


def turning(steered: Array, landing: Array, faced: Array, pivot: Array, has_target: Array, err: Array,
            a: dict[str, Array]) -> tuple[Array, Array]:
    """Which walkers turn their frames now and which stop to turn where they stand ``(N,)`` each.

    ``steered`` walkers turn at a foot's ``landing`` (a pivot step's walker brakes unturned until it
    stands); a walker ``faced`` apart from its heading or taking a ``pivot`` step that stands with its
    clock held (``steer_hold``) and a heading error ``err`` past :data:`HEADING_TOLERANCE` turns at
    once, on the spot (``steer_spot``, kept until it walks off); a braking pivot walker's step planned
    but not begun is planned again as the closing step (``steer_replan``). Also returns the walkers
    stopping to turn where they stand (faced, or with no target to walk to), whose feet must be
    square before they stand (:func:`hold`), and those taking a pivot step (a PathFollower's toward its
    last waypoint too: its hold began with a foot unturned, which the pivot waited for for good). ``a``:
    the columns :data:`TURN_COLUMNS` (live rows)."""
    n = err.shape[0]
    turns, squaring = np.empty(n, np.bool_), np.empty(n, np.bool_)
    _turning_rows(np.ascontiguousarray(steered), np.ascontiguousarray(landing), np.ascontiguousarray(faced),
                  np.ascontiguousarray(pivot), np.ascontiguousarray(has_target), as_rows(err),
                  *(a[k] for k in TURN_COLUMNS), turns, squaring)
    return turns, squaring


@jit
def _turning_rows(steered: Array, landing: Array, faced: Array, pivot: Array, has_target: Array, err: Array,
                  speed: Array, hold: Array, phase: Array, closing: Array, spot: Array, replan: Array,
                  turns: Array, squaring: Array) -> None:
    for i in range(err.size):
        landed = steered[i] and landing[i]
        standing = (faced[i] or pivot[i]) and speed[i] < STOP_SPEED  # turning on the spot
        # (standing still, both feet down, such a walker turns its frame at once, not at its next landing)
        still = standing and hold[i] and abs(err[i]) >= HEADING_TOLERANCE and not landed
        spot[i] = (spot[i] or still) and standing
        turns[i] = (landed and not (pivot[i] and not spot[i])) or still  # (a pivot step brakes unturned)
        if pivot[i] and standing and not spot[i]:  # its step planned but not begun becomes the closing step
            for leg in range(phase.shape[1]):
                replan[i, leg] = replan[i, leg] or (phase[i, leg] == HEEL_OFF and not closing[i, leg])
        squaring[i] = steered[i] and speed[i] < STOP_SPEED and (faced[i] or pivot[i] or not has_target[i])


def hold(steered: Array, err: Array, pivot: Array, square: Array, step_dt: Array,
         a: dict[str, Array]) -> None:
    """The body-yaw offset eased toward the frame by a sub-step ``step_dt`` ``(N,)`` at its blend rate,
    and the clocks of the walkers that want to stand halted once their closing step's foot is down
    (``steer_hold``, from the leg time ``steer_hold_tau``): ``steered`` walkers slower than
    :data:`STOP_SPEED` whose heading error ``err`` is within :data:`HEADING_TOLERANCE` or that take a
    ``pivot`` step, and whose feet are ``square`` where :func:`turning` asked. ``a``: the columns
    :data:`HOLD_COLUMNS` (live rows)."""
    _hold_rows(np.ascontiguousarray(steered), as_rows(err), np.ascontiguousarray(pivot),
               np.ascontiguousarray(square), as_rows(step_dt), *(a[k] for k in HOLD_COLUMNS))


@jit
def _hold_rows(steered: Array, err: Array, pivot: Array, square: Array, step_dt: Array, speed: Array,
               rate: Array, offset: Array, phase: Array, t: Array, tau: Array, closing: Array, hold: Array,
               hold_tau: Array, gait: Array) -> None:
    for i in range(err.size):
        blend = rate[i] * step_dt[i]
        offset[i] -= min(max(offset[i], -blend), blend)
        want = steered[i] and speed[i] < STOP_SPEED and (abs(err[i]) < HEADING_TOLERANCE or pivot[i]) and \
            square[i]
        t_closing = math.inf  # the closing step's foot, down late in its loading response
        hold_t = HOLD_T[gait[i]]
        for leg in range(t.shape[1]):
            if closing[i, leg] and phase[i, leg] == LOADING and t[i, leg] <= hold_t:
                t_closing = min(t_closing, t[i, leg])
        start = want and t_closing < math.inf and not hold[i]
        if start:
            hold_tau[i] = tau[i] - t_closing + hold_t
        hold[i] = want and (hold[i] or start)
