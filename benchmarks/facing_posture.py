"""Posture of walkers travelling apart from their facing (issue 23): how low the pelvis goes and how far
the knees bend, per travel direction, against the same walker walking ahead. A measuring script, not a
timed test.

Run: ``python -m benchmarks.facing_posture [--speeds 0.5 0.6] [--lanes flat up10 down10 H0.3 stairs]
[--travel 0 45 90 135 180]``.

Each lane of :mod:`tests.gait.test_facing` (flat, random H = 0.3, 10-degree ramps, stairs) holds five
``normal`` walkers travelling +X while facing 0, 45, 90, 135 and 180 degrees away (``--travel``: other
directions, degrees, one walker each a lane); ``--speeds`` set the
sideways and backward caps (default: :mod:`gait_systems.kernels.travel`'s) and each direction is asked
its cap (:func:`gait_systems.kernels.travel.speed_cap`, as the test). Over the last 8 of 14 s, per walker: the
pelvis's median height above the ground under it and its lowest (m), and the 95th percentile of the
stance knees' flexion (degrees; the probe's contact flags); over the whole run, the worst joint step in
a 60 Hz frame (degrees) and the least swing gap (cm, :func:`gait_systems.metrics.swing_foot_gap`).
Walking ahead the adult's pelvis rides about 0.9 m up with the stance knee near 30 degrees at its 95th
percentile; a walker backing off as people do (forward walking reversed in time, Grasso, Bianchi &
Lacquaniti 1998) stands as tall: its backward steps are taken on the foot turned round
(:mod:`gait_systems.kernels.foot_turn`).
"""

from __future__ import annotations

import argparse
import math

import esper
import numpy as np

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from gait_systems import metrics
from gait_systems.kernels import travel
from gait_systems.recording import record_walk
from tests.gait import test_facing as lanes

SKIP_S = 6.0
"""Seconds left out at the start (the walkers start walking ahead, then turn their travel)."""


def measure(side: float, back: float, names: list[str], directions: tuple[float, ...] = lanes.TRAVEL
            ) -> list[tuple[str, float, float, float, float, float, float]]:
    """``(lane, travel degrees, median pelvis height, lowest, stance knee p95, worst joint step in a frame
    (degrees), least swing gap (m))`` per walker of each lane and travel direction of ``directions``
    (degrees from the facing), the last two over the whole run."""
    esper.switch_world("facing-posture")
    terrain = lanes.WalkerLanes([lanes.LANES[n] for n in names], len(directions))
    gs.install_gait_systems(terrain)
    model = load_model(character_path("adult"))
    travel.SIDE_SPEED, travel.BACK_SPEED = side, back  # (each direction is asked its cap, as in the test)
    speed = {d: None if d == 0 else round(float(travel.speed_cap(np.radians([d]))[0]), 2)
             for d in directions}
    labels = []
    for k, lane in enumerate(names):
        for j, degrees in enumerate(directions):
            facing = -math.radians(degrees)
            z = lanes.SPACING * (len(directions) * k + j + 0.5)
            e = gs.spawn_walker(model, gs.presets["normal"], position=(0.0, z), heading=facing)
            esper.add_component(e, gs.WalkIntent(speed=speed[degrees], heading=0.0, facing=facing))
            labels.append((lane, degrees))
    rec = record_walk(int(lanes.SECONDS * 60))
    esper.switch_world("default")
    esper.delete_world("facing-posture")
    start = int(SKIP_S * 60)
    hips = rec.joints_ws[start:, :, 0]
    ground = terrain.height(hips[..., 0], hips[..., 2])
    up = hips[..., 1] - ground
    knee = _knee_flexion(rec.joints_ws[start:])
    stance = rec.phase[start:] != lanes.SWING
    steps = np.degrees(metrics.joint_angle_steps(rec)).max(axis=(0, 2))
    gaps = metrics.swing_foot_gap(rec).min(axis=0)
    out = []
    for i, (lane, degrees) in enumerate(labels):
        flex = knee[:, i][stance[:, i]]
        out.append((lane, degrees, float(np.median(up[:, i])), float(up[:, i].min()),
                    float(np.percentile(flex, 95)) if flex.size else float("nan"), float(steps[i]),
                    float(gaps[i])))
    return out


def _knee_flexion(joints: np.ndarray) -> np.ndarray:
    """Knee flexion ``(F, W, 2)`` in degrees between thigh (hip -> knee) and shin (knee -> ankle)."""
    from gait_systems.canonical import CANONICAL_INDEX as CJ

    legs = []
    for s in "LR":
        hip, knee, ankle = (joints[:, :, CJ[f"{n}.{s}"]] for n in ("thigh", "shin", "foot"))
        a, b = knee - hip, ankle - knee
        cos = np.sum(a * b, -1) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
        legs.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return np.stack(legs, -1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--speeds", type=float, nargs=2, default=(travel.SIDE_SPEED, travel.BACK_SPEED),
                        metavar=("SIDE", "BACK"), help="sideways and backward speeds, m/s")
    parser.add_argument("--lanes", nargs="+", default=list(lanes.LANES), choices=list(lanes.LANES))
    parser.add_argument("--travel", type=float, nargs="+", default=lanes.TRAVEL,
                        help="travel directions from the facing, degrees (to its left)")
    args = parser.parse_args()
    side, back = args.speeds
    print(f"sideways {side} m/s, backward {back} m/s; over the last {lanes.SECONDS - SKIP_S:.0f} s")
    print(f"{'lane':7s} {'travel':>6s} {'pelvis median':>13s} {'lowest':>7s} {'stance knee p95':>15s} "
          f"{'joint step':>10s} {'swing gap cm':>12s}")
    for lane, degrees, median, lowest, knee, step, gap in measure(side, back, args.lanes, tuple(args.travel)):
        print(f"{lane:7s} {degrees:6g} {median:13.3f} {lowest:7.3f} {knee:15.1f} {step:10.1f} "
              f"{gap * 100:12.1f}")


if __name__ == "__main__":
    main()
