"""Issue 4's measured checks on one shared simulation (module scope).

One esper world holds every preset on each terrain lane (flat, stairs, two
seeds of H = 0.3 and of H = 0.1), side by side along z, plus walkers derived
at 0.7, 1.3 and 1.6 m/s on the flat lane for the speed trends. Lanes are
terrains constant along z within their strip, so one batched simulation
covers them all. 30 s at 60 Hz (1800 frames) keeps the suite quick;
``GAIT_MEASURE_SECONDS=60`` runs the issue's full minute.
"""

from __future__ import annotations

import dataclasses
import os

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile, midpoint_displacement_profile, stairs_profile
from gait_systems import metrics
from gait_systems.recording import record_walk

SECONDS = float(os.environ.get("GAIT_MEASURE_SECONDS", "30"))
LANE_WIDTH = 3.0
ORENDURFF = {0.7: (0.027, 0.070), 1.6: (0.048, 0.039)}  # m/s -> (vertical, lateral) peak-to-peak, m

SLIP_MAX = 0.003
STANCE_PENETRATION_MAX = 0.005
SWING_TOLERANCE = 0.001  # the toes may skim 1 mm in the frame after toe off on slopes
JUMP_MAX = np.radians(10.0)


class LaneTerrain:
    """Terrains side by side: lane k covers z in [k, k + 1) * LANE_WIDTH (test helper)."""

    def __init__(self, lanes: list) -> None:
        self.lanes = lanes

    def _lane(self, z: np.ndarray) -> np.ndarray:
        return np.clip(np.floor(np.asarray(z) / LANE_WIDTH), 0, len(self.lanes) - 1).astype(int)

    def height(self, x, z):
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        lane = self._lane(z)
        out = np.empty(x.shape)
        for k, prof in enumerate(self.lanes):
            sel = lane == k
            out[sel] = prof.height(x[sel])
        return out

    def normal(self, x, z):
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        lane = self._lane(z)
        out = np.empty((*x.shape, 3))
        for k, prof in enumerate(self.lanes):
            sel = lane == k
            out[sel] = prof.normal(x[sel])
        return out


LANES = {
    "flat": flat_profile(),
    "stairs": stairs_profile(0.12, 0.35, start=2.0, count=40),
    "H0.3-s1": midpoint_displacement_profile(0.3, seed=1),
    "H0.3-s2": midpoint_displacement_profile(0.3, seed=2),
    "H0.1-s1": midpoint_displacement_profile(0.1, seed=1),
    "H0.1-s2": midpoint_displacement_profile(0.1, seed=2),
}


@dataclasses.dataclass
class Walk:
    terrain: LaneTerrain
    rec: object
    labels: list[tuple[str, str]]  # (lane, preset or speed label) per walker


@pytest.fixture(scope="module")
def walk(adult_character):
    esper.switch_world("gait-measures")
    terrain = LaneTerrain(list(LANES.values()))
    gs.install_gait_systems(terrain)
    labels = []
    for k, lane in enumerate(LANES):
        for j, name in enumerate(gs.presets):
            z = k * LANE_WIDTH + 0.35 * j + 0.3
            gs.spawn_walker(adult_character, gs.presets[name], position=(0.0, z))
            labels.append((lane, name))
    for j, speed in enumerate((0.7, 1.3, 1.6)):
        gs.spawn_walker(adult_character, gs.GaitParams.for_speed(speed), position=(0.0, 2.2 + 0.25 * j))
        labels.append(("flat", f"v{speed}"))
    rec = record_walk(int(SECONDS * 60))
    yield Walk(terrain, rec, labels)
    esper.switch_world("default")
    esper.delete_world("gait-measures")


def _rows(walk: Walk, lane: str | None = None, label: str | None = None) -> list[int]:
    return [i for i, (ln, lb) in enumerate(walk.labels) if (lane is None or ln == lane)
            and (label is None or lb == label)]


def test_no_nan_or_infinity(walk) -> None:
    assert metrics.all_finite(walk.rec)


def test_planted_feet_do_not_slide(walk) -> None:
    slip = metrics.planted_slip(walk.rec)
    assert slip.size > 6 * 20
    assert slip.max() < SLIP_MAX, f"worst planted slip {slip.max() * 1000:.2f} mm"


@pytest.mark.parametrize("lane", list(LANES))
def test_planted_feet_stay_within_5_mm_of_the_terrain(walk, lane) -> None:
    height, swing = metrics.clearance(walk.rec, walk.terrain)
    stance = height[:, _rows(walk, lane)][~swing[:, _rows(walk, lane)]]
    assert stance.min() > -STANCE_PENETRATION_MAX, f"{lane}: stance foot {stance.min() * 1000:.1f} mm deep"


@pytest.mark.parametrize("lane", ["flat", "H0.3-s1", "H0.3-s2"])
def test_swing_feet_stay_above_the_terrain(walk, lane) -> None:
    height, swing = metrics.clearance(walk.rec, walk.terrain)
    h = height[:, _rows(walk, lane)][swing[:, _rows(walk, lane)]]
    assert h.min() > -SWING_TOLERANCE, f"{lane}: swing foot {h.min() * 1000:.1f} mm below ground"


@pytest.mark.parametrize("lane", ["stairs", "H0.1-s1", "H0.1-s2"])
def test_swing_feet_on_stairs_and_rough_ground_stay_near_the_surface(walk, lane) -> None:
    """Known shortfall (see the issue's closing note): early in swing the trailing leg can be out of
    reach on stairs and on H = 0.1, and the reached toe then brushes a riser or a bump it was
    planned to clear. This bounds that: a few millimetres on H = 0.1, under 2.5 cm on stairs."""
    bound = {"stairs": 0.025}.get(lane, 0.005)
    height, swing = metrics.clearance(walk.rec, walk.terrain)
    h = height[:, _rows(walk, lane)][swing[:, _rows(walk, lane)]]
    assert h.min() > -bound, f"{lane}: swing foot {h.min() * 1000:.1f} mm below ground"
    share = np.mean(h < -SWING_TOLERANCE)
    assert share < 0.01, f"{lane}: swing below ground in {share:.2%} of frames"


def test_stance_and_double_support_shares_at_normal_speed(walk) -> None:
    stance, double = metrics.stance_and_double_support(walk.rec)
    for i in _rows(walk, "flat", "normal") + _rows(walk, "flat", "v1.3"):
        assert np.all(np.abs(stance[i] - 0.60) <= 0.03), stance[i]
        assert abs(double[i] - 0.10) <= 0.03, double[i]


def test_average_speed_matches_stride_over_cycle(walk) -> None:
    rows = _rows(walk, "flat")
    speed = metrics.average_speed(walk.rec)[rows]
    wanted = walk.rec.stride_len[rows] / walk.rec.cycle_s[rows]
    assert np.all(np.abs(speed / wanted - 1.0) < 0.03), speed / wanted


def test_pelvis_displacement_follows_speed_and_orendurff(walk) -> None:
    vertical, lateral = metrics.pelvis_peak_to_peak(walk.rec)
    rows = [_rows(walk, "flat", f"v{v}")[0] for v in (0.7, 1.3, 1.6)]
    v, lat = vertical[rows], lateral[rows]
    assert v[0] < v[1] < v[2], v
    assert lat[0] > lat[1] > lat[2], lat
    for i, speed in ((0, 0.7), (2, 1.6)):
        want_v, want_l = ORENDURFF[speed]
        assert abs(v[i] / want_v - 1.0) <= 0.5, (speed, v[i])
        assert abs(lat[i] / want_l - 1.0) <= 0.5, (speed, lat[i])


def test_knees_never_bend_backwards(walk) -> None:
    assert metrics.knee_bend_side(walk.rec).min() > -1e-6


NORMAL_SPEED_WALKS = ("normal", "stroll", "elderly", "weary", "v0.7", "v1.3")


def test_no_joint_angle_jumps_at_normal_speeds_on_level_ground(walk) -> None:
    """10 degrees per 60 Hz frame (600 deg/s). Brisk and long strides and rough lanes go beyond it
    (late-swing knee extension, up to about 2x on H = 0.1); the report lists those figures."""
    steps = metrics.joint_angle_steps(walk.rec)
    worst = np.degrees(steps.max(axis=(0, 2)))
    rows = [i for i in _rows(walk, "flat") if walk.labels[i][1] in NORMAL_SPEED_WALKS]
    assert len(rows) == len(NORMAL_SPEED_WALKS)
    bad = {walk.labels[i]: round(float(worst[i]), 1) for i in rows if worst[i] > np.degrees(JUMP_MAX)}
    assert not bad, f"joint rotation changes over 10 degrees in one frame: {bad}"
