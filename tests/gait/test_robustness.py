"""Random parameters anywhere in their ranges, odd time steps, spawns and despawns: always finite."""

from __future__ import annotations

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import midpoint_displacement_profile

from .conftest import canonical_model


def test_random_walkers_parameters_and_time_steps_stay_finite() -> None:
    rng = np.random.default_rng(0)
    esper.switch_world("test-robustness")
    gs.install_gait_systems(midpoint_displacement_profile(0.1, 3))
    models = [canonical_model(1.75), canonical_model(1.1, random_rest=True), canonical_model(1.95)]
    names = list(gs.presets)
    ranges = gs.param_ranges()

    def spawn(i: int) -> int:
        return gs.spawn_walker(models[i % 3], gs.presets[names[i % 6]],
                               position=tuple(rng.uniform(-3, 3, 2)), heading=float(rng.uniform(-3, 3)))

    walkers = [spawn(i) for i in range(12)]
    for frame in range(400):
        dt = float(rng.choice([1 / 60, 1 / 30, 0.0, 0.2])) if frame % 37 == 0 else 1 / 60
        esper.process(dt)
        if frame % 25 == 0:
            params = gs.GaitParams(**{k: float(rng.uniform(*r)) for k, r in ranges.items()})
            gs.set_params(walkers[int(rng.integers(len(walkers)))], params)
        if frame % 90 == 45:
            gs.despawn_walker(walkers.pop(int(rng.integers(len(walkers)))))
            walkers.append(spawn(frame))
        for batch in gs.walker_poses():
            assert np.all(np.isfinite(batch.joint_ws)), frame
    assert sorted(int(e) for b in gs.walker_poses() for e in b.entities) == sorted(walkers)
    esper.switch_world("default")
    esper.delete_world("test-robustness")
