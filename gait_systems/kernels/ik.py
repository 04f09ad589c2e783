"""Analytic two-bone IK (GAIT_SPEC §9) for legs and arms, batched.

The knee (elbow) lies in the plane through the root->target axis and the
reference ("pole") vector ``k``, on ``k``'s side: the thigh makes the smallest
possible angle with ``k``, which is the swivel the source's closed form
(eq. 6.3-6.5) picks. The joint always bends toward ``k`` (never backwards),
targets beyond reach give a straight limb pointing at the target, targets at
the root or along ``k`` fall back to a fixed perpendicular, and nothing
returns NaN.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import jit
from gait_systems.kernels.frames import cross, unit

Array = np.ndarray

_EPS = 1e-9


def solve_two_bone_ik(root: Array, target: Array, upper_len: Array, lower_len: Array,
                      pole: Array) -> tuple[Array, Array, Array]:
    """Middle-joint and end positions reaching for ``target``.

    Args:
        root: ``(..., 3)`` hip (shoulder) positions, any one space.
        target: ``(..., 3)`` wanted ankle (wrist) positions, same space.
        upper_len: ``(...)`` thigh (upper-arm) lengths, metres, > 0.
        lower_len: ``(...)`` shin (forearm) lengths, metres, > 0.
        pole: ``(..., 3)`` reference vectors; the middle joint bends toward them.

    Returns:
        ``(middle, end, hinge)``: knee positions ``(..., 3)``, reached ankle
        positions ``(..., 3)`` (the target when reachable, else the nearest
        point the limb reaches along root->target), and unit hinge axes
        ``(..., 3)`` = ``unit(pole_perp x axis)``, about which flexion is a
        positive rotation of the lower bone relative to the upper.
    """
    root = np.asarray(root, dtype=float)
    target = np.asarray(target, dtype=float)
    l1 = np.asarray(upper_len, dtype=float)
    l2 = np.asarray(lower_len, dtype=float)
    to_target = target - root
    dist = np.sqrt(np.add.reduce(to_target * to_target, axis=-1))
    pole = np.asarray(pole, dtype=float)
    axis = to_target / np.maximum(dist, _EPS)[..., None]
    at_root = ~(dist > _EPS)  # NaN too
    if np.any(at_root):
        axis[at_root] = (0.0, -1.0, 0.0)
    # Bend direction: the pole's part perpendicular to the axis (fallback: any perpendicular).
    perp = pole - np.add.reduce(pole * axis, axis=-1, keepdims=True) * axis
    perp_len = np.sqrt(np.add.reduce(perp * perp, axis=-1, keepdims=True))
    bend = perp / np.maximum(perp_len, _EPS)
    along = ~(perp_len[..., 0] > 1e-6)
    if np.any(along):
        a = axis[along]
        helper = np.where(np.abs(a[..., 1:2]) < 0.9, [0.0, 1.0, 0.0], [1.0, 0.0, 0.0])
        bend[along] = unit(cross(a, cross(helper, a)))
    reach_max = l1 + l2
    reach_min = np.abs(l1 - l2) + 1e-6
    d = np.clip(dist, reach_min, reach_max)
    cos_a = np.clip((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0)
    sin_a = np.sqrt(1.0 - cos_a * cos_a)
    middle = root + l1[..., None] * (cos_a[..., None] * axis + sin_a[..., None] * bend)
    end = root + d[..., None] * axis
    hinge = unit(cross(bend, axis))
    return middle, end, hinge


def chain_angles(root: Array, middle: Array, end: Array) -> Array:
    """Interior flexion at the middle joint, radians ``(...)`` (0 = straight)."""
    u = unit(middle - root)
    v = unit(end - middle)
    return np.arccos(np.clip(np.sum(u * v, axis=-1), -1.0, 1.0))


def drop_into_reach(root: Array, target: Array, reach: Array, softness: float) -> Array:
    """How far ``(...)`` to lower each root so it comes within ``reach`` of its target, eased in
    smoothly over ``softness`` metres (a soft maximum of 0 and the excess height: continuous, with a
    continuous rate, and practically 0 a few ``softness`` inside the reach). A target farther than
    ``reach`` horizontally asks for nothing: lowering cannot help there.

    Args:
        root: ``(..., 3)`` hip positions; target: ``(..., 3)`` ankle targets (Y up).
        reach: ``(...)`` the longest root-target distance wanted, metres.
        softness: metres over which the drop eases in, > 0.
    """
    d = root - target
    horiz2 = d[..., 0] ** 2 + d[..., 2] ** 2
    highest = np.sqrt(np.maximum(reach**2 - horiz2, 0.0))
    excess = np.where(horiz2 < reach**2, d[..., 1] - highest, -np.inf)
    return softness * np.logaddexp(0.0, excess / softness)


@jit
def two_bone_into(root: Array, target: Array, l1: float, l2: float, pole: Array, middle: Array,
                  end: Array) -> None:
    """:func:`solve_two_bone_ik` of one limb (``(3,)`` vectors) into ``middle`` and ``end``, for the
    compiled kernels: the same operations in the same order, so the same results."""
    t0, t1, t2 = target[0] - root[0], target[1] - root[1], target[2] - root[2]
    dist = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
    if dist > _EPS:
        a0, a1, a2 = t0 / dist, t1 / dist, t2 / dist
    else:  # at the root (or NaN)
        a0, a1, a2 = 0.0, -1.0, 0.0
    dot = pole[0] * a0 + pole[1] * a1 + pole[2] * a2
    p0, p1, p2 = pole[0] - dot * a0, pole[1] - dot * a1, pole[2] - dot * a2
    perp_len = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    if perp_len > 1e-6:
        b0, b1, b2 = p0 / perp_len, p1 / perp_len, p2 / perp_len
    else:  # pole along the axis: a fixed perpendicular, a x (helper x a)
        h0, h1, h2 = (0.0, 1.0, 0.0) if abs(a1) < 0.9 else (1.0, 0.0, 0.0)
        c0, c1, c2 = h1 * a2 - h2 * a1, h2 * a0 - h0 * a2, h0 * a1 - h1 * a0
        b0, b1, b2 = a1 * c2 - a2 * c1, a2 * c0 - a0 * c2, a0 * c1 - a1 * c0
        n = max(math.sqrt(b0 * b0 + b1 * b1 + b2 * b2), 1e-12)
        b0, b1, b2 = b0 / n, b1 / n, b2 / n
    d = min(max(dist, abs(l1 - l2) + 1e-6), l1 + l2)
    cos_a = min(max((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0), 1.0)
    sin_a = math.sqrt(1.0 - cos_a * cos_a)
    middle[0] = root[0] + l1 * (cos_a * a0 + sin_a * b0)
    middle[1] = root[1] + l1 * (cos_a * a1 + sin_a * b1)
    middle[2] = root[2] + l1 * (cos_a * a2 + sin_a * b2)
    end[0], end[1], end[2] = root[0] + d * a0, root[1] + d * a1, root[2] + d * a2
