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

from engine.maths.compiled import broadcast_rows, clip_value, jit, jit_inline
from gait_systems.kernels.frames import unit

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
    shape, (root, target, l1, l2, pole) = broadcast_rows(
        [(root, 1), (target, 1), (upper_len, 0), (lower_len, 0), (pole, 1)])
    middle, end, hinge = (np.empty((l1.size, 3)) for _ in range(3))
    _two_bone_rows(root, target, l1, l2, pole, middle, end, hinge)
    return middle.reshape(*shape, 3), end.reshape(*shape, 3), hinge.reshape(*shape, 3)


@jit_inline
def _unit_into(x: float, y: float, z: float, out: Array) -> None:
    """:func:`gait_systems.kernels.frames.unit` of one vector into ``out`` ``(3,)``."""
    n = max(math.sqrt(x * x + y * y + z * z), 1e-12)
    out[0], out[1], out[2] = x / n, y / n, z / n


@jit_inline
def perpendicular_into(axis: Array, out: Array) -> None:
    """A unit vector perpendicular to unit ``axis`` ``(3,)`` into ``out``: ``unit(axis x (helper x axis))``
    with helper +Y (+X where the axis is near vertical), the bend of a pole along the axis."""
    hx, hy, hz = (0.0, 1.0, 0.0) if abs(axis[1]) < 0.9 else (1.0, 0.0, 0.0)
    cx, cy, cz = hy * axis[2] - hz * axis[1], hz * axis[0] - hx * axis[2], hx * axis[1] - hy * axis[0]
    _unit_into(axis[1] * cz - axis[2] * cy, axis[2] * cx - axis[0] * cz, axis[0] * cy - axis[1] * cx, out)


@jit
def _two_bone_rows(root: Array, target: Array, l1: Array, l2: Array, pole: Array, middle: Array, end: Array,
                   hinge: Array) -> None:
    for k in range(l1.size):
        two_bone_into(root[k], target[k], l1[k], l2[k], pole[k], middle[k], end[k], hinge[k])


@jit_inline
def two_bone_into(root: Array, target: Array, a: float, b: float, p: Array, middle: Array, end: Array,
                  hinge: Array) -> None:
    """:func:`solve_two_bone_ik` of one limb (``(3,)`` vectors, bone lengths ``a``, ``b``, pole ``p``)
    into ``middle``, ``end`` and ``hinge``: the per-limb maths the compiled kernels share."""
    tx, ty, tz = target[0] - root[0], target[1] - root[1], target[2] - root[2]
    dist = math.sqrt(tx * tx + ty * ty + tz * tz)
    if dist > _EPS:
        ax, ay, az = tx / dist, ty / dist, tz / dist
    else:  # at the root (or NaN)
        ax, ay, az = 0.0, -1.0, 0.0
    # Bend direction: the pole's part perpendicular to the axis (fallback: any perpendicular).
    dot = p[0] * ax + p[1] * ay + p[2] * az
    px, py, pz = p[0] - dot * ax, p[1] - dot * ay, p[2] - dot * az
    perp_len = math.sqrt(px * px + py * py + pz * pz)
    if perp_len > 1e-6:
        bx, by, bz = px / perp_len, py / perp_len, pz / perp_len
    else:
        bend = np.empty(3)
        perpendicular_into(np.array([ax, ay, az]), bend)
        bx, by, bz = bend[0], bend[1], bend[2]
    d = clip_value(dist, abs(a - b) + 1e-6, a + b)
    cos_a = clip_value((a * a + d * d - b * b) / (2.0 * a * d), -1.0, 1.0)
    sin_a = math.sqrt(1.0 - cos_a * cos_a)
    middle[0] = root[0] + a * (cos_a * ax + sin_a * bx)
    middle[1] = root[1] + a * (cos_a * ay + sin_a * by)
    middle[2] = root[2] + a * (cos_a * az + sin_a * bz)
    end[0], end[1], end[2] = root[0] + d * ax, root[1] + d * ay, root[2] + d * az
    _unit_into(by * az - bz * ay, bz * ax - bx * az, bx * ay - by * ax, hinge)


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
