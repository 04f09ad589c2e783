"""Every pool column has one owner (issue 21 item 2): a stage writes only the columns
:data:`gait_systems.pool.SCHEMA` gives it, the frame turn only walker-frame columns, and the writes
:data:`gait_systems.pool.SHARED_WRITES` still allows are all still made (so the list only shrinks).

Each stage's ``step`` is wrapped to compare the pool's live rows before and after it, over a mixed
walk: rough ground, a steered walker turning, a path, a parameter change, a stop and level of detail.
"""

from __future__ import annotations

import collections
from collections.abc import Callable

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import midpoint_displacement_profile
from gait_systems.kernels import steering
from gait_systems.kernels.spaces import FRAME, TURNED
from gait_systems.pool import LOD, OWNERS, PARAMS, SCHEMA, SHARED_WRITES, SPAWN, STAGES, WalkerPool

from .conftest import canonical_model

FRAME_TURN = "frame turn"
"""The writer of what :func:`steering.reanchor` changes (inside the steering stage)."""


def _changed(before: dict[str, np.ndarray], pool: WalkerPool) -> set[str]:
    return {name for name, arr in pool.a.items()
            if not np.array_equal(arr[:pool.count], before[name], equal_nan=True)}


def _snapshot(pool: WalkerPool) -> dict[str, np.ndarray]:
    return {name: arr[:pool.count].copy() for name, arr in pool.a.items()}


def _watch(gait, monkeypatch: pytest.MonkeyPatch) -> dict[str, set[str]]:
    """Wrap every stage (and the frame turn inside the steering's); returns writer -> columns written."""
    writes: dict[str, set[str]] = collections.defaultdict(set)
    pool = gait.pool
    current: list[str] = []
    marks: list[dict[str, np.ndarray]] = []

    def wrap(stage) -> None:
        real = stage.step

        def step() -> None:
            current.append(stage.stage)
            marks.append(_snapshot(pool))
            real()
            writes[stage.stage] |= _changed(marks.pop(), pool)
            current.pop()

        stage.step = step

    real_turn: Callable = steering.reanchor

    def reanchor(a, rows, *args) -> None:
        writes[current[-1]] |= _changed(marks[-1], pool)  # the stage's own writes so far
        before = _snapshot(pool)
        real_turn(a, rows, *args)
        writes[FRAME_TURN] |= _changed(before, pool)
        marks[-1] = _snapshot(pool)  # the stage's later writes count from here

    for stage in gait.stages:
        wrap(stage)
    monkeypatch.setattr(steering, "reanchor", reanchor)
    return writes


@pytest.fixture(scope="module")
def writes() -> dict[str, set[str]]:
    name = "column-owners"
    esper.switch_world(name)
    gait = gs.install_gait_systems(midpoint_displacement_profile(0.3, seed=2, length=80.0, start=-10.0))
    model = canonical_model()
    walkers = [gs.spawn_walker(model, gs.presets[p], position=(0.0, 2.0 * k))
               for k, p in enumerate(("normal", "brisk", "stroll", "weary"))]
    esper.add_component(walkers[1], gs.WalkIntent(speed=1.6, heading=0.5))
    esper.add_component(walkers[2], gs.PathFollower(waypoints=[(4.0, 2.0), (8.0, -1.0)]))
    gs.set_lod(gs.LodSettings(near_distance=3.0), listener=(0.0, 0.0))
    with pytest.MonkeyPatch.context() as monkeypatch:
        seen = _watch(gait, monkeypatch)
        for frame in range(540):
            if frame == 200:
                gs.set_params(walkers[0], gs.presets["brisk"])
            if frame == 300:
                esper.add_component(walkers[3], gs.WalkIntent(speed=0.0, heading=1.0))
            esper.process(1 / 60)
    esper.switch_world("default")
    esper.delete_world(name)
    return dict(seen)


def test_every_column_declares_a_known_owner_and_space() -> None:
    assert {col.owner for col in SCHEMA.values()} <= set(OWNERS)
    assert {col.space for col in SCHEMA.values()} <= {FRAME, *TURNED, "none"}
    assert all(SCHEMA[column].owner != stage for column, stage in SHARED_WRITES)


def test_a_spawned_row_starts_at_the_declared_defaults() -> None:
    pool = WalkerPool()
    for _ in range(5):  # past the first capacity: the grown arrays too
        slot = pool.allocate()
    for name, col in SCHEMA.items():
        assert np.all(pool.a[name][slot] == col.default), name


def test_stages_write_only_the_columns_they_own(writes) -> None:
    assert writes["legs"] and writes["planning"] and writes[FRAME_TURN]  # the walk really ran and turned
    foreign = sorted((stage, column) for stage in STAGES for column in writes.get(stage, ())
                     if SCHEMA[column].owner != stage and (column, stage) not in SHARED_WRITES)
    assert not foreign, f"stage writes of columns it does not own: {foreign}"
    assert not writes.get("pose")
    assert not {c for cols in writes.values() for c in cols if SCHEMA[c].owner in (SPAWN, PARAMS, LOD)}


def test_the_frame_turn_transforms_only_walker_frame_columns(writes) -> None:
    assert {SCHEMA[c].space for c in writes[FRAME_TURN]} <= {FRAME, *TURNED}
    assert "keys" in writes[FRAME_TURN] and "foothold_nominal_x" in writes[FRAME_TURN]


def test_every_shared_write_is_still_made(writes) -> None:
    stale = sorted(pair for pair in SHARED_WRITES if pair[0] not in writes.get(pair[1], ()))
    assert not stale, f"SHARED_WRITES lists writes no stage makes any more: {stale}"


def test_the_watch_sees_a_foreign_write(monkeypatch) -> None:
    name = "column-owners-check"
    esper.switch_world(name)
    try:
        gait = gs.install_gait_systems(midpoint_displacement_profile(0.1, seed=1))
        gs.spawn_walker(canonical_model())
        pelvis = next(s for s in gait.stages if s.stage == "pelvis")
        real = pelvis.step

        def trespass() -> None:
            real()
            gait.pool.view("ground_heel_y")[:] += 1.0

        pelvis.step = trespass
        seen = _watch(gait, monkeypatch)
        esper.process(1 / 60)
        assert "ground_heel_y" in seen["pelvis"] and SCHEMA["ground_heel_y"].owner == "terrain"
    finally:
        esper.switch_world("default")
        esper.delete_world(name)
