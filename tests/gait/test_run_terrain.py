"""Runners on the walk's ground (issue 22 item 4): 10-degree ramps up and down, random H = 0.3 ground and
stairs at 3 m/s: planted feet hold (< 3 mm), no foot sinks (< 5 mm) and swinging ones clear the ground, no
knee bends backwards, no joint turns 15 deg in a 60 Hz frame, nothing is NaN. On stairs (the demo's 12 x 35
cm, a building's 17 x 28 cm, up and down, and flights of ten with 2 m landings; 3.5 m/s up 12 x 35 cm, a
sprinter up 17 x 28 cm at 4.5 and 5.5 m/s;
a foot as long as the tread) every landing is a tread or two ahead with the foot on it, and the toes' tips
stay out of the risers too; on level ground the swinging toes' tips stay out of it."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from engine.terrain import (
    flat_profile,
    midpoint_displacement_profile,
    profile_from_samples,
    stair_flights_profile,
    stairs_profile,
)
from gait_systems import metrics
from gait_systems.kernels.gaits import AIRBORNE, FLAT, RUN_GAIT, foot_modes
from gait_systems.params import GaitParams
from gait_systems.recording import record_walk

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


@pytest.mark.parametrize(("ground", "runner"), [("up10", "3.0"), ("down10", "3.0"), ("H0.3", "3.0"),
                                                ("up10", "run"), ("up10", "sprint"), ("down10", "sprint")])
def test_a_runner_keeps_the_walks_safety_bounds_on_ramps_and_rough_ground(ground, runner) -> None:
    """``runner``: a speed for :meth:`GaitParams.for_speed`, or a running preset (up the ramp the ``run``
    and ``sprint`` presets' pushing knee straightened to 5 deg before toe off, a shin turning 21-31 deg a
    frame, every stride)."""
    terrain = TERRAINS[ground]()
    esper.switch_world(f"run-{ground}")
    gs.install_gait_systems(terrain)
    params = gs.run_presets[runner] if runner in gs.run_presets else GaitParams.for_speed(float(runner))
    entity = gs.spawn_walker(canonical_model(), params)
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


STAIRS = {"up12x35": (0.12, 0.35), "down12x35": (-0.12, 0.35), "up17x28": (0.17, 0.28),
          "down17x28": (-0.17, 0.28), "flights12x35": (0.12, 0.35), "flights17x28": (0.17, 0.28)}
"""Riser (m, negative down) x tread of each stairs lane; the flights: ten up, a 2 m landing, ten down."""
STAIRS_FRAMES = 600


def _stairs(ground: str) -> object:
    rise, tread = STAIRS[ground]
    if ground.startswith("flights"):
        return stair_flights_profile(rise, tread, start=4.0, length=40.0)
    return stairs_profile(rise, tread, start=4.0, count=60)


LANES = [(ground, 3.0, "adult") for ground in STAIRS] + [
    ("up12x35", 3.5, "adult"), ("up17x28", 4.5, "adult"), ("up17x28", 5.5, "adult"),
    ("up17x28", 3.0, "canonical")]


@pytest.mark.parametrize(("ground", "speed", "body"), LANES)
def test_a_runner_takes_stairs_a_tread_or_two_a_step(ground, speed, body) -> None:
    terrain = _stairs(ground)
    rise, tread = STAIRS[ground]
    esper.switch_world(f"run-{ground}")
    gs.install_gait_systems(terrain)
    # the shipped adult, and the canonical test body, whose 28 cm foot (heel to tip) turns out to fit 28 cm
    model = canonical_model() if body == "canonical" else load_model(character_path(body))
    entity = gs.spawn_walker(model, GaitParams.for_speed(speed))
    rec = record_walk(STAIRS_FRAMES)
    still_running = gs.probe(entity).gait in ("run", "sprint")
    esper.switch_world("default")
    esper.delete_world(f"run-{ground}")
    assert still_running
    heel, toe, tip = rec.heel_ws[:, 0], rec.toe_ws[:, 0], rec.tip_ws[:, 0]
    assert all(np.all(np.isfinite(v)) for v in (heel, toe, tip, rec.joints_ws))
    assert heel[-1, :, 0].min() > 4.0 + 20 * tread  # it ran on: up, down, over landings
    modes = np.stack([foot_modes(ph, np.full(1, RUN_GAIT))[0] for ph in rec.phase])  # (the sprint's alike)
    swing = modes == AIRBORNE

    def above(p: np.ndarray) -> np.ndarray:
        return p[..., 1] - terrain.height(p[..., 0], p[..., 2])

    assert min(above(heel).min(), above(toe).min(), above(tip).min()) > -0.005  # into no tread nor riser
    assert min(above(heel)[swing].min(), above(toe)[swing].min()) > 0.0
    flat = (modes[1:] == FLAT) & (modes[:-1] == FLAT)
    for points in (heel, toe):
        assert np.linalg.norm(np.diff(points, axis=0), axis=-1)[flat].max() < 0.003
    assert np.degrees(metrics.leg_angles(rec, 0)[SETTLE:, :, 1]).min() > 0.0  # knee
    assert np.degrees(metrics.joint_angle_steps(rec)[SETTLE:]).max() < 15.0  # every joint
    # every step lands on a tread (the whole foot up, heel to ball down) one or two treads on
    strikes = [metrics.heel_strikes(rec, 0, leg, 1.0) for leg in range(2)]
    order = np.argsort(np.concatenate([t for t, _ in strikes]))
    landed = np.concatenate([h for _, h in strikes])[order]
    assert np.abs(np.diff(landed[:, 1])).max() < 2.0 * abs(rise) + 1e-6
    # a flat foot stands on one tread: the ground under its heel (5 mm behind it), its ball and, up the
    # stairs, its tip (5 mm short of it) is one height
    planted = modes == FLAT
    ends = [heel - [0.005, 0.0, 0.0], toe] + ([tip - [0.005, 0.0, 0.0]] if ground.startswith("up") else [])
    grounds = np.stack([terrain.height(p[..., 0], p[..., 2]) for p in ends])[:, planted]
    assert np.ptp(grounds, axis=0).max() < 1e-6


@pytest.mark.parametrize("preset", ["jog", "run"])
def test_a_runners_toe_tips_stay_out_of_the_ground_in_swing(preset) -> None:
    """The swing's terrain check follows the toes' tips (``adapt_swing_to_terrain``'s ``toe_len``): the
    run's foot pitches on down after toe off (``swing_pitch_early``), and the jog's tips went 1.6 mm into
    level ground in the first frames of swing (4.8 at -0.7) while heel and ball cleared it."""
    esper.switch_world(f"run-tips-{preset}")
    gs.install_gait_systems(flat_profile())
    gs.spawn_walker(load_model(character_path("adult")), gs.run_presets[preset])
    rec = record_walk(STAIRS_FRAMES)
    esper.switch_world("default")
    esper.delete_world(f"run-tips-{preset}")
    swing = np.stack([foot_modes(ph, np.full(1, RUN_GAIT))[0] for ph in rec.phase])[SETTLE:] == AIRBORNE
    assert rec.tip_ws[SETTLE:, 0, :, 1][swing].min() > -0.0005  # level ground at 0
