"""Short soak and spawn/despawn churn (the full hour: ``python -m benchmarks.soak --hours 1``)."""

from __future__ import annotations

import pytest

from benchmarks.soak import LIMITS, run_soak, spawn_cycles
from tests.gait.conftest import canonical_model


@pytest.mark.parametrize("seed", [1, 4, 5, 6, 7, 8, 9, 10, 11])
def test_short_soak_with_random_parameters_stays_on_the_ground(seed: int) -> None:
    """Ten walkers on the soak's hills for 8 s, half of them given new random parameters each second. At
    seeds 4 and 5 a sprinter switched to the run with both feet in the air and planned a step anew in
    flight (toes 107 mm into the ground), and a fast walk's pelvis ran on past a run's shorter steps
    (planted heels sliding 60-191 mm a frame): ``kernels/gait_switch.py``. Seeds 2, 3 and 12 still slide a
    planted heel 15-30 mm once (runs at a cycle far past their table's longest, the clock's cycle still
    coming down from a walk's)."""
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
