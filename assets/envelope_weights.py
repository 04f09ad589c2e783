"""Skin weights by the envelope method (GAIT_SPEC §2, source 2.2.3).

Each bone has an envelope: a tapered capsule around a segment (the bone's
*inner* region, where it moves the skin fully; a flat bone such as a foot
widens the segment into a ribbon) and a fall-off band around that (the
*outer* region, where its influence fades smoothly to zero at the edge).
The band is ``blend`` times the capsule's
radius at the nearest point of the segment, so a thin part of a bone (a knee)
blends over a short distance and a thick part (a thigh top) over a long one.
A vertex gets from every bone it may use the influence
``S(max(d, 0) / (blend * R))``, ``d`` being its distance outside the bone's
inner capsule (radius ``R`` there) and ``S`` the C2 "smootherstep" fall-off
from 1 to 0.
The 4 largest influences are kept and renormalised to sum to 1. Only bones
listed for the vertex's body part count (its own bones and their neighbours
in the joint tree), so no far joint ever pulls a vertex.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

Array = np.ndarray

MAX_INFLUENCES = 4
"""Influences per vertex (one ``vec4`` of weights in the vertex shader)."""


@dataclass(frozen=True)
class Envelope:
    """The region of influence of one bone.

    Attributes:
        head: ``(3,)`` start of the bone's segment, model space, metres.
        tail: ``(3,)`` end of the segment, metres.
        head_radius: inner capsule radius at ``head``, metres.
        tail_radius: inner capsule radius at ``tail``, metres.
        blend: width of the outer band as a multiple of the local inner radius (> 0).
        width_axis: ``(3,)`` unit vector across a flat bone (a foot), or None.
        half_width: for a flat bone, the segment is widened into a ribbon
            reaching this far (metres) both ways along ``width_axis``, so one
            thin capsule radius can cover a wide, flat body part.
    """

    head: Array
    tail: Array
    head_radius: float
    tail_radius: float
    blend: float
    width_axis: Array | None = None
    half_width: float = 0.0


def envelope_distance(points: Array, env: Envelope) -> tuple[Array, Array]:
    """Distance ``(N,)`` of ``(N, 3)`` points outside the inner capsule (<= 0 inside), and its
    radius ``(N,)`` at the segment point nearest to each."""
    axis = env.tail - env.head
    length2 = float(axis @ axis)
    t = np.clip((points - env.head) @ axis / max(length2, 1e-18), 0.0, 1.0)
    offset = points - (env.head + t[:, None] * axis)
    if env.width_axis is not None:
        across = offset @ env.width_axis
        excess = across - np.clip(across, -env.half_width, env.half_width)
        offset = offset - excess[:, None] * env.width_axis
    radius = env.head_radius + t * (env.tail_radius - env.head_radius)
    return np.linalg.norm(offset, axis=1) - radius, radius


def smootherstep_falloff(x: Array) -> Array:
    """1 at ``x <= 0`` falling to 0 at ``x >= 1`` with zero first and second derivatives at both ends."""
    x = np.clip(x, 0.0, 1.0)
    return 1.0 - x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def envelope_weights(
    points: Array,
    envelopes: Sequence[Envelope],
    allowed: Array,
) -> tuple[Array, Array]:
    """Joint indices and weights of ``(N, 3)`` vertices from bone envelopes.

    Args:
        points: ``(N, 3)`` bind-pose vertex positions, model space, metres.
        envelopes: one envelope per joint ``(J,)``; joint index = list index.
        allowed: ``(N, J)`` bool, which joints may weight each vertex; every
            row needs at least one True.

    Returns:
        ``joints`` ``(N, 4)`` uint16 and ``weights`` ``(N, 4)`` float32, sorted
        by decreasing weight, each row summing to 1 (unused slots have weight 0
        and repeat the strongest joint). A vertex outside every allowed
        envelope goes fully to the allowed joint whose inner capsule is nearest.

    Raises:
        ValueError: a vertex with no allowed joint, or shapes that disagree.
    """
    points = np.asarray(points, dtype=float)
    allowed = np.asarray(allowed, dtype=bool)
    if allowed.shape != (points.shape[0], len(envelopes)):
        raise ValueError(f"envelope_weights: allowed must be ({points.shape[0]}, {len(envelopes)}), "
                         f"got {allowed.shape}")
    if not allowed.any(axis=1).all():
        raise ValueError(f"envelope_weights: vertices {np.nonzero(~allowed.any(axis=1))[0][:5]} "
                         "may use no joint")
    dist, radius = (np.stack(a, axis=1) for a in zip(*(envelope_distance(points, e) for e in envelopes),
                                                      strict=True))
    blend = np.array([env.blend for env in envelopes])
    raw = np.where(allowed, smootherstep_falloff(dist / (blend * radius)), 0.0)
    nearest = np.argmin(np.where(allowed, dist, np.inf), axis=1)
    empty = raw.sum(axis=1) <= 0.0
    raw[empty, nearest[empty]] = 1.0
    # Stable sort on (-weight, joint index): equal weights keep joint order, so output is deterministic.
    order = np.argsort(-raw, axis=1, kind="stable")[:, :MAX_INFLUENCES]
    kept = np.take_along_axis(raw, order, axis=1)
    kept /= kept.sum(axis=1, keepdims=True)
    joints = np.where(kept > 0.0, order, order[:, :1])
    return joints.astype(np.uint16), kept.astype(np.float32)
