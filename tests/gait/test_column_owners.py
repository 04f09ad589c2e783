"""Every pool column has one owner (issue 21 item 2): a stage writes only the columns
:data:`gait_systems.pool.SCHEMA` gives it, and of a column split by rows (the pose: the legs' hips and
leg rows, the upper body's trunk, head and arm rows) only its own rows; the frame turn writes only
walker-frame columns.

Each stage's ``step`` is wrapped to compare the pool's live rows before and after it (of a split column,
row by row), and to record every column it reads, over a mixed walk: rough ground, a steered walker
turning, a path, a parameter change, a stop, a runner, a walker breaking into a run, one turning on the
spot, one stepping sideways and level of detail. A stage reads only the columns it owns (some rows of)
or declares in :data:`gait_systems.pool.STAGE_READS`, and every declared read is made.
"""

from __future__ import annotations

import collections
from collections.abc import Callable

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import midpoint_displacement_profile
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels import steering
from gait_systems.kernels.spaces import FRAME, TURNED
from gait_systems.kernels.upper_body import UPPER_JOINTS
from gait_systems.pool import (
    LOD,
    OWNERS,
    PARAMS,
    SCHEMA,
    SPAWN,
    STAGE_COLUMNS,
    STAGE_READS,
    STAGES,
    StageView,
    WalkerPool,
)

from .conftest import canonical_model

FRAME_TURN = "frame turn"
"""The writer of what :func:`steering.reanchor` changes (inside the steering stage)."""

SPLIT = tuple(name for name, col in SCHEMA.items() if col.rows)
"""The columns split by rows between stages (the pose's), whose rows the watch also records per writer."""


def _changed(before: dict[str, np.ndarray], pool: WalkerPool) -> set[str]:
    return {name for name, arr in pool.a.items()
            if not np.array_equal(arr[:pool.count], before[name], equal_nan=True)}


def _snapshot(pool: WalkerPool) -> dict[str, np.ndarray]:
    return {name: arr[:pool.count].copy() for name, arr in pool.a.items()}


class _Reading(dict):
    """The pool's arrays while a stage runs, noting the names it reads into ``log``."""

    def __init__(self, arrays: dict[str, np.ndarray], log: set[str]) -> None:
        super().__init__(arrays)
        self.log = log

    def __getitem__(self, name: str) -> np.ndarray:
        self.log.add(name)
        return super().__getitem__(name)

    def get(self, name: str, default=None):
        self.log.add(name)
        return super().get(name, default)


class _ReadingView(StageView):
    """A stage's :class:`StageView`, noting the names it reads (an undeclared one still raises)."""

    log: set[str] = set()

    def __getitem__(self, name: str) -> np.ndarray:
        self.log.add(name)
        return super().__getitem__(name)


def _watch(gait, monkeypatch: pytest.MonkeyPatch) -> tuple[dict[str, set[str]], dict[str, set[str]],
                                                             dict[tuple[str, str], set[int]]]:
    """Wrap every stage (and the frame turn inside the steering's); returns writer -> columns written,
    stage -> columns read and (stage, split column) -> the rows it wrote."""
    writes: dict[str, set[str]] = collections.defaultdict(set)
    reads: dict[str, set[str]] = collections.defaultdict(set)
    joints: dict[tuple[str, str], set[int]] = collections.defaultdict(set)
    pool = gait.pool
    current: list[str] = []
    marks: list[dict[str, np.ndarray]] = []

    def wrap(stage) -> None:
        real = stage.step

        def step() -> None:
            current.append(stage.stage)
            marks.append(_snapshot(pool))
            plain = pool.a
            pool.a = _Reading(plain, reads[stage.stage])
            try:
                real()
            finally:
                pool.a = plain
            before = marks.pop()
            writes[stage.stage] |= _changed(before, pool)
            for name in SPLIT:
                moved = (before[name] != pool.a[name][:pool.count]).reshape(*before[name].shape[:2], -1)
                joints[stage.stage, name] |= set(np.nonzero(moved.any(axis=(0, 2)))[0])
            current.pop()

        stage.step = step

    def stage_view(self: WalkerPool, stage: str) -> StageView:
        arrays = dict.items(self.a)  # the arrays themselves: building the view reads nothing
        view = _ReadingView(stage, {name: arr[: self.count] for name, arr in arrays
                                    if name in STAGE_COLUMNS[stage]})
        view.log = reads[stage]
        return view

    monkeypatch.setattr(WalkerPool, "stage_view", stage_view)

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
    return writes, reads, joints


@pytest.fixture(scope="module")
def watched() -> tuple[dict[str, set[str]], dict[str, set[str]], dict[tuple[str, str], set[int]]]:
    name = "column-owners"
    esper.switch_world(name)
    gait = gs.install_gait_systems(midpoint_displacement_profile(0.3, seed=2, length=80.0, start=-10.0))
    model = canonical_model()
    walkers = [gs.spawn_walker(model, gs.presets[p], position=(0.0, 2.0 * k))
               for k, p in enumerate(("normal", "brisk", "stroll", "weary"))]
    walkers.append(gs.spawn_walker(model, gs.GaitParams.for_speed(3.0), position=(0.0, -3.0)))  # a runner
    spot, side = (gs.spawn_walker(model, position=(0.0, z)) for z in (-6.0, -9.0))
    esper.add_component(walkers[1], gs.WalkIntent(speed=1.6, heading=0.5))
    esper.add_component(walkers[2], gs.PathFollower(waypoints=[(4.0, 2.0), (8.0, -1.0)]))
    esper.add_component(spot, gs.WalkIntent(speed=0.0, heading=0.0))  # stops, then turns on the spot
    esper.add_component(side, gs.WalkIntent(speed=0.5, heading=1.5708, facing=0.0))  # steps sideways
    gs.set_lod(gs.LodSettings(near_distance=3.0), listener=(0.0, 0.0))
    with pytest.MonkeyPatch.context() as monkeypatch:
        seen = _watch(gait, monkeypatch)
        for frame in range(540):
            if frame == 200:
                gs.set_params(walkers[0], gs.presets["brisk"])
                esper.add_component(spot, gs.WalkIntent(speed=0.0, heading=0.0, facing=2.5))
            if frame == 300:
                esper.add_component(walkers[3], gs.WalkIntent(speed=0.0, heading=1.0))
                esper.add_component(walkers[1], gs.WalkIntent(speed=3.2, heading=0.5))  # into the run
            esper.process(1 / 60)
    esper.switch_world("default")
    esper.delete_world(name)
    return dict(seen[0]), dict(seen[1]), dict(seen[2])


@pytest.fixture(scope="module")
def writes(watched) -> dict[str, set[str]]:
    return watched[0]


@pytest.fixture(scope="module")
def reads(watched) -> dict[str, set[str]]:
    return watched[1]


def test_stages_read_only_the_columns_they_own_or_declare(reads) -> None:
    assert set(STAGE_READS) == set(STAGES)
    undeclared = sorted((stage, column) for stage in STAGES for column in reads.get(stage, ())
                        if column not in STAGE_COLUMNS[stage])
    assert not undeclared, f"stage reads of columns not in pool.STAGE_READS: {undeclared}"


def test_every_declared_read_is_made(reads) -> None:
    stale = sorted((stage, column) for stage, columns in STAGE_READS.items() for column in columns
                   if column not in reads.get(stage, ()))
    assert not stale, f"pool.STAGE_READS lists reads no stage makes any more: {stale}"
    assert all(SCHEMA[c].owner != stage for stage, columns in STAGE_READS.items() for c in columns)


def test_a_stage_view_refuses_an_undeclared_column() -> None:
    pool = WalkerPool()
    pool.allocate()
    view = pool.stage_view("pelvis")
    assert view["tau"].shape == (1,)
    with pytest.raises(KeyError, match="stage 'pelvis' touches pool column 'foothold_wf'"):
        view["foothold_wf"]


def test_every_column_declares_a_known_owner_and_space() -> None:
    assert {col.owner for col in SCHEMA.values()} <= set(OWNERS)
    assert {col.space for col in SCHEMA.values()} <= {FRAME, *TURNED, "none"}
    for name in SPLIT:  # a split names other stages' rows, each row once, within the column
        col = SCHEMA[name]
        split = [row for stage, rows in col.rows for row in rows]
        others = {stage for stage, _ in col.rows}
        assert col.owner not in others and others <= set(STAGES), name
        assert len(split) == len(set(split)) and set(split) < set(range(col.shape[0])), name


def test_a_spawned_row_starts_at_the_declared_defaults() -> None:
    pool = WalkerPool()
    for _ in range(5):  # past the first capacity: the grown arrays too
        slot = pool.allocate()
    for name, col in SCHEMA.items():
        assert np.all(pool.a[name][slot] == col.default), name


def test_stages_write_only_the_columns_they_own(writes) -> None:
    assert writes["legs"] and writes["planning"] and writes[FRAME_TURN]  # the walk really ran and turned
    foreign = sorted((stage, column) for stage in STAGES for column in writes.get(stage, ())
                     if stage not in SCHEMA[column].writers)
    assert not foreign, f"stage writes of columns it does not own: {foreign}"
    assert not writes.get("pose")
    assert not {c for cols in writes.values() for c in cols if SCHEMA[c].owner in (SPAWN, PARAMS, LOD)}


def test_the_frame_turn_transforms_only_walker_frame_columns(writes) -> None:
    assert {SCHEMA[c].space for c in writes[FRAME_TURN]} <= {FRAME, *TURNED}
    assert "keys" in writes[FRAME_TURN] and "foothold_nominal_x" in writes[FRAME_TURN]


def test_stages_write_only_the_rows_they_own(watched) -> None:
    """Of a split column (the pose), each stage writes exactly its own rows: the upper body the trunk,
    head and arm joints (not the hips' rotation it poses them on), the legs the hips and the leg joints."""
    rows_written = watched[2]
    upper = set(UPPER_JOINTS)
    legs = {CJ[f"{bone}.{side}"] for bone in ("thigh", "shin", "foot", "toe") for side in "LR"} | {CJ["hips"]}
    for name in SPLIT:
        col = SCHEMA[name]
        for stage in col.writers:
            own = {row for row in range(col.shape[0]) if col.row_owner(row) == stage}
            assert rows_written[stage, name] == own, (stage, name)
        assert rows_written["upper_body", name] == upper and rows_written["legs", name] == legs
    assert not any(rows for (stage, name), rows in rows_written.items() if stage not in SCHEMA[name].writers)


def _watch_a_trespass(stage_name: str, trespass: Callable[[WalkerPool], None], monkeypatch):
    """One watched frame of one walker whose stage ``stage_name`` also does ``trespass(pool)`` after its
    step; returns :func:`_watch`'s records."""
    name = "column-owners-check"
    esper.switch_world(name)
    try:
        gait = gs.install_gait_systems(midpoint_displacement_profile(0.1, seed=1))
        gs.spawn_walker(canonical_model())
        stage = next(s for s in gait.stages if s.stage == stage_name)
        real = stage.step

        def step() -> None:
            real()
            trespass(gait.pool)

        stage.step = step
        seen = _watch(gait, monkeypatch)
        esper.process(1 / 60)
        return seen
    finally:
        esper.switch_world("default")
        esper.delete_world(name)


def test_the_watch_sees_a_foreign_write(monkeypatch) -> None:
    def trespass(pool: WalkerPool) -> None:
        pool.view("ground_heel_y")[:] += 1.0

    written, read, _ = _watch_a_trespass("pelvis", trespass, monkeypatch)
    assert "ground_heel_y" in written["pelvis"] and SCHEMA["ground_heel_y"].owner == "terrain"
    assert "ground_heel_y" in read["pelvis"] and "ground_heel_y" not in STAGE_COLUMNS["pelvis"]


def test_the_watch_sees_a_write_to_rows_a_stage_does_not_own(monkeypatch) -> None:
    """The upper body turning the hips' rotation (the legs' row of the pose), as it did until the pose was
    split by rows, is seen as a write to a row it does not own."""
    def trespass(pool: WalkerPool) -> None:
        pool.view("joint_rot_wf")[:, CJ["hips"]] *= -1.0

    _, _, rows_written = _watch_a_trespass("upper_body", trespass, monkeypatch)
    assert CJ["hips"] in rows_written["upper_body", "joint_rot_wf"]
    assert SCHEMA["joint_rot_wf"].row_owner(CJ["hips"]) == "legs"
