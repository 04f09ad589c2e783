"""Gait clock: sub-steps, phases, boundaries, half-cycle offset."""

from __future__ import annotations

import numpy as np
import pytest

from gait_systems.kernels.clock import (
    HEEL_OFF,
    LOADING,
    MAX_SUBSTEP,
    MIDSTANCE,
    PHASE_ENDS,
    PHASE_STARTS,
    SHORTEST_PHASE,
    SWING,
    advance_phase,
    longest_substep,
    phase_of,
    split_time_step,
)


def test_split_time_step() -> None:
    assert split_time_step(0.0) == []
    assert split_time_step(1 / 60) == [1 / 60]
    parts = split_time_step(0.25)
    assert len(parts) == 7 and max(parts) <= MAX_SUBSTEP and np.isclose(sum(parts), 0.25)
    for bad in (-1e-3, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="dt"):
            split_time_step(bad)
    assert split_time_step(0.5, 0.025) == [0.025] * 20


def test_a_sub_step_crosses_at_most_one_phase_boundary_in_every_gait() -> None:
    """The sub-step is shorter than each row's quickest phase: the sprint's landing at a 0.6 s cycle takes
    0.03 s, less than the 0.04 s cap."""
    gait = np.array([0, 1, 2])
    assert longest_substep(np.array([1.1, 0.7, 0.6]), gait) == pytest.approx(SHORTEST_PHASE[2] * 0.6)
    assert SHORTEST_PHASE[2] * 0.6 < MAX_SUBSTEP
    assert longest_substep(np.array([1.1]), np.array([0])) == MAX_SUBSTEP
    assert longest_substep(np.zeros(0), np.zeros(0, dtype=np.int64)) == MAX_SUBSTEP


def test_phases_and_boundaries() -> None:
    """Each phase runs from its PHASE_STARTS entry up to the next one's (swing up to 1), in the spec's
    order; toe off and heel-off where the table's note puts them."""
    order = [LOADING, MIDSTANCE, HEEL_OFF, SWING]
    assert PHASE_STARTS[0] == 0.0 and np.all(np.diff(PHASE_STARTS) > 0.0)
    assert np.array_equal(PHASE_ENDS, np.append(PHASE_STARTS[1:], 1.0))
    for p in order:
        start, end = PHASE_STARTS[p], PHASE_ENDS[p]
        inside = np.array([start, 0.5 * (start + end), np.nextafter(end, start)])
        assert phase_of(inside).tolist() == [p] * 3, p
    assert phase_of(np.array([0.999])).tolist() == [SWING]
    # toe off at 0.60: stance 64.2 - 3.5 v % at 1.3 m/s (Kirtley et al.); heel-off from people's first
    # heel rise, 22-25 % of the cycle
    assert np.isclose(PHASE_STARTS[SWING], (64.2 - 3.5 * 1.3) / 100.0, atol=0.005)
    assert 0.22 <= PHASE_STARTS[HEEL_OFF] <= 0.25


def test_advance_reports_crossings_and_wraps_with_right_leg_half_a_cycle_later() -> None:
    tau = np.array([0.095, 0.99, PHASE_STARTS[HEEL_OFF] - 0.01])  # the last 0.01 before heel-off
    tau_new, t_old, t_new, phase, crossed = advance_phase(tau, np.full(3, 0.03), np.zeros(3, dtype=np.int8))
    assert np.allclose(tau_new, tau + 0.03)
    assert np.allclose(t_new[:, 1], np.mod(t_new[:, 0] + 0.5, 1.0))
    assert crossed[0].tolist() == [True, True]  # left enters mid-stance, right (0.595 -> 0.625) swing
    assert phase[0].tolist() == [MIDSTANCE, SWING]
    assert t_new[1, 0] < 0.05 and phase[1, 0] == LOADING and crossed[1, 0]  # wrap 0.99 -> 0.02
    assert phase[2, 0] == HEEL_OFF and crossed[2, 0]
    assert np.allclose(t_old[:, 0], tau % 1.0)
