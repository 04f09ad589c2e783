"""Walls, ledges and narrow gaps (issue 17): walkers stop short of them or walk along them, never through.

One shared simulation (module scope) on a height field holding every case side by side along z, each
walker steered by a :class:`gait_systems.WalkIntent` (one walker nobody steers). The game course's
pieces are 0.7-0.75 m high with sheer sides, so the walls and ledges here are 0.75 m. Checked on
every frame of every walker: no heel or toe point further than a stride from where its step was
planned (the swing's line from its start to its foothold, the planted foot's heel), heel and toe never
inside the ground, and for each case where the walker ends up.
"""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import heightfield_from_grid
from gait_systems.kernels.clock import SWING

CELL = 0.05
X0, X1 = -3.0, 16.0
BAND = 6.0
"""Each case has a band of z this wide to itself."""
WALL_X = 6.0
HIGH = 0.75
SECONDS = 12.0


def _grid() -> tuple[np.ndarray, np.ndarray]:
    x = np.arange(X0, X1 + CELL / 2, CELL)
    z = np.arange(0.0, len(CASES) * BAND + CELL / 2, CELL)
    return np.meshgrid(x, z)


def _band(z: np.ndarray, k: int) -> np.ndarray:
    return (z >= k * BAND) & (z < (k + 1) * BAND)


CASES = {
    # name: (ground height at (x, z from the band's middle), start x, heading, speed, what the walker does)
    "wall ahead": (lambda x, z: np.where(x > WALL_X, HIGH, 0.0), 0.0, 0.0, 1.3, "stops"),
    "wall ahead, brisk": (lambda x, z: np.where(x > WALL_X, HIGH, 0.0), 0.0, 0.0, 1.9, "stops"),
    "ledge ahead": (lambda x, z: np.where(x > WALL_X, -HIGH, 0.0), 0.0, 0.0, 1.3, "stops"),
    "block step 0.3 m": (lambda x, z: np.where(x > WALL_X, 0.3, 0.0), 0.0, 0.0, 1.3, "stops"),
    "stair 0.15 m": (lambda x, z: np.where(x > WALL_X, 0.15, 0.0), 0.0, 0.0, 1.3, "passes"),
    "wall at 45 deg": (lambda x, z: np.where(x - WALL_X > z, HIGH, 0.0), 0.0, 0.0, 1.3, "along"),
    "gap of 0.9 m": (lambda x, z: np.where((np.abs(x - WALL_X - 0.5) < 0.5) & (np.abs(z) > 0.45), HIGH, 0.0),
                     0.0, 0.0, 1.3, "passes"),
    "gap of 0.2 m": (lambda x, z: np.where((np.abs(x - WALL_X - 0.5) < 0.5) & (np.abs(z) > 0.1), HIGH, 0.0),
                     0.0, 0.0, 1.3, "stops"),
    "wall beside": (lambda x, z: np.where(z > 0.3, HIGH, 0.0), 0.0, 0.0, 1.3, "passes"),
    "wall closing in at 10 deg": (lambda x, z: np.where(z < -1.0 + 0.18 * x, HIGH, 0.0), 0.0, 0.0, 1.3,
                                  "passes"),
    "ledge closing in at 10 deg": (lambda x, z: np.where(z < -1.0 + 0.18 * x, -HIGH, 0.0), 0.0, 0.0, 1.3,
                                   "passes"),
    "wall ahead, nobody steering": (lambda x, z: np.where(x > WALL_X, HIGH, 0.0), 0.0, 0.0, None, "stops"),
}


def course_walls():
    """The cases' ground: case ``k`` in z band ``k`` (its own coordinates centred on the band)."""
    gx, gz = _grid()
    heights = np.zeros_like(gx)
    for k, (ground, *_rest) in enumerate(CASES.values()):
        band = _band(gz, k)
        heights[band] = ground(gx[band], gz[band] - (k + 0.5) * BAND)
    return heightfield_from_grid(heights, CELL, origin=(X0, 0.0), interpolation="linear")


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    t = np.clip(np.sum((p - a) * d, -1) / np.maximum(np.sum(d * d, -1), 1e-12), 0.0, 1.0)
    return np.linalg.norm(a + t[..., None] * d - p, axis=-1)


def plan_deviation() -> np.ndarray:
    """How far ``(W, 2)`` each foot's heel or toe is from where its step was planned, metres: in swing
    from the line of the swing's start to its foothold, in stance from the heel's landing point (the
    toe a foot's length less)."""
    gait = gs.gait_world()
    pool = gait.pool
    heel, toe = gait.to_world(pool.view("heel_wf")), gait.to_world(pool.view("toe_wf"))
    start, hold = gait.to_world(pool.view("swing_start_wf")), gait.to_world(pool.view("foothold_wf"))
    landed = gait.to_world(pool.view("heel_anchor_wf"))
    foot = np.linalg.norm(pool.view("toe_off_ms") - pool.view("heel_off_ms"), axis=-1)
    swing = pool.view("phase") == SWING
    worst = np.zeros(swing.shape)
    for point, slack in ((heel, 0.0), (toe, foot)):
        off = np.where(swing, _segment_distance(point, start, hold), np.linalg.norm(point - landed, axis=-1))
        worst = np.maximum(worst, off - slack)
    return worst


@dataclasses.dataclass
class Walls:
    terrain: object
    names: list[str]
    entities: list[int]
    roots: np.ndarray  # (F, W, 3) hips
    feet: np.ndarray  # (F, W, 4, 3) heels then toes
    deviation: np.ndarray  # (F, W, 2)
    phase: np.ndarray  # (F, W, 2)
    stride: np.ndarray  # (W,)


@pytest.fixture(scope="module")
def walls(adult_character):
    esper.switch_world("walls")
    terrain = course_walls()
    gs.install_gait_systems(terrain)
    names, entities = list(CASES), []
    for k, (_, x, heading, speed, _) in enumerate(CASES.values()):
        entity = gs.spawn_walker(adult_character, gs.presets["normal"], position=(x, (k + 0.5) * BAND),
                                 heading=heading)
        if speed is not None:
            esper.add_component(entity, gs.WalkIntent(speed=speed, heading=heading))
        entities.append(entity)
    gait = gs.gait_world()
    roots, feet, deviation, phase = [], [], [], []
    for _ in range(int(SECONDS * 60)):
        esper.process(1 / 60)
        probes = [gs.probe(e) for e in entities]
        roots.append([p.root_ws for p in probes])
        feet.append([np.concatenate([p.heel_ws, p.toe_ws]) for p in probes])
        deviation.append(plan_deviation())
        phase.append(gait.pool.view("phase").copy())
    stride = 2.0 * gait.effective_params(np.arange(len(entities)))["step"]
    yield Walls(terrain, names, entities, np.array(roots), np.array(feet), np.array(deviation),
                np.array(phase), stride)
    esper.switch_world("default")
    esper.delete_world("walls")


def _case(walls: Walls, name: str) -> int:
    return walls.names.index(name)


def test_no_foot_point_leaves_its_planned_step_by_a_stride(walls):
    worst = walls.deviation.max(axis=(0, 2))
    bad = {n: round(float(w), 2) for n, w, s in zip(walls.names, worst, walls.stride, strict=True) if w >= s}
    assert not bad, f"heel or toe further than a stride from its planned step: {bad}"
    assert worst.max() < 0.3, f"worst {worst.max():.2f} m from the planned step"


def test_feet_never_inside_the_ground(walls):
    f = walls.feet
    depth = walls.terrain.height(f[..., 0], f[..., 2]) - f[..., 1]
    assert depth.max() < 0.005, f"a foot {depth.max() * 1000:.1f} mm inside the ground"


@pytest.mark.parametrize("name", [n for n, c in CASES.items() if c[4] == "stops"])
def test_walker_stops_short_of_the_edge_with_its_feet_planted(walls, name):
    k = _case(walls, name)
    x_feet = walls.feet[:, k, :, 0]
    edge = WALL_X
    assert x_feet.max() < edge, f"{name}: a foot went to x = {x_feet.max():.2f} past the edge at {edge}"
    assert x_feet[-1].max() > edge - 0.9, f"{name}: stopped {edge - x_feet[-1].max():.2f} m short of the edge"
    last = walls.feet[-120:, k]
    assert np.abs(last - last[0]).max() < 1e-3, f"{name}: the feet still move in the last 2 s (marking time)"
    assert not np.any(walls.phase[-120:, k] == SWING), f"{name}: a foot still swings"


@pytest.mark.parametrize("name", [n for n, c in CASES.items() if c[4] == "passes"])
def test_walker_walks_on_where_the_way_is_open(walls, name):
    k = _case(walls, name)
    assert walls.roots[-1, k, 0] > WALL_X + 3.0, f"{name}: only got to x = {walls.roots[-1, k, 0]:.2f}"


def test_no_foot_climbs_a_wall_or_goes_down_a_ledge(walls):
    f = walls.feet
    ground = np.abs(walls.terrain.height(f[..., 0], f[..., 2])).max(axis=(0, 2))
    bad = {n: round(float(g), 2) for n, g in zip(walls.names, ground, strict=True) if g > 0.16}
    assert not bad, f"a foot on ground this high above or below the start (only the 0.15 m stair may): {bad}"


def test_a_gap_as_wide_as_a_body_is_walked_through_on_the_ground(walls):
    k = _case(walls, "gap of 0.9 m")
    f = walls.feet[:, k]
    ground = walls.terrain.height(f[..., 0], f[..., 2])
    assert ground.max() < 0.01, "no foot on the walls"
    hips_z = walls.roots[:, k, 2] - (k + 0.5) * BAND
    through = np.abs(walls.roots[:, k, 0] - WALL_X - 0.5) < 0.5
    assert np.abs(hips_z[through]).max() < 0.45 - 0.15, "the hips keep clear of the walls in the gap"


def test_a_wall_met_at_a_slant_is_walked_along(walls):
    k = _case(walls, "wall at 45 deg")
    f = walls.feet[:, k]
    ground = walls.terrain.height(f[..., 0], f[..., 2])
    assert ground.max() < 0.01, "no foot up the wall"
    along = walls.roots[-1, k, 2] - (k + 0.5) * BAND
    assert along > 2.0, f"walked only {along:.2f} m along the wall (toward +z, where it gives way)"
