"""How a WalkIntent's speed, set_params and presets interact: an intent without a speed walks at the
walker's own parameters' speed (a preset's, and the new one after set_params); a number overrides it."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs

STEP_S = 1.0 / 60.0


def _speeds(entities: list[int], settle_s: float, cycles: int = 2) -> np.ndarray:
    """Mean forward (+x) hip speed of each walker over ``cycles`` of its own gait cycles, after
    ``settle_s`` (whole cycles: the hips' speed varies within one)."""
    for _ in range(round(settle_s / STEP_S)):
        esper.process(STEP_S)
    pool = gs.gait_world().pool
    frames = [round(cycles * pool.a["cycle_s"][gs.gait_world().slot_of(e)] / STEP_S) for e in entities]
    xs = [[gs.probe(e).root_ws[0]] for e in entities]
    for frame in range(max(frames)):
        esper.process(STEP_S)
        for i, e in enumerate(entities):
            if frame < frames[i]:
                xs[i].append(gs.probe(e).root_ws[0])
    return np.array([(x[-1] - x[0]) / (n * STEP_S) for x, n in zip(xs, frames, strict=True)])


def test_an_intent_without_speed_walks_at_the_preset_speed(flat_world, adult_model) -> None:
    elderly, brisk = gs.presets["elderly"], gs.presets["brisk"]
    free = gs.spawn_walker(adult_model, elderly, position=(0.0, 0.0))
    steered = gs.spawn_walker(adult_model, elderly, position=(0.0, 6.0))
    esper.add_component(steered, gs.WalkIntent())  # heading 0, speed None: the parameters' own
    quick = gs.spawn_walker(adult_model, brisk, position=(0.0, 12.0))
    esper.add_component(quick, gs.WalkIntent())
    path = gs.spawn_walker(adult_model, elderly, position=(0.0, 18.0))
    esper.add_component(path, gs.PathFollower(waypoints=[(100.0, 18.0)]))
    v_free, v_steered, v_quick, v_path = _speeds([free, steered, quick, path], 2.0)
    assert v_steered == pytest.approx(v_free, rel=0.02)
    assert v_path == pytest.approx(v_free, rel=0.02)
    assert v_steered < 1.0  # the elderly speed, not the 1.3 m/s a fixed default gave
    assert v_quick > 1.3 * v_steered  # brisk's own speed, not elderly's and not a fixed default


def test_set_params_under_a_default_intent_changes_the_speed(flat_world, adult_model) -> None:
    """The issue's case: ``set_params(e, presets["elderly"])`` under a default intent walks at the
    elderly speed, not at 1.3 m/s; a walker with an explicit intent speed keeps that speed."""
    default = gs.spawn_walker(adult_model, position=(0.0, 0.0))
    esper.add_component(default, gs.WalkIntent())
    fixed = gs.spawn_walker(adult_model, position=(0.0, 6.0))
    esper.add_component(fixed, gs.WalkIntent(speed=1.3))
    reference = gs.spawn_walker(adult_model, gs.presets["elderly"], position=(0.0, 12.0))
    for _ in range(60):
        esper.process(STEP_S)
    gs.set_params(default, gs.presets["elderly"])
    gs.set_params(fixed, gs.presets["elderly"])
    v_default, v_fixed, v_reference = _speeds([default, fixed, reference], 5.0)
    assert v_default == pytest.approx(v_reference, rel=0.01)
    assert v_default < 1.0
    assert v_fixed == pytest.approx(1.3, rel=0.04)  # the intent's number overrides the parameters


def test_an_intent_asked_for_its_own_speed_walks_as_without_one(flat_world, adult_model) -> None:
    free = gs.spawn_walker(adult_model, position=(0.0, 0.0))
    steered = gs.spawn_walker(adult_model, position=(0.0, 6.0))
    esper.add_component(steered, gs.WalkIntent(speed=None, heading=0.0))
    for _ in range(240):
        esper.process(STEP_S)
    a, b = gs.probe(free), gs.probe(steered)
    assert a.root_ws[0] == pytest.approx(b.root_ws[0], abs=1e-6)
    assert np.allclose(a.heel_ws[:, 0], b.heel_ws[:, 0], atol=1e-6)


def test_intent_speed_is_checked() -> None:
    assert gs.WalkIntent().speed is None and gs.PathFollower(waypoints=[(1.0, 0.0)]).speed is None
    with pytest.raises(ValueError, match="WalkIntent: speed"):
        gs.WalkIntent(speed=-1.0)
    with pytest.raises(ValueError, match="PathFollower: speed"):
        gs.PathFollower(waypoints=[(1.0, 0.0)], speed="fast")
