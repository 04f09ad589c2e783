"""Pelvis trajectory (GAIT_SPEC §10): keyed translation and cycle rotation curves, batched.

**Keys.** Key ``k`` sits at cycle time ``KEY_START + 0.25 k``: even keys lie
early in a double support (vertical minimum, forward position chosen by the
search), odd keys mid-stance (vertical maximum above the stance foot, lateral
extreme toward it, forward position a parameter ahead of the stance heel).
Each walker keeps them in a ring ``(8, 3)`` (x forward, y height, z lateral,
walker frame) indexed by ``k mod 8``. Between keys: forward progression by
the split curve (fastest in double support, slowest at mid-stance), height
by an ease between the extremes, lateral by an ease between the mid-stance
keys (one lateral period per stride).

**Rotations** (rotation, list, tilt) and the arm swings are periodic curves
over the cycle whose amplitudes come from the parameters; a parameter change
is blended in from the next segment on (spec §6) and the changed curve
replaces the old one when its cycle wraps.
"""

from __future__ import annotations

import numpy as np

from engine.maths.bezier import apply_change_from_next_segment, find_segment
from gait_systems.kernels import curves

Array = np.ndarray

KEY_START = 0.015
"""Cycle time of key 0: the vertical minimum early in double support (spec: minimum in double
support). Earlier than its middle (0.05) so the pelvis has nearly stopped falling when the heel
strikes and is rising through loading response: the landing knee flexes less (25 deg, was 39)."""

KEY_SPACING = 0.25
"""Cycle time between keys."""

RING = 8

PROGRESSION = curves.pelvis_progression_y()
"""Forward progression y values, double support -> mid-stance and mid-stance -> double support."""


def key_number(tau: Array) -> Array:
    """Number ``k`` of the last key at or before cycle time ``tau`` (int array)."""
    return np.floor((np.asarray(tau) - KEY_START) / KEY_SPACING).astype(np.int64)


def key_time(k: Array) -> Array:
    """Cycle time of key ``k``."""
    return KEY_START + KEY_SPACING * np.asarray(k, dtype=float)


def _gather(keys: Array, k: Array) -> Array:
    """Rows ``keys[..., k mod 8, :]`` for ``keys`` ``(..., 8, 3)`` and ``k`` broadcasting to ``(...)``."""
    idx = np.mod(k, RING)
    if keys.ndim == 3 and idx.shape == keys.shape[:1]:  # one time per walker: plain indexing
        return keys[np.arange(keys.shape[0]), idx]
    # Fancy indexing on the unbroadcast ring: several times faster than take_along_axis on it broadcast.
    axes = curves.batch_index(keys.shape[:-2], idx.ndim)
    return keys[(*axes, idx)]


def pelvis_position(tau: Array, keys: Array) -> Array:
    """Pelvis (hips joint) position ``(..., 3)`` in the walker frame at cycle time ``tau``.

    Args:
        tau: ``(...)`` cycle times.
        keys: ``(..., 8, 3)`` key rings (broadcast against ``tau``).
    """
    tau = np.asarray(tau, dtype=float)
    k = key_number(tau)
    u = (tau - key_time(k)) / KEY_SPACING
    a, b = _gather(keys, k), _gather(keys, k + 1)
    from_ds = np.mod(k, 2) == 0
    ds_to_ms, ms_to_ds = PROGRESSION
    fwd = curves.uniform_segment_y(np.where(from_ds[..., None], ds_to_ms, ms_to_ds), u)
    x = a[..., 0] + (b[..., 0] - a[..., 0]) * fwd
    y = a[..., 1] + (b[..., 1] - a[..., 1]) * curves.uniform_segment_y(curves.EASE_Y, u)
    k_ms = np.where(from_ds, k - 1, k)
    ms_a, ms_b = _gather(keys, k_ms), _gather(keys, k_ms + 2)
    u_lat = (tau - key_time(k_ms)) / (2 * KEY_SPACING)
    z = ms_a[..., 2] + (ms_b[..., 2] - ms_a[..., 2]) * curves.uniform_segment_y(curves.EASE_Y, u_lat)
    return np.stack([x, y, z], axis=-1)


def build_periodic_curves(rotation: Array, pelvic_list: Array, tilt: Array, shoulder: Array,
                          elbow: Array) -> Array:
    """The seven cycle curves ``(W, 7, 13, 2)`` from amplitudes (radians, ``(W,)`` each).

    Order as :data:`gait_systems.pool.PERIODIC_CURVES`: pelvic rotation, list,
    tilt, left/right shoulder swing (peak-to-peak ``shoulder``, 30 % more
    backward than forward), left/right elbow flexion swing (added to the
    hanging flexion). Arm curves start at mid double support, when the arms
    are widest apart; the left arm is back while the left leg leads.
    """
    shoulder_curve = curves.periodic_cosine(0.5 * shoulder, -0.15 * shoulder)
    elbow_curve = curves.periodic_cosine(0.5 * elbow, 0.5 * elbow)
    return np.stack([
        curves.pelvic_rotation_curve(rotation), curves.pelvic_list_curve(pelvic_list),
        curves.pelvic_tilt_curve(tilt), shoulder_curve, shoulder_curve, elbow_curve, elbow_curve,
    ], axis=1)


def periodic_x(tau: Array, offsets: Array) -> Array:
    """Curve abscissae ``(W, C)`` of the periodic curves at cycle times ``tau`` ``(W,)``."""
    return np.mod(tau[:, None] - offsets, 1.0)


def advance_periodic_curves(current: Array, target: Array, x_old: Array, x_new: Array) -> None:
    """Start a new cycle of every curve that wrapped (in place on ``current`` ``(W, C, 13, 2)``).

    The new cycle is the target curve, except that its first point and handle
    continue the cycle just finished (spec §6 across the wrap: the segment
    after the last one is the next cycle's first); from the next wrap on the
    curve is the target's own, whose ends meet.
    """
    wrapped = x_new < x_old
    if not np.any(wrapped):
        return
    old = current[wrapped]
    new = target[wrapped].copy()
    new[..., 0, 1] = old[..., -1, 1]
    new[..., 1, 1] = old[..., -1, 1] + (old[..., -1, 1] - old[..., -2, 1])
    current[wrapped] = new


def blend_parameter_change(current: Array, changed: Array, x_now: Array) -> Array:
    """Curves after a parameter change with no jump (spec §6): ``(..., 13, 2)``.

    The segment in progress at ``x_now`` and the next segment's first two
    control points stay; the rest comes from ``changed``.
    """
    return apply_change_from_next_segment(current, changed, find_segment(current, x_now))


def evaluate_periodic(current: Array, x: Array) -> Array:
    """Values ``(W, C)`` of the periodic curves ``(W, C, 13, 2)`` at ``x`` ``(W, C)``."""
    return curves.thirds_y_at_x(current, x)
