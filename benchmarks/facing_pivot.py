"""Figures of sharp turns while walking (issue 23's pivot step): walkers walking ahead on the flat are asked
by their WalkIntent to turn by each angle (past 90 degrees: a pivot step, ``travel.pivoting``) at 3 s. A
measuring script, not a timed test.

Run: ``python -m benchmarks.facing_pivot [--speeds 1.0 1.33] [--turns 100 135 180 -135] [--asks 180]``
(``--asks``: the frames at which to ask, one run each; the walking turns' gaps depend on the moment of the
stride: ``--turns 90 -90 60 -60 45 -45 --asks 180 200 220``).

Prints per speed and turn: the overshoot (how far the pelvis goes on along the old heading after the ask),
the most the pelvis strays off the corner path (the ask's point, then straight along the new heading),
the time to walk out (the middle of the first second over which the pelvis moves at 90 % of the speed or
more within 10 degrees of the new heading), the least swing gap (centre lines), the worst joint step in
a 60 Hz frame; and the worst planted slip of them all, and how many walkers' swings came within 5 cm.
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
"""Frame at which the walkers (walking ahead since the start) are asked to turn, by default."""

WINDOW = 60
"""Frames (1 s, about a gait cycle) over which the walk-out speed is averaged."""


def record(cases: list[tuple[float, float]], ask: int) -> Recording:
    """Walkers at ``(speed m/s, turn degrees)`` each, 10 m apart, asked to turn at frame ``ask``; 7 s on."""
    esper.switch_world("facing-pivot")
    gs.install_gait_systems(flat_profile())
    model = load_model(character_path("adult"))
    intents = [gs.WalkIntent(heading=0.0, speed=v) for v, _ in cases]
    for k, intent in enumerate(intents):
        esper.add_component(gs.spawn_walker(model, gs.presets["normal"], position=(0.0, 10.0 * k)), intent)

    def frame(i: int) -> None:
        if i == ask:
            for intent, (_, turn) in zip(intents, cases, strict=True):
                intent.heading = math.radians(turn)

    rec = record_walk(ask + 7 * 60, on_frame=frame)
    esper.switch_world("default")
    esper.delete_world("facing-pivot")
    return rec


def figures(rec: Recording, ask: int, k: int, speed: float, turn: float) -> dict[str, float]:
    """Walker ``k``'s overshoot and off-corner distance (m), walk-out time (s) after the ask at frame
    ``ask``."""
    p = rec.joints_ws[ask:, k, 0, ::2]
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
    ap.add_argument("--asks", type=int, nargs="+", default=[ASK_FRAME])
    args = ap.parse_args()
    cases = [(v, t) for v in args.speeds for t in args.turns]
    print(f"{'ask':>4} {'speed':>6} {'turn':>6} {'over m':>7} {'off m':>6} {'out s':>6} {'gap cm':>7} "
          f"{'joint':>6}")
    slip, near = 0.0, 0
    for ask in args.asks:
        rec = record(cases, ask)
        gap = metrics.swing_foot_gap(rec)[ask:].min(axis=0)
        steps = np.degrees(metrics.joint_angle_steps(rec))[ask:].max(axis=(0, 2))
        for k, (v, t) in enumerate(cases):
            f = figures(rec, ask, k, v, t)
            print(f"{ask:4d} {v:6.2f} {t:6.0f} {f['over']:7.2f} {f['off']:6.2f} {f['out']:6.2f} "
                  f"{gap[k] * 100:7.1f} {steps[k]:6.1f}")
        slip, near = max(slip, float(metrics.planted_slip(rec).max())), near + int(np.sum(gap < 0.05))
    print(f"worst planted slip {slip * 1000:.2f} mm; walkers within 5 cm: {near} of "
          f"{len(cases) * len(args.asks)}")


if __name__ == "__main__":
    main()
