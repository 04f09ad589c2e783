"""Compile the walking's numba kernels ahead of the first game: ``python -m game_demo.warmup``.

Runs :func:`gait_systems.warmup.warm_up` on the shipped adult (``scripts/setup.sh`` does it) with a
progress bar (``tqdm``) of the kernels compiled so far and its estimate of the time left; ``--report``
lists what each kernel cost to compile. Kernels already in the cache load in seconds.
"""

from __future__ import annotations

import argparse
import sys
import time

from numba.core import event

from assets import character_path
from engine.assets import load_model
from engine.maths import compiled
from gait_systems.warmup import warm_up_in_background


class _CompileTimes(event.Listener):
    """numba's compile events: seconds per kernel, the time spent inside nested compiles taken out."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}
        self._stack: list[list[float]] = []

    def on_start(self, event) -> None:
        self._stack.append([time.perf_counter(), 0.0])

    def on_end(self, event) -> None:
        start, nested = self._stack.pop()
        spent = time.perf_counter() - start
        name = getattr(event.data.get("dispatcher"), "py_func", None)
        label = f"{name.__module__}.{name.__qualname__}" if name is not None else "?"
        self.seconds[label] = self.seconds.get(label, 0.0) + spent - nested
        if self._stack:
            self._stack[-1][1] += spent


def main(argv: list[str] | None = None) -> int:
    """Compile (or load) every kernel with a progress bar; ``--report`` prints each kernel's cost."""
    from tqdm import tqdm

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--report", action="store_true", help="list the compile time of each kernel")
    args = parser.parse_args(argv)
    warm = compiled.cache_is_warm("gait_systems") and compiled.cache_is_warm("engine")
    times = _CompileTimes()
    event.register("numba:compile", times)
    errors: list[BaseException | None] = []
    started = time.perf_counter()
    thread = warm_up_in_background(load_model(character_path("adult")), errors.append)
    desc = "loading the cached kernels" if warm else "compiling the walking kernels (once per version)"
    with tqdm(total=compiled.compiled_kernels()[1], desc=desc, unit="kernel", file=sys.stderr) as bar:
        while thread.is_alive():
            thread.join(0.2)
            done, total = compiled.compiled_kernels()
            bar.total = total
            bar.update(done - bar.n)
        bar.total = bar.n  # kernels a walk never calls (root finders kept for other uses) are not waited for
        bar.refresh()
    event.unregister("numba:compile", times)
    if errors and errors[0] is not None:
        raise errors[0]
    done, total = compiled.compiled_kernels()
    print(f"game_demo.warmup: {done} of {total} kernels ready in {time.perf_counter() - started:.1f} s "
          f"(cache {compiled.cache_dir('gait_systems')})", file=sys.stderr)
    if args.report:
        for label, seconds in sorted(times.seconds.items(), key=lambda kv: -kv[1]):
            print(f"{seconds:7.2f} s  {label}")
        print(f"{sum(times.seconds.values()):7.2f} s  in all (numba's compile events, nested ones apart)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
