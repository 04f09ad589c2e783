"""The steered walkers' wishes as per-row arrays (issue 18): the values
:mod:`gait_systems.steering_wishes` reads from the :class:`WalkIntent` / :class:`PathFollower`
components, laid into the pool's rows in one compiled pass (the numpy it replaces was about 25
operations a frame over the crowd).
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import as_rows, jit

Array = np.ndarray

FINAL_ARRIVE = 0.05
"""Arrive radius (m) at the last waypoint of an open path (where the walker stops)."""

INTENT_FIELDS = 8
"""Values per intent: heading, speed (NaN: the walker's own), arrive radius, target x, z (NaN: none),
facing, look-at x, z (NaN: none)."""

PATH_FIELDS = 8
"""Values per path: goal x, z (its present waypoint), arrive radius, speed (NaN: own), 1 on the last
waypoint of an open path, facing, look-at x, z (NaN: none)."""


def wish_rows(heading: Array, own: Array, intent_rows: Array, intents: Array, path_rows: Array, paths: Array,
              path_heading: Array) -> tuple[Array, ...]:
    """Per-walker wishes ``(steered, wish heading, wish speed, target (N, 2), has target, arrive radius,
    faces (N, 3), by intent)`` of the ``N`` live rows, and whether any walker faces a point.

    Walkers with neither component walk their frame's ``heading`` at their parameters' speed ``own``
    (``(N,)`` each), unsteered. The rows ``intent_rows`` ``(I,)`` walk their intents' values
    ``intents`` ``(I, INTENT_FIELDS)``; the rows ``path_rows`` ``(P,)`` their paths' ``paths``
    ``(P, PATH_FIELDS)`` toward the waypoint at the heading ``path_heading`` ``(P,)``, a PathFollower
    taking precedence over a WalkIntent. ``faces``: the facing and the look-at point (NaN: none)."""
    n = heading.shape[0]
    steered, has_target, by_intent = np.empty(n, np.bool_), np.empty(n, np.bool_), np.empty(n, np.bool_)
    wish_h, wish_v, radius = np.empty(n), np.empty(n), np.empty(n)
    target, faces = np.empty((n, 2)), np.empty((n, 3))
    looks = _wish_rows(as_rows(heading), as_rows(own), np.ascontiguousarray(intent_rows, dtype=np.int64),
                       as_rows(intents), np.ascontiguousarray(path_rows, dtype=np.int64), as_rows(paths),
                       as_rows(path_heading), steered, wish_h, wish_v, target, has_target, radius, faces,
                       by_intent)
    return steered, wish_h, wish_v, target, has_target, radius, faces, by_intent, looks


@jit
def _wish_rows(heading: Array, own: Array, intent_rows: Array, intents: Array, path_rows: Array, paths: Array,
               path_heading: Array, steered: Array, wish_h: Array, wish_v: Array, target: Array,
               has_target: Array, radius: Array, faces: Array, by_intent: Array) -> bool:
    for r in range(heading.size):
        steered[r], has_target[r], by_intent[r] = False, False, False
        wish_h[r], wish_v[r], radius[r] = heading[r], own[r], 0.0
        target[r, 0], target[r, 1] = 0.0, 0.0
        faces[r, 0], faces[r, 1], faces[r, 2] = math.nan, math.nan, math.nan
    for m in range(intent_rows.size):
        r = intent_rows[m]
        steered[r], by_intent[r] = True, True
        wish_h[r], radius[r] = intents[m, 0], intents[m, 2]
        wish_v[r] = own[r] if math.isnan(intents[m, 1]) else intents[m, 1]
        if not math.isnan(intents[m, 3]):
            has_target[r], target[r, 0], target[r, 1] = True, intents[m, 3], intents[m, 4]
        faces[r, 0], faces[r, 1], faces[r, 2] = intents[m, 5], intents[m, 6], intents[m, 7]
    for m in range(path_rows.size):
        r = path_rows[m]
        steered[r], by_intent[r], has_target[r] = True, False, paths[m, 4] > 0.5
        target[r, 0], target[r, 1], radius[r] = paths[m, 0], paths[m, 1], FINAL_ARRIVE
        wish_v[r] = own[r] if math.isnan(paths[m, 3]) else paths[m, 3]
        wish_h[r] = path_heading[m]
        faces[r, 0], faces[r, 1], faces[r, 2] = paths[m, 5], paths[m, 6], paths[m, 7]
    looks = False
    for r in range(heading.size):
        looks = looks or not math.isnan(faces[r, 1])
    return looks
