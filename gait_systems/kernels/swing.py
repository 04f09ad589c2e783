"""Swing planning before each step (GAIT_SPEC §8): curves, uphill landing, terrain adaptation.

All functions are batched over ``N`` planned steps (one leg of one walker
each) and take a ``ground`` callable returning terrain heights for
walker-frame ``(x, z)`` arrays of shape ``(N, S)``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from engine.maths.compiled import as_rows, jit
from gait_systems.kernels import curves
from gait_systems.kernels import gait_shape as gs
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.legs import foot_points, solve_leg_ik, swing_heel

Array = np.ndarray
Ground = Callable[[Array, Array], Array]

SAMPLES = 50
"""Samples of the simulated step (spec §8)."""

ADAPT_PASSES = 6
"""Raise passes: each raises the curve where the simulated step misses most."""

LANDING_PITCH = 0.3
"""Foot pitch above the ground at heel strike on level ground, radians (heel first): about 17 deg,
as people land (Perry: ankle neutral, shank inclined forward), with the ankle behind the heel."""

SWING_REACH = 0.998
"""Share of thigh + shin the simulated swing may stretch to (keeps the knee off its singular,
fully straight pose). Above the planning's landing reach (0.995): a lower value made every landing
"out of reach" in late swing, where raising the curve bulges it (the swing foot kicked up behind)."""

UPHILL_RAMP_END = 0.75
"""Swing progress by which an uphill step's height difference is climbed."""

DOWNHILL_RAMP_START = 0.4
"""Swing progress from which a downhill step's height difference is descended (the spec's ramp starts
at push-off): the heel crosses the upper level's edge before it comes down, as people's does over a
stair nose. The spec's ramp put the heel 9 cm under a top tread at u = 0.86 and the raise there,
amplified near the pinned landing, lifted the curve's second join 40 cm (issue 4: stairs, frames with
a joint over 10 deg a frame in 30 s, 13 -> 6)."""

DOWNHILL_RAMP_END = 0.85
"""Earliest swing progress by which a step down has descended (:func:`downhill_ramp_end`): the spec's ramp
descended until the landing, so a heel stepping off a flight's last tread onto the floor still fell 1.7
cm a 60 Hz frame as it landed, and the knee straightened 11 deg into it (a normal walker, 17 x 28 cm)."""

RAMP_AFTER_EDGE = 0.5
"""Swing progress the descent takes on after the last point of the heel's path standing above the
landing's level (:func:`downhill_ramp_end`)."""

PATH_SAMPLES = 16
"""Ground samples along the heel's path that :func:`downhill_ramp_end` reads."""


def downhill_ramp_end(start_heel: Array, hold: Array, ground: Ground) -> Array:
    """Swing progress ``(N,)`` by which a step from ``start_heel`` to the foothold ``hold`` ``(N, 3)`` has
    descended (:func:`build_swing_curves`' ``ramp_end``): :data:`RAMP_AFTER_EDGE` after the last of
    :data:`PATH_SAMPLES` points of the straight heel path (as a share of it) whose ground stands
    :data:`EDGE_RISE` above the foothold, from :data:`DOWNHILL_RAMP_END` to the landing (1). A step off a
    flight's last tread has its nose behind it early and lands like a level step; a step down a tread a
    step passes its last nose late and keeps the spec's ramp to the landing, and so does a steady slope."""
    f = np.linspace(0.0, 1.0, PATH_SAMPLES + 1)[None, 1:-1]
    x = start_heel[:, None, 0] + f * (hold[:, None, 0] - start_heel[:, None, 0])
    z = start_heel[:, None, 2] + f * (hold[:, None, 2] - start_heel[:, None, 2])
    edge = np.max(np.where(ground(x, z) > hold[:, 1:2] + EDGE_RISE, f, 0.0), axis=1)
    return np.clip(edge + RAMP_AFTER_EDGE, DOWNHILL_RAMP_END, 1.0)


MAX_LIFT = 0.15
"""Largest raise of one pass, metres (a step over more than this needs several passes)."""

CLEARANCE = 0.015
"""Least height of heel and toe above the terrain the adaptation leaves, metres (at 8 mm a stair
climber's toes, pushed off 1-2 cm higher and 4-7 deg further down than the planning foresaw, passed 2 mm
into the next riser)."""


def build_swing_curves(start_heel_y: Array, ground_start_y: Array, ground_end_y: Array,
                       start_pitch: Array, knee_lift: Array, shape: Array = gs.TABLE,
                       ramp_end: Array | float = 1.0) -> tuple[Array, Array]:
    """Heel-height ``(N, 10, 2)`` and foot-rotation ``(N, 4, 2)`` curves of a step before adaptation.

    The height curve starts at the actual heel height above the starting
    foothold, gets the knee-lift bump at mid-swing, and has the terrain
    difference to the next foothold added as a ramp ``x * h`` (keeps shape,
    ends and collinearity; uphill the ramp ends at :data:`UPHILL_RAMP_END`,
    downhill it starts at :data:`DOWNHILL_RAMP_START` and ends at ``ramp_end`` ``(N,)``, the landing
    by default: :func:`downhill_ramp_end` gives the walk's).
    The rotation curve goes from the push-off pitch to :data:`LANDING_PITCH`. ``shape``: the gait's
    row of :mod:`gait_systems.kernels.gait_shape` ``(K,)``, or each step's ``(N, K)`` (its
    ``swing_glide``, ``swing_settle`` and swing pitch handles; default the walk's).
    """
    shape = np.asarray(shape)
    height = curves.heel_height_curve(np.maximum(start_heel_y - ground_start_y, 0.02),
                                      shape[..., gs.SWING_GLIDE], shape[..., gs.SWING_SETTLE])
    height = curves.raise_curve_at(height, np.full(height.shape[0], 0.5), knee_lift)
    rise = (ground_end_y - ground_start_y)[:, None]
    # Uphill the ramp is complete by 75 % of the swing, so the heel comes down onto the new level
    # from above instead of rising into it; downhill it waits until 40 %, so the heel crosses the edge
    # before coming down.
    ramp = np.where(rise > 0, np.minimum(height[..., 0] / UPHILL_RAMP_END, 1.0),
                    np.clip((height[..., 0] - DOWNHILL_RAMP_START)
                             / (np.reshape(ramp_end, (-1, 1)) - DOWNHILL_RAMP_START), 0.0, 1.0))
    height[..., 1] += ramp * rise
    rotation = curves.swing_rotation_curve(start_pitch, np.full_like(start_pitch, LANDING_PITCH),
                                           shape[..., gs.SWING_PITCH_EARLY], shape[..., gs.SWING_PITCH_LATE])
    return height, rotation


def correct_uphill_landing(rotation: Array, hip_land_wf: Array, target_heel_wf: Array, yaw: Array,
                           thigh_len: Array, shin_len: Array, heel_off_ms: Array, toe_off_ms: Array,
                           ground: Ground) -> Array:
    """Try the landing (fig. 6.9): if the foot would cut into the slope, turn the landing up.

    The leg is put at the target by IK from the hip at heel strike; when the
    foot-terrain angle of the landed foot is negative, the rotation curve's
    last two control points are shifted by that angle so the foot lands
    parallel to the terrain.

    Returns:
        Corrected rotation curves ``(N, 4, 2)``.
    """
    pitch = rotation[:, -1, 1]
    ankle_target = target_heel_wf - apply(yaw_pitch_matrix(yaw, pitch), heel_off_ms)
    _, ankle, _ = solve_leg_ik(hip_land_wf, ankle_target, yaw, thigh_len, shin_len)
    heel, toe = foot_points(ankle, yaw, pitch, heel_off_ms, toe_off_ms)
    g = ground(np.stack([heel[:, 0], toe[:, 0]], 1), np.stack([heel[:, 2], toe[:, 2]], 1))
    run = np.maximum(np.hypot(toe[:, 0] - heel[:, 0], toe[:, 2] - heel[:, 2]), 1e-6)
    angle = np.arctan2(toe[:, 1] - heel[:, 1], run) - np.arctan2(g[:, 1] - g[:, 0], run)
    out = rotation.copy()
    out[:, 2:, 1] -= np.minimum(angle, 0.0)[:, None]
    return out


def adapt_swing_to_terrain(rows: dict[str, Array], hip_wf: Array, u: Array, hip_z_wf: Array,
                           thigh_len: Array, shin_len: Array, heel_off_ms: Array, toe_off_ms: Array,
                           ground: Ground, toe_len: Array | None = None) -> Array:
    """Raise the heel-height curve where the simulated step is out of reach or under ground.

    Simulates the step at the sample progresses ``u`` ``(S,)`` with the hip
    positions ``hip_wf`` ``(N, S, 3)`` the pelvis plan gives: wherever the
    wanted ankle is beyond thigh + shin, the curve is raised by what brings it
    into reach; then wherever heel or toe is below the terrain (plus
    :data:`CLEARANCE`), by the depth. Each pass raises at the worst sample
    (spec fig. 6.11 keeps it smooth); the last sample (the landing) is fixed. Steps whose path
    crosses a terrain edge (a stair nose between two samples) are checked again on
    :data:`EDGE_DENSITY` times the samples. Last, the curve's end handles clear the ground next to
    push-off and landing (:func:`_clear_ends`).

    Args:
        rows: swing rows for :func:`gait_systems.kernels.legs.swing_heel`,
            leading shape ``(N,)``; ``rows["swing_height"]`` is the curve adapted.
        hip_wf: ``(N, S, 3)`` hip joint positions at the samples.
        u: ``(S,)`` swing progress of the samples, evenly spaced, ending at 1.
        hip_z_wf: ``(N,)`` lateral hip line.
        thigh_len, shin_len: ``(N,)``.
        heel_off_ms, toe_off_ms: ``(N, 3)``.
        ground: terrain heights for walker-frame ``(x, z)``.
        toe_len: ``(N,)`` the toes' length from the toe point (the ball) to their tips, which the
            ground checks then follow too, the toes bent as the swing bends them (:func:`_worse_toe`;
            0: a row's ball only); None: the ball only (the walk's: its tips are not held out of the
            ground). The run's swing pitches the foot on down after toe off, and its tips, 2-4 cm below
            the ball, went 1.6 mm (the jog's; 4.8 with the foot pitched further) into level ground there
            while heel and ball cleared it.

    Returns:
        The adapted heel-height curves ``(N, 10, 2)``.
    """
    legs = (thigh_len, shin_len, heel_off_ms, toe_off_ms, toe_len)
    height, edgy = _raise_passes(rows, rows["swing_height"], hip_wf, u, hip_z_wf, *legs, ground)
    if np.any(edgy):
        dense = np.linspace(u[0] / EDGE_DENSITY, 1.0, EDGE_DENSITY * u.size)
        at = np.clip(np.interp(dense, u, np.arange(u.size)), 0.0, u.size - 1.0)
        lo = np.minimum(at.astype(int), u.size - 2)
        f = (at - lo)[None, :, None]
        hip_dense = hip_wf[edgy][:, lo] * (1.0 - f) + hip_wf[edgy][:, lo + 1] * f
        sub = {k: v[edgy] for k, v in rows.items()}
        height[edgy] = _raise_passes(sub, height[edgy], hip_dense, dense, hip_z_wf[edgy],
                                     *(None if a is None else a[edgy] for a in legs),
                                     ground_rows(ground, edgy))[0]
    return _clear_ends(rows, height, hip_z_wf, heel_off_ms, toe_off_ms, toe_len, ground)


def ground_rows(ground: Ground, keep: Array) -> Ground:
    """``ground`` for the walkers ``keep`` (bool ``(N,)``) of those it was made for."""
    def sub(x: Array, z: Array) -> Array:
        full_x = np.zeros((keep.size, *x.shape[1:]))
        full_z = np.zeros_like(full_x)
        full_x[keep], full_z[keep] = x, z
        return ground(full_x, full_z)[keep]
    return sub


PUSH_OFF_U = 0.1
"""Swing progress before which the raise passes leave the curve to :func:`_clear_ends`."""

LANDING_U = 0.85
"""Swing progress after which the raise passes leave the ground clearance to :func:`_clear_ends` (the
reach they still raise for)."""


EDGE_RISE = 0.02
"""Ground height change (m) between neighbouring swing samples taken as a terrain edge."""

EDGE_DENSITY = 4
"""Times more samples a swing crossing an edge is checked on again: a heel crossing a stair nose
between two of the 50 samples cut 4 mm into it (with 200, under 0.5 mm)."""


TIP_FROM_U = 0.03
"""Swing progress from which the ground checks follow the toes' tips (:func:`_worse_toe`): the tips leave
the ground last, and one just under a bump at toe off raised the height curve's first handle by many times
its shortfall (its weight is near 0 there): a runner on H = 0.3 ground turned a joint 20.6 deg a frame."""


def _worse_toe(toe: Array, toe_y: Array, yaw: Array, toes_pitch: Array, toe_len: Array | None,
               u: Array, ground: Ground) -> tuple[Array, Array]:
    """Ground under the toes and the toes' height (``(N, S)`` each) at the point of them, ball (``toe``
    ``(N, S, 3)``, at height ``toe_y`` over any reference) or tip (``toe_len`` ``(N,)`` on along ``yaw``
    and ``toes_pitch``, the foot's pitch plus the toes' bend, as :func:`gait_systems.recording.toe_tips`
    puts it), that is deeper under the ground, the tip only at swing progress ``u`` ``(S,)`` of
    :data:`TIP_FROM_U` or more; the ball's where ``toe_len`` is None."""
    g_toe = ground(toe[..., 0], toe[..., 2])
    if toe_len is None:
        return g_toe, toe_y
    c = np.cos(toes_pitch)
    length = toe_len[:, None]
    g_tip = ground(toe[..., 0] + length * np.cos(yaw) * c, toe[..., 2] - length * np.sin(yaw) * c)
    tip_y = toe_y + length * np.sin(toes_pitch)
    tip_worse = (g_tip - tip_y > g_toe - toe_y) & (u >= TIP_FROM_U)
    return np.where(tip_worse, g_tip, g_toe), np.where(tip_worse, tip_y, toe_y)


def _raise_passes(rows: dict[str, Array], height: Array, hip_wf: Array, u: Array, hip_z_wf: Array,
                  thigh_len: Array, shin_len: Array, heel_off_ms: Array, toe_off_ms: Array,
                  toe_len: Array | None, ground: Ground) -> tuple[Array, Array]:
    """:func:`adapt_swing_to_terrain`'s raise passes on samples ``u`` from the curves ``height``:
    the raised curves and ``(N,)`` True where the ground under heel or toe jumps by over
    :data:`EDGE_RISE` between neighbouring samples."""
    n, s = hip_wf.shape[:2]
    reach = (thigh_len + shin_len)[:, None] * SWING_REACH
    height = height.copy()
    # Raising the height curve moves the foot straight up: its path's x and z, its turn and pitch,
    # the ground under heel and toe and the hips' horizontal reach stay as they are, found once.
    heel, pitch, yaw, bend = swing_heel({**rows, "swing_height": height}, np.broadcast_to(u, (n, s)),
                                        hip_z_wf, rows.get("swing_shape", gs.TABLE))
    rot = yaw_pitch_matrix(yaw, pitch)
    heel_to_ankle = apply(rot, heel_off_ms[:, None])
    ankle_to_toe = apply(rot, toe_off_ms[:, None])
    ankle = heel - heel_to_ankle
    toe = ankle + ankle_to_toe
    g_heel = ground(heel[..., 0], heel[..., 2])
    g_toe, toe_y = _worse_toe(toe, ankle_to_toe[..., 1], yaw, pitch + bend, toe_len, u, ground)
    edgy = np.any(np.abs(np.diff(np.stack([g_heel, g_toe], 1), axis=2)) > EDGE_RISE, axis=(1, 2))
    d = ankle - hip_wf
    horiz2 = d[..., 0] ** 2 + d[..., 2] ** 2
    # Lift that brings the ankle to the reach sphere (0 when inside, or when no lift can).
    vertical_ok = np.sqrt(np.maximum(reach**2 - horiz2, 0.0))
    inside = horiz2 < reach**2
    # The toes leave the ground at u = 0 and the heel lands at u = 1: the clearance asked for
    # grows over the first tenth of the swing and shrinks over the last.
    wanted = CLEARANCE * np.clip(np.minimum(u, 1.0 - u) / 0.1, 0.0, 1.0)
    _raise_rows(height, as_rows(u), as_rows(rows["swing_ground_y"]), as_rows(heel_to_ankle[..., 1]),
                as_rows(toe_y), as_rows(hip_wf[..., 1]), inside, as_rows(vertical_ok),
                as_rows(g_heel), as_rows(g_toe), wanted, gs.value(gs.TRIM_FROM))
    return height, edgy


@jit
def _raise_rows(height: Array, u: Array, ground_y: Array, heel_to_ankle_y: Array, ankle_to_toe_y: Array,
                hip_y: Array, inside: Array, vertical_ok: Array, g_heel: Array, g_toe: Array,
                wanted: Array, trim_from: float) -> None:
    """:func:`_raise_passes`' passes, step by step: each raises the curve ``height[i]`` (in place) at
    the sample that misses most, until none misses by 0.1 mm or :data:`ADAPT_PASSES` are done."""
    lift = np.empty(u.size)
    for i in range(height.shape[0]):
        for _ in range(ADAPT_PASSES):
            for k in range(u.size):
                heel_y = ground_y[i] + curves.thirds_at(height[i], u[k])  # as swing_heel
                ankle_y = heel_y - heel_to_ankle_y[i, k]
                # terminal swing is held in reach by the legs (legs.trim_swing_ankle_into), not raised
                reach = max(hip_y[i, k] - ankle_y - vertical_ok[i, k], 0.0) \
                    if inside[i, k] and u[k] < trim_from else 0.0
                ground = max(max(g_heel[i, k] - heel_y, g_toe[i, k] - (ankle_y + ankle_to_toe_y[i, k]))
                             + wanted[k], 0.0)
                # the landing stays where it is planned, and so does the push-off: a raise within the
                # swing's first tenth (where the clearance asked for grows from 0) lifts the whole early
                # curve by many times the need, as the pinned start holds it there: on jagged ground a
                # toe 2 cm short 0.06 into the swing raised the heel 38 cm and flexed the knee 18 deg a
                # frame. Near the landing likewise for the ground: a heel 9 cm under a top tread at
                # u = 0.88 raised the second join 36 cm. _clear_ends raises the end handles there.
                lift[k] = max(reach, ground if u[k] <= LANDING_U else 0.0)
                if k == u.size - 1 or u[k] < PUSH_OFF_U:
                    lift[k] = 0.0
            worst = np.argmax(lift)
            amount = min(lift[worst], MAX_LIFT)
            if not amount > 1e-4:  # each step stops on its own, whoever shares its planning batch
                break
            curves.raise_at_into(height[i], u[worst], amount)


END_U = np.linspace(0.0025, 0.15, 32)
"""Swing progress after push-off (and as much before the landing), inside the height curve's first and
last segments, at which :func:`_clear_ends`
checks that heel and toe stay above the terrain."""


def _clear_ends(rows: dict[str, Array], height: Array, hip_z_wf: Array, heel_off_ms: Array,
                toe_off_ms: Array, toe_len: Array | None, ground: Ground) -> Array:
    """Raise the height curve's first (last) handle where heel or toe would brush the ground just
    after push-off (before the landing); ours, beyond the spec's fig. 6.11, whose raise moves the
    curve's joins and so cannot lift it near its pinned ends: the toes left ground rising ahead of
    them and cut into it in the first frames of swing (1.5-2.4 mm into bumps on H = 0.1, 15 mm into
    a stair nosing, whose 1 cm riser also fell between the 50 samples), and heels came down into a
    bump or stair edge behind the foothold (0.6-6.5 mm; issue 4).

    A handle's lift is the largest shortfall over its samples (:data:`END_U`, inside the curve's first
    segment, 0.3 of the swing, and its last, 0.37), each divided by the handle's Bernstein weight
    there, so every sample clears; the curve's ends and joins stay. The toes are the worse of ball and
    tip where ``toe_len`` is given (:func:`_worse_toe`).
    """
    n, s = height.shape[0], 2 * END_U.size
    u = np.concatenate([END_U, 1.0 - END_U])
    heel, pitch, yaw, bend = swing_heel({**rows, "swing_height": height}, np.broadcast_to(u, (n, s)),
                                        hip_z_wf, rows.get("swing_shape", gs.TABLE))
    heel_off, toe_off = heel_off_ms[:, None], toe_off_ms[:, None]
    ankle = heel - apply(yaw_pitch_matrix(yaw, pitch), heel_off)
    _, toe = foot_points(ankle, yaw, pitch, heel_off, toe_off)
    g_toe, toe_y = _worse_toe(toe, toe[..., 1], yaw, pitch + bend, toe_len, u, ground)
    wanted = CLEARANCE * np.clip(np.minimum(u, 1.0 - u) / 0.1, 0.0, 1.0)
    short = np.maximum(np.maximum(ground(heel[..., 0], heel[..., 2]) - heel[..., 1], g_toe - toe_y) + wanted,
                       0.0)
    first = u[None, :] / height[:, 3:4, 0]  # within the first segment
    last = (u[None, :] - height[:, 6:7, 0]) / (1.0 - height[:, 6:7, 0])  # within the last
    out = height.copy()
    k = END_U.size
    out[:, 1, 1] += np.max(short[:, :k] / (3.0 * first[:, :k] * (1.0 - first[:, :k]) ** 2), axis=1)
    out[:, 8, 1] += np.max(short[:, k:] / (3.0 * last[:, k:] ** 2 * (1.0 - last[:, k:])), axis=1)
    return out
