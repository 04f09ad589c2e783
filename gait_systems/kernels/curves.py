"""The method's Bézier curve shapes (GAIT_SPEC §8, §10, §11) as batched control points.

Every builder returns control points ``(..., 3n+1, 2)`` for
:mod:`engine.maths.bezier` (x = normalised time, y = value). Segment x
handles sit at thirds of each segment, so ``x(t)`` is linear and Regula Falsi
converges at once; the y values carry the shapes. Amplitudes broadcast over
the leading (walker / leg) axes; :func:`thirds_y_at_x` evaluates them.
"""

from __future__ import annotations

import numpy as np

from engine.maths.bezier import segment_count
from engine.maths.compiled import as_rows, clip_value, jit, jit_inline, shared_rows

Array = np.ndarray

def uniform_segment_y(ys: Array, u: Array) -> Array:
    """``y(x)`` of single cubic segments whose x handles sit at thirds, at ``x = u`` in [0, 1].

    With x control points ``0, 1/3, 2/3, 1`` the curve's ``x(t)`` is ``t``, so
    the Regula Falsi of :func:`engine.maths.bezier.y_at_x` would return
    ``t = u`` at once; this evaluates that cubic directly (the fixed shapes
    below are all of this kind).

    Args:
        ys: ``(..., 4)`` control point y values (broadcast against ``u``).
        u: ``(...)`` abscissae, clamped to [0, 1].
    """
    shape, rows, which, u = _curve_rows(ys, 1, u)
    out = np.empty(u.size)
    _uniform_rows(rows, which, u, out)
    return out.reshape(shape)


def thirds_y_at_x(points: Array, x: Array) -> Array:
    """``y(x)`` of piecewise curves ``(..., 3n+1, 2)`` whose x handles sit at thirds of each segment.

    For such curves ``x(t)`` is linear in each segment, so the Regula Falsi of
    :func:`engine.maths.bezier.y_at_x` lands on ``t = (x - x0) / (x3 - x0)`` at
    its first step; this takes that step directly (every curve the gait builds
    is of this kind, and this runs for all walkers every frame). ``x`` is
    clamped to the curve's span; ``points`` and ``x`` broadcast over leading axes.
    """
    shape, rows, which, x = _curve_rows(points, 2, x)
    out = np.empty(x.size)
    _thirds_rows(rows, which, x, out)
    return out.reshape(shape)


def _curve_rows(table: Array, trailing: int, x: Array) -> tuple[tuple[int, ...], Array, Array, Array]:
    """For curves ``table`` ``(..., *trailing axes)`` evaluated at ``x`` ``(...)``: the broadcast shape,
    the curves as rows with the row of each flat query (:func:`engine.maths.compiled.shared_rows`)
    and the flat queries ``(S,)``."""
    table = as_rows(table)
    x = as_rows(x)
    lead = table.shape[:table.ndim - trailing]
    shape = lead if x.shape == lead else np.broadcast_shapes(x.shape, lead)
    rows, which = shared_rows(table, trailing, shape)
    return shape, rows, which, (x if x.shape == shape else np.broadcast_to(x, shape).flatten()).reshape(-1)


@jit_inline
def _cubic(q0: float, q1: float, q2: float, q3: float, t: float) -> float:
    s = 1.0 - t
    return s * s * s * q0 + 3.0 * s * s * t * q1 + 3.0 * s * t * t * q2 + t * t * t * q3


@jit
def _uniform_rows(ys: Array, which: Array, u: Array, out: Array) -> None:
    for k in range(u.size):
        q = ys[which[k] if which.size else k]
        out[k] = _cubic(q[0], q[1], q[2], q[3], clip_value(u[k], 0.0, 1.0))


@jit
def _thirds_rows(points: Array, which: Array, x: Array, out: Array) -> None:
    for k in range(x.size):
        out[k] = thirds_at(points[which[k] if which.size else k], x[k])


@jit_inline
def thirds_at(p: Array, xk: float) -> float:
    """:func:`thirds_y_at_x` of one curve ``(3n+1, 2)`` at one abscissa (for compiled kernels)."""
    n = (p.shape[0] - 1) // 3
    seg = 0
    for j in range(1, n):  # interior knots at or below x
        if xk >= p[3 * j, 0]:
            seg += 1
    i0 = 3 * seg
    span = p[i0 + 3, 0] - p[i0, 0]
    if span < 1e-12:
        span = 1e-12
    t = clip_value((xk - p[i0, 0]) / span, 0.0, 1.0)
    return _cubic(p[i0, 1], p[i0 + 1, 1], p[i0 + 2, 1], p[i0 + 3, 1], t)


EASE_Y = np.array([0.0, 0.0, 1.0, 1.0])
"""Easing from 0 to 1 with zero slope at both ends (width, fig. 6.7; pelvis height and lateral)."""


def chain(knots_x: Array, knots_y: Array, slopes: Array) -> Array:
    """Hermite-style chain of cubic segments through knots with given slopes.

    Args:
        knots_x: ``(n+1,)`` increasing knot abscissae (shared by the batch).
        knots_y: ``(..., n+1)`` knot values.
        slopes: ``(..., n+1)`` dy/dx at each knot (shared at joins: smooth, collinear handles).

    Returns:
        ``(..., 3n+1, 2)`` control points.
    """
    knots_x = np.asarray(knots_x, dtype=float)
    knots_y = np.asarray(knots_y, dtype=float)
    slopes = np.broadcast_to(np.asarray(slopes, dtype=float), knots_y.shape)
    n = knots_x.size - 1
    batch = knots_y.shape[:-1]
    pts = np.empty((*batch, 3 * n + 1, 2))
    dx = np.diff(knots_x) / 3.0
    pts[..., 0::3, 0] = knots_x
    pts[..., 0::3, 1] = knots_y
    pts[..., 1::3, 0] = knots_x[:-1] + dx
    pts[..., 1::3, 1] = knots_y[..., :-1] + slopes[..., :-1] * dx
    pts[..., 2::3, 0] = knots_x[1:] - dx
    pts[..., 2::3, 1] = knots_y[..., 1:] - slopes[..., 1:] * dx
    return pts


def periodic_cosine(amplitude: Array, offset: Array | float = 0.0) -> Array:
    """``offset - amplitude * cos(2 pi x)`` on x in [0, 1] as 4 segments (13 points).

    Extremes at x = 0, 0.5 (and 1), neutral crossings at 0.25 and 0.75.
    """
    amplitude = np.asarray(amplitude, dtype=float)[..., None]
    offset = np.asarray(offset, dtype=float)[..., None]
    ys = offset + amplitude * np.array([-1.0, 0.0, 1.0, 0.0, -1.0])
    slopes = amplitude * np.array([0.0, 2 * np.pi, 0.0, -2 * np.pi, 0.0])
    return chain(np.linspace(0.0, 1.0, 5), ys, slopes)


def pelvic_rotation_curve(amplitude_rad: Array) -> Array:
    """Pelvic rotation over the left leg's cycle: extreme at each heel strike, neutral at mid-stance.

    Negative (left hip forward) at left heel strike (x = 0), positive at right
    heel strike (x = 0.5).
    """
    return periodic_cosine(amplitude_rad)


def pelvic_list_curve(amplitude_rad: Array) -> Array:
    """Pelvic list over the left leg's cycle: zero at heel strike, extreme at the end of double support.

    Positive (right hip lower) after left heel strike, peaking at x = 0.12;
    negative peaking at 0.62.
    """
    amplitude = np.asarray(amplitude_rad, dtype=float)[..., None]
    xs = np.array([0.0, 0.12, 0.5, 0.62, 1.0])
    ys = amplitude * np.array([0.0, 1.0, 0.0, -1.0, 0.0])
    slopes = amplitude * np.array([5.0, 0.0, -5.0, 0.0, 5.0])
    return chain(xs, ys, slopes)


def pelvic_tilt_curve(amplitude_rad: Array) -> Array:
    """Pelvic tilt (anterior positive): minimal at heel strikes, maximal at mid-stances (two cycles)."""
    amplitude = np.asarray(amplitude_rad, dtype=float)[..., None]
    ys = amplitude * np.array([-1.0, 1.0, -1.0, 1.0, -1.0])
    return chain(np.linspace(0.0, 1.0, 5), ys, np.zeros(5))


def pelvis_progression_y(variation: float = 0.12) -> tuple[Array, Array]:
    """The level-walking forward progression split in two (fig. 6.15, Chung & Hahn), as y values.

    Returns ``(ds_to_ms, ms_to_ds)`` ``(4,)`` each, thirds-spaced segments
    from 0 to 1 (see :func:`uniform_segment_y`): the pelvis is fastest in
    double support (slope ``1 + variation``) and slowest at mid-stance
    (``1 - variation``).
    """
    fast, slow = 1.0 + variation, 1.0 - variation
    return (np.array([0.0, fast / 3, 1 - slow / 3, 1.0]), np.array([0.0, slow / 3, 1 - fast / 3, 1.0]))


HEEL_HEIGHT_X = np.array([0.0, 0.2 / 3, 0.4 / 3, 0.2, 0.2 + 0.35 / 3, 0.2 + 0.7 / 3, 0.55, 0.7, 0.85, 1.0])
"""Abscissae (swing progress) of the heel-height curve's control points: joins at 0.2 (its top) and 0.55."""

HEEL_HEIGHT_Y = np.array([1.0, 1.22, 1.38, 1.38, 1.38, 0.845, 0.495, 0.045, 0.2, 0.0])
"""Heel height over the swing, as multiples of its height at push-off (ours, fitted to people's joint
angles at free speed: up by 38 % again in the first fifth of the swing while the knee folds, under the
push-off height from 40 %, gliding a few centimetres over the ground through terminal swing; the run's
as it stands). The spec's fig. 6.10 shape rose by an eighth and came down late, so the swing knee
folded late and the leg reached forward stretched. Lower (30 % up, 45 % at 55 %), the far walkers'
coarser terrain check put a swing foot 25 cm from the full one on hills (``tests/gait/test_lod.py``).
A gait's ``swing_glide`` and ``swing_settle`` replace the 0.55 join and the last handle
(:func:`heel_height_curve`)."""


GLIDE_SLOPE = -3.0
"""Slope of the heel-height curve at its 0.55 join, in push-off heights per unit of swing progress: the
handles either side of the join (at 0.433 and 0.7) lie on this line through it, so the join stays
collinear whatever the join's height (a gait's ``swing_glide``)."""


def heel_height_curve(start_height: Array, glide: Array | float = HEEL_HEIGHT_Y[6],
                      settle: Array | float = HEEL_HEIGHT_Y[8]) -> Array:
    """Swing heel height above the starting foothold's ground (fig. 6.10, Dadashi et al.), metres:
    three segments (10 points, :data:`HEEL_HEIGHT_X`, :data:`HEEL_HEIGHT_Y`) scaled by the actual heel
    height at push-off ``start_height``, with the 0.55 join at ``glide`` push-off heights (its handles on
    :data:`GLIDE_SLOPE` through it) and the last handle at ``settle`` (a gait's ``swing_glide`` and
    ``swing_settle``, :class:`gait_systems.kernels.gait_shape.WalkShape`; the defaults are
    :data:`HEEL_HEIGHT_Y`'s)."""
    start = np.asarray(start_height, dtype=float)
    glide = np.broadcast_to(np.asarray(glide, dtype=float), start.shape)
    ys = start[..., None] * HEEL_HEIGHT_Y
    ys[..., 5] = start * (glide - GLIDE_SLOPE * (HEEL_HEIGHT_X[6] - HEEL_HEIGHT_X[5]))
    ys[..., 6] = start * glide
    ys[..., 7] = start * (glide + GLIDE_SLOPE * (HEEL_HEIGHT_X[7] - HEEL_HEIGHT_X[6]))
    ys[..., 8] = start * np.broadcast_to(np.asarray(settle, dtype=float), start.shape)
    return np.stack([np.broadcast_to(HEEL_HEIGHT_X, ys.shape), ys], axis=-1)


SWING_ROTATION_HANDLES = (-0.3, 1.0)
"""The swing foot pitch curve's two handles by default (the run's), as shares of the way from push-off
to landing: it pitches on down for a fifth of the swing after toe off and comes up to the landing angle
late, without overshooting it. The spec's curve (0.1, 1.0) rose at once, so the mid-swing foot hung
toes-up and the knee folded further to clear it. A gait's own are its ``swing_pitch_early`` and
``swing_pitch_late`` (:class:`gait_systems.kernels.gait_shape.WalkShape`)."""


def swing_rotation_curve(start_angle: Array, landing_angle: Array,
                         early: Array | float = SWING_ROTATION_HANDLES[0],
                         late: Array | float = SWING_ROTATION_HANDLES[1]) -> Array:
    """Swing foot pitch (toes up positive), radians, from its push-off angle to the landing angle.

    Fig. 6.8's swing part (plantar flexion back to about neutral), scaled by
    the actual push-off angle, with the handles ``early`` and ``late`` (shares of the way, default
    :data:`SWING_ROTATION_HANDLES`). One
    segment; points 2 and 3 set the landing, which the uphill correction shifts (fig. 6.9).
    """
    s = np.asarray(start_angle, dtype=float)
    land = np.broadcast_to(np.asarray(landing_angle, dtype=float), s.shape)
    a, b = (np.broadcast_to(np.asarray(h, dtype=float), s.shape) for h in (early, late))
    ys = np.stack([s, s + a * (land - s), s + b * (land - s), land], axis=-1)
    xs = np.broadcast_to(np.array([0.0, 1 / 3, 2 / 3, 1.0]), ys.shape)
    return np.stack([xs, ys], axis=-1)


def raise_curve_at(points: Array, x: Array, lift: Array) -> Array:
    """Raise a 3-segment curve around abscissa ``x`` keeping it smooth (GAIT_SPEC §8, fig. 6.11).

    The lift goes to the inner join(s) of the segment holding ``x`` with
    their neighbouring handles (so joins stay collinear); the curve's own
    first and last points never move. In the middle segment the lift is split
    between its two joins by where ``x`` lies. The joins are scaled so the
    curve rises by ``lift`` at ``x`` (near the pinned ends, where the joins
    barely move the curve, by less: the joins never move more than 3.3 x lift).

    Args:
        points: ``(..., 10, 2)`` control points (3 segments).
        x: ``(...)`` abscissae in [0, 1].
        lift: ``(...)`` wanted rise at ``x``, >= 0.

    Returns:
        New control points, same shape.
    """
    points = np.asarray(points, dtype=float)
    if segment_count(points) != 3:
        raise ValueError(f"raise_curve_at: needs a 3-segment curve, got {points.shape[-2]} points")
    shape = np.broadcast_shapes(points.shape[:-2], np.shape(x), np.shape(lift))
    out = np.broadcast_to(points, (*shape, 10, 2)).reshape(-1, 10, 2).copy()
    x, lift = (np.broadcast_to(np.asarray(a, dtype=float), shape).ravel() for a in (x, lift))
    _raise_rows(out, x, lift)
    return out.reshape(*shape, 10, 2)


@jit
def _raise_rows(points: Array, x: Array, lift: Array) -> None:
    for k in range(x.size):
        raise_at_into(points[k], x[k], lift[k])


@jit_inline
def raise_at_into(p: Array, x: float, lift: float) -> None:
    """:func:`raise_curve_at` of one curve ``(10, 2)``, in place (for compiled kernels)."""
    j1, j2 = p[3, 0], p[6, 0]
    seg = 0 if x < j1 else (1 if x < j2 else 2)
    lo = p[0, 0] if seg == 0 else (j1 if seg == 1 else j2)
    hi = j1 if seg == 0 else (j2 if seg == 1 else p[9, 0])
    t = clip_value((x - lo) / max(hi - lo, 1e-12), 0.0, 1.0)
    rise_right = 3 * (1 - t) * t * t + t**3  # effect of lifting the segment's end join + handle
    rise_left = (1 - t) ** 3 + 3 * (1 - t) ** 2 * t  # effect of lifting its start join + handle
    w_left = 0.0 if seg == 0 else (1.0 - t if seg == 1 else 1.0)
    w_right = 0.0 if seg == 2 else (t if seg == 1 else 1.0)
    delta = lift / max(w_left * rise_left + w_right * rise_right, 0.3)
    # Amount added to join 1 (index 3) and join 2 (index 6), each with both neighbouring handles.
    add1 = (w_right if seg == 0 else (w_left if seg == 1 else 0.0)) * delta
    add2 = (w_right if seg == 1 else (w_left if seg == 2 else 0.0)) * delta
    for i in range(2, 5):
        p[i, 1] += add1
    for i in range(5, 8):
        p[i, 1] += add2


TIMING_KNOTS = 50
"""Intervals of a swing's timing table (:mod:`gait_systems.kernels.swing_timing`)."""


@jit_inline
def timed_progress(table: Array, s: float) -> float:
    """Swing progress ``u`` at swing time ``s`` in [0, 1] by a step's timing ``table``."""
    x = min(max(s, 0.0), 1.0) * TIMING_KNOTS
    k = min(int(x), TIMING_KNOTS - 1)
    f = x - k
    return s + table[k] * (1.0 - f) + table[k + 1] * f
