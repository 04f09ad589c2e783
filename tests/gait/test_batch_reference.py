"""Batching changes nothing: walkers simulated together equal each walker simulated alone (issue 8).

The reference path runs one walker per esper world (no batching); each
solo world first creates the entities the crowd world made before it, so the
walker gets the same entity id and hence the same planning offset, and it is
spawned at the same simulated time. Mixed presets, three body sizes, mixed
headings and spawn times, random 2-D hills, three seconds.
"""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import hills_heightfield
from gait_systems.kernels import planning
from tests.gait.conftest import canonical_model

FRAMES = 180
DT = 1.0 / 60.0

# (body height m, preset, (x, z), heading rad, spawn frame)
CROWD = [
    (1.75, "normal", (0.0, 0.0), 0.0, 0),
    (1.20, "stroll", (1.5, 2.0), 2.4, 0),
    (1.95, "brisk", (-2.0, 1.0), -1.1, 7),
    (1.75, "elderly", (3.0, -2.5), 0.7, 7),
    (1.20, "confident", (-1.0, -3.0), -2.9, 23),
    (1.95, "weary", (4.0, 3.5), 1.9, 41),
]


@pytest.fixture(scope="module")
def terrain():
    return hills_heightfield((40.0, 40.0), 0.5, roughness=0.7, seed=5, amplitude=0.8, origin=(-20.0, -20.0))


@pytest.fixture(scope="module")
def models():
    return {h: canonical_model(h) for h in {c[0] for c in CROWD}}


def _record(frames: int, spawns: dict[int, list[tuple]], models, world: str, terrain) -> dict[int, dict]:
    """Run ``frames`` frames in a fresh world, spawning ``spawns[frame]`` first; per entity, per frame:
    joint world matrices, footstep events."""
    if world in esper.list_worlds():
        esper.switch_world("default")
        esper.delete_world(world)
    esper.switch_world(world)
    gs.install_gait_systems(terrain)
    out: dict[int, dict] = {}
    for frame in range(frames):
        for spec, dummies in spawns.get(frame, []):
            for _ in range(dummies):
                esper.create_entity()
            height, preset, position, heading, _ = spec
            entity = gs.spawn_walker(models[height], gs.presets[preset], position=position, heading=heading)
            out[entity] = {"poses": {}, "events": []}
        esper.process(DT)
        for batch in gs.walker_poses():
            for row, entity in enumerate(batch.entities):
                out[int(entity)]["poses"][frame] = batch.joint_ws[row].copy()
        for ev in gs.footstep_events():
            out[ev.entity]["events"].append((ev.foot, ev.kind, ev.time, ev.position_ws.copy()))
    esper.switch_world("default")
    esper.delete_world(world)
    return out


def test_batched_crowd_equals_each_walker_alone(terrain, models):
    spawns: dict[int, list] = {}
    for spec in CROWD:
        spawns.setdefault(spec[4], []).append((spec, 0))
    crowd = _record(FRAMES, spawns, models, "batch-reference-crowd", terrain)
    assert sorted(crowd) == list(range(1, len(CROWD) + 1))
    for entity, spec in zip(sorted(crowd), CROWD, strict=True):
        alone = _record(FRAMES, {spec[4]: [(spec, entity - 1)]}, models, "batch-reference-alone", terrain)
        assert list(alone) == [entity]
        ref, got = alone[entity], crowd[entity]
        assert sorted(ref["poses"]) == sorted(got["poses"]) and len(ref["poses"]) == FRAMES - spec[4]
        for frame, joint_ws in ref["poses"].items():
            diff = float(np.max(np.abs(got["poses"][frame] - joint_ws)))
            assert diff < 1e-5, f"walker {entity} ({spec[1]}), frame {frame}: joints differ by {diff:.3g}"
        assert len(ref["events"]) == len(got["events"]) >= 4
        for (foot, kind, t, pos), (foot2, kind2, t2, pos2) in zip(ref["events"], got["events"], strict=True):
            assert (foot, kind) == (foot2, kind2) and abs(t - t2) < 1e-9
            np.testing.assert_allclose(pos2, pos, atol=1e-5)
    # The walkers moved and posed (not a trivially equal standstill).
    first = crowd[1]["poses"]
    assert np.linalg.norm(first[FRAMES - 1][0, :3, 3] - first[0][0, :3, 3]) > 2.0


def _one_row(ground, row: int, n: int):
    """``ground`` (heights for walker-frame points of ``n`` rows) asked for row ``row`` only."""
    def g(x: np.ndarray, z: np.ndarray) -> np.ndarray:
        big_x, big_z = np.zeros((n, *x.shape[1:])), np.zeros((n, *z.shape[1:]))
        big_x[row], big_z[row] = x[0], z[0]
        return ground(big_x, big_z)[row:row + 1]
    return g


def test_swing_adaptation_gives_each_step_what_it_gets_alone(monkeypatch):
    """A step's adapted swing curve does not depend on the other steps of its planning batch (the
    lifting passes stop per step), so crowds and level of detail change nobody's footpath."""
    real = planning.adapt_swing_to_terrain
    batches = []

    def spy(rows, hip_wf, u, hip_z_wf, thigh, shin, heel_off, toe_off, ground):
        out = real(rows, hip_wf, u, hip_z_wf, thigh, shin, heel_off, toe_off, ground)
        batches.append(((rows, hip_wf, u, hip_z_wf, thigh, shin, heel_off, toe_off, ground), out))
        return out

    monkeypatch.setattr(planning, "adapt_swing_to_terrain", spy)
    esper.switch_world("swing-batches")
    gs.install_gait_systems(hills_heightfield((30.0, 30.0), 0.5, roughness=1.0, seed=3, amplitude=1.5,
                                              origin=(-15.0, -15.0)))
    model = canonical_model()
    for i in range(40):  # spawned together: their steps are planned in shared batches
        gs.spawn_walker(model, gs.presets["brisk"], position=(0.3 * i - 2.0, 1.1 * (i % 4) - 2.0))
    for _ in range(240):
        esper.process(DT)
    esper.switch_world("default")
    esper.delete_world("swing-batches")
    shared = [b for b in batches if b[1].shape[0] > 1]
    assert len(shared) >= 5
    raised = 0
    for (rows, hip_wf, u, hip_z, thigh, shin, heel_off, toe_off, ground), out in shared:
        n = out.shape[0]
        raised += int(np.sum(np.any(out != rows["swing_height"], axis=(1, 2))))
        for r in range(n):
            alone = real({k: v[r:r + 1] for k, v in rows.items()}, hip_wf[r:r + 1], u, hip_z[r:r + 1],
                         thigh[r:r + 1], shin[r:r + 1], heel_off[r:r + 1], toe_off[r:r + 1],
                         _one_row(ground, r, n))
            np.testing.assert_allclose(out[r], alone[0], rtol=0.0, atol=1e-12, err_msg=f"row {r} of {n}")
    assert raised >= 5  # the hills made the adaptation lift curves (not a trivially equal flat walk)
