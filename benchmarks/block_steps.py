"""Which block steps up and down the walk takes cleanly: the figures behind the edge limits of
:mod:`gait_systems.kernels.safety`.

Run: ``python -m benchmarks.block_steps --model adult --heights 0.15 0.17 0.19`` (also ``child``,
``tall`` or a model path). Every preset walks for 12 s toward one block step of each height (up and
down, lanes side by side along z, the step at x = 4 m); per step it prints the largest joint turn in
one 60 Hz frame over the walkers (``metrics.joint_angle_steps``, the 10 deg bound of the walking
measures) with the preset that made it, the heels' highest point above the ground, and how far the
walkers got (a step refused by the edge limits leaves them at x < 4).
"""

from __future__ import annotations

import argparse

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import heightfield_from_grid
from game_demo.state import resolve_model
from gait_systems import metrics
from gait_systems.recording import record_walk

LANE = 3.0
"""Width of each step's lane along z, metres."""
STEP_X = 4.0
CELL = 0.05


def block_lanes(heights: list[float]):
    """A height field of lanes along z, lane ``k`` a block step of ``heights[k]`` metres at x = 4 m."""
    x = np.arange(-5.0, 30.0 + CELL, CELL)
    rows = []
    for h in heights:
        lane = np.where(x > STEP_X, h, 0.0)
        rows += [lane] * int(round(LANE / CELL))
    return heightfield_from_grid(np.array(rows), CELL, origin=(-5.0, 0.0), interpolation="linear")


def measure(model_name: str, heights: list[float], seconds: float = 12.0) -> list[tuple[float, float, str,
                                                                                        float, float]]:
    """``(step height, worst joint turn in a frame (deg), its preset, highest heel (m), least end x)``
    per signed step height (up, then down, for each of ``heights``)."""
    signed = [s * h for h in heights for s in (1.0, -1.0)]
    terrain = block_lanes(signed)
    esper.switch_world("block-steps")
    gs.install_gait_systems(terrain)
    model = resolve_model(model_name)
    lanes = []
    for k in range(len(signed)):
        for j, name in enumerate(gs.presets):
            gs.spawn_walker(model, gs.presets[name], position=(0.0, k * LANE + 0.3 + 0.35 * j))
            lanes.append((k, name))
    rec = record_walk(int(seconds * 60))
    esper.switch_world("default")
    esper.delete_world("block-steps")
    jumps = np.degrees(metrics.joint_angle_steps(rec).max(axis=(0, 2)))
    height, _ = metrics.clearance(rec, terrain)
    out = []
    for k, h in enumerate(signed):
        rows = [i for i, (lane, _) in enumerate(lanes) if lane == k]
        worst = rows[int(np.argmax(jumps[rows]))]
        out.append((h, float(jumps[worst]), lanes[worst][1], float(height[:, rows, :, 0].max()),
                    float(rec.pelvis_wf[-1, rows, 0].min())))
    return out


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="adult", help="a shipped character name or a model file path")
    p.add_argument("--heights", type=float, nargs="+", default=[0.15, 0.17, 0.19, 0.21, 0.23, 0.25, 0.35])
    a = p.parse_args(argv)
    print(f"{a.model}: block steps, every preset, 12 s")
    for h, jump, preset, heel, end_x in measure(a.model, a.heights):
        taken = "taken" if end_x > STEP_X else "refused"
        print(f"  step {h:+.2f} m: worst joint turn {jump:5.1f} deg a frame ({preset}), highest heel {heel:.2f} m, "
              f"{taken} (walkers at x >= {end_x:.1f})")


if __name__ == "__main__":
    main()
