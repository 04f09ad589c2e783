"""Footstep events are kept until read, whatever the ratio of simulation steps to drawn frames."""

from __future__ import annotations

import esper
import pytest

import gait_systems as gs
from engine.app import FixedStepClock
from engine.terrain import flat_profile

SECONDS = 6.0
STEP_S = 1.0 / 60.0


@pytest.fixture
def walkers(flat_world, adult_model):
    """Three walkers on flat ground in a fresh esper world."""
    entities = [gs.spawn_walker(adult_model, gs.presets[p], position=(0.0, 2.0 * i))
                for i, p in enumerate(("normal", "brisk", "elderly"))]
    return flat_world, entities


def _key(event: gs.FootstepEvent) -> tuple:
    return event.entity, event.foot, event.kind, round(event.time, 9), tuple(event.position_ws.round(9))


def _walk(adult_model, draw_hz: float | None) -> list[tuple]:
    """Three walkers for SECONDS; every event read after each ``esper.process`` (``draw_hz`` None,
    the reference) or once per drawn frame of a 60 Hz :class:`FixedStepClock` at ``draw_hz``."""
    name = f"footsteps-walk-{draw_hz}"
    esper.switch_world(name)
    try:
        gait = gs.install_gait_systems(flat_profile())
        for i, preset in enumerate(("normal", "brisk", "elderly")):
            gs.spawn_walker(adult_model, gs.presets[preset], position=(0.0, 2.0 * i))
        steps = round(SECONDS / STEP_S)
        events = []
        if draw_hz is None:
            for _ in range(steps):
                esper.process(STEP_S)
                events += [_key(e) for e in gait.pool.events]  # the events of this process call only
            return events
        clock = FixedStepClock(step_s=STEP_S, max_steps=10)
        while clock.steps < steps:
            clock.advance(min(1.0 / draw_hz, (steps - clock.steps) * STEP_S))
            events += [_key(e) for e in gs.footstep_events()]  # once per drawn frame
        assert clock.steps == steps
        return events
    finally:
        esper.switch_world("default")
        esper.delete_world(name)


@pytest.fixture(scope="module")
def every_step_events(adult_model) -> list[tuple]:
    return _walk(adult_model, None)


@pytest.mark.parametrize("draw_hz", [60.0, 30.0, 20.0, 12.0, 7.0])
def test_reading_once_per_drawn_frame_loses_no_event(adult_model, every_step_events, draw_hz: float) -> None:
    strikes = [e for e in every_step_events if e[2] == "heel_strike"]
    # each walker strikes twice a cycle (normal 1.1 s, elderly 1.4 s): 6 s give each at least 8
    assert {e[0] for e in strikes} and all(sum(1 for e in strikes if e[0] == entity) >= 8
                                             for entity in {e[0] for e in strikes})
    got = _walk(adult_model, draw_hz)
    assert got == every_step_events  # the same events, in the same order (oldest first)


def test_each_queue_gets_every_event_until_closed(walkers) -> None:
    gait, _ = walkers
    sounds, dust = gs.footstep_queue(), gs.footstep_queue()
    for _ in range(120):
        esper.process(STEP_S)
    first = [_key(e) for e in sounds.read()]
    assert first and first == [_key(e) for e in dust.read()] == [_key(e) for e in gs.footstep_events()]
    assert sounds.read() == [] and len(sounds) == 0
    dust.close()
    assert dust.closed
    for _ in range(120):
        esper.process(STEP_S)
    assert sounds.read() and dust.read() == []


def test_a_queue_nobody_reads_keeps_the_newest_and_counts_the_dropped(walkers) -> None:
    queue = gs.footstep_queue(max_unread=5)
    for _ in range(180):
        esper.process(STEP_S)
    total = len(gs.footstep_events())
    assert total > 5
    kept = queue.read()
    assert len(kept) == 5 and queue.dropped == total - 5
    with pytest.raises(ValueError, match="max_unread"):
        gs.footstep_queue(max_unread=0)


def test_a_game_processor_after_the_gait_pipeline_sees_each_step_events(walkers) -> None:
    """The documented pattern for per-step reading: a processor below the gait's priority."""
    lowest = gs.GAIT_PRIORITY

    class Sounds(esper.Processor):
        def __init__(self) -> None:
            self.queue = gs.footstep_queue()
            self.heard: list[tuple] = []

        def process(self, dt: float) -> None:
            self.heard += [_key(e) for e in self.queue.read()]

    sounds = Sounds()
    esper.add_processor(sounds, priority=lowest - 1)
    events = []
    for _ in range(180):
        esper.process(STEP_S)
        events += [_key(e) for e in gs.footstep_events()]
        assert sounds.heard == events  # heard in the same process call
    assert events
