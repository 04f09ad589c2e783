"""export_motion bakes in a scratch copy of the world: the clip equals the bake of running the world
itself forward, and the game's walkers, clock, processors and footstep events are left as they were."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.app import ProcessorTimer
from engine.terrain import midpoint_displacement_profile
from gait_systems.lod import LodSettings

FPS = 30
SECONDS = 2.0


class CountingProcessor(esper.Processor):
    """A game's own processor: counts its calls."""

    def __init__(self) -> None:
        self.calls = 0

    def process(self, dt: float) -> None:
        self.calls += 1


def _game(name: str, model, lod: bool) -> tuple[int, CountingProcessor]:
    """A small game world: rough ground, four walkers (one exported, one on a looping path beside it,
    one steered, one free), a processor of its own; 30 frames played."""
    esper.switch_world(name)
    gs.install_gait_systems(midpoint_displacement_profile(roughness_h=0.3, seed=5))
    exported = gs.spawn_walker(model, gs.presets["brisk"], position=(0.0, 0.0))
    pathed = gs.spawn_walker(model, position=(1.0, 0.6))
    esper.add_component(pathed, gs.PathFollower(waypoints=[(4.0, 0.0), (4.0, 2.0), (0.0, 1.0)], loop=True))
    steered = gs.spawn_walker(model, gs.presets["elderly"], position=(-1.0, -1.5), heading=0.4)
    esper.add_component(steered, gs.WalkIntent(heading=-0.2))
    gs.spawn_walker(model, position=(-3.0, 2.5))
    counter = CountingProcessor()
    esper.add_processor(counter, priority=0)
    if lod:
        gs.set_lod(LodSettings(near_distance=2.0), listener=(0.0, 0.0))
    for _ in range(30):
        esper.process(1 / 60)
    return exported, counter


def _state() -> dict:
    gait = gs.gait_world()
    pool = gait.pool
    state = {f"pool.{k}": v[:pool.count].copy() for k, v in pool.a.items()}
    state["time"] = pool.time
    state["poses"] = [(b.entities.copy(), b.joint_ws.copy()) for b in gait.poses]
    state["path index"] = [c.index for _, c in esper.get_component(gs.PathFollower)]
    return state


@pytest.mark.parametrize("lod", [False, True], ids=["full", "lod"])
def test_export_equals_running_the_world_and_leaves_it_untouched(tmp_path, adult_model, lod: bool) -> None:
    try:
        entity, reference_counter = _game("export-reference", adult_model, lod)
        reference = [gs.walker_poses()]  # the old bake: the world itself run forward
        for _ in range(round(SECONDS * FPS)):
            esper.process(1 / FPS)
            reference.append(gs.walker_poses())
        baked = np.stack([np.asarray(b.joint_ws[np.nonzero(b.entities == entity)[0][0]], dtype=float)
                          for poses in reference for b in poses if entity in b.entities])

        entity, counter = _game("export-scratch", adult_model, lod)
        timer = ProcessorTimer([esper.get_processor(gs.GaitSystem), counter])  # as a game times them
        queue = gs.footstep_queue()
        before = _state()
        calls, timed = counter.calls, dict(timer.last_ms)
        motion = gs.export_motion(entity, tmp_path / "walk.glb", seconds=SECONDS, fps=FPS)
        assert esper.current_world == "export-scratch"
        assert np.array_equal(motion.joint_ws, baked)  # today's bake, to the last bit
        after = _state()
        assert after.keys() == before.keys()
        for key, value in before.items():
            if key == "poses":
                for (e0, j0), (e1, j1) in zip(value, after[key], strict=True):
                    assert np.array_equal(e0, e1) and np.array_equal(j0, j1)
            else:
                assert np.array_equal(value, after[key]), key
        assert counter.calls == calls and timer.last_ms == timed  # no processor of the game ran
        assert len(queue) == 0  # no footstep event of the bake reached the game
        assert not [w for w in esper.list_worlds() if w.startswith("__gait_scratch")]
        esper.process(1 / FPS)  # the game goes on from where it was
        assert gs.gait_world().pool.time == pytest.approx(before["time"] + 1 / FPS)
        assert reference_counter.calls > 0
    finally:
        esper.switch_world("default")
        for name in ("export-reference", "export-scratch"):
            esper.delete_world(name)


def test_export_of_a_bad_walker_leaves_no_scratch_world(tmp_path, flat_world, adult_model) -> None:
    gs.spawn_walker(adult_model)
    with pytest.raises(ValueError, match="not a walker"):
        gs.export_motion(99, tmp_path / "walk.glb", seconds=1.0)
    assert not [w for w in esper.list_worlds() if w.startswith("__gait_scratch")]
