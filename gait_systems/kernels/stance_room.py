"""Room between a new foothold and the stance foot (issue 23 item 2: the feet never pass within 5 cm).

A step is planned beside the stance foot by the parameters' width across the walker frame. Where the frame
has turned since the stance foot landed (a walker turning toward a new facing, up to 25 degrees a landing,
while it walks or stops), the two feet point different ways and the new foot's tip or heel can come
within a centimetre of the stance foot: the swing then lifts off and lands on it
(``python -m benchmarks.random_intents``: 606 walker-frames of 35,980 with a swing within 5 cm). The new
foothold of a body turned since the stance foot landed is moved out to its own side, by the least of
:data:`ROOM_SHIFTS`, until the centre lines (heel
to toe tip) of the two feet keep :data:`STANCE_ROOM` (at most :data:`WIDTH_SHARE` of the walk's width:
a narrow walk chosen in the parameters stays narrow).
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray

STANCE_ROOM = 0.06
"""Least distance (m) between the centre lines of a new foothold's foot and the stance foot: the issue's
5 cm and a centimetre for the swing's path off its planned line."""

WIDTH_SHARE = 0.8
"""Largest share of the step's width the room asks: walking straight ahead the feet's centre lines keep
about the width (toes out), so a walk's footholds never move; a walk with 5 cm between its heels' lines
keeps 4 cm."""

ROOM_SHIFTS = np.array([0.0, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.10])
"""Shifts (m) of the new foothold out to its own side tried, the least that keeps the room taken (the
last where none does)."""

TURNED_LEAST = np.radians(3.0)
"""Least turn (rad) of the body between the stance foot's landing and the new foothold for which the room
is kept (:func:`turned_since`): steps planned in a frame that has not turned keep the parameters' width
(a slant up the stairs, its footholds shifted along the treads, turned a joint 10.2 degrees a frame where
the room moved them too)."""

ALONG_LEAST = 0.5
"""Least cosine between the travel and the facing for which the room is kept by moving the foothold
across the travel (the planner's z): stepping more sideways than that, across the travel is along the
feet, and the side step's width keeps the feet apart (:func:`gait_systems.kernels.travel.side_step_width`)."""

SAMPLES = np.linspace(0.0, 1.0, 9)
"""Shares along each centre line of the points whose distance to the other line is measured (here and by
:func:`gait_systems.metrics.swing_foot_gap`)."""


def foot_length(heel_off: Array, toe_off: Array, toe_len: Array) -> Array:
    """Heel to toe tip ``(N,)`` (m, on the ground plane) of feet whose heel and toe points lie at
    ``heel_off``, ``toe_off`` ``(N, 3)`` from the ankle and whose toes are ``toe_len`` ``(N,)`` long."""
    run = toe_off - heel_off
    return np.hypot(run[:, 0], run[:, 2]) + toe_len


def _to_segment(p: Array, a: Array, b: Array) -> Array:
    """Distances ``(...)`` from points ``p`` to segments ``a`` -> ``b`` (``(..., D)`` each)."""
    d = b - a
    along = np.clip(np.sum((p - a) * d, axis=-1) / np.maximum(np.sum(d * d, axis=-1), 1e-12), 0.0, 1.0)
    return np.linalg.norm(a + along[..., None] * d - p, axis=-1)


def centre_line_gap(heel_a: Array, tip_a: Array, heel_b: Array, tip_b: Array) -> Array:
    """Least distance ``(...)`` between two feet's centre lines, heels to toe tips ``(..., D)`` each: that
    of :data:`SAMPLES` points along each line to the other (crossing lines too)."""
    gap = np.full(np.broadcast_shapes(heel_a.shape, heel_b.shape)[:-1], np.inf)
    for f in SAMPLES:
        gap = np.minimum(gap, _to_segment(heel_a + f * (tip_a - heel_a), heel_b, tip_b))
        gap = np.minimum(gap, _to_segment(heel_b + f * (tip_b - heel_b), heel_a, tip_a))
    return gap


def feet_gap(heel_a: Array, yaw_a: Array, len_a: Array, heel_b: Array, yaw_b: Array, len_b: Array) -> Array:
    """Least distance ``(N,)`` (m) between two feet's centre lines on the ground plane
    (:func:`centre_line_gap`): heels ``(N, 2)`` (x, z), yaws ``(N,)`` (rad, x toward -z as the walker
    frame turns) and heel-to-tip lengths ``(N,)``."""
    tip_a = heel_a + len_a[:, None] * np.stack([np.cos(yaw_a), -np.sin(yaw_a)], 1)
    tip_b = heel_b + len_b[:, None] * np.stack([np.cos(yaw_b), -np.sin(yaw_b)], 1)
    return centre_line_gap(heel_a, tip_a, heel_b, tip_b)


def turned_since(yaw: Array, stance_yaw: Array, side: Array, fpa: Array, turned: Array,
                 stance_turned: Array) -> Array:
    """Whether ``(N,)`` the body has turned by :data:`TURNED_LEAST` or more between the stance foot and the
    new foothold: their yaws ``(N,)`` (rad) less each foot's toeing out by ``fpa`` ``(N,)`` (the new foot on
    side ``side``, -1 left, the stance foot on the other) and less pi for feet turned round
    (``turned``, ``stance_turned`` ``(N,)``: :mod:`gait_systems.kernels.foot_turn`)."""
    body = yaw + side * fpa - np.pi * turned
    stance_body = stance_yaw - side * fpa - np.pi * stance_turned
    return np.abs(np.angle(np.exp(1j * (body - stance_body)))) >= TURNED_LEAST


def room_from_stance(new_x: Array, new_z: Array, yaw: Array, length: Array, stance_heel: Array,
                     stance_yaw: Array, stance_length: Array, side: Array, along: Array,
                     width: Array, turned: Array) -> Array:
    """The new foothold's z ``(N,)`` (the planner's frame) moved out to its side ``side`` (``(N,)``, -1
    left, +1 right) until its foot keeps :data:`STANCE_ROOM` (or :data:`WIDTH_SHARE` of ``width``) from
    the stance foot.

    Args:
        new_x, new_z: ``(N,)`` the new heel's place; yaw, length: ``(N,)`` its foot's yaw and heel to toe
            tip.
        stance_heel: ``(N, 3)`` the stance foot's heel; stance_yaw, stance_length: ``(N,)``.
        along: ``(N,)`` cosine of the facing in the frame (1 walking ahead): below :data:`ALONG_LEAST`
            the foothold stays.
        width: ``(N,)`` the step's width (m).
        turned: ``(N,)`` whether the body turned since the stance foot landed (:func:`turned_since`):
            where not, the foothold stays.
    """
    want = np.minimum(STANCE_ROOM, WIDTH_SHARE * width)
    z = new_z[:, None] + side[:, None] * ROOM_SHIFTS
    n, k = z.shape
    gap = feet_gap(np.stack([np.repeat(new_x, k), z.ravel()], 1), np.repeat(yaw, k), np.repeat(length, k),
                   np.repeat(stance_heel[:, ::2], k, 0), np.repeat(stance_yaw, k),
                   np.repeat(stance_length, k)).reshape(n, k)
    ok = gap >= want[:, None]
    pick = np.where(ok.any(axis=1), ok.argmax(axis=1), k - 1)
    return np.where((np.abs(along) >= ALONG_LEAST) & turned, z[np.arange(n), pick], new_z)
