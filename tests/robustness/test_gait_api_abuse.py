"""Bad parameters and time steps at the gait API (issue 9): refused with the parameter and its range,
0 a no-op, negative / NaN refused without touching the state, 1 s sub-stepped like 25 x 0.04 s."""

from __future__ import annotations

import dataclasses
import math
from functools import partial

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from tests.gait.conftest import canonical_model

RANGES = gs.param_ranges()


@pytest.fixture
def walker():
    esper.switch_world("api-abuse")
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(1.75))
    esper.process(1 / 60)
    yield entity
    esper.switch_world("default")
    esper.delete_world("api-abuse")


def _bad_values(name: str) -> list[float]:
    low, high = RANGES[name]
    return [low - 0.01 * (high - low) - 1e-6, high + 0.01 * (high - low) + 1e-6, math.nan, math.inf]


@pytest.mark.parametrize("name", sorted(RANGES))
def test_every_out_of_range_field_is_refused_everywhere_naming_it_and_its_range(name: str, walker) -> None:
    model = canonical_model(1.75)
    before = gs.gait_world().pool.view("params").copy()
    for value in _bad_values(name):
        change = {name: value}
        for make in (partial(gs.GaitParams, **change), partial(gs.GaitParams().replace, **change),
                     partial(dataclasses.replace, gs.GaitParams(), **change)):  # refused when made
            with pytest.raises(ValueError) as err:
                make()
            assert repr(name) in str(err.value) and str(list(RANGES[name])).strip("[]") in str(err.value)
        bad = gs.GaitParams()
        object.__setattr__(bad, name, value)  # one made past the check: refused where it is used
        calls = ((bad.validate, ()), (gs.set_params, (walker, bad)), (gs.spawn_walker, (model, bad)))
        for call, args in calls:
            with pytest.raises(ValueError) as err:
                call(*args)
            assert repr(name) in str(err.value) and str(list(RANGES[name])).strip("[]") in str(err.value)
    if name != "speed":
        with pytest.raises(ValueError, match=name):
            gs.GaitParams.for_speed(1.3, **{name: _bad_values(name)[1]})
    assert np.array_equal(gs.gait_world().pool.view("params"), before), "a refused change changed nothing"
    assert gs.gait_world().pool.count == 1, "a refused spawn left no walker behind"


def test_wrong_types_and_places_are_refused(walker) -> None:
    model = canonical_model(1.75)
    with pytest.raises(TypeError, match="GaitParams"):
        gs.set_params(walker, {"speed": 1.0})
    with pytest.raises(TypeError, match="Model"):
        gs.spawn_walker("adult")
    with pytest.raises(TypeError, match="terrain"):
        gs.install_gait_systems(object())
    for position, heading in (((math.nan, 0.0), 0.0), ((0.0, 0.0), math.inf), ((1.0,), 0.0), ("xz", 0.0)):
        with pytest.raises(ValueError, match="position|heading"):
            gs.spawn_walker(model, position=position, heading=heading)
    with pytest.raises(ValueError, match="not a walker"):
        gs.set_params(10**6, gs.GaitParams())


def _state() -> dict[str, np.ndarray]:
    pool = gs.gait_world().pool
    return {k: pool.view(k).copy() for k in ("tau", "t", "joint_pos_wf", "heel_wf", "keys")}


def test_time_steps_zero_negative_nan_and_one_second(walker) -> None:
    before, time_before = _state(), gs.gait_world().pool.time
    esper.process(0.0)
    after = _state()
    assert all(np.array_equal(before[k], after[k]) for k in before)
    assert gs.gait_world().pool.time == time_before
    for dt in (-1 / 60, math.nan, math.inf, -math.inf):
        with pytest.raises(ValueError, match="time step"):
            esper.process(dt)
        assert all(np.array_equal(before[k], v) for k, v in _state().items()), dt
    esper.process(1.0)
    one = _state()
    esper.switch_world("api-abuse-small")
    gs.install_gait_systems(flat_profile())
    gs.spawn_walker(canonical_model(1.75))
    esper.process(1 / 60)
    for _ in range(25):
        esper.process(0.04)
    small = _state()
    esper.switch_world("api-abuse")
    esper.delete_world("api-abuse-small")
    for key in one:
        np.testing.assert_allclose(one[key], small[key], atol=1e-9, err_msg=key)
    assert np.all(np.isfinite(one["joint_pos_wf"])) and one["tau"][0] > 0.5
