"""The gait rig: canonical joints found by name or map, measured rest pose, leg-length scaling."""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.assets.model import Model
from engine.skeleton import Skeleton
from engine.terrain import flat_profile
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.canonical import CANONICAL_JOINTS
from gait_systems.rig import HEEL_BACK_SHARE, TOE_SHARE, build_gait_rig
from tests.shared_models import SHARED_MODELS, needs_shared_models

from .conftest import canonical_model


def _renamed(model: Model, prefix: str) -> Model:
    skel = model.skeleton
    names = [prefix + n for n in skel.names]
    new, _ = Skeleton.build(names, skel.parents, skel.rest_local, skel.inverse_bind)
    return Model(path=model.path + " renamed", skeleton=new, meshes=[], materials=[])


def test_rest_measurements_of_the_fixture(adult_model) -> None:
    rig = build_gait_rig(adult_model)
    assert np.isclose(rig.leg_length, 0.530 * 1.75)
    assert np.allclose(rig.thigh_len + rig.shin_len, np.linalg.norm(
        rig.rest_pos_ms[[13, 17]] - rig.rest_pos_ms[[15, 19]], axis=1), rtol=0.01)
    # No foot mesh: the ball is the toe joint. The heel point lies HEEL_BACK_SHARE of the ankle-to-ball
    # run behind the ankle, in its sagittal line; the toe point under the ball; both on the sole plane
    # (y = 0 here, the ankle 0.039 of body height above it); the toes TOE_SHARE of that run long.
    ankle, ball = rig.rest_pos_ms[[CJ["foot.L"], CJ["foot.R"]]], rig.rest_pos_ms[[CJ["toe.L"], CJ["toe.R"]]]
    run = ball[:, 0] - ankle[:, 0]
    assert np.allclose(run, 0.085 * 1.75)
    np.testing.assert_allclose(rig.heel_off_ms, np.column_stack([-HEEL_BACK_SHARE * run,
                                                                 np.full(2, -0.039 * 1.75), np.zeros(2)]))
    np.testing.assert_allclose(rig.toe_off_ms, np.column_stack([run, np.full(2, -0.039 * 1.75),
                                                                ball[:, 2] - ankle[:, 2]]))
    np.testing.assert_allclose(rig.toe_len, TOE_SHARE * run)
    # heel point to the toes' tip: a person's foot length (0.152 of body height, Drillis & Contini)
    assert np.allclose(rig.toe_off_ms[:, 0] + rig.toe_len - rig.heel_off_ms[:, 0], 0.152 * 1.75, rtol=0.1)
    # Knees flex about -Z (forward), elbows about +Z.
    assert np.allclose(rig.knee_axis_ms, [[0, 0, -1]] * 2, atol=0.02)
    assert np.allclose(rig.elbow_axis_ms, [[0, 0, 1]] * 2, atol=0.05)


def test_random_rest_orientations_give_the_same_measurements(adult_model, twisted_model) -> None:
    a, b = build_gait_rig(adult_model), build_gait_rig(twisted_model)
    for field in ("leg_length", "thigh_len", "shin_len", "heel_off_ms", "toe_off_ms", "toe_len",
                  "knee_axis_ms", "arm_hang_dirs_ms", "trunk_lengths"):
        assert np.allclose(getattr(a, field), getattr(b, field)), field
    assert not np.allclose(a.heel_fs, b.heel_fs)  # foot-space points do depend on the rest frame


def test_joint_map_and_missing_joints(adult_model) -> None:
    renamed = _renamed(adult_model, "mixamorig:")
    with pytest.raises(ValueError, match=r"lacks canonical joints .*hips"):
        build_gait_rig(renamed, {"thigh.L": "mixamorig:thigh.L"})  # an explicit map is not extended
    rig = build_gait_rig(renamed, {c: "mixamorig:" + c for c in CANONICAL_JOINTS})
    assert np.allclose(rig.rest_pos_ms, build_gait_rig(adult_model).rest_pos_ms)
    assert np.allclose(build_gait_rig(renamed).rest_pos_ms, rig.rest_pos_ms)  # no map: found by name
    with pytest.raises(ValueError, match="unknown canonical"):
        build_gait_rig(adult_model, {"tail": "tail"})


def test_a_child_walks_with_shorter_quicker_steps() -> None:
    esper.switch_world("test-rig-child")
    gs.install_gait_systems(flat_profile())
    adult, child = canonical_model(1.75), canonical_model(1.10)
    ea = gs.spawn_walker(adult, position=(0.0, 0.0))
    ec = gs.spawn_walker(child, position=(0.0, 2.0))
    events = []
    for _ in range(360):
        esper.process(1 / 60)
        events.extend(gs.footstep_events())
    strikes = {e: [ev for ev in events if ev.entity == e and ev.kind == "heel_strike"] for e in (ea, ec)}
    steps = {e: np.median(np.abs(np.diff([ev.position_ws[0] for ev in s]))) for e, s in strikes.items()}
    times = {e: np.median(np.diff([ev.time for ev in s])) for e, s in strikes.items()}
    ratio = 1.10 / 1.75
    assert np.isclose(steps[ec] / steps[ea], ratio, rtol=0.05)
    assert np.isclose(times[ec] / times[ea], np.sqrt(ratio), rtol=0.05)
    assert np.all(np.isfinite(gs.walker_poses()[1].joint_ws))
    esper.switch_world("default")
    esper.delete_world("test-rig-child")


def test_rig_rejects_a_model_lying_down(adult_model) -> None:
    skel = adult_model.skeleton
    flip = np.diag([1.0, -1.0, -1.0, 1.0])
    local = skel.rest_local.copy()
    local[0] = flip @ local[0]
    upside, _ = Skeleton.build(skel.names, skel.parents, local)
    model = dataclasses.replace(adult_model, skeleton=upside)
    with pytest.raises(ValueError, match="hip joints are not above the feet"):
        build_gait_rig(model)


@pytest.mark.parametrize("folder, name", [
    ("gltf_kaykit_rig_medium_mannequin", "manny_med_mod.gltf"),
    ("glb_cesiumman_collada2gltf", "CesiumMan.glb"),
    ("dae_cts_boy_joints_in_library_nodes", "JointsInLN.dae"),
])
@needs_shared_models
def test_real_rigs_walk_through_their_joint_maps(folder, name) -> None:
    """Rigs without clavicles, neck, hands or toes get virtual ones; +Z-facing glTF is turned."""
    from engine.assets import load_model

    path = SHARED_MODELS / folder / name
    from gait_systems.rig_mapping import map_humanoid_joints

    model = load_model(path)
    joint_map = map_humanoid_joints(model.skeleton, forward_axis=model.metadata.get("forward_axis"))
    rig = build_gait_rig(model, joint_map)
    assert np.all(rig.rest_pos_ms[[16, 20], 0] > rig.rest_pos_ms[[15, 19], 0])  # toes ahead: faces +X
    esper.switch_world(f"test-rig-{name}")
    gs.install_gait_systems(flat_profile())
    e = gs.spawn_walker(model, joint_map=joint_map)
    start = gs.probe(e).root_ws
    for _ in range(120):
        esper.process(1 / 60)
    assert np.all(np.isfinite(gs.walker_poses()[0].joint_ws))
    assert gs.probe(e).root_ws[0] - start[0] > 1.0
    esper.switch_world("default")
    esper.delete_world(f"test-rig-{name}")
