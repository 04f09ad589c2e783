"""Short soak and spawn/despawn churn (the full hour: ``python -m benchmarks.soak --hours 1``)."""

from __future__ import annotations

import pytest

from benchmarks.soak import LIMITS, run_soak, spawn_cycles
from tests.gait.conftest import canonical_model

HOLDING = [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13]
"""Seeds of 1-13 that hold."""

FAILING = {10: "a sprint spawned at a 2.37 s cycle lands its leg straight at a 0.9 s cycle with 1.59 m steps "
                "and slides a planted heel 38 mm",
           12: "a run at a 1.22 s cycle, past its table's longest, slides a planted heel 38 mm"}
"""Seeds of 1-13 that do not hold today, and why: the run's known cycle gap (issue 22), kept in the suite
as strict failures so that a change fixing one says so, and a change breaking a holding one fails."""


@pytest.mark.parametrize("seed", HOLDING + [
    pytest.param(seed, marks=pytest.mark.xfail(strict=True, reason=why)) for seed, why in FAILING.items()])
def test_short_soak_with_random_parameters_stays_on_the_ground(seed: int) -> None:
    """Ten walkers on the soak's hills for 8 s, half of them given new random parameters each second. At
    seeds 4 and 5 a sprinter switched to the run with both feet in the air and planned a step anew in
    flight (toes 107 mm into the ground), and a fast walk's pelvis ran on past a run's shorter steps
    (planted heels sliding 60-191 mm a frame): ``kernels/gait_switch.py``. Seed 2 holds since the dash
    (``kernels/gaits.py``) took the runs from 5 m/s; seed 12 held from then until the fast walk's table
    (issue 16) changed its walkers' course (a run at a 1.22 s cycle slides a heel 38 mm). Seeds 3, 6 and 9
    hold since a switch between two running tables waits for the cycle to be the new table's
    (``kernels/gait_switch.py``). Not every seed holds (:data:`FAILING`): of seeds 1-40, 10, 15, 18, 19
    each have one walker (a run or a sprint with parameters drawn each on its own, at a cycle past its
    table's as the clock's comes down from a walk's) sliding a planted heel or sinking; seeds 41-140, 17
    of 100."""
    result = run_soak(canonical_model(1.75), walkers=10, seconds=8.0, seed=seed)
    w = result.watch
    assert w.frames > 400 and result.param_changes > 25
    assert w.non_finite is None, w.non_finite
    assert w.penetration < LIMITS["penetration_m"], w
    assert w.planted_drift < LIMITS["planted_drift_m"], w


def test_spawning_and_despawning_leaves_memory_and_pool_flat() -> None:
    first, last, cap_first, cap_last = spawn_cycles(canonical_model(1.75), cycles=1500, alive=5)
    assert cap_last == cap_first, "the pool reuses its rows"
    assert last - first < 0.5, f"traced memory grew {last - first:.2f} MB over 1350 spawn/despawn cycles"
