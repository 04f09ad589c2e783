"""The step planning's cost benchmark (issue 18 item 3): its fit, its schedule counts and a small run."""

from __future__ import annotations

import pytest

from benchmarks import planning_cost
from gait_systems import processors
from gait_systems.kernels import planning


def test_the_fit_splits_a_call_into_its_fixed_cost_and_its_cost_per_leg() -> None:
    fixed, per_leg = planning_cost.fit_fixed_and_per_leg([(10, 0.0030), (40, 0.0060), (160, 0.0180)])
    assert fixed == pytest.approx(0.002) and per_leg == pytest.approx(1e-4)


def test_the_schedule_counts_frames_by_the_planners_they_call_and_the_legs_planned_in_the_air() -> None:
    calls = [(0, "plan_steps", 4, 0), (1, "plan_swings", 3, 1), (1, "plan_steps", 2, 2),
             (3, "plan_swings", 1, 0)]
    got = planning_cost.schedule(calls, 4)
    assert (got["frames_none"], got["frames_one"], got["frames_both"]) == (1, 2, 1)
    assert got["calls_per_frame"] == 1.0 and got["legs_per_frame"] == 2.5
    assert got["airborne_share"] == pytest.approx(3 / 10)


def test_a_small_crowd_is_counted_replayed_and_the_planners_put_back(capsys: pytest.CaptureFixture) -> None:
    steps, table = planning.plan_steps, processors.PLANNERS
    assert planning_cost.main(["--count", "240", "--frames", "20", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert "planning stage" in out and "frames_one" in out
    for name in ("plan_steps", "plan_swings"):
        assert f"{name}: " in out and "a call +" in out.split(f"{name}: ")[1].splitlines()[0]
    assert planning.plan_steps is steps and processors.PLANNERS is table
