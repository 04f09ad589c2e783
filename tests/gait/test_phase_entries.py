"""Phase entries on hand-built leg rows (issue 21 item 5): what each phase records as it begins, and
that a leg that crossed nothing is left alone (:func:`gait_systems.kernels.legs.enter_phases`)."""

from __future__ import annotations

import numpy as np

from gait_systems.kernels import gait_shape
from gait_systems.kernels.clock import HEEL_OFF, LOADING, MIDSTANCE, PHASE_ENDS, SWING
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.heel_off import BALL_LIFT, heel_off_base
from gait_systems.kernels.legs import enter_phases
from gait_systems.kernels.planning import PLANNED, start_swings_from_feet
from gait_systems.pool import WalkerPool

HEEL_OFF_MS = np.array([-0.05, -0.08, 0.0])
"""Ankle to heel of the hand-built foot (model space, m)."""
TOE_OFF_MS = np.array([0.13, -0.07, 0.0])
"""Ankle to toe point."""
THIGH, SHIN, TOE_LEN = 0.45, 0.42, 0.075
"""Leg bones and the toes' length beyond the toe point (m)."""
STEP_DT = 1 / 60
"""The rows' sub-step (s)."""


def _rows(walkers: int = 2) -> dict[str, np.ndarray]:
    pool = WalkerPool()
    for _ in range(walkers):
        pool.allocate()
    s = {k: pool.view(k) for k in pool.a}
    s["heel_off_ms"][:] = HEEL_OFF_MS
    s["toe_off_ms"][:] = TOE_OFF_MS
    s["foothold_wf"][:] = [[1.0, 0.2, -0.1], [1.7, 0.25, 0.1]]
    s["foothold_yaw"][:] = [0.1, -0.1]
    s["ground_pitch"][:] = 0.05
    s["swing_rotation"][..., -1, 1] = 0.3  # the landing pitch the swing ends with
    s["plan_stage"][:] = PLANNED
    s["thigh_len"][:], s["shin_len"][:], s["toe_len"][:] = THIGH, SHIN, TOE_LEN
    s["cycle_s"][:] = 1.1
    return s


def _hips_over_footholds(s: dict[str, np.ndarray], height: float) -> np.ndarray:
    """Hips ``(W, 2, 3)`` ``height`` m straight above each leg's foothold."""
    return s["foothold_wf"] + np.array([0.0, height, 0.0])


def _enter(s: dict[str, np.ndarray], phase: int, crossed: np.ndarray, hips: np.ndarray | None = None,
           base: float | None = None) -> None:
    """Enter ``phase`` on the ``crossed`` legs; ``base``: the least heel rise the planning stage gives a
    heel-off beginning (its one writer, ``ho_base``)."""
    w = crossed.shape[0]
    hips = _hips_over_footholds(s, 0.85) if hips is None else hips
    if base is not None:
        s["ho_base"][crossed] = base
    enter_phases(s, np.full(crossed.shape, phase), crossed, hips, np.full(w, STEP_DT))


def test_loading_response_takes_its_foothold_and_the_landing_angle() -> None:
    s = _rows()
    crossed = np.array([[True, False], [False, True]])
    _enter(s, LOADING, crossed)
    np.testing.assert_array_equal(s["heel_anchor_wf"][crossed], s["foothold_wf"][crossed])
    np.testing.assert_array_equal(s["foot_yaw"][crossed], s["foothold_yaw"][crossed])
    np.testing.assert_allclose(s["land_rel"][crossed], 0.3 - 0.05)
    assert np.all(s["plan_stage"] == PLANNED)  # the planning stage marks the next step due (its column)
    assert np.all(s["heel_anchor_wf"][~crossed] == 0.0)  # the legs that crossed nothing: untouched


def test_mid_stance_puts_the_ankle_where_the_flat_foot_keeps_its_heel() -> None:
    s = _rows()
    crossed = np.ones((2, 2), dtype=bool)
    _enter(s, LOADING, crossed)
    _enter(s, MIDSTANCE, crossed)
    rot = yaw_pitch_matrix(s["foot_yaw"], s["ground_pitch"])
    heel = s["ankle_anchor_wf"] + apply(rot, s["heel_off_ms"])
    np.testing.assert_allclose(heel, s["heel_anchor_wf"], atol=1e-12)
    np.testing.assert_array_equal(s["anchor_pitch"], s["ground_pitch"])


def test_heel_off_pins_the_toes_no_lower_than_the_ground() -> None:
    s = _rows()
    crossed = np.ones((2, 2), dtype=bool)
    _enter(s, LOADING, crossed)
    _enter(s, MIDSTANCE, crossed)
    s["ground_toe_y"][:] = [[-1.0, -1.0], [5.0, -1.0]]  # walker 1's left toe stands under the ground
    _enter(s, HEEL_OFF, crossed)
    rot = yaw_pitch_matrix(s["foot_yaw"], s["anchor_pitch"])
    toe = s["ankle_anchor_wf"] + apply(rot, s["toe_off_ms"])
    above = np.array([[True, True], [False, True]])
    np.testing.assert_allclose(s["toe_anchor_wf"][above], toe[above], atol=1e-12)
    np.testing.assert_allclose(s["toe_anchor_wf"][1, 0, [0, 2]], toe[1, 0, [0, 2]], atol=1e-12)
    assert s["toe_anchor_wf"][1, 0, 1] == 5.0


def test_heel_off_records_the_knee_it_starts_from_and_its_least_rise_whatever_the_hips() -> None:
    """Heel-off keeps the knee's flexion as it begins (its knee course eases from it), starts with the
    heel down and takes the least rise handed in; the hips are not read until the heel rises."""
    states = []
    for height in (0.5, 0.85, 2.0):  # a crouched, a standing and an unreachable pelvis
        s = _rows()
        crossed = np.array([[True, True], [False, True]])
        s["knee_flex"][:] = [[0.1, 0.2], [0.3, 0.4]]
        s["ho_lift"][:] = 0.7  # what the previous heel-off left
        _enter(s, LOADING, crossed)
        _enter(s, MIDSTANCE, crossed)
        _enter(s, HEEL_OFF, crossed, _hips_over_footholds(s, height), base=0.9)
        np.testing.assert_array_equal(s["ho_knee0"][crossed], s["knee_flex"][crossed])
        assert np.all(s["ho_lift"][crossed] == 0.0) and np.all(s["ho_base"][crossed] == 0.9)
        assert s["ho_knee0"][1, 0] == 0.0 and s["ho_lift"][1, 0] == 0.7  # crossed nothing: untouched
        states.append(s)
    for other in states[1:]:
        assert all(np.array_equal(states[0][k], other[k]) for k in states[0])


def _at_toe_off(lift: float, late: float) -> dict[str, np.ndarray]:
    """Rows in heel-off raised ``lift`` rad, their legs ``late`` s past toe off at the sub-step's end."""
    s = _rows()
    crossed = np.ones((2, 2), dtype=bool)
    _enter(s, LOADING, crossed)
    _enter(s, MIDSTANCE, crossed)
    _enter(s, HEEL_OFF, crossed, base=float(heel_off_base(0.7, THIGH + SHIN, np.linalg.norm(TOE_OFF_MS))))
    s["ho_lift"][:] = lift
    s["t"][:] = PHASE_ENDS[HEEL_OFF] + late / s["cycle_s"][:, None]
    return s


def test_the_swing_starts_from_the_heel_off_foot_carried_to_toe_off_at_its_rate() -> None:
    """The hips far beyond reach ask the heel-off heel to rise all it can: over the part of the sub-step
    before toe off it rises by the shape table's ``lift_rate``, no more, about the pinned ball (toes flat
    on the ground), and the swing's curves start from that foot; a leg that reached toe off as its
    sub-step began keeps the rise it had."""
    lift, late = 0.3, 0.25 * STEP_DT
    rate = gait_shape.value(gait_shape.LIFT_RATE)
    heels = []
    for delay, rise in ((late, rate * (STEP_DT - late)), (STEP_DT, 0.0)):
        s = _at_toe_off(lift, delay)
        planned = s["swing_height"].copy(), s["swing_rotation"].copy()
        _enter(s, SWING, np.ones((2, 2), dtype=bool), _hips_over_footholds(s, 3.0))
        # the legs fly the planned curves moved to the foot; the planning stage moves its own next
        assert np.all(s["swings"] == 1) and np.array_equal(s["swing_height"], planned[0]) \
            and np.array_equal(s["swing_rotation"], planned[1])
        start_swings_from_feet(s)
        assert np.all(s["swings_started"] == 1)
        assert lift + rise < BALL_LIFT  # about the ball alone: the toes stay flat, the toe point pinned
        pitch = s["anchor_pitch"] - (lift + rise)
        np.testing.assert_allclose(s["swing_rotation"][..., 0, 1], pitch, atol=1e-12)
        np.testing.assert_allclose(s["swing_toe_bend"], lift + rise, atol=1e-12)
        rot = yaw_pitch_matrix(s["foot_yaw"], pitch)
        toe = s["swing_start_wf"] + apply(rot, s["toe_off_ms"] - s["heel_off_ms"])
        np.testing.assert_allclose(toe, s["toe_anchor_wf"], atol=1e-12)
        assert np.all(s["swing_ground_y"] == s["heel_anchor_wf"][..., 1])
        np.testing.assert_allclose(s["swing_height"][..., 0, 1],
                                   s["swing_start_wf"][..., 1] - s["swing_ground_y"], atol=1e-12)
        heels.append(s["swing_start_wf"][..., 1])
    assert np.all(heels[0] > heels[1])


def test_nothing_crossed_changes_nothing() -> None:
    s = _rows()
    before = {k: v.copy() for k, v in s.items()}
    for phase in (LOADING, MIDSTANCE, HEEL_OFF, SWING):
        _enter(s, phase, np.zeros((2, 2), dtype=bool))
    assert all(np.array_equal(s[k], before[k]) for k in s)
