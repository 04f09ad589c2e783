"""Walking up and down steep slopes (ours, beyond the spec; issue 6's "ankle bends unnaturally").

On the source's gait a 10 deg ramp bent the stance ankle to 44 deg of
dorsiflexion and a 20 deg one to 55 (people: about 15-25 and 25-30), with the
landing knee folding to 60-80 deg. Four changes, each off on level ground:

- :func:`double_support_height`: the spec keys the double-support pelvis
  minimum at the previous mid-stance height less the vertical amplitude, so up
  a slope the pelvis sinks into double support and climbs the whole rise in the
  new stance. On steep slopes the minimum now sits halfway up (or down) the rise.
- :func:`limit_heel_off_dorsiflexion`: in heel-off the heel rises earlier about
  the pinned toes (a real heel-off, no slide) where the ankle would pass
  :data:`MAX_STANCE_DORSIFLEXION` or the leg its reach.
- :func:`downhill_landing`: the foot lands heel first above a downhill slope,
  not above the level (it slapped down 37 deg on 20 deg).
- :func:`slope_step_share`: steps onto steep ground shorten, as people's do.
"""

from __future__ import annotations

import math

import numpy as np

from engine.maths.compiled import as_rows, jit
from gait_systems.kernels.heel_off import heel_off_ankle_into
from gait_systems.kernels.ik import two_bone_into

Array = np.ndarray


STEEP_FROM, STEEP_FULL = np.tan(np.radians(6.0)), np.tan(np.radians(10.0))
"""Ground slope between two footholds (rise over run) from which the double-support key starts to
follow the rise, and from which it follows it fully (rougher, gentler ground keeps the spec's key:
rigged models on H = 0.3 hills turned joints up to 28 deg a frame with the change there)."""


def double_support_height(ms_other_y: Array, rise: Array, run: Array, vertical: Array) -> Array:
    """Height ``(N,)`` of the double-support pelvis key: the spec's (previous mid-stance key's less the
    vertical amplitude, lower by a lower foothold's drop), moved to half the ground's rise on steep
    slopes (see :data:`STEEP_FROM`).

    Args:
        ms_other_y: ``(N,)`` previous mid-stance key height (the stance leg about to push off), metres.
        rise: ``(N,)`` new foothold's ground height minus the stance foothold's, metres.
        run: ``(N,)`` forward distance between the two footholds, metres.
        vertical: ``(N,)`` pelvis vertical amplitude, metres.
    """
    spec = np.minimum(rise, 0.0)
    return ms_other_y - vertical + spec + _steepness(rise, run) * (0.5 * rise - spec)


def _steepness(rise: Array, run: Array) -> Array:
    """``(N,)`` 0 on ground gentler than :data:`STEEP_FROM` between two footholds, 1 from
    :data:`STEEP_FULL`, linear between (``run`` taken as at least 5 cm)."""
    return np.clip((np.abs(rise) / np.maximum(run, 0.05) - STEEP_FROM) / (STEEP_FULL - STEEP_FROM), 0.0, 1.0)


MAX_STANCE_DORSIFLEXION = np.radians(21.0)
"""Most dorsiflexion (shin forward over the foot) a foot in heel-off is left at, radians, by the
limiter's own measure (in the foot's plane, the knee toward the foot's forward), which reads 2-4 deg
under the walker-frame sagittal angle people's figures use. Uphill walking's stance peak is 15-25 deg
on 10 deg, 25-30 on 20 (McIntosh et al. 2006); the lift stays off on level ground
(:data:`LEVEL_PITCH`). With the pelvis smooth through double support
(:func:`gait_systems.kernels.pelvis.pelvis_position`) the side-slope's uphill foot peaked at 25.0 deg
under a 23 deg limit (22.5 and 22: the same); at 21 it is 23.4 (people's bound 25), up 10 deg 22.3,
up 20 29.6, down 10 22.4, down 20 21.2 (``tests/gait/test_slopes.py``'s walker)."""

LIFT_STEPS = np.radians(np.arange(0.0, 41.0, 5.0))
"""Extra heel lifts tried (radians about the pinned toes), least first."""

REACH_SHARE = 0.998
"""Share of thigh + shin beyond which a heel-off ankle counts as out of reach (lifted too)."""

LIFT_RATE = np.radians(150.0)
"""Fastest change of the extra lift, rad/s (2.5 deg a 60 Hz frame): the knee, which bends as the ankle
rises, stays under 10 deg a frame (at 180 deg/s it reached 9.5 across a 15 deg side slope)."""

LIFT_LEVER = 0.18
"""Toe lever (ankle to toe point) over leg length (thigh + shin) up to which :data:`LIFT_RATE` holds
(the shipped adult's is 0.171; the test rigs' 0.26-0.49)."""


def lift_rate(toe_off_ms: Array, leg_len: Array) -> Array:
    """Fastest change ``(N,)`` of the extra heel lift, rad/s: :data:`LIFT_RATE`, slower for feet whose
    toe lever is longer against the leg than the adult's (:data:`LIFT_LEVER`), so the ankle rises as
    fast against the leg's length (rigs with long feet on short legs, such as KayKit's, ratio 0.49,
    turned the knee 10.6 deg in the frame the lift started)."""
    lever = np.linalg.norm(toe_off_ms, axis=-1) / leg_len
    return LIFT_RATE * np.minimum(1.0, LIFT_LEVER / lever)


LEVEL_PITCH = np.radians(3.0)
"""Ground slope under the stance foot up to which the heel lift stays off: level and gently rolling
ground keep the spec's heel-off (rigged models that reach 25 deg there turned joints 11-20 deg a
frame with it)."""

LEVEL_FADE = np.radians(3.0)
"""Slope over which the lift fades in above :data:`LEVEL_PITCH`."""


def limit_heel_off_dorsiflexion(feet: Array, hip_wf: Array, toe_anchor_wf: Array, yaw: Array,
                                anchor_pitch: Array, pitch: Array, ground_slope: Array, lift: Array,
                                rate: Array,
                                dt: Array, time_left: Array, toe_off_ms: Array, toe_len: Array, thigh: Array,
                                shin: Array, ankle_wf: Array, toe_bend: Array) -> None:
    """Heel-off feet raised further about their pinned toes where the shin would lean more than
    :data:`MAX_STANCE_DORSIFLEXION` over them or the leg would not reach (steep slopes: the heel rises
    earlier, as people's does), moving toward that lift by at most ``rate * dt``.

    In place on the feet ``feet`` (bool ``(N,)``, the legs in heel-off): their ``ankle_wf``, ``pitch``,
    ``toe_bend`` and ``lift`` become the lifted foot's
    (:func:`gait_systems.kernels.heel_off.heel_off_ankle_into`'s); every other foot's ``lift`` is reset to 0.
    One compiled loop over the feet; level ground tries no lift.

    Args:
        feet: ``(N,)`` the feet to limit.
        hip_wf: ``(N, 3)`` hip joints; toe_anchor_wf: ``(N, 3)`` pinned toe points.
        yaw, anchor_pitch, pitch: ``(N,)`` foot yaw, the flat foot's pitch and the heel-off pitch the legs
            gave it, radians.
        ground_slope: ``(N,)`` slope of the ground the foot stood flat on (the larger of its pitch
            along the foot and its side roll), radians: nothing changes under :data:`LEVEL_PITCH`,
            the full lift from :data:`LEVEL_PITCH` + :data:`LEVEL_FADE` on.
        lift: ``(N,)`` the extra lift of the previous sub-step (0 at heel-off's start), radians.
        rate: ``(N,)`` fastest change of the lift, rad/s (:func:`lift_rate`); dt: ``(N,)`` this
            sub-step's duration, seconds.
        time_left: ``(N,)`` seconds to toe off: the lift is back to 0 by then at ``rate``, so the
            swing starts from the stride curve's foot it was planned from.
        toe_off_ms: ``(N, 3)`` toe point minus ankle in the rest foot; toe_len, thigh, shin: ``(N,)``.
        ankle_wf: ``(N, 3)`` the feet's ankles; toe_bend: ``(N,)`` their toe joints' bend.

    The wanted lift is the least (interpolated between :data:`LIFT_STEPS`) that brings the ankle to the
    limit, or the largest tried. The dorsiflexion is the foot's pitch minus the shin's forward lean (IK
    from the hip, knee toward the foot's forward), in the foot's sagittal plane.
    """
    _limit_rows(feet, *(as_rows(a) for a in (hip_wf, toe_anchor_wf, yaw, anchor_pitch, ground_slope, rate, dt,
                                             time_left, toe_off_ms, toe_len, thigh, shin)), pitch, lift,
                                             ankle_wf,
                toe_bend)


@jit
def _limit_rows(feet: Array, hip: Array, toe: Array, yaw: Array, anchor: Array, ground_slope: Array,
                rate: Array, dt: Array, time_left: Array, toe_off: Array, toe_len: Array, thigh: Array,
                shin: Array,
                pitch: Array, lift: Array, ankle: Array, toe_bend: Array) -> None:
    k = LIFT_STEPS.size
    over = np.empty(k)
    rot, step, knee, reached, scratch = np.empty((3, 3)), np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    pole, hinge = np.empty(3), np.empty(3)
    for i in range(feet.size):
        if not feet[i]:
            lift[i] = 0.0
            continue
        level = min(max((ground_slope[i] - LEVEL_PITCH) / LEVEL_FADE, 0.0), 1.0)
        want = 0.0
        if level > 0.0:
            pole[0], pole[1], pole[2] = math.cos(yaw[i]), 0.0, -math.sin(yaw[i])
            first = -1
            for j in range(k):
                # this trial's ankle
                trial, _ = heel_off_ankle_into(toe[i], yaw[i], anchor[i],
                                               anchor[i] - pitch[i] + LIFT_STEPS[j], toe_off[i], toe_len[i],
                                               rot, scratch, step)
                two_bone_into(hip[i], step, thigh[i], shin[i], pole, knee, reached, hinge)
                along = ((reached[0] - knee[0]) * pole[0] + (reached[1] - knee[1]) * pole[1]
                         + (reached[2] - knee[2]) * pole[2])
                bend = trial - math.atan2(along, -(reached[1] - knee[1])) - MAX_STANCE_DORSIFLEXION
                # an ankle out of reach (the leg straight, its shin leaning less than it will) is over too
                d0, d1, d2 = step[0] - hip[i, 0], step[1] - hip[i, 1], step[2] - hip[i, 2]
                stretch = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) - REACH_SHARE * (thigh[i] + shin[i])
                over[j] = max(bend, stretch)
                if over[j] <= 0.0:
                    first = j
                    break
            if first < 0:
                first = k - 1
            prev = max(first - 1, 0)
            hi, lo = over[prev], over[first]
            share = hi / (hi - lo) if first > 0 and hi > lo else 0.0
            want = LIFT_STEPS[prev] + min(max(share, 0.0), 1.0) * (LIFT_STEPS[first] - LIFT_STEPS[prev])
        max_change = rate[i] * dt[i]
        want = min(want, max(rate[i] * time_left[i] - max_change, 0.0)) * level
        lift[i] = lift[i] + min(max(want - lift[i], -max_change), max_change)
        pitch[i], toe_bend[i] = heel_off_ankle_into(toe[i], yaw[i], anchor[i], anchor[i] - pitch[i] + lift[i],
                                                    toe_off[i], toe_len[i], rot, scratch, ankle[i])


def downhill_landing(rotation: Array, ground_pitch: Array) -> Array:
    """Swing rotation curves ``(N, 4, 2)`` with the landing turned down by a downhill foothold's slope:
    the heel still lands first, :data:`gait_systems.kernels.swing.LANDING_PITCH` above the slope (was
    above the level: 20 deg down it landed 37 deg toes-up to the slope, the ankle at 30 deg).

    Args:
        rotation: ``(N, 4, 2)`` foot-rotation curves of the planned swings (landing in points 2, 3).
        ground_pitch: ``(N,)`` ground pitch under the new foothold, radians (< 0 downhill).
    """
    out = rotation.copy()
    out[:, 2:, 1] += np.minimum(ground_pitch, 0.0)[:, None]
    return out


SHORTEN_FROM = np.radians(12.0)
"""Ground pitch under a planned foothold above which steps shorten (level ground, stairs' treads and
most rough ground keep their length)."""

SHORTEN_PER_RADIAN = 1.2
"""Share of the step length lost per radian of pitch beyond :data:`SHORTEN_FROM` (17 % at 20 deg):
people shorten their steps on steep slopes, and each step then climbs or drops less."""

SHORTEST_SHARE = 0.4
"""Least share (from 41 deg on): steeper ground is left to :mod:`gait_systems.kernels.safety`'s reach
rule, which shortens further where a step would climb or drop too much."""


def slope_step_share(ground_pitch: Array) -> Array:
    """Share ``(N,)`` of the step length to take onto ground pitched ``ground_pitch`` ``(N,)`` radians."""
    return np.maximum(1.0 - SHORTEN_PER_RADIAN * np.maximum(np.abs(ground_pitch) - SHORTEN_FROM, 0.0),
                      SHORTEST_SHARE)
