"""Issue 23: walking with a facing apart from the travel direction, on one shared simulation.

On each lane (flat, random H = 0.3 ground, 10-degree ramps up and down, stairs) five walkers travel
+X while facing 0, 45, 90, 135 and 180 degrees away from it (so ahead, at a forward slant, sideways,
at a backward slant and backward), each at a speed its direction allows; the walking issue's bounds
hold for every one of them (planted slip < 3 mm, heel and toe < 5 mm below the ground, no NaN, no
knee bent backward, no joint turning 10 degrees in a 60 Hz frame), the swing foot keeps 5 cm from
the stance foot, and each walks where it is sent, facing where it is told.
"""

from __future__ import annotations

import dataclasses
import math

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile, midpoint_displacement_profile, profile_from_samples
from gait_systems import metrics
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels import reach, steering
from gait_systems.kernels.clock import LOADING, SWING
from gait_systems.kernels.travel import speed_cap
from gait_systems.recording import record_walk
from gait_systems.world import gait_world

from .test_measures import JUMP_MAX, PENETRATION_MAX, SLIP_MAX, LaneTerrain, stair_hills

SECONDS = 14.0
TRAVEL = (0, 45, 90, 135, 180)
"""Degrees from the facing to the travel direction (to the walker's left)."""

SPEED = {d: None if d == 0 else round(float(speed_cap(np.radians([d]))[0]), 2) for d in TRAVEL}
"""Speed (m/s) asked of each travel direction: its cap (:func:`gait_systems.kernels.travel.speed_cap`:
0.6, 0.8, 0.63 and 1.0 m/s at 45, 90, 135 and 180 degrees; None ahead: the walker's own, 1.33 m/s)."""

FEET_GAP = 0.05
"""Least distance (m) between a swinging foot's centre line and the stance foot's."""

OWN_SPEED = gs.presets["normal"].speed
"""The normal preset's own speed, m/s."""

SPACING = 2.5
"""Distance (m) between the walkers' lines of travel: each has a strip of ground to itself, clear of the
others (walkers step aside for one another within 1 m)."""


def ramp(degrees: float):
    """Level to x = 2 m, then a ramp of ``degrees`` (negative: down)."""
    return profile_from_samples(np.array([-10.0, 2.0, 60.0]), np.array([0.0, 0.0, 58.0 * math.tan(
        math.radians(degrees))]))


LANES = {
    "flat": flat_profile(),
    "H0.3": midpoint_displacement_profile(0.3, seed=1, length=135.0),
    "up10": ramp(10.0),
    "down10": ramp(-10.0),
    "stairs": stair_hills(),
}


class WalkerLanes(LaneTerrain):
    """The :data:`LANES` side by side along z, each :data:`SPACING` times ``per_lane`` wide (walkers a lane;
    default one a direction of :data:`TRAVEL`)."""

    def __init__(self, lanes: list, per_lane: int = len(TRAVEL)) -> None:
        super().__init__(lanes)
        self.width = SPACING * per_lane

    def _lane(self, z: np.ndarray) -> np.ndarray:
        return np.clip(np.floor(np.asarray(z) / self.width), 0, len(self.lanes) - 1).astype(int)


@dataclasses.dataclass
class Walk:
    terrain: LaneTerrain
    rec: object
    labels: list[tuple[str, int]]  # (lane, travel degrees) per walker


@pytest.fixture(scope="module")
def walk(adult_character):
    esper.switch_world("gait-facing")
    terrain = WalkerLanes(list(LANES.values()))
    gs.install_gait_systems(terrain)
    labels = []
    for k, lane in enumerate(LANES):
        for j, travel in enumerate(TRAVEL):
            facing = -math.radians(travel)  # travel +X, `travel` degrees to the walker's left
            z = SPACING * (len(TRAVEL) * k + j + 0.5)
            e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, z), heading=facing)
            esper.add_component(e, gs.WalkIntent(speed=SPEED[travel], heading=0.0, facing=facing))
            labels.append((lane, travel))
    rec = record_walk(int(SECONDS * 60))
    yield Walk(terrain, rec, labels)
    esper.switch_world("default")
    esper.delete_world("gait-facing")


def _rows(walk: Walk, lane: str | None = None) -> list[int]:
    return [i for i, (ln, _) in enumerate(walk.labels) if lane is None or ln == lane]


def test_no_nan_or_infinity(walk) -> None:
    assert metrics.all_finite(walk.rec)


def test_walkers_travel_where_sent_and_face_where_told(walk) -> None:
    """Over the last 8 s each walker moves +X (within 5 degrees) at its speed (within 15 %; on the
    stairs at least half of it: a tread a step, as walking ahead there) and keeps its frame on its
    facing."""
    start = int(6.0 * 60)
    hips = walk.rec.joints_ws[:, :, 0]
    for i, (lane, travel) in enumerate(walk.labels):
        d = hips[-1, i] - hips[start, i]
        speed = math.hypot(d[0], d[2]) / ((hips.shape[0] - 1 - start) * walk.rec.dt)
        direction = math.degrees(math.atan2(-d[2], d[0]))
        assert abs(direction) < 5.0, (lane, travel, direction)
        ratio = speed / (SPEED[travel] or OWN_SPEED)
        assert (0.5 if lane == "stairs" else 0.85) < ratio < 1.15, (lane, travel, speed)
        assert abs(math.degrees(walk.rec.heading[i]) + travel) < 1.0, (lane, travel, walk.rec.heading[i])


def test_planted_feet_do_not_slide(walk) -> None:
    slip = metrics.planted_slip(walk.rec)
    assert slip.size > len(walk.labels) * 10
    assert slip.max() < SLIP_MAX, f"worst planted slip {slip.max() * 1000:.2f} mm"


@pytest.mark.parametrize("lane", LANES)
def test_heel_and_toe_never_more_than_5_mm_below_the_terrain(walk, lane) -> None:
    height, _ = metrics.clearance(walk.rec, walk.terrain)
    h = height[:, _rows(walk, lane)]
    worst = np.unravel_index(np.argmin(h), h.shape)
    assert h.min() > -PENETRATION_MAX, (
        f"{lane}: heel or toe {h.min() * 1000:.1f} mm below (travel {TRAVEL[worst[1]]}, frame {worst[0]})")


def test_knees_never_bend_backwards(walk) -> None:
    bend = metrics.knee_bend_side(walk.rec)
    assert bend.min() > -1e-6, walk.labels[int(np.argmin(bend.min(axis=(0, 2))))]


@pytest.mark.parametrize("lane", LANES)
def test_no_joint_angle_jumps_more_than_10_degrees_between_frames(walk, lane) -> None:
    rows = _rows(walk, lane)
    worst = np.degrees(metrics.joint_angle_steps(walk.rec)[:, rows].max(axis=(0, 2)))
    bad = {walk.labels[i][1]: round(float(w), 1) for i, w in zip(rows, worst, strict=True)
           if w >= np.degrees(JUMP_MAX)}
    assert not bad, f"{lane}: joint rotation changes over 10 degrees in one frame (travel: deg): {bad}"


@pytest.mark.parametrize("lane", LANES)
def test_the_swing_foot_keeps_5_cm_from_the_stance_foot(walk, lane) -> None:
    rows = _rows(walk, lane)
    gap = metrics.swing_foot_gap(walk.rec)[:, rows].min(axis=0)
    bad = {walk.labels[i][1]: round(float(g) * 100, 1) for i, g in zip(rows, gap, strict=True)
           if g < FEET_GAP}
    assert not bad, f"{lane}: swing foot closer than 5 cm to the stance foot (travel: cm): {bad}"


TALL_LANES = tuple(LANES)
"""Lanes on which a walker backing off keeps its pelvis as high as walking ahead: every one (on the stairs,
under the recovery cap of walking ahead, :func:`gait_systems.kernels.reach.recovery_rise`, it rode 17 cm
lower at 135 and 180 degrees: ``benchmarks.facing_posture``)."""

TALL_WITHIN = 0.07
"""Most metres the pelvis's median height above the ground of a walker travelling 135 or 180 degrees from
its facing lies under that of the walker ahead on its lane (steps planned forward with the body turned
round put it 18 cm lower on the flat, 47 cm lower up the 10-degree ramp)."""


def test_walkers_backing_off_stand_as_tall_as_walking_ahead(walk) -> None:
    start = int(6.0 * 60)
    hips = walk.rec.joints_ws[start:, :, 0]
    up = np.median(hips[..., 1] - walk.terrain.height(hips[..., 0], hips[..., 2]), axis=0)
    for lane in TALL_LANES:
        ahead = up[walk.labels.index((lane, 0))]
        for travel in (135, 180):
            low = ahead - up[walk.labels.index((lane, travel))]
            assert low < TALL_WITHIN, f"{lane}, travel {travel}: pelvis {low * 100:.1f} cm lower than ahead"


SIDE_LANES = ("flat", "H0.3", "down10")
"""Lanes on which a walker side-stepping at its cap keeps its pelvis within :data:`TALL_WITHIN` of the walker
ahead (up the 10-degree ramp it rides 12 cm lower, on the stairs 7: ``benchmarks.facing_posture``)."""


def test_side_steppers_stand_nearly_as_tall_as_walking_ahead(walk) -> None:
    """At 0.8 m/s sideways with the walker's own cadence the lead step spanned 1.0 m and the pelvis rode
    13 cm lower than ahead on the flat."""
    start = int(6.0 * 60)
    hips = walk.rec.joints_ws[start:, :, 0]
    up = np.median(hips[..., 1] - walk.terrain.height(hips[..., 0], hips[..., 2]), axis=0)
    for lane in SIDE_LANES:
        low = up[walk.labels.index((lane, 0))] - up[walk.labels.index((lane, 90))]
        assert low < TALL_WITHIN, f"{lane}: the side-stepping pelvis {low * 100:.1f} cm lower than ahead"


def test_backward_steps_land_toe_first(walk) -> None:
    """Walking straight backward each foot lands on its ball, the heel at least 1 cm higher (people's
    backward walking is the forward walk reversed in time: Grasso, Bianchi & Lacquaniti 1998)."""
    rec, start = walk.rec, int(6.0 * 60)
    for i in (k for k, (_, travel) in enumerate(walk.labels) if travel == 180):
        for leg in range(2):
            ph = rec.phase[start:, i, leg]
            lands = np.nonzero((ph[1:] == LOADING) & (ph[:-1] == SWING))[0] + 1 + start
            assert lands.size >= 4, walk.labels[i]
            lift = rec.heel_ws[lands, i, leg, 1] - rec.toe_ws[lands, i, leg, 1]
            assert lift.min() > 0.01, (walk.labels[i], leg, np.round(lift * 100, 1))



def _along_facing(walk: Walk, i: int, name: str) -> np.ndarray:
    """Joint ``name`` of walker ``i`` ahead of its hips along its facing (m), each frame of the last 8 s."""
    j = walk.rec.joints_ws[int(6.0 * 60):, i]
    h = walk.rec.heading[i]
    return (j[:, CJ[name]] - j[:, CJ["hips"]]) @ np.array([math.cos(h), 0.0, -math.sin(h)])


def _line_yaw(walk: Walk, i: int, joint: str) -> np.ndarray:
    """Degrees the line from the right ``joint`` to the left one of walker ``i`` is turned from its facing
    (positive: to the left, the right side ahead), each frame of the last 8 s."""
    j = walk.rec.joints_ws[int(6.0 * 60):, i]
    d = j[:, CJ[f"{joint}.L"]] - j[:, CJ[f"{joint}.R"]]
    return np.degrees(steering.wrap_angle(np.arctan2(-d[:, 2], d[:, 0]) - math.pi / 2 - walk.rec.heading[i]))


def _swings(walk: Walk, i: int) -> dict[str, np.ndarray]:
    """Walker ``i``'s right foot's lead over the left along the facing, its right hand's over the left, and
    the turn of its pelvis (hip joints) and of its shoulders, each frame of the last 8 s."""
    return {"feet": _along_facing(walk, i, "foot.R") - _along_facing(walk, i, "foot.L"),
            "hands": _along_facing(walk, i, "hand.R") - _along_facing(walk, i, "hand.L"),
            "pelvis": _line_yaw(walk, i, "thigh"), "shoulders": _line_yaw(walk, i, "upper_arm")}


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.corrcoef(a, b)[0, 1])


def test_pelvis_trunk_and_arms_counter_rotate_as_walking_ahead(walk) -> None:
    """Ahead, at a slant and backward the pelvis turns the leading foot's hip ahead, the shoulders turn
    against it and each arm swings against its own leg, the swings at least half as wide as ahead's for
    the fore-aft share of the steps (backward walking is the forward walk reversed in time: Grasso,
    Bianchi & Lacquaniti 1998). The pelvis's rotation curve run as ahead, walking backward turned the
    trailing foot's hip ahead and swung each arm with its own leg, a pacer's gait."""
    for lane in LANES:
        ahead = _swings(walk, walk.labels.index((lane, 0)))
        for travel in (0, 45, 135, 180):
            sw = _swings(walk, walk.labels.index((lane, travel)))
            share = 0.5 * abs(math.cos(math.radians(travel)))
            assert _corr(sw["pelvis"], sw["feet"]) > 0.6, (lane, travel, _corr(sw["pelvis"], sw["feet"]))
            assert _corr(sw["shoulders"], sw["pelvis"]) < -0.9, (lane, travel)
            assert _corr(sw["hands"], sw["feet"]) < -0.6, (lane, travel, _corr(sw["hands"], sw["feet"]))
            for part in ("pelvis", "shoulders", "hands"):
                assert np.ptp(sw[part]) > share * np.ptp(ahead[part]), (lane, travel, part)


def test_side_steppers_counter_rotate_as_walking_ahead(walk) -> None:
    """Straight sideways, the legs leading neither way along the facing, the pelvis and shoulders still
    turn against each other and the arms swing against each other as walking ahead (issue 23)."""
    for lane in LANES:
        ahead = _swings(walk, walk.labels.index((lane, 0)))
        side = _swings(walk, walk.labels.index((lane, 90)))
        assert _corr(side["shoulders"], side["pelvis"]) < -0.9, lane
        for part in ("pelvis", "shoulders", "hands"):
            assert np.ptp(side[part]) > 0.8 * np.ptp(ahead[part]), (lane, part, np.ptp(side[part]))


def test_the_head_keeps_to_the_facing(walk) -> None:
    """In every travel direction the head looks along the facing, within 1 degree, and level."""
    rec, start = walk.rec, int(6.0 * 60)
    forward = rec.rot_ws[start:, :, CJ["head"], :, 0]  # where the head faces
    yaw = np.degrees(np.abs(steering.wrap_angle(np.arctan2(-forward[..., 2], forward[..., 0]) - rec.heading)))
    pitch = np.degrees(np.abs(np.arcsin(np.clip(forward[..., 1], -1.0, 1.0))))
    for i, label in enumerate(walk.labels):
        assert yaw[:, i].max() < 1.0 and pitch[:, i].max() < 1.0, (label, yaw[:, i].max(), pitch[:, i].max())


TURNS = (90.0, -90.0, 180.0, 45.0, 135.0)
"""Turns on the spot asked of standing walkers, degrees (positive: to the left). Each stands with its right
foot to lift first: to the left that is a spin turn (the right foot steps across in front of the left's
toes), to the right a step turn (the right foot opens the turn, the left closes in)."""

HEADING_TURNS = (57.3, -90.0)
"""Turns on the spot asked of standing walkers without a facing, by their WalkIntent's heading (degrees):
they turn at most 25 degrees a step, as walking."""

ASK_FRAME = 180
"""Frame at which the standing walkers (stopped since about 1.5 s) are asked to turn."""


def most_steps(turn: float) -> int:
    """The issue's bound: at most 2 steps per 90 degrees of turn (and 2 for less: each foot turns)."""
    return max(2, math.ceil(2.0 * abs(turn) / 90.0))


@pytest.fixture(scope="module")
def turns(adult_character):
    """Walkers stopped on the spot, asked at :data:`ASK_FRAME` to face ``TURNS`` away, recorded for 7 s
    more, their frames' headings frame by frame."""
    esper.switch_world("gait-facing-turns")
    gs.install_gait_systems(flat_profile())
    intents = []
    for k in range(len(TURNS) + len(HEADING_TURNS)):
        e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, 3.0 * k), heading=0.0)
        intents.append(gs.WalkIntent(speed=0.0, heading=0.0, facing=0.0 if k < len(TURNS) else None))
        esper.add_component(e, intents[-1])
    strikes: list[list[float]] = [[] for _ in intents]
    queue = gs.footstep_queue()
    pool = gait_world().pool
    rows = [int(e) for e in pool.view("entity")]
    headings = []

    def frame(i: int) -> None:
        if i == ASK_FRAME:
            queue.read()
            for intent, turn in zip(intents, TURNS + HEADING_TURNS, strict=True):
                if intent.facing is None:
                    intent.heading = math.radians(turn)
                else:
                    intent.facing = math.radians(turn)
        if i > ASK_FRAME:
            for event in queue.read():
                if event.kind == "heel_strike":
                    strikes[rows.index(event.entity)].append(event.time)
        headings.append(pool.view("heading").copy())

    rec = record_walk(ASK_FRAME + 7 * 60, on_frame=frame)
    headings = np.roll(np.array(headings), -1, axis=0)  # (each frame's heading after its process)
    headings[-1] = pool.view("heading")
    yield (rec, strikes, headings, pool.view("steer_hold").copy(), pool.view("foot_yaw").copy())
    esper.switch_world("default")
    esper.delete_world("gait-facing-turns")


def test_standing_walkers_turn_on_the_spot_in_few_steps_and_stand_square(turns) -> None:
    rec, strikes, headings, hold, foot_yaw = turns
    heading = headings[-1]
    for k, turn in enumerate(TURNS):
        off = math.degrees(steering.wrap_angle(heading[k] - math.radians(turn)))
        assert abs(off) < 1.0, (turn, heading[k])
        assert hold[k], f"turn {turn}: not standing at the end"
        assert len(strikes[k]) <= most_steps(turn), (turn, strikes[k])
        assert np.all(np.abs(np.degrees(foot_yaw[k])) < 15.0), (turn, np.degrees(foot_yaw[k]))


def test_turning_on_the_spot_keeps_the_feet_apart_and_the_joints_smooth(turns) -> None:
    rec, headings = turns[0], turns[2]
    gap = metrics.swing_foot_gap(rec)[ASK_FRAME:].min(axis=0)
    assert np.all(gap >= FEET_GAP), dict(zip(TURNS + HEADING_TURNS, np.round(gap * 100, 1), strict=True))
    worst = np.degrees(metrics.joint_angle_steps(rec)).max()
    assert worst < np.degrees(JUMP_MAX), worst
    assert metrics.knee_bend_side(rec, headings).min() > -1e-6
    assert metrics.planted_slip(rec).max() < SLIP_MAX


HIP_TWIST = 65.0
"""Most degrees between a stance foot and the pelvis (each's heading) while turning on the spot: the pelvis
keeps between the feet, not turned round at once above a foot still pointing the old way."""


def hip_twists(rec) -> np.ndarray:
    """Degrees ``(F, W, 2)`` between each planted foot's heading (heel to toe) and the pelvis's (0: swing)."""
    forward = rec.rot_ws[:, :, 0, :, 0]  # the hips' x axis: where the pelvis faces
    pelvis = np.arctan2(-forward[..., 2], forward[..., 0])
    along = rec.toe_ws - rec.heel_ws
    foot = np.arctan2(-along[..., 2], along[..., 0])
    twist = np.degrees(np.abs(steering.wrap_angle(foot - pelvis[..., None])))
    return np.where(rec.phase == SWING, 0.0, twist)


def test_turning_on_the_spot_keeps_the_pelvis_between_the_feet(turns) -> None:
    twist = hip_twists(turns[0])[ASK_FRAME:].max(axis=(0, 2))
    assert np.all(twist < HIP_TWIST), dict(zip(TURNS + HEADING_TURNS, np.round(twist), strict=True))


def test_walkers_without_a_facing_stand_square_after_turning_on_the_spot(turns) -> None:
    """A heading turned to on the spot ends with both feet along the frame, toes out by the progression
    angle (within 8 degrees), not the last-but-one foot still turned up to 25 degrees the old way."""
    _, strikes, headings, hold, foot_yaw = turns
    fpa = math.radians(gs.presets["normal"].foot_progression_angle)
    for k, turn in enumerate(HEADING_TURNS, start=len(TURNS)):
        assert abs(math.degrees(steering.wrap_angle(headings[-1][k] - math.radians(turn)))) < 8.0, turn
        assert hold[k], f"heading {turn}: not standing at the end"
        off = np.degrees(foot_yaw[k] + np.array([-fpa, fpa]))
        assert np.all(np.abs(off) < 8.0), (turn, off)


def test_a_walker_that_side_stepped_then_turns_on_the_spot_stays_up(adult_character) -> None:
    """Side steps carry the feet off the walker frame's walking line (its z = 0): 1.3 m of them, a stop and a
    turn on the spot to a new facing. Planned back onto the line, the turn's first step landed 1.4 m from
    the other foot and the pelvis went 1.6 m down (0.36 m into the ground) to reach both."""
    esper.switch_world("gait-facing-drift")
    gs.install_gait_systems(flat_profile())
    walker = gs.spawn_walker(adult_character, gs.presets["normal"], heading=math.pi / 2)
    intent = gs.WalkIntent(speed=0.5, heading=0.0, facing=math.pi / 2)  # sideways along +X
    esper.add_component(walker, intent)

    def frame(i: int) -> None:
        if i == 240:
            intent.speed = 0.0
        if i == 360:
            intent.facing = math.pi / 2 + 0.7

    rec = record_walk(660, on_frame=frame)
    esper.switch_world("default")
    esper.delete_world("gait-facing-drift")
    assert rec.joints_ws[240, 0, 0, 0] > 1.0  # it side-stepped (1.27 m in 4 s, from standing)
    height, _ = metrics.clearance(rec, flat_profile())
    assert height.min() > -PENETRATION_MAX
    assert rec.joints_ws[360:, 0, 0, 1].min() > 0.75
    assert metrics.planted_slip(rec).max() < SLIP_MAX


def test_only_backward_steps_rise_further_after_a_deep_double_support() -> None:
    """The recovery cap (:func:`gait_systems.kernels.reach.recovery_rise`) is the walk's own, bit for bit,
    from ahead to sideways, and looser from 90 degrees back (all of it from 135 on)."""
    vertical, climb = np.full(7, 0.03), np.linspace(-0.1, 0.2, 7)
    travel = np.radians([0.0, -45.0, 90.0, -90.0, 120.0, 135.0, 180.0])
    own = reach.RECOVERY_AMPLITUDES * vertical + reach.RECOVERY_CLIMB_SHARE * np.maximum(climb, 0.0)
    rise = reach.recovery_rise(vertical, climb, travel)
    assert np.array_equal(rise[:4], own[:4])
    assert np.array_equal(reach.recovery_rise(vertical, climb), own)
    more = (rise - own) / vertical
    assert 0.0 < more[4] < more[5]
    assert np.allclose(more[5:], reach.RECOVERY_BACK_AMPLITUDES)
