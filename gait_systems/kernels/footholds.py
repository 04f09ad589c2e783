"""Foothold choice (GAIT_SPEC §10, and ours beyond it): a foot put flat on the terrain, and the forward
shift that keeps a planned foot off terrain edges and its step near its nominal length."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.kernels.frames import apply, yaw_pitch_matrix

Array = np.ndarray
Ground = Callable[[Array, Array], Array]


def flat_foot(heel_wf: Array, yaw: Array, heel_off_ms: Array, toe_off_ms: Array,
              ground: Ground) -> tuple[Array, Array, Array]:
    """Ankle, toe and ground pitch of a foot put flat on the terrain with its heel at ``heel_wf``."""
    level_toe = heel_wf + apply(yaw_pitch_matrix(yaw, np.zeros_like(yaw)), toe_off_ms - heel_off_ms)
    g = ground(np.stack([heel_wf[:, 0], level_toe[:, 0]], 1), np.stack([heel_wf[:, 2], level_toe[:, 2]], 1))
    run = np.maximum(np.hypot(level_toe[:, 0] - heel_wf[:, 0], level_toe[:, 2] - heel_wf[:, 2]), 1e-6)
    pitch = np.arctan2(g[:, 1] - g[:, 0], run)
    rot = yaw_pitch_matrix(yaw, pitch)
    ankle = heel_wf - apply(rot, heel_off_ms)
    return ankle, ankle + apply(rot, toe_off_ms), pitch


FOOTHOLD_SHIFTS = np.array([0.0, -0.04, 0.04, -0.08, 0.08, -0.12, 0.12, -0.16, -0.20, -0.24])
"""Forward shifts (m) of a foothold tried when the foot would stand on uneven ground; on a tie of
:func:`foothold_shift`'s cost the earlier one wins."""


EDGE_STEP = 0.02
"""Height variation under a foot (m) from which a foothold costs more (see :func:`foothold_shift`)."""


EDGE_LIMIT = 0.05
"""Height variation under a foot (m) a foothold is never given while another shift avoids it: stairs'
edges (12 cm) always get whole-foot treads."""


SPREAD_TIE = 0.002
"""Height variations (m) within this of the least count as equal when every shift straddles an edge:
an even slope, alike under every shift, keeps its foothold (was: the shift float noise made least, up to
0.16 m, issue 9)."""


LONG_STEP_WEIGHT = 2.0
"""Cost per square metre of a step made longer than its nominal length by the shifts of its two footholds
(this one's minus the stance foot's), against 1 per square metre of shift: a foot set back stays back a
step or two rather than being followed by a long step, whose double support the pelvis must crouch through
(issue 4: steps of 1.0-1.07 m for a 0.83 m nominal drove toe-off joint turns of 12-16 deg a frame)."""


LONGEST_GROWTH = 0.2
"""Most (m) the shifts may lengthen a step beyond its nominal length: a longer one is never chosen (on
rough ground the only even foothold was 27 cm beyond a stance foot set back, and the legs spanned
1.07 m and 20 cm up through a 38 cm deep double support)."""


SPREAD_WEIGHT = 1.0
"""Cost per square metre of height variation under the foot beyond :data:`EDGE_STEP`: on rough ground a
slightly uneven foothold beats a shift (the hard rule of 2 cm sent brisk walkers on H = 0.3 ground into
long steps, 13.6 deg a frame at toe off; now 9.7)."""


FOOT_MARGIN = 0.01
"""Ground (m) sampled behind the heel and beyond the toes' tip when a foothold is chosen."""


def foothold_shift(heel_x: Array, heel_z: Array, yaw: Array, heel_to_toe_ms: Array, toe_len: Array,
                   ground: Ground, prev_shift: Array) -> Array:
    """Forward shift ``(N,)`` that keeps a planned foot off terrain edges and steps near their length
    (ours, beyond the spec).

    The ground is sampled at 8 points over the foot's own length, from :data:`FOOT_MARGIN` behind the
    heel to as far beyond the toes' tip (``toe_len`` ahead of the toe point), for each shift in
    :data:`FOOTHOLD_SHIFTS`: a longer span (it was 2.1 heel-to-ball lengths, 0.36 m for the adult)
    straddles every 35 cm tread, so no shift was free of the edge and a toe landed 4 cm inside the
    riser. Shifts whose height variation reaches :data:`EDGE_LIMIT` are
    out while any other is in (else those within :data:`SPREAD_TIE` of the least variation remain);
    of the rest the cheapest wins: shift squared, the lengthening of the step beyond its nominal
    (``shift - prev_shift``, the stance foot's own shift) squared times :data:`LONG_STEP_WEIGHT`, and
    the variation beyond :data:`EDGE_STEP` squared times :data:`SPREAD_WEIGHT`. Smooth ground keeps
    the nominal foothold; stairs get whole-foot treads.
    """
    run = np.maximum(np.hypot(heel_to_toe_ms[:, 0], heel_to_toe_ms[:, 2]), 1e-6)
    along = (np.linspace(0.0, 1.0, 8)[None] * (run + toe_len + 2.0 * FOOT_MARGIN)[:, None]
             - FOOT_MARGIN) / run[:, None]
    dx = heel_to_toe_ms[:, 0] * np.cos(yaw) + heel_to_toe_ms[:, 2] * np.sin(yaw)
    dz = -heel_to_toe_ms[:, 0] * np.sin(yaw) + heel_to_toe_ms[:, 2] * np.cos(yaw)
    xs = heel_x[:, None, None] + FOOTHOLD_SHIFTS[None, :, None] + (dx[:, None] * along)[:, None, :]
    zs = np.broadcast_to(heel_z[:, None, None] + (dz[:, None] * along)[:, None, :], xs.shape)
    n, k, m = xs.shape
    heights = ground(xs.reshape(n, k * m), zs.reshape(n, k * m)).reshape(n, k, m)
    spread = np.ptp(heights, axis=2)
    longer = np.maximum(FOOTHOLD_SHIFTS - prev_shift[:, None], 0.0)
    short = longer <= LONGEST_GROWTH
    ok = (spread < EDGE_LIMIT) & short
    tie = spread <= np.min(np.where(short, spread, np.inf), axis=1, keepdims=True) + SPREAD_TIE
    allowed = np.where(np.any(ok, axis=1, keepdims=True), ok, tie & short)
    cost = (FOOTHOLD_SHIFTS ** 2 + LONG_STEP_WEIGHT * longer ** 2
            + SPREAD_WEIGHT * np.maximum(spread - EDGE_STEP, 0.0) ** 2 + 1e-9 * np.arange(k))
    return FOOTHOLD_SHIFTS[np.argmin(np.where(allowed, cost, np.inf), axis=1)]
