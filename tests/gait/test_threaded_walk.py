"""The opt-in threaded mode (gs.set_threads) walks exactly as one thread: every kernel made with
``jit_threaded`` splits its rows among threads, each row worked out as on one thread."""

from __future__ import annotations

import esper
import numba
import numpy as np
import pytest

import gait_systems as gs
from engine.maths import compiled
from engine.terrain import hills_heightfield
from tests.gait.conftest import canonical_model

FRAMES = 100


def _crowd_walk() -> dict[str, np.ndarray]:
    """Every pool column after :data:`FRAMES` frames of a mixed crowd on hills: walkers of every preset
    and runners, steered round each other toward points or along loops, some facing away from where
    they go (side and back steps)."""
    esper.switch_world("threads")
    try:
        gs.install_gait_systems(hills_heightfield((40.0, 40.0), 1.0, roughness=0.8, seed=8, amplitude=1.0,
                                                  origin=(-20.0, -20.0)))
        model = canonical_model()
        rng = np.random.default_rng(7)
        kinds = [*gs.presets.values(), *gs.run_presets.values()]
        for i in range(36):
            start = tuple(map(float, rng.uniform(-4.0, 4.0, 2)))
            e = gs.spawn_walker(model, kinds[i % len(kinds)], position=start,
                                heading=float(rng.uniform(-np.pi, np.pi)))
            points = [tuple(map(float, p)) for p in rng.uniform(-6.0, 6.0, (3, 2))]
            if i % 3 == 0:
                esper.add_component(e, gs.PathFollower(waypoints=points, loop=True))
            else:
                intent = gs.WalkIntent(target=points[0])
                if i % 3 == 2:
                    intent.facing = float(rng.uniform(-np.pi, np.pi))
                esper.add_component(e, intent)
        for _ in range(FRAMES):
            esper.process(1 / 60)
        pool = gs.gait_world().pool
        return {name: np.array(pool.view(name)) for name in pool.a}
    finally:
        esper.switch_world("default")
        esper.delete_world("threads")


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="a one-core machine has no threaded mode")
def test_the_threaded_walk_is_the_walk_of_one_thread_bit_for_bit() -> None:
    one = _crowd_walk()
    try:
        gs.set_threads(2)
        two = _crowd_walk()
    finally:
        gs.set_threads(1)
    assert one.keys() == two.keys()
    differ = [name for name in one if not np.array_equal(one[name], two[name], equal_nan=True)]
    assert not differ, f"columns that differ on two threads: {differ}"
    assert np.ptp(one["origin_ws"][:, 0]) > 1.0  # (the crowd walked)
    # the walk went through the threaded kernels (each compiled its threaded version when first called)
    unused = [k.__qualname__ for k in compiled.THREADED if not k.threaded]
    assert not unused, f"threaded kernels the walk never ran threaded: {unused}"
