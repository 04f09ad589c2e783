"""2 m cliffs, 1 m steps and 45 degree slopes, up and down: walkers stop or take short steps, never
NaN, never through the ground (issue 9; the rule is ``gait_systems.kernels.safety``)."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from benchmarks.soak import GaitWatch
from engine.terrain import heightfield_from_grid, profile_from_samples, stairs_heightfield
from gait_systems.kernels.safety import MAX_EDGE_UP, MAX_RISE_SHARE, edge_limits, safe_foothold
from tests.gait.conftest import canonical_model

EDGE = 2.0


def _edge(height: float):
    return profile_from_samples(np.array([-10.0, EDGE, EDGE + 0.001, 40.0]),
                                np.array([0.0, 0.0, height, height]))


def _slope(sign: float):
    cell = 0.05
    x = np.arange(241) * cell - 2.0
    grid = np.broadcast_to(sign * np.maximum(x - 1.0, 0.0), (25, x.size))
    return heightfield_from_grid(grid, cell, origin=(-2.0, -0.6), interpolation="linear")


CASES = {
    "cliff_down_2m": (lambda: _edge(-2.0), "stops"),
    "wall_up_2m": (lambda: _edge(2.0), "stops"),
    "step_up_1m": (lambda: _edge(1.0), "stops"),
    "step_down_1m": (lambda: _edge(-1.0), "stops"),
    "cliff_down_2m_heightfield": (lambda: stairs_heightfield(
        (12.0, 3.0), 0.1, start=(EDGE, 0.0), heading=np.pi, step_height=2.0, step_depth=0.5, steps=1,
        origin=(-4.0, -1.5)), "stops"),
    # 0.4 m is within half a leg of the adult, but an edge the swing cannot take (the heel was flung a
    # metre up, joints turned 40-90 deg a frame): refused by both (kernels/safety.py's edge limits).
    "step_up_0.4m": (lambda: _edge(0.4), "stops"),
    "step_down_0.4m": (lambda: _edge(-0.4), "stops"),
    "step_up_0.15m": (lambda: _edge(0.15), "reach"),  # a stair riser: taken by both
    # Adult and child (0.27 m rise allowed) both get 1.8 m up or down in 5 s, in steps shortened to 0.4
    # (kernels/slope.py) and, for the child, halved again by the reach rule (even slopes no longer get
    # edge shifts, which pushed the child's half steps past its reach: it marked time at x = 1.86).
    "slope_up_45deg": (lambda: _slope(1.0), "onto"),
    "slope_down_45deg": (lambda: _slope(-1.0), "onto"),
}


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("height", [1.75, 1.1])
def test_walker_on_hard_terrain_stays_safe(name: str, height: float) -> None:
    make, expected = CASES[name]
    terrain = make()
    esper.switch_world(f"abuse-{name}")
    try:
        gs.install_gait_systems(terrain)
        walker = gs.spawn_walker(canonical_model(height), gs.presets["brisk"])
        pool = gs.gait_world().pool
        if expected == "reach":
            leg = pool.a["thigh_len"][0, 0] + pool.a["shin_len"][0, 0]
            expected = "climbs" if 0.15 <= edge_limits(np.array([leg]))[0][0] else "stops"
        watch = GaitWatch()
        for _ in range(300):  # 5 s: the edge is reached after about 1.5 s
            esper.process(1 / 60)
            watch.check(terrain)
        assert watch.non_finite is None, watch.non_finite
        assert watch.penetration < 0.01, f"{name}: a foot {watch.penetration:.3f} m inside the ground"
        assert watch.planted_drift < 0.005, f"{name}: a planted foot slid {watch.planted_drift:.4f} m"
        root = gs.probe(walker).root_ws
        if expected == "stops":
            assert root[0] < EDGE, f"{name}: walker went over the edge to x = {root[0]:.2f}"
            assert root[0] > EDGE - 1.0, f"{name}: walker stopped {EDGE - root[0]:.2f} m before the edge"
            heels = gs.probe(walker).heel_ws
            assert np.all(heels[:, 0] < EDGE + 0.05)
        elif expected == "onto":
            assert root[0] > EDGE + 0.8, f"{name}: only got to x = {root[0]:.2f}"
        else:
            assert root[0] > EDGE + 1.0, f"{name}: did not get over the slope or step (x = {root[0]:.2f})"
    finally:
        esper.switch_world("default")
        esper.delete_world(f"abuse-{name}")


def test_safe_foothold_shortens_only_refused_steps() -> None:
    """Rows: a gentle slope (kept), a 45 degree slope (half a step: 0.75 of it rises 0.525 m > 0.45 m),
    a wall just ahead of the feet (a quarter step back), an edge between the two feet (the foot steps
    where it stands), a block step higher than :data:`MAX_EDGE_UP` (short of it)."""
    legs = np.full(5, 0.9)
    walls = np.array([np.inf, np.inf, 0.3, np.inf, 0.5])

    def ground(x: np.ndarray, z: np.ndarray) -> np.ndarray:
        x, z = np.broadcast_arrays(x, z)
        rate = np.array([0.1, 1.0, 0.0, 0.0, 0.0]).reshape(-1, *[1] * (x.ndim - 1))
        wall = walls.reshape(rate.shape)
        height = np.array([0.0, 0.0, 2.0, 0.0, MAX_EDGE_UP + 0.05]).reshape(rate.shape)
        ledge = np.array([0.0, 0.0, 0.0, 1.0, 0.0]).reshape(rate.shape) * (z < 0.0)
        return rate * x + np.where(x > wall, height, 0.0) + ledge

    def place(nominal_x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        z = np.full(5, 0.1)
        toe_over = (nominal_x < walls) & (nominal_x + 0.2 > walls)
        return nominal_x, ground(nominal_x[:, None], z[:, None])[:, 0], np.where(toe_over, 10.0, 0.0)

    nominal = np.full(5, 0.7)
    x, y, slope = place(nominal)
    hold = np.stack([x, y, np.full(5, 0.1)], axis=1)
    other_y = ground(np.zeros((5, 1)), np.full((5, 1), -0.1))[:, 0]
    other = np.stack([np.zeros(5), other_y, np.full(5, -0.1)], axis=1)
    own_y = ground(np.full((5, 1), -0.7), np.full((5, 1), 0.1))[:, 0]
    own = np.stack([np.full(5, -0.7), own_y, np.full(5, 0.1)], axis=1)
    got_nominal, got = safe_foothold(nominal, hold, slope, np.zeros(5), other, np.full(5, -0.7), own,
                                     np.full(5, 0.7), legs, place, ground)
    assert got_nominal[0] == 0.7 and got[0, 1] == pytest.approx(0.07), "allowed: kept"
    assert got_nominal[1] == pytest.approx(0.35) and abs(got[1, 1]) <= MAX_RISE_SHARE * 0.9, "steep: half"
    assert got_nominal[2] == pytest.approx(0.0) and got[2, 1] == 0.0, "wall ahead: beside the other foot"
    assert got_nominal[3] == -0.7 and np.array_equal(got[3], own[3]), "an edge between the feet: stays"
    assert 0.0 < got_nominal[4] < 0.5 - 0.2 and got[4, 1] == 0.0, "a block step too high: short of it"
