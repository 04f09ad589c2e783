"""Which block steps up and down the walk takes cleanly: the figures behind the edge limits of
:mod:`gait_systems.kernels.safety`.

Run: ``python -m benchmarks.block_steps --model adult --heights 0.15 0.17 0.19`` (also ``child``,
``tall`` or a model path). For each height, up and down, every preset walks for 12 s toward one sharp
block step (a 1 mm riser at x = 4 m); it prints the largest joint turn in one 60 Hz frame over the
walkers (``metrics.joint_angle_steps``, the 10 deg bound of the walking measures) with the preset that
made it, the heels' highest point above the ground, and how far the walkers got (a step refused by the
edge limits leaves them short of x = 4).
"""

from __future__ import annotations

import argparse

import esper
import numpy as np

import gait_systems as gs
from engine.assets import Model
from engine.terrain import profile_from_samples
from gait_systems import metrics
from gait_systems.recording import record_walk
from game_demo.state import resolve_model

STEP_X = 4.0
"""Where the riser stands, world x (the walkers start at 0)."""


def block_step(height: float):
    """Level ground with one riser of ``height`` metres (negative: down) at :data:`STEP_X`."""
    return profile_from_samples(np.array([-5.0, STEP_X, STEP_X + 0.001, 60.0]),
                                np.array([0.0, 0.0, height, height]))


def measure(model: Model, height: float, seconds: float = 12.0) -> tuple[float, str, float, float]:
    """``(worst joint turn in a frame (deg), its preset, highest heel above the ground (m), least end x)``
    of every preset walking ``seconds`` toward :func:`block_step` ``(height)``."""
    terrain = block_step(height)
    esper.switch_world("block-steps")
    try:
        gs.install_gait_systems(terrain)
        names = list(gs.presets)
        for j, name in enumerate(names):
            gs.spawn_walker(model, gs.presets[name], position=(0.0, 0.6 * j))
        rec = record_walk(int(seconds * 60))
    finally:
        esper.switch_world("default")
        esper.delete_world("block-steps")
    jumps = np.degrees(metrics.joint_angle_steps(rec).max(axis=(0, 2)))
    heel, _ = metrics.clearance(rec, terrain)
    worst = int(np.argmax(jumps))
    return float(jumps[worst]), names[worst], float(heel[..., 0].max()), float(rec.pelvis_wf[-1, :, 0].min())


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="adult", help="a shipped character name or a model file path")
    p.add_argument("--heights", type=float, nargs="+", default=[0.15, 0.17, 0.19, 0.23, 0.25, 0.35])
    a = p.parse_args(argv)
    model = resolve_model(a.model)
    print(f"{a.model}: one block step, every preset, 12 s")
    for h in (s * h for h in a.heights for s in (1.0, -1.0)):
        jump, preset, heel, end_x = measure(model, h)
        taken = "taken" if end_x > STEP_X else "refused"
        print(f"  step {h:+.2f} m: worst joint turn {jump:5.1f} deg a frame ({preset}), "
              f"highest heel {heel:.2f} m, {taken} (walkers at x >= {end_x:.1f})", flush=True)


if __name__ == "__main__":
    main()
