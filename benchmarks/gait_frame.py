"""Cost of one gait frame, and of the frames that plan steps, for 1 / 10 / 100 / 1000 walkers.

Run: ``python -m benchmarks.gait_frame [--frames 240] [--counts 1 10 100 1000]``.
Walkers use the shipped adult character (or the skeleton fixture when the
assets are missing) on flat ground, all presets mixed, spawned at one cycle
phase (the worst case for planning spikes: every walker plans in the same
window, spread only by its own planning offset). Prints per count: median,
95th percentile and slowest frame (ms), slowest / median, cost per walker
(us), median of the frames that planned a step vs those that did not, and
pool bytes per walker.
"""

from __future__ import annotations

import argparse
import time

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import flat_profile


def _model():
    try:
        from assets import character_path
        from engine.assets import load_model

        return load_model(character_path("adult"))
    except (ImportError, OSError, ValueError):
        import sys
        from pathlib import Path

        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "gait"))
        from conftest import canonical_model

        return canonical_model()


def measure(count: int, frames: int, model) -> dict[str, float]:
    """Frame timings of ``count`` walkers over ``frames`` frames at 60 Hz."""
    name = f"bench-{count}"
    esper.switch_world(name)
    gait = gs.install_gait_systems(flat_profile())
    presets = list(gs.presets.values())
    for i in range(count):
        gs.spawn_walker(model, presets[i % len(presets)], position=(0.0, 1.0 * i))
    for _ in range(60):
        esper.process(1 / 60)
    times, planned = [], []
    pending = gait.pool.view("plan_stage")
    for _ in range(frames):
        before = int(pending.sum())
        t0 = time.perf_counter()
        esper.process(1 / 60)
        times.append(time.perf_counter() - t0)
        pending = gait.pool.view("plan_stage")
        planned.append(int(pending.sum()) < before)
    times_ms = np.array(times) * 1000
    planned = np.array(planned)
    pool = gait.pool
    per_walker = sum(a.nbytes for a in pool.a.values()) / pool.a["entity"].shape[0]
    esper.switch_world("default")
    esper.delete_world(name)
    med = float(np.median(times_ms))
    return {
        "median_ms": med,
        "p95_ms": float(np.percentile(times_ms, 95)),
        "max_ms": float(times_ms.max()),
        "max_over_median": float(times_ms.max() / med),
        "us_per_walker": 1000 * med / count,
        "planning_median_ms": float(np.median(times_ms[planned])) if planned.any() else float("nan"),
        "other_median_ms": float(np.median(times_ms[~planned])) if (~planned).any() else float("nan"),
        "planning_frames": int(planned.sum()),
        "bytes_per_walker": per_walker,
    }


def main(argv: list[str] | None = None) -> int:
    """Print the figures for each walker count."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=240)
    parser.add_argument("--counts", type=int, nargs="+", default=[1, 10, 100, 1000])
    args = parser.parse_args(argv)
    model = _model()
    print(f"{'walkers':>7} {'median':>8} {'p95':>8} {'max':>8} {'max/med':>7} {'us/walker':>9} "
          f"{'plan med':>8} {'other med':>9} {'plan frames':>11} {'B/walker':>9}")
    for count in args.counts:
        r = measure(count, args.frames, model)
        print(f"{count:7d} {r['median_ms']:8.2f} {r['p95_ms']:8.2f} {r['max_ms']:8.2f} "
              f"{r['max_over_median']:7.2f} {r['us_per_walker']:9.1f} {r['planning_median_ms']:8.2f} "
              f"{r['other_median_ms']:9.2f} {r['planning_frames']:11d} {r['bytes_per_walker']:9.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
