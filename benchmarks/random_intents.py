"""Walkers given random intents (issue 23's facing, heading and speed changing at once), on gentle hills: the
walking bounds over the whole run. A measuring script, not a timed test.

Run: ``python -m benchmarks.random_intents [--walkers 20] [--seconds 30] [--every 2] [--seed 5]``.

``--walkers`` adult ``normal`` walkers stand 6 m apart on hills of 0.6 m; every ``--every`` seconds each
gets a new random heading, facing (uniform) and speed (0, 0.3, 0.5 or 0.6 m/s: within the facing caps of
:mod:`gait_systems.kernels.travel`). Prints the worst planted slip, the deepest heel or ball in the ground,
the worst joint step in a 60 Hz frame with the frames at or over 10 and 15 degrees, and the frames where a
swing passes within 5 cm of the stance foot (:mod:`gait_systems.metrics`).
"""

from __future__ import annotations

import argparse

import esper
import numpy as np

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from engine.terrain import hills_heightfield
from gait_systems import metrics
from gait_systems.recording import record_walk

SPEEDS = (0.0, 0.3, 0.5, 0.6)
"""Speeds (m/s) drawn for the intents."""


def measure(walkers: int, seconds: float, every: float, seed: int) -> dict[str, float]:
    """The bounds' figures of one run (module docstring)."""
    rng = np.random.default_rng(seed)
    esper.switch_world("random-intents")
    terrain = hills_heightfield((200.0, 200.0), 1.0, roughness=0.5, seed=3, amplitude=0.6,
                               origin=(-100.0, -100.0))
    gs.install_gait_systems(terrain)
    model = load_model(character_path("adult"))
    side = int(np.ceil(np.sqrt(walkers)))
    intents = []
    for i in range(walkers):
        e = gs.spawn_walker(model, gs.presets["normal"], position=(6.0 * (i % side), 6.0 * (i // side)))
        intents.append(gs.WalkIntent(speed=0.5, heading=0.0, facing=0.0))
        esper.add_component(e, intents[-1])
    period = max(int(every * 60), 1)

    def frame(i: int) -> None:
        if i % period == period // 2:
            for intent in intents:
                intent.heading, intent.facing = (float(a) for a in rng.uniform(-np.pi, np.pi, 2))
                intent.speed = float(rng.choice(SPEEDS))

    rec = record_walk(int(seconds * 60), on_frame=frame)
    esper.switch_world("default")
    esper.delete_world("random-intents")
    steps = np.degrees(metrics.joint_angle_steps(rec)).max(axis=2)
    height, _ = metrics.clearance(rec, terrain)
    return {"slip_mm": 1000.0 * float(metrics.planted_slip(rec).max()),
            "deepest_mm": -1000.0 * float(height.min()), "joint_step_max": float(steps.max()),
            "frames_over_10": int((steps >= 10.0).sum()), "frames_over_15": int((steps >= 15.0).sum()),
            "frames_gap_under_5cm": int((metrics.swing_foot_gap(rec) < 0.05).sum()),
            "walker_frames": int(steps.size)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--walkers", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--every", type=float, default=2.0, help="seconds between new intents")
    parser.add_argument("--seed", type=int, default=5)
    args = parser.parse_args()
    for name, value in measure(args.walkers, args.seconds, args.every, args.seed).items():
        print(f"{name:22s} {value:.2f}" if isinstance(value, float) else f"{name:22s} {value}")


if __name__ == "__main__":
    main()
