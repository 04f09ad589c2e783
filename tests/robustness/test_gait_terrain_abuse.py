"""2 m cliffs, 1 m steps and 45 degree slopes, up and down: walkers stop or take short steps, never
NaN, never through the ground (issue 9; the rule is ``gait_systems.kernels.safety``)."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from benchmarks.soak import GaitWatch
from engine.terrain import heightfield_from_grid, profile_from_samples, stairs_heightfield
from gait_systems.kernels.safety import MAX_RISE_SHARE, safe_foothold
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
    "step_up_0.4m": (lambda: _edge(0.4), "reach"),  # taken by the adult (0.46 m allowed), not the child
    "step_down_0.4m": (lambda: _edge(-0.4), "reach"),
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
            expected = "climbs" if 0.4 <= MAX_RISE_SHARE * leg else "stops"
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
    legs = np.full(3, 0.9)
    nominal = np.array([0.7, 0.7, 0.7])
    y = np.array([0.1, 2.0, 0.7])  # allowed, cliff (steep under every foothold), steep: half a step
    steep = 1.0  # 45 degrees: 0.75 of the step rises 0.525 m > 0.45 m, half a step 0.35 m

    def place(nominal_x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return nominal_x, np.array([0.1, 2.0, steep]) * nominal_x, np.array([0.0, 5.0, 0.0])

    got_nominal, got_x, got_y = safe_foothold(nominal, nominal.copy(), y, np.zeros(3), np.zeros(3),
                                              np.full(3, 0.01), np.zeros(3), np.full(3, 0.7), legs, place)
    assert got_nominal[0] == 0.7 and got_y[0] == 0.1
    assert got_nominal[1] == 0.0 and got_x[1] == 0.01 and got_y[1] == 0.0  # beside the other foot
    assert got_nominal[2] == pytest.approx(0.35) and abs(got_y[2]) <= MAX_RISE_SHARE * 0.9
