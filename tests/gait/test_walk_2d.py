"""Issue 6's measured checks: walking in a 2-D world (turns, paths, start and stop, targets).

Three module-scoped simulations (flat, hills, stairs at an angle), each with
several steered walkers far enough apart not to meet. On each, the walking
issue's measures (planted slip < 3 mm, stance penetration < 5 mm, no NaN, no
joint rotation step > 10 degrees per 60 Hz frame) must hold, and walkers sent
to targets stand within 0.3 m of them at the end.
"""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_heightfield, heightfield_from_grid, hills_heightfield, stairs_heightfield
from gait_systems import metrics
from gait_systems.kernels.clock import MIDSTANCE
from gait_systems.recording import Recording, record_walk
from tests.gait.conftest import canonical_model

SLIP_MAX = 0.003
STANCE_PENETRATION_MAX = 0.005
JUMP_MAX = np.radians(10.0)
TARGET_REACH = 0.3
DT = 1.0 / 60.0
ZIG_RADIUS = 0.25
"""The zig-zag's arrive radius (m): its waypoints count as reached when the coming step passes them
this close; 0.3 m and less used to send the walker round its first waypoint (0.4 m needed)."""


@dataclasses.dataclass
class Walk:
    terrain: object
    rec: Recording
    entities: dict[str, int]
    targets: dict[str, tuple[float, float]]
    centres: dict[str, tuple[float, float]]
    final: dict[str, gs.WalkerProbe]
    roll: np.ndarray  # (F, W, 2) feet's side roll, radians

    def row(self, label: str) -> int:
        return int(np.nonzero(self.rec.entities == self.entities[label])[0][0])


def circle(centre: tuple[float, float], radius: float, points: int = 24, start: float = -np.pi / 2):
    """Waypoints around a circle, counter-clockwise seen from above (+Y), first after ``start``."""
    angles = start + np.linspace(0.0, 2 * np.pi, points, endpoint=False)[1:]
    angles = np.append(angles, start + 2 * np.pi)
    return [(centre[0] + radius * np.cos(a), centre[1] - radius * np.sin(a)) for a in angles]


def _simulate(world: str, terrain, walkers: dict[str, dict], frames: int, schedule=None) -> Walk:
    esper.switch_world(world)
    esper.clear_database()
    gs.install_gait_systems(terrain)
    model = canonical_model()
    entities, targets, centres = {}, {}, {}
    for label, spec in walkers.items():
        e = gs.spawn_walker(model, position=spec["at"], heading=spec.get("heading", 0.0))
        if "component" in spec:
            esper.add_component(e, spec["component"])
        entities[label] = e
        if "target" in spec:
            targets[label] = spec["target"]
        if "centre" in spec:
            centres[label] = spec["centre"]
    rolls = []

    def on_frame(i: int) -> None:
        if i:
            rolls.append(gs.gait_world().pool.view("sideroll_foot").copy())
        if schedule is not None:
            schedule(i, entities)

    rec = record_walk(frames, DT, on_frame)
    rolls.append(gs.gait_world().pool.view("sideroll_foot").copy())
    final = {label: gs.probe(e) for label, e in entities.items()}
    walk = Walk(terrain, rec, entities, targets, centres, final, np.array(rolls))
    esper.switch_world("default")
    esper.delete_world(world)
    return walk


def _start_stop(i: int, entities: dict[str, int]) -> None:
    """Speed changes at any time: walk, stop, stand, start, slow, turn on the spot, walk on."""
    plan = {0: (1.3, 0.0), 150: (0.0, 0.0), 330: (1.0, 0.0), 420: (0.5, 0.0), 480: (0.0, 1.6),
            660: (1.3, 1.6), 780: (0.0, 1.6)}
    if i in plan:
        intent = esper.component_for_entity(entities["start_stop"], gs.WalkIntent)
        intent.speed, intent.heading = plan[i]


@pytest.fixture(scope="module")
def flat() -> Walk:
    terrain = flat_heightfield((60.0, 60.0), 1.0, origin=(-30.0, -30.0))
    zig = [(3.0 * k, 8.0 + (0.8 if k % 2 else -0.8)) for k in range(1, 5)]
    return _simulate("walk2d-flat", terrain, {
        "circle": {"at": (0.0, 0.0), "centre": (0.0, -2.0),
                   "component": gs.PathFollower(waypoints=circle((0.0, -2.0), 2.0), loop=True,
                                                arrive_radius=0.45, speed=1.1)},
        "zigzag": {"at": (0.0, 8.0), "component": gs.PathFollower(waypoints=zig, arrive_radius=ZIG_RADIUS)},
        "start_stop": {"at": (0.0, 16.0), "component": gs.WalkIntent(speed=1.3, heading=0.0)},
        "target": {"at": (-10.0, -12.0), "target": (-4.0, -16.0),
                   "component": gs.WalkIntent(speed=1.3, target=(-4.0, -16.0))},
        "behind": {"at": (-20.0, 0.0), "heading": 0.0, "target": (-22.5, 0.5),
                   "component": gs.WalkIntent(speed=1.0, target=(-22.5, 0.5))},
    }, 960, _start_stop)


@pytest.fixture(scope="module")
def hills() -> Walk:
    terrain = hills_heightfield((40.0, 40.0), 0.5, roughness=0.8, seed=4, amplitude=0.8,
                                origin=(-20.0, -20.0))
    return _simulate("walk2d-hills", terrain, {
        "target": {"at": (-8.0, -8.0), "target": (-2.0, -3.0),
                   "component": gs.WalkIntent(speed=1.2, target=(-2.0, -3.0))},
        "target2": {"at": (8.0, 8.0), "heading": 2.0, "target": (3.0, 12.0),
                    "component": gs.WalkIntent(speed=1.0, target=(3.0, 12.0))},
        "circle": {"at": (6.0, -6.0), "centre": (6.0, -8.0),
                   "component": gs.PathFollower(waypoints=circle((6.0, -8.0), 2.0), loop=True,
                                                arrive_radius=0.45, speed=1.1)},
    }, 720)


@pytest.fixture(scope="module")
def stairs() -> Walk:
    # Flights rising toward heading 0.5 with a top landing and the same flights down again; walkers
    # cross them at an angle (about 25 degrees off the flights' direction), up and over.
    terrain = stairs_heightfield((40.0, 40.0), 0.1, start=(0.0, 0.0), heading=0.5, step_height=0.12,
                                 step_depth=0.4, steps=6, flights=1, top_length=1.6, origin=(-20.0, -20.0))
    over = [(2.0 * np.cos(0.07) * k, -2.0 * np.sin(0.07) * k) for k in range(1, 5)]
    return _simulate("walk2d-stairs", terrain, {
        "over": {"at": (-2.5, 0.6),
                 "component": gs.PathFollower(waypoints=over, arrive_radius=0.4, speed=1.1)},
        "target": {"at": (-2.0, 3.0), "target": (2.2, 0.4),
                   "component": gs.WalkIntent(speed=1.0, target=(2.2, 0.4))},
        # Unsteered walkers crossing the same stairs straight: the base gait's own figures.
        "straight": {"at": (-2.5, -1.5), "heading": 0.5 - 0.45},
        "straight2": {"at": (-2.5, -3.5), "heading": 0.5 + 0.45},
    }, 720)


WALKS = ("flat", "hills", "stairs")


@pytest.fixture(params=WALKS)
def walk(request) -> Walk:
    return request.getfixturevalue(request.param)


def test_no_nan_or_infinity(walk) -> None:
    assert metrics.all_finite(walk.rec)


def test_planted_feet_do_not_slide(walk) -> None:
    slip = metrics.planted_slip(walk.rec)
    assert slip.size >= 10
    assert slip.max() < SLIP_MAX, f"worst planted slip {slip.max() * 1000:.2f} mm"


def test_planted_feet_stay_within_5_mm_of_the_terrain(walk) -> None:
    height, swing = metrics.clearance(walk.rec, walk.terrain)
    stance = height[~swing]
    assert stance.min() > -STANCE_PENETRATION_MAX, f"stance foot {stance.min() * 1000:.1f} mm deep"


def test_no_joint_angle_jumps(walk) -> None:
    """10 degrees per 60 Hz frame for every walker sent somewhere (circle, zig-zag, targets, over the
    stairs at an angle: 9.5 deg at most). The unsteered ``straight`` walkers on the stairs are the
    base gait's reference there, not checked here: 11.4 deg at toe off, issue 4's open stairs
    shortfall (a strict xfail in ``test_measures``)."""
    steered = [label for label in walk.entities if not label.startswith("straight")]
    worst = {label: float(np.degrees(metrics.joint_angle_steps(walk.rec)[:, walk.row(label)].max()))
             for label in steered}
    bad = {label: round(v, 1) for label, v in worst.items() if v >= np.degrees(JUMP_MAX)}
    assert not bad, f"joint rotation changes of 10 degrees or more in one frame: {bad}"


def test_walkers_reach_their_targets(walk) -> None:
    assert walk.targets
    for label, target in walk.targets.items():
        root = walk.final[label].root_ws
        miss = float(np.hypot(root[0] - target[0], root[2] - target[1]))
        assert miss < TARGET_REACH, f"{label}: stopped {miss:.2f} m from its target"
        assert all(walk.final[label].contact), f"{label}: not standing on both feet"


def test_circle_walkers_keep_to_a_2_m_radius(walk) -> None:
    """After the first quarter turn (the walker starts on the circle heading along its tangent)."""
    for label, centre in walk.centres.items():
        pelvis = walk.rec.joints_ws[240:, walk.row(label), 0]
        radius = np.hypot(pelvis[:, 0] - centre[0], pelvis[:, 2] - centre[1])
        assert 1.6 < radius.min() and radius.max() < 2.4, (label, radius.min(), radius.max())
        turned = np.unwrap(np.arctan2(-(pelvis[:, 2] - centre[1]), pelvis[:, 0] - centre[0]))
        assert turned[-1] - turned[0] > np.pi, f"{label}: {np.degrees(turned[-1] - turned[0]):.0f} deg round"


def test_zigzag_turns_both_ways_and_ends_at_its_last_waypoint(flat) -> None:
    """It passes every waypoint (at 3 m spacing, 0.8 m either side) without circling one: it never
    walks back along x, and swings out past the waypoints' line by a few decimetres at most."""
    row = flat.row("zigzag")
    pelvis = flat.rec.joints_ws[:, row, 0]
    z = pelvis[:, 2]
    assert z.max() - z.min() > 1.0
    back = np.max(np.maximum.accumulate(pelvis[:, 0]) - pelvis[:, 0])
    assert back < 0.05, f"walked {back:.2f} m back along the zig-zag"
    assert z.min() > 7.2 - 0.4 and z.max() < 8.8 + 0.4, (z.min(), z.max())
    root = flat.final["zigzag"].root_ws
    assert np.hypot(root[0] - 12.0, root[2] - 7.2) < TARGET_REACH


def test_start_stop_sequence_stands_still_with_feet_side_by_side(flat) -> None:
    row = flat.row("start_stop")
    heel = flat.rec.heel_ws[:, row]
    for frame in (320, 950):  # standing after the first stop and after the turn and last stop
        moved = np.abs(heel[frame] - heel[frame - 30]).max()
        assert moved < 1e-9, f"frame {frame}: feet moved {moved * 1000:.2f} mm while standing"
        beside = heel[frame, 0] - heel[frame, 1]  # left minus right: to the left (-Z) across the heading
        heading = flat.final["start_stop"].heading if frame > 900 else 0.0
        forward = beside[0] * np.cos(heading) - beside[2] * np.sin(heading)
        across = beside[0] * np.sin(heading) + beside[2] * np.cos(heading)
        assert abs(forward) < 0.05 and -0.25 < across < -0.03 and abs(beside[1]) < 0.01, (forward, across)
    pelvis = flat.rec.joints_ws[:, row, 0]
    assert np.hypot(*(pelvis[440] - pelvis[340])[::2]) > 0.5  # it started again


def test_turn_on_the_spot_faces_the_wished_heading(flat) -> None:
    """Asked to face 1.6 rad while standing (frame 480), it steps round on the spot, then walks."""
    row = flat.row("start_stop")
    pelvis = flat.rec.joints_ws[:, row, 0]
    on_spot = np.hypot(*(pelvis[650] - pelvis[480])[::2])
    assert on_spot < 0.5, f"turning on the spot moved the pelvis {on_spot:.2f} m"
    walked = pelvis[775] - pelvis[660]
    assert abs(np.arctan2(-walked[2], walked[0]) - 1.6) < 0.25
    assert abs(flat.final["start_stop"].heading - 1.6) < 0.15


def test_a_target_behind_turns_the_walker_round(flat) -> None:
    root = flat.final["behind"].root_ws
    assert np.hypot(root[0] + 22.5, root[2] - 0.5) < TARGET_REACH


def _side_slope(angle_deg: float):
    """Ground rising to the walkers' left (-Z) by ``angle_deg`` (a 2-D grid as a game would pass one)."""
    z = np.arange(0.0, 16.01, 0.5) - 8.0
    rows = -np.tan(np.radians(angle_deg)) * z
    return heightfield_from_grid(np.repeat(rows[:, None], 41, axis=1), 0.5, origin=(-10.0, -8.0))


def test_feet_roll_to_the_side_slope_within_their_range() -> None:
    """Walking across a slope rising to the left, planted feet roll with it (the slope along each
    foot's own side axis), up to the anatomical limit of 20 deg; the contacts stay planted."""
    for angle in (12.0, 30.0):
        walk = _simulate("walk2d-side", _side_slope(angle), {"across": {"at": (-3.0, 0.0)}}, 180)
        assert metrics.planted_slip(walk.rec).max() < SLIP_MAX
        yaw = walk.rec.foot_yaw[60:, 0]
        mid = walk.rec.phase[60:, 0] == MIDSTANCE
        want = np.minimum(np.degrees(np.arctan(np.tan(np.radians(angle)) * np.cos(yaw))), 20.0)
        got = np.degrees(walk.roll[60:, 0])
        assert mid.sum() > 20
        assert np.allclose(got[mid], want[mid], atol=0.05), (angle, got[mid].min(), got[mid].max())
        assert np.abs(got).max() <= 20.0 + 1e-9
    flat_roll = _simulate("walk2d-level", flat_heightfield((20.0, 20.0), 1.0, origin=(-10.0, -10.0)),
                          {"level": {"at": (0.0, 0.0)}}, 60).roll
    assert np.all(flat_roll == 0.0)
