"""Figures of sharp turns while walking (issue 23's pivot step): walkers walking ahead on the flat are asked
by their WalkIntent to turn by each angle (past 90 degrees: a pivot step, ``travel.pivoting``) at 3 s. A
measuring script, not a timed test.

Run: ``python -m benchmarks.facing_pivot [--speeds 1.0 1.33] [--turns 100 135 180 -135]``.

Prints per speed and turn: the overshoot (how far the pelvis goes on along the old heading after the ask),
the most the pelvis strays off the corner path (the ask's point, then straight along the new heading),
the time to walk out (the middle of the first second over which the pelvis moves at 90 % of the speed or
more within 10 degrees of the new heading), the least swing gap (centre lines), the worst joint step in
a 60 Hz frame; and the worst planted slip of them all.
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
from gait_systems.recording import Recording, record_walk

ASK_FRAME = 180
"""Frame at which the walkers (walking ahead since the start) are asked to turn."""

WINDOW = 60
"""Frames (1 s, about a gait cycle) over which the walk-out speed is averaged."""


def record(cases: list[tuple[float, float]]) -> Recording:
    """Walkers at ``(speed m/s, turn degrees)`` each, 10 m apart, asked to turn at :data:`ASK_FRAME`; 7 s
    on."""
    esper.switch_world("facing-pivot")
    gs.install_gait_systems(flat_profile())
    model = load_model(character_path("adult"))
    intents = [gs.WalkIntent(heading=0.0, speed=v) for v, _ in cases]
    for k, intent in enumerate(intents):
        esper.add_component(gs.spawn_walker(model, gs.presets["normal"], position=(0.0, 10.0 * k)), intent)

    def frame(i: int) -> None:
        if i == ASK_FRAME:
            for intent, (_, turn) in zip(intents, cases, strict=True):
                intent.heading = math.radians(turn)

    rec = record_walk(ASK_FRAME + 7 * 60, on_frame=frame)
    esper.switch_world("default")
    esper.delete_world("facing-pivot")
    return rec


def figures(rec: Recording, k: int, speed: float, turn: float) -> dict[str, float]:
    """Walker ``k``'s overshoot and off-corner distance (m), walk-out time (s) after the ask."""
    p = rec.joints_ws[ASK_FRAME:, k, 0, ::2]
    q = p - p[0]
    h = math.radians(turn)
    d = np.array([math.cos(h), -math.sin(h)])
    off = q - np.maximum(q @ d, 0.0)[:, None] * d
    vel = (p[WINDOW:] - p[:-WINDOW]) / (WINDOW * rec.dt)
    ang = np.abs(np.angle(np.exp(1j * (np.arctan2(-vel[:, 1], vel[:, 0]) - h))))
    out = np.nonzero((vel @ d >= 0.9 * speed) & (ang < math.radians(10.0)))[0]
    return {"over": float(q[:, 0].max()), "off": float(np.hypot(off[:, 0], off[:, 1]).max()),
            "out": (out[0] + WINDOW / 2) * rec.dt if out.size else math.nan}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=float, nargs="+", default=[1.0, 1.33])
    ap.add_argument("--turns", type=float, nargs="+", default=[100.0, 135.0, 180.0, -135.0])
    args = ap.parse_args()
    cases = [(v, t) for v in args.speeds for t in args.turns]
    rec = record(cases)
    gap = metrics.swing_foot_gap(rec)[ASK_FRAME:].min(axis=0)
    steps = np.degrees(metrics.joint_angle_steps(rec))[ASK_FRAME:].max(axis=(0, 2))
    print(f"{'speed':>6} {'turn':>6} {'over m':>7} {'off m':>6} {'out s':>6} {'gap cm':>7} {'joint':>6}")
    for k, (v, t) in enumerate(cases):
        f = figures(rec, k, v, t)
        print(f"{v:6.2f} {t:6.0f} {f['over']:7.2f} {f['off']:6.2f} {f['out']:6.2f} {gap[k] * 100:7.1f} "
              f"{steps[k]:6.1f}")
    print(f"worst planted slip {metrics.planted_slip(rec).max() * 1000:.2f} mm")


if __name__ == "__main__":
    main()
