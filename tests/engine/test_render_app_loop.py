"""The fixed-step clock of :mod:`engine.app`: whole steps, catch-up cap, pause, single step, slow motion."""

from __future__ import annotations

import pytest

from engine.app import FixedStepClock

STEP = 1.0 / 60.0


def make_clock(**kwargs):
    calls = []
    return FixedStepClock(process=calls.append, step_s=STEP, **kwargs), calls


def test_runs_whole_steps_and_carries_the_remainder():
    clock, calls = make_clock()
    assert clock.advance(2.5 * STEP) == 2
    assert clock.advance(0.6 * STEP) == 1  # 0.5 carried + 0.6
    assert calls == [STEP] * 3
    assert clock.sim_time == pytest.approx(3 * STEP)


def test_catch_up_is_capped_and_the_backlog_dropped():
    clock, calls = make_clock(max_steps=4)
    assert clock.advance(1.0) == 4
    assert clock.advance(0.5 * STEP) == 0
    assert len(calls) == 4


def test_pause_and_single_step():
    clock, calls = make_clock()
    clock.paused = True
    assert clock.advance(10 * STEP) == 0
    clock.single_step()
    assert len(calls) == 1 and clock.steps == 1


def test_slow_motion_scales_simulated_time():
    clock, calls = make_clock(time_scale=0.25)
    ran = sum(clock.advance(STEP) for _ in range(8))
    assert ran == 2


def test_bad_step_is_refused():
    with pytest.raises(ValueError, match="step_s"):
        FixedStepClock(process=print, step_s=0.0)
