"""Cost of :func:`gait_systems.walker_transforms` against :func:`gait_systems.probe` (issue 20).

Run: ``python -m benchmarks.walker_transforms [--counts 20 100 1000] [--repeats 200]``.

For each count, walkers of the test skeleton (half of them a second, shorter model) walk on flat
ground for 30 frames; then ``walker_transforms()`` is called ``--repeats`` times and, for the
smaller counts, ``probe(e)`` once per walker. Prints the median microseconds per call and per
walker (wall clock; on a shared machine compare runs of one session only).
"""

from __future__ import annotations

import argparse
import time

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import flat_profile
from tests.gait.conftest import canonical_model


def measure(count: int, repeats: int) -> tuple[float, float | None]:
    """Median us per ``walker_transforms()`` call and per ``probe`` of one walker (None if skipped)."""
    name = f"bench-walker-transforms-{count}"
    esper.switch_world(name)
    try:
        gs.install_gait_systems(flat_profile())
        models = (canonical_model(), canonical_model(1.2))
        walkers = [gs.spawn_walker(models[k % 2], position=(1.5 * (k // 40), 1.5 * (k % 40)))
                   for k in range(count)]
        for _ in range(30):
            esper.process(1 / 60)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            gs.walker_transforms()
            times.append(time.perf_counter() - start)
        per_call = 1e6 * float(np.median(times))
        probe_us = None
        if count <= 100:
            probes = []
            for e in walkers:
                start = time.perf_counter()
                gs.probe(e)
                probes.append(time.perf_counter() - start)
            probe_us = 1e6 * float(np.median(probes))
        return per_call, probe_us
    finally:
        esper.switch_world("default")
        esper.delete_world(name)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[20, 100, 1000])
    parser.add_argument("--repeats", type=int, default=200)
    args = parser.parse_args(argv)
    print("walkers | walker_transforms() us per call | us per walker | probe() us per walker")
    for count in args.counts:
        per_call, probe_us = measure(count, args.repeats)
        probe_text = "-" if probe_us is None else f"{probe_us:.1f}"
        print(f"{count:7d} | {per_call:31.1f} | {per_call / count:13.3f} | {probe_text}")


if __name__ == "__main__":
    main()
