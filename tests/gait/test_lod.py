"""Level of detail (issue 8): near walkers unchanged, far ones re-posed less often, nothing else moves."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import hills_heightfield
from gait_systems.lod import LodSettings, set_lod, set_lod_listener
from tests.gait.conftest import canonical_model

FRAMES = 150
INTERVAL = 3
NEAR = 10.0
# (x, z), heading, preset: four walkers around the listener at (0, 0), four 40 m away.
CROWD = [((0.0, 0.0), 0.3, "normal"), ((2.0, 1.0), 2.0, "brisk"), ((-1.5, 2.0), -1.0, "elderly"),
         ((1.0, -2.5), 3.0, "stroll"), ((40.0, 0.0), 1.0, "normal"), ((41.0, 3.0), -2.0, "weary"),
         ((38.0, -3.0), 0.0, "confident"), ((0.0, 42.0), -0.6, "brisk")]


@pytest.fixture(scope="module")
def runs():
    """Per LOD on / off: per entity, per frame, joint matrices; footstep events; the model's hips index."""
    terrain = hills_heightfield((120.0, 120.0), 1.0, roughness=0.7, seed=11, amplitude=1.2,
                                origin=(-60.0, -60.0))
    model = canonical_model()
    out = {}
    for lod in (False, True):
        esper.switch_world("lod-test")
        gs.install_gait_systems(terrain)
        if lod:
            set_lod(LodSettings(near_distance=NEAR, far_pose_interval=INTERVAL, far_swing_samples=10,
                                far_update_interval=1),
                    listener=(5.0, 5.0))
            set_lod_listener((0.0, 0.0))
        entities = [gs.spawn_walker(model, gs.presets[p], position=xz, heading=h) for xz, h, p in CROWD]
        poses = {e: [] for e in entities}
        events = []
        for _ in range(FRAMES):
            esper.process(1 / 60)
            for batch in gs.walker_poses():
                for row, e in enumerate(batch.entities):
                    poses[int(e)].append(batch.joint_ws[row].copy())
            events += [(ev.entity, ev.foot, ev.kind, ev.time, *ev.position_ws) for ev in gs.footstep_events()]
        esper.switch_world("default")
        esper.delete_world("lod-test")
        out[lod] = {e: np.array(p) for e, p in poses.items()}, np.array(events)
    return out, model.skeleton.names.index("hips")


def test_near_walkers_are_unchanged(runs):
    (off, _), (on, _) = runs[0][False], runs[0][True]
    for e in list(off)[:4]:
        np.testing.assert_allclose(on[e], off[e], atol=1e-5, err_msg=f"near walker {e}")


def test_far_walkers_repose_every_interval_frames_and_glide_between(runs):
    (off, _), (on, _) = runs[0][False], runs[0][True]
    hips = runs[1]
    for e in list(off)[4:]:
        # The hips follow the simulation every frame (limbs held relative to them in between).
        np.testing.assert_allclose(on[e][:, hips, :3, 3], off[e][:, hips, :3, 3], atol=1e-4)
        rel = on[e][:, :, :3, 3] - on[e][:, hips, None, :3, 3]
        # (1e-4 m: the poses are float32, 40 m out a held limb's position rounds by up to 4e-6 m)
        changed = np.any(np.abs(np.diff(rel, axis=0)) > 1e-4, axis=(1, 2))
        frames = np.nonzero(changed)[0]
        assert frames.size >= (FRAMES - 1) // INTERVAL - 1, f"far walker {e} re-posed {frames.size} times"
        assert np.all(np.diff(frames) == INTERVAL), f"far walker {e} re-posed at frames {frames}"
        # ...and on its frames the full simulated pose (the swing foot off by the coarser terrain check).
        legs_free = [i for i in range(on[e].shape[1]) if i != hips]
        due = frames + 1
        assert np.max(np.abs(on[e][due][:, legs_free, :3, 3] - off[e][due][:, legs_free, :3, 3])) < 0.2
    # Re-posing is spread: the four far walkers do not all re-pose on the same frames.
    starts = {int(np.nonzero(np.any(np.abs(np.diff(on[e][:, :, :3, 3] - on[e][:, hips, None, :3, 3], axis=0))
                                    > 1e-4, axis=(1, 2)))[0][0]) % INTERVAL for e in list(off)[4:]}
    assert len(starts) > 1


def test_where_and_when_walkers_step_does_not_change(runs):
    (_, ev_off), (_, ev_on) = runs[0][False], runs[0][True]
    assert len(ev_off) > 40
    np.testing.assert_allclose(ev_on[:, 3:].astype(float), ev_off[:, 3:].astype(float), atol=1e-6)
    assert np.array_equal(ev_on[:, :3], ev_off[:, :3])


@pytest.mark.parametrize("kwargs, field", [
    ({"near_distance": -1.0}, "near_distance"), ({"near_distance": float("nan")}, "near_distance"),
    ({"far_pose_interval": 0}, "far_pose_interval"), ({"far_pose_interval": 2.5}, "far_pose_interval"),
    ({"far_swing_samples": 7}, "far_swing_samples"), ({"far_swing_samples": 0}, "far_swing_samples"),
])
def test_bad_settings_name_the_field(kwargs, field):
    esper.switch_world("lod-bad")
    gs.install_gait_systems(hills_heightfield((4.0, 4.0), 1.0, roughness=0.5, seed=1))
    try:
        with pytest.raises(ValueError, match=field):
            set_lod(LodSettings(**kwargs))
        with pytest.raises(TypeError, match="LodSettings"):
            set_lod({"near_distance": 5.0})
        with pytest.raises(RuntimeError, match="set_lod"):
            set_lod_listener((0.0, 0.0))
        set_lod(LodSettings())
        with pytest.raises(ValueError, match="listener"):
            set_lod_listener((0.0, float("inf")))
        with pytest.raises(ValueError, match="listener"):
            set_lod_listener("here")
        set_lod(None)
        assert gs.gait_world().lod is None
    finally:
        esper.switch_world("default")
        esper.delete_world("lod-bad")
