"""Runners on the walk's ground (issue 22 item 4): 10-degree ramps up and down and random H = 0.3 ground at
3 m/s: planted feet hold (< 3 mm), no foot sinks (< 5 mm) and swinging ones clear the ground, no knee
bends backwards, no joint turns 15 deg in a 60 Hz frame, nothing is NaN. (Stairs at a run are not yet
safe: see the README.)"""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import midpoint_displacement_profile, profile_from_samples
from gait_systems.params import GaitParams

from .conftest import canonical_model

FRAMES, SETTLE = 360, 30


def _ramp(angle_deg: float) -> object:
    rise = np.tan(np.radians(angle_deg)) * 60.0
    return profile_from_samples(np.array([-1000.0, 2.0, 62.0]), np.array([0.0, 0.0, rise]))


TERRAINS = {"up10": lambda: _ramp(10.0), "down10": lambda: _ramp(-10.0),
            "H0.3": lambda: midpoint_displacement_profile(0.3, 1)}


def _angle(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    cos = np.sum(u * v, axis=-1) / (np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1))
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


@pytest.mark.parametrize("ground", ["up10", "down10", "H0.3"])
def test_a_runner_keeps_the_walks_safety_bounds_on_ramps_and_rough_ground(ground) -> None:
    terrain = TERRAINS[ground]()
    esper.switch_world(f"run-{ground}")
    gs.install_gait_systems(terrain)
    entity = gs.spawn_walker(canonical_model(), GaitParams.for_speed(3.0))
    heel, toe, contact, phase, knee, joints = [], [], [], [], [], []
    for _ in range(FRAMES):
        esper.process(1 / 60)
        pr = gs.probe(entity)
        heel.append(pr.heel_ws.copy())
        toe.append(pr.toe_ws.copy())
        contact.append(pr.contact.copy())
        phase.append([p[0] for p in pr.phase])
        knee.append(np.degrees(pr.knee_flexion))
        legs = np.array([[pr.joint_ws(f"{j}.{s}") for j in ("thigh", "shin", "foot", "toe")] for s in "LR"])
        joints.append(np.stack([_angle(legs[:, 1] - legs[:, 0], np.array([0.0, -1.0, 0.0])),
                                _angle(legs[:, 2] - legs[:, 1], legs[:, 3] - legs[:, 2])], axis=-1))
    esper.switch_world("default")
    esper.delete_world(f"run-{ground}")
    heel, toe, contact, phase, knee, joints = (np.array(v) for v in (heel, toe, contact, phase, knee, joints))
    assert all(np.all(np.isfinite(v)) for v in (heel, toe, knee, joints))
    assert heel[-1, :, 0].min() > 15.0  # it ran on
    above_heel = heel[..., 1] - terrain.height(heel[..., 0], heel[..., 2])
    above_toe = toe[..., 1] - terrain.height(toe[..., 0], toe[..., 2])
    assert min(above_heel.min(), above_toe.min()) > -0.005
    assert min(above_heel[~contact].min(), above_toe[~contact].min()) > 0.0  # swing feet clear the ground
    flat = (phase[1:] == "mid_stance") & (phase[:-1] == "mid_stance")
    for points in (heel, toe):
        assert np.linalg.norm(np.diff(points, axis=0), axis=-1)[flat].max() < 0.003
    assert knee.min() > 0.0
    steps = np.abs(np.diff(np.concatenate([knee[..., None], joints], axis=-1)[SETTLE:], axis=0))
    assert steps.max() < 15.0
