"""The public entry points: install, spawn, poses, probe, events, parameters."""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile, stairs_profile
from gait_systems.canonical import CANONICAL_JOINTS
from gait_systems.processors import (
    GAIT_PIPELINE,
    GaitClockProcessor,
    LegsProcessor,
    PelvisProcessor,
    PoseProcessor,
    SteeringProcessor,
    StepPlanningProcessor,
    TerrainQueryProcessor,
    UpperBodyProcessor,
)


@pytest.fixture
def world(request: pytest.FixtureRequest):
    """A fresh esper world with the gait systems on flat ground."""
    name = f"test-{request.node.name}"
    esper.switch_world(name)
    gait = gs.install_gait_systems(flat_profile())
    yield gait
    esper.switch_world("default")
    esper.delete_world(name)


def test_pipeline_order_is_declared_once_and_installed(world) -> None:
    assert list(GAIT_PIPELINE) == [
        GaitClockProcessor, SteeringProcessor, TerrainQueryProcessor, StepPlanningProcessor, PelvisProcessor,
        LegsProcessor, UpperBodyProcessor, PoseProcessor]
    assert [type(s) for s in world.stages] == list(GAIT_PIPELINE)
    system = esper.get_processor(gs.GaitSystem)
    assert system is not None and system.gait is world and system.priority == gs.GAIT_PRIORITY
    with pytest.raises(ValueError, match="GAIT_PIPELINE"):
        gs.GaitSystem(_world_with(world, world.stages[::-1]))


def _world_with(gait: gs.GaitWorld, stages: list) -> gs.GaitWorld:
    other = gs.GaitWorld(gait.terrain)
    other.stages = stages
    return other


def test_a_games_processors_see_whole_frames_before_or_after_the_walk(world, adult_model) -> None:
    """A frame of 0.1 s is three sub-steps: a processor above GAIT_PRIORITY sees it before any of them,
    one below after all, each once a frame; every stage's time is summed over the sub-steps."""
    gs.spawn_walker(adult_model)
    seen: list[tuple[str, float, int]] = []

    class Watch(esper.Processor):
        def __init__(self, name: str) -> None:
            self.name = name

        def process(self, dt: float) -> None:
            seen.append((self.name, world.pool.time))

    esper.add_processor(Watch("before"), priority=gs.GAIT_PRIORITY + 1)
    esper.add_processor(Watch("after"), priority=gs.GAIT_PRIORITY - 1)
    calls = []
    clock = world.stages[0]
    step = clock.step
    clock.step = lambda: (calls.append(world.pool.sub_dt), step())[1]
    for _ in range(2):
        esper.process(0.1)
    assert len(calls) == 6 and sum(calls) == pytest.approx(0.2)
    assert [name for name, _ in seen] == ["before", "after", "before", "after"]
    assert [t for _, t in seen] == pytest.approx([0.0, 0.1, 0.1, 0.2])
    times = esper.get_processor(gs.GaitSystem).times
    assert list(times.last_ms) == [cls.__name__ for cls in GAIT_PIPELINE]
    assert all(ms > 0.0 for ms in times.last_ms.values()) and times.mean_ms.keys() == times.last_ms.keys()


def test_spawned_walker_stands_on_terrain_and_poses_cover_the_skeleton(world, adult_model) -> None:
    e = gs.spawn_walker(adult_model, position=(1.0, 2.0))
    esper.process(1 / 60)
    batches = gs.walker_poses()
    assert len(batches) == 1
    batch = batches[0]
    assert batch.model is adult_model
    assert batch.entities.tolist() == [e]
    assert batch.joint_ws.shape == (1, adult_model.skeleton.joint_count, 4, 4)
    assert batch.joint_ws.dtype == np.float32
    pr = gs.probe(e)
    assert np.all(np.abs(pr.heel_ws[:, 1]) < 0.10) and np.min(pr.heel_ws[:, 1]) < 0.005  # one heel rising
    assert abs(pr.root_ws[0] - 1.0) < 0.3 and abs(pr.root_ws[2] - 2.0) < 0.1
    for name in CANONICAL_JOINTS:
        j = adult_model.skeleton.index(name)
        assert np.allclose(batch.joint_ws[0, j, :3, 3], pr.joint_ws(name), atol=1e-5)
    with pytest.raises(KeyError, match="no canonical joint"):
        pr.joint_ws("tail")


def test_heading_walks_in_its_direction(world, adult_model) -> None:
    heading = 0.7
    e = gs.spawn_walker(adult_model, position=(0.0, 0.0), heading=heading)
    start = gs.probe(e).root_ws
    for _ in range(240):
        esper.process(1 / 60)
    moved = gs.probe(e).root_ws - start
    direction = np.array([np.cos(heading), -np.sin(heading)])
    assert np.dot(moved[[0, 2]], direction) > 3.0
    sideways = moved[0] * direction[1] - moved[2] * direction[0]
    assert abs(sideways) < 0.1


def test_footstep_events_alternate_and_lie_on_the_ground(world, adult_model) -> None:
    e = gs.spawn_walker(adult_model)
    events = []
    for _ in range(300):
        esper.process(1 / 60)
        events.extend(gs.footstep_events())
    assert gs.footstep_events() == []
    strikes = [ev for ev in events if ev.kind == "heel_strike"]
    offs = [ev for ev in events if ev.kind == "toe_off"]
    assert len(strikes) >= 7 and len(offs) >= 7
    assert all(ev.entity == e for ev in events)
    feet = [ev.foot for ev in strikes]
    assert all(a != b for a, b in zip(feet, feet[1:], strict=False))
    assert all(abs(ev.position_ws[1]) < 0.01 for ev in strikes)
    times = [ev.time for ev in strikes]
    assert np.all(np.diff(times) > 0.3)


def test_zero_dt_changes_nothing_and_bad_dt_is_refused(world, adult_model) -> None:
    e = gs.spawn_walker(adult_model)
    esper.process(1 / 60)
    before = gs.walker_poses()[0].joint_ws.copy()
    esper.process(0.0)
    assert np.array_equal(gs.walker_poses()[0].joint_ws, before)
    for bad in (-0.01, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="dt"):
            esper.process(bad)
    assert gs.probe(e).phase[0][0] == "loading_response"


def test_large_time_steps_are_split(world, adult_model) -> None:
    e = gs.spawn_walker(adult_model)
    esper.process(0.5)
    pr = gs.probe(e)
    assert np.all(np.isfinite(pr.heel_ws))
    assert abs(pr.phase[0][1] - 0.5 / gs.GaitParams().cycle_duration) < 1e-3 * 5


@pytest.mark.parametrize("remove", ["despawn_walker", "esper.delete_entity"])
def test_removing_a_walker_keeps_the_others(world, adult_model, twisted_model, remove) -> None:
    """Also an entity deleted through esper, not :func:`despawn_walker`: the next frame forgets its
    row, so no ghost walks on."""
    a = gs.spawn_walker(adult_model, position=(0.0, 0.0))
    b = gs.spawn_walker(twisted_model, position=(0.0, 3.0))
    c = gs.spawn_walker(adult_model, position=(0.0, 6.0))
    esper.process(1 / 60)
    (gs.despawn_walker if remove == "despawn_walker" else esper.delete_entity)(a)
    esper.process(1 / 60)
    assert world.pool.count == 2
    assert abs(gs.probe(c).root_ws[2] - 6.0) < 0.1
    assert abs(gs.probe(b).root_ws[2] - 3.0) < 0.1
    assert sorted(int(e) for bt in gs.walker_poses() for e in bt.entities) == sorted([b, c])
    with pytest.raises(ValueError, match="not a walker"):
        gs.despawn_walker(a)


def test_clearing_esper_leaves_no_ghost_walker(world, adult_model) -> None:
    """``esper.clear_database`` keeps the processors and restarts entity ids: the cleared walkers'
    rows are dropped, and a new walker with a reused id is only itself."""
    old = [gs.spawn_walker(adult_model, position=(0.0, 3.0 * i)) for i in range(3)]
    esper.process(1 / 60)
    esper.clear_database()
    assert gs.install_gait_systems(flat_profile()) is world  # processors stay: the same gait world
    d = gs.spawn_walker(adult_model, position=(0.0, 9.0))
    e = gs.spawn_walker(adult_model, position=(0.0, 12.0))
    assert e in old  # the id of a cleared walker whose row was still in the pool
    for _ in range(3):
        esper.process(1 / 60)
    assert world.pool.count == 2
    assert sorted(int(x) for bt in gs.walker_poses() for x in bt.entities) == sorted([d, e])
    assert abs(gs.probe(d).root_ws[2] - 9.0) < 0.1 and abs(gs.probe(e).root_ws[2] - 12.0) < 0.1


def test_random_rest_orientations_walk_the_same(world, adult_model, twisted_model) -> None:
    a = gs.spawn_walker(adult_model, position=(0.0, 0.0))
    b = gs.spawn_walker(twisted_model, position=(0.0, 2.0))
    for _ in range(90):
        esper.process(1 / 60)
    pa, pb = gs.probe(a), gs.probe(b)
    for name in CANONICAL_JOINTS:
        assert np.allclose(pa.joint_ws(name) + [0.0, 0.0, 2.0], pb.joint_ws(name), atol=1e-6), name
    # The retargeted matrices reproduce the rest bone offsets: child = parent @ rest_local.
    for batch in gs.walker_poses():
        skel = batch.model.skeleton
        for j, p in enumerate(skel.parents):
            if p < 0:
                continue
            child = batch.joint_ws[0, j, :3, 3]
            via_rest = (batch.joint_ws[0, p] @ skel.rest_local[j].astype(np.float32))[:3, 3]
            name = skel.names[j]
            if name.startswith(("spine", "chest", "neck", "head", "shoulder", "upper_arm", "thigh", "toe")):
                assert np.allclose(child, via_rest, atol=1e-4), name


def test_bad_arguments_are_refused_by_name(world, adult_model) -> None:
    with pytest.raises(TypeError, match="Model"):
        gs.spawn_walker("adult.dae")
    with pytest.raises(ValueError, match="position"):
        gs.spawn_walker(adult_model, position=(1.0,))
    with pytest.raises(ValueError, match="finite"):
        gs.spawn_walker(adult_model, heading=float("nan"))
    e = gs.spawn_walker(adult_model)
    with pytest.raises(ValueError, match=r"'step_length'.*\[0\.15, 2\.0\]"):
        gs.set_params(e, dataclasses.replace(gs.GaitParams(), step_length=3.0))
    with pytest.raises(TypeError, match="install_gait_systems|terrain"):
        gs.install_gait_systems(object())


def test_worlds_are_separate(adult_model) -> None:
    esper.switch_world("gait-a")
    gs.install_gait_systems(flat_profile())
    a = gs.spawn_walker(adult_model)
    esper.switch_world("gait-b")
    gs.install_gait_systems(stairs_profile(0.15, 0.3))
    assert gs.walker_poses() == []
    esper.process(1 / 60)
    esper.switch_world("gait-a")
    esper.process(1 / 60)
    assert gs.walker_poses()[0].entities.tolist() == [a]
    for name in ("gait-a", "gait-b"):
        esper.switch_world("default")
        esper.delete_world(name)
