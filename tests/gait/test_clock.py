"""Gait clock: sub-steps, phases, boundaries, half-cycle offset."""

from __future__ import annotations

import numpy as np
import pytest

from gait_systems.kernels.clock import (
    HEEL_OFF,
    LOADING,
    MAX_SUBSTEP,
    MIDSTANCE,
    SWING,
    advance_phase,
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


def test_phases_and_boundaries() -> None:
    t = np.array([0.0, 0.1199, 0.12, 0.30, 0.31, 0.59, 0.60, 0.999])
    assert phase_of(t).tolist() == [LOADING, LOADING, MIDSTANCE, MIDSTANCE, HEEL_OFF, HEEL_OFF, SWING, SWING]


def test_advance_reports_crossings_and_wraps_with_right_leg_half_a_cycle_later() -> None:
    tau = np.array([0.095, 0.99, 0.30])
    tau_new, t_old, t_new, phase, crossed = advance_phase(tau, np.full(3, 0.03))
    assert np.allclose(tau_new, tau + 0.03)
    assert np.allclose(t_new[:, 1], np.mod(t_new[:, 0] + 0.5, 1.0))
    assert crossed[0].tolist() == [True, True]  # left enters mid-stance, right (0.595 -> 0.625) swing
    assert phase[0].tolist() == [MIDSTANCE, SWING]
    assert t_new[1, 0] < 0.05 and phase[1, 0] == LOADING and crossed[1, 0]  # wrap 0.99 -> 0.02
    assert phase[2, 0] == HEEL_OFF and crossed[2, 0]
    assert np.allclose(t_old[:, 0], tau % 1.0)
