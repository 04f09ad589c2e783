"""Steering benchmark (issue 6): cost of the steering stage and of a whole frame with steered walkers.

Run: ``python -m benchmarks.steering [--counts 300 1000] [--frames 60]``.

Walkers (the test skeleton) stand on a 2.5 m grid on flat ground at random
headings; for each count it runs once unsteered and once with every walker on
a looping :class:`gait_systems.PathFollower` of four random waypoints within
8 m (so avoidance finds its neighbours), warms up 30 frames, then times
``--frames`` frames of ``esper.process(1 / 60)``. Prints per run: mean ms per
frame and the steering stage's own mean ms per frame (wall clock; on a shared
machine compare runs of one session only).
"""

from __future__ import annotations

import argparse
import math
import time

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import flat_heightfield
from gait_systems.steering_stage import SteeringProcessor
from tests.gait.conftest import canonical_model


def run(count: int, steered: bool, frames: int) -> tuple[float, float]:
    """Mean wall ms per frame and of the steering stage for ``count`` walkers."""
    esper.switch_world(f"bench-steering-{count}-{steered}")
    gait = gs.install_gait_systems(flat_heightfield((240.0, 240.0), 2.0, origin=(-120.0, -120.0)))
    model = canonical_model()
    rng = np.random.default_rng(1)
    side = math.ceil(math.sqrt(count))
    for k in range(count):
        x, z = (k % side) * 2.5 - 40.0, (k // side) * 2.5 - 40.0
        e = gs.spawn_walker(model, position=(x, z), heading=float(rng.uniform(-np.pi, np.pi)))
        if steered:
            points = [(x + rng.uniform(-8, 8), z + rng.uniform(-8, 8)) for _ in range(4)]
            esper.add_component(e, gs.PathFollower(waypoints=points, loop=True))
    for _ in range(30):
        esper.process(1 / 60)
    stage = next(s for s in gait.stages if isinstance(s, SteeringProcessor))
    inner = stage.step
    spent = [0.0]

    def timed() -> None:
        start = time.perf_counter()
        inner()
        spent[0] += time.perf_counter() - start

    stage.step = timed
    start = time.perf_counter()
    for _ in range(frames):
        esper.process(1 / 60)
    total = time.perf_counter() - start
    esper.switch_world("default")
    esper.delete_world(f"bench-steering-{count}-{steered}")
    return 1000 * total / frames, 1000 * spent[0] / frames


def main() -> None:
    """Parse the arguments and print one line per run."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[300, 1000])
    parser.add_argument("--frames", type=int, default=60)
    args = parser.parse_args()
    for count in args.counts:
        for steered in (False, True):
            frame, stage = run(count, steered, args.frames)
            print(f"{count:5d} walkers, paths={'yes' if steered else 'no ':3s}: {frame:7.1f} ms/frame, "
                  f"steering stage {stage:6.2f} ms/frame")


if __name__ == "__main__":
    main()
