"""Neighbour search benchmark (issue 18): our compiled grid against ``scipy.spatial.cKDTree``.

Run: ``python -m benchmarks.neighbour_search [--counts 100 1000 2000] [--densities 0.1 1 3]``.

For each count and density (walkers per m^2, uniform over a square), the median over 30 calls of
:func:`gait_systems.kernels.neighbours.nearest_neighbours` (24 nearest within 6 m, every walker a
query) and of building a ``cKDTree`` and querying it for the same (``k=25`` with the walker itself,
``distance_upper_bound``), in ms; the two answers' distances are checked equal. Needs scipy (not a
dependency of the package: only this comparison uses it).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gait_systems.kernels.neighbours import nearest_neighbours

K, REACH, CALLS = 24, 6.0, 30


def median_ms(fn) -> float:
    times = []
    for _ in range(CALLS):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return 1000.0 * float(np.median(times))


def main(argv: list[str] | None = None) -> int:
    """Print both searches' medians for each count and density."""
    from scipy.spatial import cKDTree

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[100, 1000, 2000])
    parser.add_argument("--densities", type=float, nargs="+", default=[0.1, 1.0, 3.0])
    args = parser.parse_args(argv)
    rng = np.random.default_rng(0)
    for count in args.counts:
        query = np.arange(count)
        for density in args.densities:
            side = np.sqrt(count / density)
            pos = rng.uniform(0.0, side, (count, 2))
            ours = nearest_neighbours(pos, query, REACH, K)[1]

            def tree(pos=pos):
                return cKDTree(pos).query(pos, k=K + 1, distance_upper_bound=REACH)[0][:, 1:]

            assert np.allclose(ours, tree()), "the two searches disagree"
            a = median_ms(lambda pos=pos, query=query: nearest_neighbours(pos, query, REACH, K))
            b = median_ms(tree)
            print(f"{count:5d} walkers at {density:g}/m^2: grid {a:.3f} ms, cKDTree {b:.3f} ms "
                  f"(CPU medians of {CALLS} calls)", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
