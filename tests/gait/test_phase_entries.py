"""Phase entries on hand-built leg rows (issue 21 item 5): what each phase records as it begins, and
that a leg that crossed nothing is left alone (:func:`gait_systems.kernels.legs.enter_phases`)."""

from __future__ import annotations

import numpy as np

from gait_systems.kernels.clock import HEEL_OFF, LOADING, MIDSTANCE
from gait_systems.kernels.frames import apply, yaw_pitch_matrix
from gait_systems.kernels.legs import enter_phases
from gait_systems.kernels.planning import PELVIS_DUE, PLANNED
from gait_systems.pool import WalkerPool

HEEL_OFF_MS = np.array([-0.05, -0.08, 0.0])
"""Ankle to heel of the hand-built foot (model space, m)."""
TOE_OFF_MS = np.array([0.13, -0.07, 0.0])
"""Ankle to toe point."""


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
    return s


def _enter(s: dict[str, np.ndarray], phase: int, crossed: np.ndarray) -> None:
    enter_phases(s, np.full(crossed.shape, phase), crossed, np.full(crossed.shape[0], 1.4))


def test_loading_response_takes_its_foothold_and_asks_for_the_next_plan() -> None:
    s = _rows()
    crossed = np.array([[True, False], [False, True]])
    _enter(s, LOADING, crossed)
    np.testing.assert_array_equal(s["heel_anchor_wf"][crossed], s["foothold_wf"][crossed])
    np.testing.assert_array_equal(s["foot_yaw"][crossed], s["foothold_yaw"][crossed])
    np.testing.assert_allclose(s["land_rel"][crossed], 0.3 - 0.05)
    assert np.all(s["plan_stage"][crossed] == PELVIS_DUE) and np.all(s["plan_stage"][~crossed] == PLANNED)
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


def test_nothing_crossed_changes_nothing() -> None:
    s = _rows()
    before = {k: v.copy() for k, v in s.items()}
    for phase in (LOADING, MIDSTANCE, HEEL_OFF):
        _enter(s, phase, np.zeros((2, 2), dtype=bool))
    assert all(np.array_equal(s[k], before[k]) for k in s)
