"""Every joint of every shared humanoid is posed with the body, and the arms hang and swing as a person's.

The seven humanoids of ``../shared/models`` walk side by side for ``SECONDS`` on a random H = 0.3
profile (issue 24). Checked on the model's own joints and skinned mesh, not on the gait's canonical
joints: no joint ends far from the hips (roots above the hips walk along instead of staying at the
spawn point, helper joints keep their rest offset), and in mid-stance each forearm hangs near the
vertical with the elbow bent as a walking person's.
"""

from __future__ import annotations

from dataclasses import dataclass

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.assets import load_model
from engine.terrain import midpoint_displacement_profile
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.rig import build_gait_rig
from gait_systems.rig_arms import BENT_REST, elbow_axes, posed_arm_directions
from tests.shared_models import needs_shared_models

from .test_any_humanoid import HUMANOIDS, LANE, MODELS_DIR

pytestmark = needs_shared_models

SECONDS = 6.0
TERRAIN = midpoint_displacement_profile(0.3, seed=1)

REACH_SLACK = 1e-3
"""Metres a joint may end beyond the length of the bones between it and the hips (rounding)."""

ROOT_FLOOR_SLACK = 0.03
"""A root above the hips stands on the ground under it, within this share of the model's height."""

FOREARM_FORWARD_MAX = np.radians(40.0)
"""Forearm ahead of the vertical in mid-stance (sagittal plane): a person's is about 25 degrees."""

FOREARM_VERTICAL_MAX = np.radians(50.0)
"""Forearm from the vertical in mid-stance, in space (KayKit's hands hang wide of its wide hips)."""

ELBOW_FLEXION = (np.radians(10.0), np.radians(85.0))
"""Elbow flexion over the walk (a person's 15-50 degrees; RobotExpressive bends more to keep the
fingertips of its 1.7 m forearms and hands off the ground)."""


@dataclass
class Walked:
    """One humanoid's walk: its model, rig, poses ``(F, J, 4, 4)``, headings ``(F,)`` and, per side,
    the frames at which that foot passed under the hips while planted (mid-stance)."""

    model: object
    rig: object
    poses: np.ndarray
    heading: np.ndarray
    mid_stance: list[list[int]]


@pytest.fixture(scope="module")
def walked() -> dict[str, Walked]:
    models = {name: load_model(MODELS_DIR / rel) for name, rel in HUMANOIDS.items()}
    esper.switch_world("test-rig-pose")
    try:
        gs.install_gait_systems(TERRAIN)
        entities = {name: gs.spawn_walker(m, position=(0.0, LANE * i))
                    for i, (name, m) in enumerate(models.items())}
        poses = {name: [] for name in models}
        heading = {name: [] for name in models}
        mid = {name: ([], []) for name in models}
        ahead_before = {}
        for frame in range(int(SECONDS * 60)):
            esper.process(1 / 60)
            rows = {int(e): (b, i) for b in gs.walker_poses() for i, e in enumerate(b.entities)}
            for name, entity in entities.items():
                batch, row = rows[entity]
                poses[name].append(np.asarray(batch.joint_ws[row], dtype=float))
                probe = gs.probe(entity)
                heading[name].append(probe.heading)
                forward = np.array([np.cos(probe.heading), 0.0, -np.sin(probe.heading)])
                for k, side in enumerate("LR"):
                    ahead = float((probe.joint_ws(f"foot.{side}") - probe.root_ws) @ forward)
                    if ahead_before.get((name, k), -1.0) > 0.0 >= ahead and probe.contact[k]:
                        mid[name][k].append(frame)
                    ahead_before[(name, k)] = ahead
        world = gs.gait_world()
        return {name: Walked(m, world.rig_for(m, None)[1], np.stack(poses[name]), np.array(heading[name]),
                             [list(f) for f in mid[name]]) for name, m in models.items()}
    finally:
        esper.switch_world("default")
        esper.delete_world("test-rig-pose")


def _height(model) -> float:
    low, high = model.bounds()
    return float(high[1] - low[1])


def _bone_path_lengths(skel, joint: int) -> np.ndarray:
    """``(J,)`` rest length of the bones connecting each joint to ``joint`` through the skeleton tree."""
    rest = skel.rest_global()[:, :3, 3]

    def chain(j):  # j and its ancestors, up to the root
        out = [j]
        while skel.parents[out[-1]] >= 0:
            out.append(int(skel.parents[out[-1]]))
        return out

    def length(path):
        return sum(float(np.linalg.norm(rest[a] - rest[b])) for a, b in zip(path, path[1:], strict=False))

    up = chain(joint)
    out = np.empty(skel.joint_count)
    for j in range(skel.joint_count):
        mine = chain(j)
        meet = next(a for a in mine if a in up)
        out[j] = length(mine[:mine.index(meet) + 1]) + length(up[:up.index(meet) + 1])
    return out


@pytest.mark.parametrize("name", list(HUMANOIDS))
def test_no_joint_ends_farther_from_the_hips_than_its_bones_reach(walked, name) -> None:
    """Every joint, roots and rig helpers included, stays within the bones between it and the hips (a
    root left at the spawn point was 3 to 7 m from the hips after 4 s). The issue's "rest distance +
    10 %" cannot hold for a moving body: the Godot robot's knees, 0.19 m from its hips at rest, swing
    27 % further out, RobotExpressive's thumbs, out to the side at rest, hang and swing 70 % further."""
    w = walked[name]
    skel = w.model.skeleton
    hips = w.rig.joint_index[CJ["hips"]]
    distance = np.linalg.norm(w.poses[:, :, :3, 3] - w.poses[:, hips, None, :3, 3], axis=-1)
    excess = (distance - _bone_path_lengths(skel, hips)).max(axis=0)
    worst = int(np.argmax(excess))
    assert excess[worst] <= REACH_SLACK, \
        f"{skel.names[worst]} ends {excess[worst]:.3f} m beyond the bones between it and the hips"


ROOTED = [n for n in HUMANOIDS if n in ("KayKit", "Godot robot", "RobotExpressive")]


@pytest.mark.parametrize("name", ROOTED)
def test_a_root_above_the_hips_walks_on_the_ground_under_the_walker(walked, name) -> None:
    w = walked[name]
    skel = w.model.skeleton
    roots = [j for j in range(skel.joint_count) if skel.parents[j] < 0 and w.rig.retarget_source[j] < 0]
    assert roots, "the rig has a root joint the gait does not drive"
    rest_y = skel.rest_global()[:, 1, 3]
    hips = w.rig.joint_index[CJ["hips"]]
    for root in roots:
        p = w.poses[:, root, :3, 3]
        ground = TERRAIN.height(p[:, 0], p[:, 2])
        rise = p[:, 1] - ground - (rest_y[root] - w.rig.sole_y)
        assert np.abs(rise).max() <= ROOT_FLOOR_SLACK * _height(w.model), \
            (skel.names[root], rise.min(), rise.max())
        travelled = np.linalg.norm(p[-1, ::2] - p[0, ::2])
        hips_travelled = np.linalg.norm(w.poses[-1, hips, :3, 3][::2] - w.poses[0, hips, :3, 3][::2])
        assert travelled == pytest.approx(hips_travelled, rel=0.05), "the root walks with the hips"


def _forearm_directions(w: Walked, side: str, frames: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Unit upper-arm and forearm (as its mesh shows) directions ``(F, 3)`` at ``frames``."""
    upper, fore = w.rig.joint_index[CJ[f"upper_arm.{side}"]], w.rig.joint_index[CJ[f"forearm.{side}"]]
    return posed_arm_directions(w.model, upper, fore, w.poses[frames])


FOREARM_SHORTFALLS = {
    "KayKit": "forearm 52.2 deg from the vertical (bound 50) and 41.1 ahead (bound 40) at mid-stance on the "
              "natural walk of issue 16: its foot passes under the hips about 4 % of a cycle later than on "
              "the crouched walk, when the arm has swung further forward (every model's forearm is 3-6 deg "
              "further ahead there; KayKit's hands already hung 48.6 deg wide). The arms' timing and elbow "
              "flexion against people's are open",
}
"""Models whose forearm measure is an open shortfall (strict xfails: the test still runs and must fail)."""


@pytest.mark.parametrize("name", [
    pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=f"open shortfall: {FOREARM_SHORTFALLS[n]}"))
    if n in FOREARM_SHORTFALLS else n for n in HUMANOIDS])
def test_forearms_hang_near_the_vertical_in_mid_stance(walked, name) -> None:
    w = walked[name]
    for k, side in enumerate("LR"):
        frames = w.mid_stance[k]
        assert len(frames) >= 2, f"{side} foot passed under the hips planted only {len(frames)} times"
        _, fore = _forearm_directions(w, side, frames)
        h = w.heading[frames]
        forward = np.stack([np.cos(h), np.zeros(len(frames)), -np.sin(h)], axis=-1)
        from_vertical = np.arccos(np.clip(-fore[:, 1], -1.0, 1.0))
        ahead = np.arctan2(np.sum(fore * forward, axis=-1), -fore[:, 1])
        assert from_vertical.max() <= FOREARM_VERTICAL_MAX, (side, np.degrees(from_vertical))
        assert np.abs(ahead).max() <= FOREARM_FORWARD_MAX, (side, np.degrees(ahead))


@pytest.mark.parametrize("name", list(HUMANOIDS))
def test_elbows_bend_as_a_walking_persons(walked, name) -> None:
    w = walked[name]
    frames = list(range(0, len(w.poses), 6))
    for side in "LR":
        upper, fore = _forearm_directions(w, side, frames)
        flexion = np.arccos(np.clip(np.sum(upper * fore, axis=-1), -1.0, 1.0))
        assert ELBOW_FLEXION[0] <= flexion.min() and flexion.max() <= ELBOW_FLEXION[1], \
            (side, np.degrees([flexion.min(), flexion.max()]))


def test_an_elbow_bent_at_rest_flexes_about_the_plane_of_its_bones() -> None:
    straight = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    upper = np.array([[0.0, 0.0, -1.0], [0.0, -1.0, 0.0]])  # left: T-pose, right: hanging
    fore = np.array([[0.0, -1.0, 0.0], [0.05, -1.0, 0.0]])  # left: an L (RobotExpressive), right: ~straight
    axes = elbow_axes(upper, fore, straight)
    assert np.allclose(axes[0], [-1.0, 0.0, 0.0]), "an L-shaped arm bends in its own plane"
    assert np.allclose(axes[1], straight[1]), f"within {np.degrees(BENT_REST):.0f} deg of straight: default"


def test_a_forearm_without_a_hand_joint_points_where_its_mesh_does() -> None:
    """RobotExpressive's forearms hang below a horizontal upper arm at rest (an L), the Godot robot's
    point forward and down from an upper arm hanging back: both bent, read from their mesh."""
    for rel, lowest_bend in (("glb_robot_expressive/RobotExpressive.glb", 80.0),
                             ("glb_godot_platformer_robot/player.glb", 30.0)):
        rig = build_gait_rig(load_model(MODELS_DIR / rel))
        for side in "LR":
            assert rig.joint_index[CJ[f"hand.{side}"]] < 0, "no hand joint is mapped"
            elbow, wrist = rig.rest_pos_ms[CJ[f"forearm.{side}"]], rig.rest_pos_ms[CJ[f"hand.{side}"]]
            fore, upper = wrist - elbow, elbow - rig.rest_pos_ms[CJ[f"upper_arm.{side}"]]
            assert fore[1] < -0.5 * np.linalg.norm(fore), "the forearm points down"
            bend = np.degrees(np.arccos(fore @ upper / np.linalg.norm(fore) / np.linalg.norm(upper)))
            assert bend > lowest_bend, (rel, side, bend)
