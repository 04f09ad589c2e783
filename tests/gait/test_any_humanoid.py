"""Acceptance of issue 7: every humanoid with legs in ``../shared/models`` walks, spawned as it loads.

One esper world per terrain (flat and two random H = 0.3 profiles) holds all
seven models side by side along z; each is spawned with ``spawn_walker(model)``
alone (no joint map: the rig maps it) and recorded for ``SECONDS``. The
walking issue's measures are checked per model and terrain: planted slip,
stance feet in the ground, NaN, and joint-angle steps per 60 Hz frame.
"""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.assets import Model, load_model
from engine.maths.transforms import translation
from engine.skeleton import Skeleton
from engine.skinning import skin_vertices, skinning_palette
from engine.terrain import flat_profile, midpoint_displacement_profile
from gait_systems import metrics
from gait_systems.canonical import CANONICAL_INDEX
from gait_systems.recording import Recording, record_walk
from gait_systems.rig import build_gait_rig
from tests.shared_models import SHARED_MODELS as MODELS_DIR
from tests.shared_models import needs_shared_models

pytestmark = needs_shared_models

HUMANOIDS = {
    "RiggedFigure": "dae_riggedfigure_blender/RiggedFigure.dae",
    "CesiumMan.dae": "dae_cesiumman_blender/CesiumMan.dae",
    "CesiumMan.glb": "glb_cesiumman_collada2gltf/CesiumMan.glb",
    "CTS boy": "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae",
    "KayKit": "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf",
    "Godot robot": "glb_godot_platformer_robot/player.glb",
    "RobotExpressive": "glb_robot_expressive/RobotExpressive.glb",
}
TERRAINS = {
    "flat": flat_profile(),
    "H0.3-s1": midpoint_displacement_profile(0.3, seed=1),
    "H0.3-s2": midpoint_displacement_profile(0.3, seed=2),
}
SECONDS = 10.0
LANE = 2.5  # metres between walkers along z (profiles are constant along z)

SLIP_MAX = 0.003
PENETRATION_MAX = 0.005
JUMP_MAX_DEG = 10.0


@dataclasses.dataclass
class Walk:
    """One terrain's recording: names (walker order), models, terrain."""

    names: list[str]
    models: dict[str, object]
    terrain: object
    rec: Recording
    start_x: np.ndarray
    poses_finite: bool
    last_pose: dict[str, np.ndarray]
    flat_foot_pose: dict[tuple[str, str], np.ndarray]


@pytest.fixture(scope="module")
def models():
    return {name: load_model(MODELS_DIR / rel) for name, rel in HUMANOIDS.items()}


def walk_side_by_side(models: dict[str, Model], terrain, world: str, seconds: float = SECONDS) -> Walk:
    """Spawn ``models`` side by side along z on ``terrain`` in esper world ``world`` (deleted
    afterwards), as loaded, and record ``seconds`` of walking."""
    esper.switch_world(world)
    try:
        gs.install_gait_systems(terrain)
        entities = [gs.spawn_walker(model, position=(0.0, LANE * i))
                    for i, model in enumerate(models.values())]
        start = np.array([gs.probe(e).root_ws[0] for e in entities])
        rec = record_walk(int(seconds * 60))
        batches = gs.walker_poses()
        finite = all(np.all(np.isfinite(b.joint_ws)) for b in batches)
        assert [int(e) for e in rec.entities] == entities
        last = _poses(models, entities)
        flat = _flat_foot_poses(models, entities)
        return Walk(list(models), models, terrain, rec, start, finite, last, flat)
    finally:
        esper.switch_world("default")
        esper.delete_world(world)


def _poses(models: dict[str, Model], entities: list[int]) -> dict[str, np.ndarray]:
    """Each model's posed joint matrices now, by name."""
    batches = gs.walker_poses()
    return {name: np.asarray(b.joint_ws[list(b.entities).index(e)], dtype=float)
            for name, e in zip(models, entities, strict=True) for b in batches if e in b.entities}


def _flat_foot_poses(models: dict[str, Model], entities: list[int]) -> dict[tuple[str, str], np.ndarray]:
    """Walking on, each model's pose at the first frame its foot ``side`` is in mid-stance (flat on
    the ground: a heel-off foot stands 60-80 degrees steep, its sole behind the ankle), by
    ``(name, side)``."""
    out: dict[tuple[str, str], np.ndarray] = {}
    for _ in range(120):
        esper.process(1 / 60)
        for name, e in zip(models, entities, strict=True):
            for leg, side in enumerate("LR"):
                if (name, side) not in out and gs.probe(e).phase[leg][0] == "mid_stance":
                    out[name, side] = _poses({name: models[name]}, [e])[name]
    return out


@pytest.fixture(scope="module")
def walks(models) -> dict[str, Walk]:
    return {tname: walk_side_by_side(models, terrain, f"test-any-humanoid-{tname}")
            for tname, terrain in TERRAINS.items()}


def _one(rec: Recording, w: int) -> Recording:
    """The recording of walker ``w`` alone (walker axis kept, length 1)."""
    per_frame = {f.name for f in dataclasses.fields(rec)} - {"dt", "entities", "heading", "stride_len",
                                                              "cycle_s", "swing_height_raw", "swing_height"}
    sliced = {k: getattr(rec, k)[:, w:w + 1] for k in per_frame}
    sliced.update({k: getattr(rec, k)[w:w + 1] for k in ("entities", "heading", "stride_len", "cycle_s",
                                                          "swing_height_raw", "swing_height")})
    return dataclasses.replace(rec, **sliced)


CASES = [(t, n) for t in TERRAINS for n in HUMANOIDS]


def test_each_walks_its_original_model_with_no_joint_map(walks, models) -> None:
    """The renderer draws the model as loaded: one pose batch per model, all of its joints."""
    walk = walks["flat"]
    assert walk.poses_finite and metrics.all_finite(walk.rec)
    esper.switch_world("test-any-humanoid-poses")
    try:
        gs.install_gait_systems(flat_profile())
        for i, model in enumerate(models.values()):
            gs.spawn_walker(model, position=(0.0, LANE * i))
        esper.process(1 / 60)
        batches = {id(b.model): b for b in gs.walker_poses()}
        for model in models.values():
            assert batches[id(model)].joint_ws.shape == (1, model.skeleton.joint_count, 4, 4)
    finally:
        esper.switch_world("default")
        esper.delete_world("test-any-humanoid-poses")


@pytest.mark.parametrize("terrain, name", CASES, ids=[f"{t}-{n}" for t, n in CASES])
def test_walks_forward_taking_turns_without_nan(walks, terrain, name) -> None:
    walk = walks[terrain]
    w = walk.names.index(name)
    rec = _one(walk.rec, w)
    assert walk.poses_finite and metrics.all_finite(rec)
    moved = rec.joints_ws[-1, 0, 0] - rec.joints_ws[0, 0, 0]
    assert moved[0] > 0.5 * SECONDS * rec.stride_len[0] / rec.cycle_s[0]  # at least half its stride speed
    assert abs(moved[2]) < 0.05 * moved[0]
    stance, _ = metrics.stance_and_double_support(rec)
    assert np.all((stance > 0.45) & (stance < 0.8)), stance


@pytest.mark.parametrize("terrain, name", CASES, ids=[f"{t}-{n}" for t, n in CASES])
def test_planted_feet_hold_and_stay_on_the_ground(walks, terrain, name) -> None:
    walk = walks[terrain]
    rec = _one(walk.rec, walk.names.index(name))
    slip = metrics.planted_slip(rec)
    assert slip.size >= 2 * int(SECONDS / rec.cycle_s[0]) - 4
    assert slip.max() < SLIP_MAX, f"{name} on {terrain}: planted slip {slip.max() * 1000:.1f} mm"
    height, swing = metrics.clearance(rec, walk.terrain)
    deepest = height[~swing].min()
    assert deepest > -PENETRATION_MAX, f"{name} on {terrain}: stance foot {deepest * 1000:.1f} mm deep"
    assert height[swing].min() > -PENETRATION_MAX


@pytest.mark.parametrize("terrain, name", CASES, ids=[f"{t}-{n}" for t, n in CASES])
def test_no_joint_angle_jumps(walks, terrain, name) -> None:
    walk = walks[terrain]
    worst = float(np.degrees(metrics.joint_angle_steps(_one(walk.rec, walk.names.index(name))).max()))
    assert worst < JUMP_MAX_DEG, f"{name} on {terrain}: a joint turns {worst:.1f} degrees in one frame"


FACE_PARTS = {
    "CTS boy": "glass",  # its sunglasses (material)
    "KayKit": "Head_Screen",  # the screen with the face on its helmet
    "Godot robot": "player_glow",  # its glowing eyes (material; the head's part of it)
    "RobotExpressive": "Head_4",  # the face plate (three.js drives its expression morph targets)
}
"""Each model's face part, a mesh name part or a material name; the others have no face to tell
(RiggedFigure's head is a box, CesiumMan's a round helmet)."""


def _part_vertices(model: Model, joint_ws: np.ndarray, keep) -> np.ndarray:
    """World vertices of the posed model's primitives for which ``keep(mesh, material_name)``."""
    palette = skinning_palette(joint_ws, model.skeleton.inverse_bind)
    out = [skin_vertices(m.positions, m.joints, m.weights, palette) for m in model.meshes
           if keep(m, model.materials[m.material].name if isinstance(m.material, int) else str(m.material))]
    return np.concatenate(out)


@pytest.mark.parametrize("name", list(HUMANOIDS))
def test_walks_where_its_toes_point_and_its_face_looks(walks, models, name) -> None:
    """Facing from the posed mesh after the flat walk: each foot's mesh, posed in that foot's
    mid-stance, lies ahead of its ankle along the way walked, and the face part ahead of the head
    joint (RobotExpressive's stored pose holds its head turned backwards: the gait turns it to its
    clips' forward-looking hold)."""
    walk = walks["flat"]
    model, pose = models[name], walk.last_pose[name]
    w = walk.names.index(name)
    way = walk.rec.joints_ws[-1, w, 0] - walk.rec.joints_ws[0, w, 0]
    way = np.array([way[0], 0.0, way[2]]) / np.hypot(way[0], way[2])
    rig = build_gait_rig(model)
    for side in "LR":
        flat = walk.flat_foot_pose[name, side]
        pts = _part_vertices(model, flat, lambda m, _: True)
        foot = rig.joint_index[CANONICAL_INDEX[f"foot.{side}"]]
        below = [foot]
        for j in range(foot + 1, model.skeleton.joint_count):  # parents come before their children
            if model.skeleton.parents[j] in below:
                below.append(j)
        share = np.concatenate([np.sum(np.where(np.isin(m.joints, below), m.weights, 0.0), axis=1)
                                for m in model.meshes])
        ahead = (pts[share > 0.5] - flat[foot, :3, 3]) @ way
        assert np.mean(ahead) > 0.0 and ahead.max() > -ahead.min(), f"{name}: {side} toes point backwards"
    if name in FACE_PARTS:
        key = FACE_PARTS[name]
        face = _part_vertices(model, pose, lambda m, mat: key in m.name or key == mat)
        head = pose[rig.joint_index[CANONICAL_INDEX["head"]], :3, 3]
        neck = rig.rest_pos_ms[CANONICAL_INDEX["neck"], 1] - rig.rest_pos_ms[CANONICAL_INDEX["head"], 1]
        off = face[face[:, 1] > head[1] + neck].mean(axis=0) - head  # the part above the neck
        off[1] = 0.0
        assert off @ way > 0.5 * np.linalg.norm(off), f"{name}: face looks along {off.round(3)}, walks {way}"


def test_feet_are_measured_in_the_rest_pose_whatever_the_bind_pose(models) -> None:
    """glTF files may bind the mesh in another pose than the rest pose (RobotExpressive's hands):
    the sole and the ball of the foot come from the mesh skinned to the rest pose."""
    model = models["CesiumMan.glb"]
    shift = translation(np.array([0.3, 1.0, -0.2]))
    skel = model.skeleton
    rebound, _ = Skeleton.build(list(skel.names), skel.parents, skel.rest_local,
                                skel.inverse_bind @ np.linalg.inv(shift))
    meshes = [dataclasses.replace(m, positions=(m.positions + shift[:3, 3]).astype(np.float32))
              for m in model.meshes]
    moved = Model(model.path, rebound, meshes, model.materials, model.metadata)
    a, b = build_gait_rig(model), build_gait_rig(moved)
    assert b.sole_y == pytest.approx(a.sole_y, abs=1e-5)
    np.testing.assert_allclose(b.toe_off_ms, a.toe_off_ms, atol=1e-5)
    np.testing.assert_allclose(b.heel_off_ms, a.heel_off_ms, atol=1e-5)


def test_the_demo_model_box_loads_and_walks_each() -> None:
    """The demo's open-file box (game_demo.state.switch_model) takes each shared humanoid by path."""
    from game_demo import state as demo

    world = demo.new_state("adult", walkers=2)
    try:
        for rel in HUMANOIDS.values():
            path = str(MODELS_DIR / rel)
            assert demo.switch_model(world, path), world.message
            assert world.message == "" and len(world.walkers) == 2
            for _ in range(30):
                esper.process(1 / 60)
            (batch,) = gs.walker_poses()
            assert batch.model is world.model and np.all(np.isfinite(batch.joint_ws))
    finally:
        name = esper.current_world
        esper.switch_world("default")
        esper.delete_world(name)
