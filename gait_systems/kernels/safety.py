"""Footholds out of reach refused (ours, beyond the spec): cliffs, walls and too-steep slopes.

The spec plans every step one step length ahead whatever the ground does
there. A 2 m cliff, a 1 m step or a 45 degree slope then asks a leg for more
than it has, and the feet end up floating or inside the ground. Here a
foothold whose ground lies more than :data:`MAX_RISE_SHARE` of the leg's
length above or below the stance foot's is refused, and the step is
shortened through :data:`STEP_FRACTIONS` down to none at all: on a steep slope
the walker takes short steps, at a cliff edge or a wall it marks time with its
feet side by side until the game turns it. A foothold whose toes would hang
over an edge (ground steeper than :data:`MAX_FOOT_SLOPE` under the foot) is
refused alike.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Array = np.ndarray
Placement = Callable[[Array], tuple[Array, Array, Array]]
Ground = Callable[[Array, Array], Array]

MAX_RISE_SHARE = 0.5
"""Largest height change between the stance foot and the next foothold, as a share of thigh + shin
(0.46 m for the 1.75 m adult: a high stair, well under the 1 m step or 2 m cliff it must refuse)."""

MAX_FOOT_SLOPE = float(np.tan(np.radians(60.0)))
"""Steepest ground (rise over run) allowed between two points under a planted foot: a 45 degree slope
is walked, a cliff edge under the toes (a near-vertical face) is not."""

STEP_FRACTIONS = np.array([0.75, 0.5, 0.25, 0.0, -0.25])
"""Shares of the step length tried, in order, after the full step was refused; when none fits, the foot
goes beside the other one."""


def within_reach(rise: Array, leg_length: Array) -> Array:
    """True ``(N,)`` where a foothold ``rise`` metres above (or below) the stance foot is allowed.

    Args:
        rise: ``(N,)`` foothold ground height minus stance foothold height, metres.
        leg_length: ``(N,)`` thigh + shin of the stepping leg, metres.
    """
    return np.abs(rise) <= MAX_RISE_SHARE * leg_length


def foot_slope(heel_x: Array, heel_z: Array, yaw: Array, heel_to_toe_ms: Array, ground: Ground) -> Array:
    """Steepest ground ``(N,)`` (|rise| / run) between 6 points from the heel to the toe of a flat foot.

    Args:
        heel_x, heel_z: ``(N,)`` walker-frame heel position, metres.
        yaw: ``(N,)`` foot yaw about +Y, radians.
        heel_to_toe_ms: ``(N, 3)`` toe point minus heel point in the rest foot, metres.
        ground: terrain heights at walker-frame ``(x, z)`` arrays ``(N, ...)``.
    """
    along = np.linspace(0.0, 1.0, 6)
    dx = heel_to_toe_ms[:, 0] * np.cos(yaw) + heel_to_toe_ms[:, 2] * np.sin(yaw)
    dz = -heel_to_toe_ms[:, 0] * np.sin(yaw) + heel_to_toe_ms[:, 2] * np.cos(yaw)
    heights = ground(heel_x[:, None] + dx[:, None] * along, heel_z[:, None] + dz[:, None] * along)
    run = np.maximum(np.hypot(dx, dz) * (along[1] - along[0]), 1e-6)
    return np.max(np.abs(np.diff(heights, axis=1)), axis=1) / run


def safe_foothold(nominal: Array, x: Array, y: Array, slope: Array, other_nominal: Array, other_x: Array,
                  other_y: Array, step: Array, leg_length: Array,
                  place: Placement) -> tuple[Array, Array, Array]:
    """The planned foothold, shortened where its ground is out of reach.

    Args:
        nominal: ``(N,)`` walker-frame x of the full step before edge shifts, metres.
        x, y: ``(N,)`` walker-frame x and ground height of the full step's foothold.
        slope: ``(N,)`` its :func:`foot_slope`.
        other_nominal, other_x, other_y: ``(N,)`` nominal x, x and ground height of the
            stance foot's foothold.
        step: ``(N,)`` step length, metres.
        leg_length: ``(N,)`` thigh + shin of the stepping leg.
        place: nominal x ``(N,)`` -> (foothold x, ground height, foot slope) ``(N,)`` each,
            the planner's own placement (edge shifts included).

    Returns:
        ``(nominal, x, y)`` ``(N,)`` each: unchanged where the full step is allowed,
        else those of the longest allowed shorter step (a quarter step back, or
        beside the other foot on its own ground, at worst).
    """
    bad = ~within_reach(y - other_y, leg_length) | (slope > MAX_FOOT_SLOPE)
    if not np.any(bad):
        return nominal, x, y
    nominal, x, y = nominal.copy(), x.copy(), y.copy()
    for fraction in STEP_FRACTIONS:
        trial_nominal = other_nominal + fraction * step
        trial_x, trial_y, trial_slope = place(trial_nominal)
        take = bad & within_reach(trial_y - other_y, leg_length) & (trial_slope <= MAX_FOOT_SLOPE)
        nominal[take], x[take], y[take] = trial_nominal[take], trial_x[take], trial_y[take]
        bad &= ~take
        if not np.any(bad):
            return nominal, x, y
    nominal[bad], x[bad], y[bad] = other_nominal[bad], other_x[bad], other_y[bad]
    return nominal, x, y
