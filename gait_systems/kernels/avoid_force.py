"""The avoidance's force (issue 18): Karamouzas, Skinner and Guy's time-to-collision law.

Pedestrians' interaction energy falls with the time to their next collision, ``E = k / t^2 exp(-t / t0)``
(Physical Review Letters 113, 2014); its force on a walker from the neighbours that would come closest
soonest at their present motions (:func:`urgent_into`), over the reaction time :data:`REACTION`, bends
its wished velocity into the one asked of the gait (:mod:`gait_systems.kernels.avoidance`). The law is
smooth in the positions and motions, so the asked heading does not flip between two choices (no
turning back and forth); a slight preference for stepping to the right (:data:`RIGHT_BIAS`) breaks
exact head-on symmetry the same way for everyone.

Positions are world ``(x, z)``; headings as :mod:`gait_systems.kernels.steering`'s (direction
``(cos h, -sin h)``, positive turns left, the walker's right is ``(sin h, cos h)``).
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import jit_inline

Array = np.ndarray

HORIZON = 4.0
"""Contacts foreseen later than this (s) are ignored (the law's force is negligible by then)."""

K, TAU0, POWER = 1.5, 3.0, 2.0
"""The law's strength (m^2/s^2), its anticipation time (s) and the power of ``t`` (Karamouzas et al.)."""

REACTION = 0.54
"""Reaction time (s) over which the force bends the wished velocity (the law's relaxation time)."""

MAX_FORCE = 10.0
"""Largest avoidance force (m/s^2) one walker feels."""

RADIUS_SHARE = 0.65
"""Hips closer than this share of a pair's clearance count as a collision (0.65 m for two adults)."""

PUSH = 4.0
"""Force (m/s^2 per metre of overlap) pushing apart two walkers already closer than that."""

RIGHT_BIAS = 0.15
"""Share of each neighbour's force turned toward the walker's right (right-hand traffic: a symmetric
meeting, head on or at right angles, resolves the same way for both)."""


@jit_inline
def motions(heading: Array, speed: Array) -> tuple[Array, Array]:
    """The walkers' present velocities ``(N,)`` x and z from their headings and speeds ``(N,)``."""
    now_x, now_z = np.empty(heading.size), np.empty(heading.size)
    for i in range(heading.size):
        now_x[i], now_z[i] = speed[i] * math.cos(heading[i]), -speed[i] * math.sin(heading[i])
    return now_x, now_z


@jit_inline
def force_into(i: int, idx: Array, pos: Array, now_x: Array, now_z: Array, heading: Array,
               clearance: Array, force: Array) -> None:
    """The avoidance force ``force`` ``(2,)`` on walker ``i`` from its neighbours ``idx[i]`` (m/s^2)."""
    fx, fz = 0.0, 0.0
    rx, rz = math.sin(heading[i]), math.cos(heading[i])  # the walker's right
    for m in range(idx.shape[1]):
        j = idx[i, m]
        if j < 0:
            break
        wx, wz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        vx, vz = now_x[i] - now_x[j], now_z[i] - now_z[j]
        radius = RADIUS_SHARE * 0.5 * (clearance[i] + clearance[j])
        dist = math.sqrt(wx * wx + wz * wz)
        if dist < radius:  # already too close: push apart, and foresee the rest of the overlap
            push = PUSH * (radius - dist) / max(dist, 1e-6)
            fx -= push * wx
            fz -= push * wz
            radius = radius - dist
        a = vx * vx + vz * vz
        b = wx * vx + wz * vz
        c = wx * wx + wz * wz - radius * radius
        disc = b * b - a * c
        if disc <= 0.0 or a < 1e-9:
            continue
        root = math.sqrt(disc)
        t = (b - root) / a
        if t <= 0.0 or t > HORIZON:
            continue
        scale = -K * math.exp(-t / TAU0) / (a * t ** POWER) * (POWER / t + 1.0 / TAU0)
        px, pz = scale * (vx - (b * vx - a * wx) / root), scale * (vz - (b * vz - a * wz) / root)
        side = RIGHT_BIAS * math.sqrt(px * px + pz * pz)  # the same way for everyone: no symmetric standoff
        fx += px + side * rx
        fz += pz + side * rz
    size = math.sqrt(fx * fx + fz * fz)
    if size > MAX_FORCE:
        fx, fz = fx * MAX_FORCE / size, fz * MAX_FORCE / size
    force[0], force[1] = fx, fz


@jit_inline
def urgent_into(i: int, pool: Array, pos: Array, now_x: Array, now_z: Array, clearance: Array,
                score: Array, idx: Array, by_time: bool) -> None:
    """Row ``i`` of ``idx`` ``(N, K)``: the ``K`` neighbours of ``pool[i]`` (nearest first, -1 padded)
    whose hips would come nearest, soonest, at the present motions (gap at the closest approach within
    :data:`HORIZON`, over the pair's clearance, plus the time to it over the horizon), most urgent first;
    not ``by_time``: the ``K`` nearest now, nearest first (``score``: scratch of ``K``)."""
    k = idx.shape[1]
    found = 0
    for m in range(pool.shape[1]):
        j = pool[i, m]
        if j < 0:
            break
        px, pz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        if not by_time:
            found = keep_least(i, found, px * px + pz * pz, j, score, idx)
            continue
        wx, wz = now_x[i] - now_x[j], now_z[i] - now_z[j]
        a = wx * wx + wz * wz
        t = min(max((wx * px + wz * pz) / a, 0.0), HORIZON) if a > 1e-12 else 0.0
        gx, gz = px - wx * t, pz - wz * t  # (sqrt, not hypot: this loop is half the kernel's time)
        u = math.sqrt(gx * gx + gz * gz) / (0.5 * (clearance[i] + clearance[j])) + t / HORIZON
        found = keep_least(i, found, u, j, score, idx)
    for m in range(found, k):
        idx[i, m] = -1


@jit_inline
def keep_least(i: int, found: int, key: float, j: int, keys: Array, idx: Array) -> int:
    """Neighbour ``j`` of score ``key`` into row ``i`` of ``idx`` ``(N, K)``, whose first ``found`` entries
    hold the least scores so far (``keys`` ``(K,)``), least first, where it is among the ``K`` least;
    returns how many entries hold neighbours now."""
    k = idx.shape[1]
    if found == k and key >= keys[k - 1]:
        return found
    slot = found if found < k else k - 1
    while slot > 0 and keys[slot - 1] > key:
        keys[slot], idx[i, slot] = keys[slot - 1], idx[i, slot - 1]
        slot -= 1
    keys[slot], idx[i, slot] = key, j
    return found + 1 if found < k else k
