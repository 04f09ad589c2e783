"""walker_transforms(): every walker's root, heading, speed, cycle and phases agree with probe()."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from gait_systems.kernels.clock import PHASE_NAMES
from tests.gait.conftest import canonical_model


def test_transforms_match_probe_for_two_models_and_a_turning_walker(flat_world, adult_model) -> None:
    child = canonical_model(1.2)
    walkers = [gs.spawn_walker(adult_model if k % 2 else child, gs.presets["brisk" if k % 3 else "normal"],
                               position=(0.0, 3.0 * k), heading=0.3 * k) for k in range(6)]
    esper.add_component(walkers[2], gs.WalkIntent(heading=1.5))  # its body turns toward it
    gs.despawn_walker(walkers.pop(0))  # a row moved: the arrays follow the pool
    for _ in range(100):
        esper.process(1 / 60)
    got = gs.walker_transforms()
    assert sorted(int(e) for e in got.entities) == sorted(walkers)
    assert got.root_ws.shape == (5, 3) and got.phase.shape == (5, 2) and got.contact.dtype == bool
    for e in walkers:
        row, snap = got.row(e), gs.probe(e)
        assert np.allclose(got.root_ws[row], snap.root_ws, atol=1e-9)
        assert got.heading[row] == pytest.approx(snap.heading, abs=1e-12)
        assert tuple(PHASE_NAMES[k] for k in got.phase[row]) == tuple(name for name, _ in snap.phase)
        assert np.array_equal(got.contact[row], snap.contact)
        assert 0.0 <= got.cycle[row] < 1.0
        assert got.cycle[row] == pytest.approx(snap.phase[0][1], abs=1e-9)  # the left leg's time
    assert np.all((got.speed > 0.8) & (got.speed < 2.0))
    with pytest.raises(ValueError, match="not a walker"):
        got.row(10_000)


def test_speed_is_the_walking_speed_and_arrays_are_copies(flat_world, adult_model) -> None:
    e = gs.spawn_walker(adult_model)
    for _ in range(180):
        esper.process(1 / 60)
    cycle_s = flat_world.pool.a["cycle_s"][0]
    before = gs.walker_transforms()
    frames = round(2 * cycle_s * 60)
    for _ in range(frames):
        esper.process(1 / 60)
    after = gs.walker_transforms()
    walked = (after.root_ws[0, 0] - before.root_ws[0, 0]) / (frames / 60)
    assert before.speed[0] == pytest.approx(walked, rel=0.02)
    assert before.root_ws[0, 0] != after.root_ws[0, 0]  # the first result did not change
    esper.add_component(e, gs.WalkIntent(speed=0.0))  # stop: the speed falls to 0
    for _ in range(240):
        esper.process(1 / 60)
    stopped = gs.walker_transforms()
    assert stopped.speed[0] == pytest.approx(0.0, abs=1e-6) and np.all(stopped.contact[0])


def test_no_walkers_gives_empty_arrays(flat_world) -> None:
    got = gs.walker_transforms()
    assert got.entities.shape == (0,) and got.root_ws.shape == (0, 3)
