"""Backward steps on the foot turned round (issue 23): the toe takes the heel's part, the heel the ball's.

People walking backward land toe first and roll back onto the front foot's heel (forward walking reversed
in time: Grasso, Bianchi & Lacquaniti 1998), so a snapshot of their double support is a forward walk's.
Planned as forward steps with the body turned round, both feet touched the ground at their far ends (the
rear foot's heel, the front foot's ball): the legs reached them only with the pelvis low (0.72 m above the
flat instead of 0.905, 0.44 m up a 10-degree ramp: ``python -m benchmarks.facing_posture``).

So a leg stepping more backward than sideways (:func:`wants_turn`) walks on a *turned* foot: the foot's
working geometry (the pool's ``heel_off_ms``, ``toe_off_ms``, ``toe_len``, which every stance and swing
kernel reads) is the real foot turned half round about the ankle (:data:`TURN`), its heel at the real
ball, its ball at the real heel, no toes beyond; its yaw is the real one plus pi and its pitch the real one
negated (``Ry(yaw + pi) Rz(-pitch) TURN = Ry(yaw) Rz(pitch)``: the same physical foot). The kernels then
land it on its (working) heel, the real ball, lower it, and roll it onto its (working) ball, the real heel,
as they walk any foot; the real toes lie on the ground while the ball is down and the foot points its toes
down (:func:`toes_on_ground`). A leg changes model only in the air, at the start of its swing
(:func:`turn_foot_round_into`); the pose, the probe and the recordings read the real foot
(:func:`real_foot_angles`, :func:`real_foot_points`), the IK bends the knee toward the real foot's front.
Landing on the toes' tip instead (the whole foot's length), the flat foot lay on the tip-to-heel chord and
its ball sank 6.7 mm into random H = 0.3 ground.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from engine.maths.compiled import jit_inline
from gait_systems.canonical import CANONICAL_INDEX
from gait_systems.kernels.frames import apply, yaw_pitch_into, yaw_pitch_matrix
from gait_systems.kernels.gaits import AIRBORNE, TABLES

Array = np.ndarray

TURN = np.array([-1.0, 1.0, -1.0])
"""The half turn about the vertical (``Ry(pi)``), as a diagonal: a foot-space offset seen from the turned
foot."""

TURN_BELOW = -0.25
"""Cosine of the travel direction from the facing below which a step is taken on the turned foot (about
105 degrees: straight sideways and the forward slants keep the real foot)."""


def wants_turn(travel_yaw: Array) -> Array:
    """Whether steps along ``travel_yaw`` ``(N,)`` (rad, from the facing) are taken on the turned foot."""
    return np.cos(travel_yaw) < TURN_BELOW


def foot_geometry(heel_rest: Array, toe_rest: Array, toe_len_rest: Array, turned: Array
                  ) -> tuple[Array, Array, Array]:
    """Working ``(heel_off, toe_off, toe_len)`` ``(N, 3)``, ``(N, 3)``, ``(N,)`` of feet with rest geometry
    ``heel_rest``, ``toe_rest`` (ankle to heel and to ball, model space) and ``toe_len_rest`` (ball to tip),
    turned round where ``turned`` ``(N,)`` (see the module docstring), else the rest geometry."""
    on = np.asarray(turned, dtype=bool)[:, None]
    return (np.where(on, toe_rest * TURN, heel_rest), np.where(on, heel_rest * TURN, toe_rest),
            np.where(on[:, 0], 0.0, toe_len_rest))


def hold_shift(heel_off: Array, toe_off: Array, yaw: Array, turned: Array) -> Array:
    """Walker-frame ``(x, z)`` ``(N, 2)`` from where the planner would put a real foot's heel to where a foot
    of working geometry ``heel_off``, ``toe_off`` ``(N, 3)`` and yaw ``yaw`` ``(N,)`` has its working heel
    when it stands in that real foot's place: its real heel-to-ball run where ``turned`` ``(N,)``, else 0.
    Footholds of turned feet are moved by it, so that the feet stand where real ones would (anchored at the
    front, two feet toed out fanned from there, and a backward slant's landing toes met the other heel
    2.5 cm off)."""
    run = apply(yaw_pitch_matrix(yaw, np.zeros_like(yaw)), heel_off - toe_off)  # the real heel to ball
    return np.asarray(turned, dtype=float)[:, None] * run[:, ::2]


TOES_DOWN_FROM = 0.25
"""Share of a swing over which a turned foot's real toes come to lie along the ground under it
(:func:`toes_on_ground`), from none: a foot turned round as its swing began, its real heel up, bent its
toes from the real foot's bend to the ground under it at once, 9-11 deg in that frame on H = 0.3 ground
(a walker reversing from walking ahead to backing off at 0.8-1.0 m/s)."""



def toes_down(gait: Array, phase: Array, t: Array) -> Array:
    """``(W, 2)`` the share of :func:`toes_on_ground`'s bend the toes take, legs in phase ``phase`` at
    leg phase time ``t`` ``(W, 2)`` of rows of gait ``gait`` ``(W,)``: 1 in stance, rising from 0 to 1
    over the first :data:`TOES_DOWN_FROM` of a swing."""
    g = gait[:, None]
    start, end = TABLES.phase_starts[g, phase], TABLES.phase_ends[g, phase]
    u = (t - start) / ((end - start) * TOES_DOWN_FROM)
    return np.where(TABLES.foot[g, phase] == AIRBORNE, np.minimum(u, 1.0), 1.0)


def toes_on_ground(toe_bend: Array, pitch: Array, ground_pitch: Array, turned: Array,
                   down: Callable[[], Array]) -> Array:
    """Toe bend ``(W, 2)`` (radians, up from the foot) of feet of working ``pitch`` over ground of working
    ``ground_pitch``: a turned foot (``turned`` 1) pointing its real toes down, its working toes up, bends
    them up by as much, to lie on the ground (people land backward on the ball with the toes flat), at least
    its ``toe_bend``; a real foot's ``toe_bend`` as it is. ``down()``: ``(W, 2)`` how much of that the toes
    take (:func:`toes_down`; called only with a foot turned)."""
    on = np.asarray(turned) != 0.0
    if not np.any(on):  # (every frame, for every walker: most walk on their real feet)
        return toe_bend
    return np.where(on, np.maximum(toe_bend, (pitch - ground_pitch) * down()), toe_bend)


def real_foot_angles(yaw: Array, pitch: Array, toe_bend: Array, turned: Array) -> tuple[Array, Array, Array]:
    """The real foot's yaw, pitch and toe bend (``(...)`` each, radians) of working ones: a turned foot's
    yaw less pi, its pitch negated (its toes bend as the working foot's: only through a swing that began
    on the real foot, the turned foot having none to bend). With no foot turned, the arrays themselves
    (the pose reads these every frame)."""
    on = np.asarray(turned) != 0.0
    if not np.any(on):
        return yaw, pitch, toe_bend
    return np.where(on, yaw - math.pi, yaw), np.where(on, -pitch, pitch), np.broadcast_to(toe_bend, on.shape)


def real_foot_points(heel_wf: Array, toe_wf: Array, ankle_wf: Array, yaw: Array, pitch: Array,
                     heel_rest: Array, toe_rest: Array, turned: Array) -> tuple[Array, Array]:
    """The real heel and ball ``(..., 3)`` of feet whose working points are ``heel_wf``, ``toe_wf``: as they
    are where the foot is not turned, else the rest offsets from the ankle ``ankle_wf`` turned by the real
    yaw and pitch (``yaw``, ``pitch``: :func:`real_foot_angles`')."""
    rot = yaw_pitch_matrix(yaw, pitch)
    on = (np.asarray(turned) != 0.0)[..., None]
    return (np.where(on, ankle_wf + apply(rot, heel_rest), heel_wf),
            np.where(on, ankle_wf + apply(rot, toe_rest), toe_wf))


@jit_inline
def turn_foot_round_into(yaw: float, pitch: float, into_turned: bool, heel_rest: Array, toe_rest: Array,
                         toe_len_rest: float, heel_off: Array, toe_off: Array,
                         rot: Array) -> tuple[float, float, float]:
    """A foot in the air of working ``yaw``, ``pitch`` changes model: turned round (``into_turned``) or back
    to the real foot. Writes its new working geometry into ``heel_off``, ``toe_off`` ``(3,)`` and the new
    yaw-pitch matrix into ``rot``; returns ``(yaw, pitch, toe_len)`` of the same physical foot in the new
    model."""
    yaw = yaw + math.pi if into_turned else yaw - math.pi
    pitch = -pitch
    for c in range(3):
        heel_off[c] = toe_rest[c] * TURN[c] if into_turned else heel_rest[c]
        toe_off[c] = heel_rest[c] * TURN[c] if into_turned else toe_rest[c]
    yaw_pitch_into(yaw, pitch, rot)
    return yaw, pitch, 0.0 if into_turned else toe_len_rest


_ANKLES = np.array([CANONICAL_INDEX["foot.L"], CANONICAL_INDEX["foot.R"]])


def real_heel_toe(a: dict[str, Array], rows: Array) -> tuple[Array, Array]:
    """The real heels and balls ``(N, 2, 3)`` (walker frame) of pool rows ``rows`` of the pool arrays ``a``
    (:func:`real_foot_points` of their working points and pose): what the probe and recordings report."""
    turned = a["foot_turned"][rows]
    if not np.any(turned):
        return a["heel_wf"][rows], a["toe_wf"][rows]
    yaw, pitch, _ = real_foot_angles(a["foot_yaw"][rows], a["foot_pitch"][rows], 0.0, turned)
    return real_foot_points(a["heel_wf"][rows], a["toe_wf"][rows], a["joint_pos_wf"][rows][:, _ANKLES], yaw,
                            pitch, a["heel_rest_ms"][rows], a["toe_rest_ms"][rows], turned)
