"""Figures of turning on the spot to a facing (issue 23): every walking preset, standing on the flat, is
asked to face 90 degrees left, 90 right and 180 degrees round (one of the quarter turns is a spin turn,
the other a step turn, by the foot its walk stopped on). A measuring script, not a timed test.

Run: ``python -m benchmarks.turn_on_spot [--presets normal brisk] [--turns 90 -90 180]``.

Prints per preset and turn: the steps taken (heel strikes), whether it stands at the end facing the new
way with both feet square, the swing foot's least distance to the stance foot (centre lines), the worst
joint step in a 60 Hz frame, and the most degrees between a stance foot and the pelvis.
"""

from __future__ import annotations

import argparse
import math

import esper
import numpy as np

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from engine.terrain import flat_profile
from gait_systems import metrics
from gait_systems.kernels import steering, travel
from gait_systems.recording import record_walk
from gait_systems.world import gait_world
from tests.gait.test_facing import ASK_FRAME, hip_twists

WALKS = ("normal", "brisk", "confident", "stroll", "weary", "elderly")


def measure(preset: str, turns: list[float]) -> list[dict]:
    """Turn walkers of ``preset`` on the spot by ``turns`` (degrees, positive to the left); their figures."""
    esper.switch_world("turn-on-spot")
    gs.install_gait_systems(flat_profile())
    model = load_model(character_path("adult"))
    intents = [gs.WalkIntent(speed=0.0, heading=0.0, facing=0.0) for _ in turns]
    for k, intent in enumerate(intents):
        esper.add_component(gs.spawn_walker(model, gs.presets[preset], position=(0.0, 3.0 * k)), intent)
    pool, queue = gait_world().pool, gs.footstep_queue()
    rows = [int(e) for e in pool.view("entity")]
    steps = [0 for _ in turns]

    def frame(i: int) -> None:
        if i == ASK_FRAME:
            queue.read()
            for intent, turn in zip(intents, turns, strict=True):
                intent.facing = math.radians(turn)
        for event in queue.read():
            if i > ASK_FRAME and event.kind == "heel_strike":
                steps[rows.index(event.entity)] += 1

    rec = record_walk(ASK_FRAME + 7 * 60, on_frame=frame)
    fpa = np.radians(pool.view("params")[:, gait_world().param_col["foot_progression_angle"]])
    square = travel.feet_square(pool.view("foot_yaw"), fpa)
    off = np.abs(steering.wrap_angle(pool.view("heading") - np.radians(turns)))
    stands = pool.view("steer_hold") & (off < steering.HEADING_TOLERANCE) & square
    out = []
    for k, turn in enumerate(turns):
        out.append({
            "turn": turn, "steps": steps[k], "stands": bool(stands[k]),
            "gap_cm": 100.0 * metrics.swing_foot_gap(rec)[ASK_FRAME:, k].min(),
            "joint_deg": np.degrees(metrics.joint_angle_steps(rec)[ASK_FRAME:, k].max()),
            "twist_deg": hip_twists(rec)[ASK_FRAME:, k].max(),
        })
    esper.switch_world("default")
    esper.delete_world("turn-on-spot")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presets", nargs="+", default=list(WALKS), help="walking presets")
    parser.add_argument("--turns", nargs="+", type=float, default=[90.0, -90.0, 180.0], help="degrees")
    args = parser.parse_args()
    heads = ("turn", "steps", "stands", "gap cm", "joint", "twist")
    print(f"{'preset':>9s} " + " ".join(f"{h:>6s}" for h in heads))
    for preset in args.presets:
        for f in measure(preset, args.turns):
            print(f"{preset:>9s} {f['turn']:6.0f} {f['steps']:5d} {str(f['stands']):>6s} {f['gap_cm']:6.1f} "
                  f"{f['joint_deg']:6.1f} {f['twist_deg']:6.0f}")


if __name__ == "__main__":
    main()
