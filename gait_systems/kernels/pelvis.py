"""Pelvis trajectory (GAIT_SPEC §10): keyed translation and cycle rotation curves, batched.

**Keys.** Key ``k`` sits at cycle time ``key_times[0] + k key_spacing`` of the
row's gait table (:data:`gait_systems.kernels.gaits.TABLES`; the walk's: ``0.25 k``):
in the walk even keys lie early in a double support (vertical minimum, forward
position chosen by the search), odd keys mid-stance (vertical maximum above the stance foot, lateral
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

import math

import numpy as np
from numba import prange

from engine.maths.bezier import apply_change_from_next_segment, find_segment
from engine.maths.compiled import as_rows, block_span, clip_value, jit, jit_inline, jit_threaded, row_blocks
from gait_systems.kernels import curves
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.gaits import TABLES, WALK_GAIT

Array = np.ndarray

RING = 8
"""Pelvis keys kept per walker: a ring buffer indexed by key number mod ``RING`` (the pool's ``keys``)."""



def key_number(tau: Array, gait: Array | None = None) -> Array:
    """Number ``k`` of the last key at or before cycle time ``tau`` (int array) in each row's ``gait``
    (``(...)`` like ``tau``; None: the walk's keys)."""
    return np.floor((np.asarray(tau) - key_start(gait)) / key_spacing(gait)).astype(np.int64)


def key_time(k: Array, gait: Array | None = None) -> Array:
    """Cycle time of key ``k`` in each row's ``gait`` (None: the walk's keys)."""
    return key_start(gait) + key_spacing(gait) * np.asarray(k, dtype=float)


def key_start(gait: Array | None = None) -> Array:
    """Cycle time of key 0 in each row's ``gait`` (:data:`gait_systems.kernels.gaits.TABLES`' first key
    time; None: the walk's)."""
    return TABLES.key_times[WALK_GAIT if gait is None else np.asarray(gait), 0]


def key_spacing(gait: Array | None = None) -> Array:
    """Cycle time between keys in each row's ``gait`` (:data:`gait_systems.kernels.gaits.TABLES`; None:
    the walk's)."""
    return TABLES.key_spacing[WALK_GAIT if gait is None else np.asarray(gait)]


def pelvis_position(tau: Array, keys: Array, turn: Array | None = None, shape: Array | None = None,
                    gait: Array | None = None) -> Array:
    """Pelvis (hips joint) position ``(..., 3)`` in the walker frame at cycle time ``tau``.

    Forward by the split progression curve (fig. 6.15): fastest at the double-support keys (1.12 x the
    mean), slowest at mid-stance (0.88 x). The spec sets each quarter's end speeds from that quarter
    alone, so a double-support key off the middle of its two mid-stance keys changed the pelvis's
    speed there up to 3:1 in a frame (confident walkers on stairs: 1.0 to 2.9 m/s at heel strike, the
    landing knee turned 14 deg a frame). Ours: the speed at a double-support key is 1.12 x the mean
    over its two quarters, the same on both sides, so the pelvis moves smoothly through it; evenly
    spaced keys (level walking) keep the spec's curve, mid-stance keys keep theirs. Affine in the key
    positions, as the double-support search's basis rings need, but for the fall's handle, which goes
    from the table's ``pelvis_fall`` to its ``pelvis_fall_deep`` over falls of ``deep_fall_from`` to
    ``deep_fall_full`` metres (a step down): level walks and stairs are each affine. Height: from a
    double-support key up to a mid-stance key and back down by :func:`height_ease` (``shape``:
    :mod:`gait_systems.kernels.gait_shape`'s table; the speeds at the keys are its ``low_key_speed``
    and ``high_key_speed``).

    One compiled loop over the queries; key rings shared by many queries are not copied.

    Args:
        tau: ``(...)`` cycle times.
        keys: ``(..., 8, 3)`` key rings (broadcast against ``tau``).
        turn: ``(...)`` radians about +Y, or None: the keys are interpolated turned by it and the
            position turned back. The keys are interpolated per axis (forward, height, lateral by
            different curves), which a turn of the walker frame would bend: right after
            :func:`gait_systems.kernels.steering.reanchor` they are interpolated in the old frame's
            orientation (``turn`` = the body-yaw offset) and the offset blends that orientation into
            the new frame's, so the pelvis never jumps.
        shape: one shape row ``(K,)`` every query reads, or None: each its gait's
            (:data:`gait_systems.kernels.gait_shape.SHAPES`).
        gait: ``(...)`` each query's gait, or None: all walk. Each query reads its gait's key times and
            spacing (:data:`gait_systems.kernels.gaits.TABLES`).
    """
    lead, rings, which, tau = curves._curve_rows(keys, 2, tau)
    turn = np.zeros(1) if turn is None else np.broadcast_to(np.asarray(turn, dtype=float), lead).ravel()
    rows = np.full(1, WALK_GAIT) if gait is None else \
        np.ascontiguousarray(np.broadcast_to(np.asarray(gait, dtype=np.int64), lead).ravel())
    shapes = gs.SHAPES if shape is None else np.ascontiguousarray(np.broadcast_to(shape, gs.SHAPES.shape))
    out = np.empty((tau.size, 3))
    _position_rows(rings, which, tau, turn, shapes, rows, _KEY_STARTS, _KEY_SPACINGS, out,
                   row_blocks(tau.size))
    return out.reshape(*lead, 3)


_KEY_STARTS = np.ascontiguousarray(TABLES.key_times[:, 0])
_KEY_SPACINGS = np.ascontiguousarray(TABLES.key_spacing)
"""Each gait's first key time and key spacing, as :func:`_position_rows` reads them."""


_EASE = curves.EASE_Y

def height_ease(shape: Array = gs.TABLE) -> tuple[Array, Array]:
    """Thirds-spaced y values ``(4,)`` of the pelvis's height from a double-support key up to the next
    mid-stance key and from a mid-stance key down to the next double-support key, as shares of the rise
    and fall (the table's ``pelvis_rise`` and ``pelvis_fall``, see
    :class:`gait_systems.kernels.gait_shape.WalkShape`): a level fall's, the one the double-support
    search's key shares assume (a step down's comes earlier in the pelvis, so the trailing leg there has
    the reach they give it, or more)."""
    return (np.array([0.0, shape[gs.PELVIS_RISE], 1.0, 1.0]),
            np.array([0.0, 0.0, shape[gs.PELVIS_FALL], 1.0]))


@jit_inline
def _turned(key: Array, c: float, s: float) -> tuple[float, float, float]:
    return c * key[0] - s * key[2], key[1], s * key[0] + c * key[2]


@jit_threaded
def _position_rows(rings: Array, which: Array, tau: Array, turn: Array, shapes: Array, gait: Array,
                   starts: Array, spacings: Array, out: Array, blocks: int) -> None:
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        lo, hi = block_span(block, blocks, tau.size)
        for q in range(lo, hi):
            g = gait[q if gait.size > 1 else 0]
            shape, start, spacing = shapes[g], starts[g], spacings[g]
            rise, fall = shape[gs.PELVIS_RISE], shape[gs.PELVIS_FALL]
            fast, slow = shape[gs.LOW_KEY_SPEED], shape[gs.HIGH_KEY_SPEED]
            keys = rings[which[q] if which.size else q]
            c, s = 1.0, 0.0
            if turn.size > 1 or turn[0] != 0.0:
                c, s = math.cos(turn[q if turn.size > 1 else 0]), math.sin(turn[q if turn.size > 1 else 0])
            k = int(math.floor((tau[q] - start) / spacing))
            u = clip_value((tau[q] - (start + spacing * k)) / spacing, 0.0, 1.0)
            a, b = _turned(keys[k % RING], c, s), _turned(keys[(k + 1) % RING], c, s)
            # forward by the split progression curve (fastest in double support), height by an ease; the
            # speed at a double-support key is from the mid-stance keys either side (C1 through it)
            if k % 2 == 0:
                ds = 0.5 * fast * (b[0] - _turned(keys[(k - 1) % RING], c, s)[0])
                h1, h2 = a[0] + ds / 3.0, b[0] - slow * (b[0] - a[0]) / 3.0
            else:
                ds = 0.5 * fast * (_turned(keys[(k + 2) % RING], c, s)[0] - a[0])
                h1, h2 = a[0] + slow * (b[0] - a[0]) / 3.0, b[0] - ds / 3.0
            x = curves._cubic(a[0], h1, h2, b[0], u)
            if k % 2 == 0:
                ease = curves._cubic(0.0, rise, 1.0, 1.0, u)
            else:  # a deep fall (a step down) by its own handle, blended in over the table's span of falls
                deep = clip_value((a[1] - b[1] - shape[gs.DEEP_FALL_FROM])
                                  / (shape[gs.DEEP_FALL_FULL] - shape[gs.DEEP_FALL_FROM]), 0.0, 1.0)
                ease = curves._cubic(0.0, 0.0, fall + (shape[gs.PELVIS_FALL_DEEP] - fall) * deep, 1.0, u)
            out[q, 1] = a[1] + (b[1] - a[1]) * ease
            # lateral: an ease between the mid-stance keys, one lateral period per stride
            k_ms = k - 1 if k % 2 == 0 else k
            u_lat = clip_value((tau[q] - (start + spacing * k_ms)) / (2 * spacing), 0.0, 1.0)
            za, zb = _turned(keys[k_ms % RING], c, s)[2], _turned(keys[(k_ms + 2) % RING], c, s)[2]
            z = za + (zb - za) * curves._cubic(_EASE[0], _EASE[1], _EASE[2], _EASE[3], u_lat)
            if turn.size > 1 or turn[0] != 0.0:
                x, z = c * x + s * z, -s * x + c * z
            out[q, 0], out[q, 2] = x, z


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
    tau = as_rows(tau)
    out = np.empty((tau.size, offsets.size))
    _periodic_rows(tau, as_rows(offsets), out)
    return out


@jit
def _periodic_rows(tau: Array, offsets: Array, out: Array) -> None:
    for w in range(tau.size):
        for c in range(offsets.size):
            out[w, c] = (tau[w] - offsets[c]) % 1.0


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
    current[wrapped] = next_cycle_curves(current[wrapped], target[wrapped])


def next_cycle_curves(current: Array, target: Array) -> Array:
    """The curves ``(..., 13, 2)`` the cycle after ``current``'s runs on: ``target`` with its first point
    and handle continuing ``current``'s last (:func:`advance_periodic_curves`)."""
    new = target.copy()
    new[..., 0, 1] = current[..., -1, 1]
    new[..., 1, 1] = current[..., -1, 1] + (current[..., -1, 1] - current[..., -2, 1])
    return new


def blend_parameter_change(current: Array, changed: Array, x_now: Array) -> Array:
    """Curves after a parameter change with no jump (spec §6): ``(..., 13, 2)``.

    The segment in progress at ``x_now`` and the next segment's first two
    control points stay; the rest comes from ``changed``.
    """
    return apply_change_from_next_segment(current, changed, find_segment(current, x_now))


def evaluate_periodic(current: Array, x: Array) -> Array:
    """Values ``(W, C)`` of the periodic curves ``(W, C, 13, 2)`` at ``x`` ``(W, C)``."""
    return curves.thirds_y_at_x(current, x)
