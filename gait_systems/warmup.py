"""Compile the walking's numba kernels ahead of the first game: ``python -m gait_systems.warmup``.

A first start of a new version otherwise compiles every kernel as it is first used (about half a
minute on two cores) before the first frame. :func:`warm_up` walks a few walkers for a few seconds
on the terrain kinds a game uses (a 1-D profile, rough ground, a 2-D height field), steered and not,
with and without level of detail, so that every kernel is compiled with the argument types a game
passes and written to the cache (:func:`engine.maths.compiled.cache_dir`); later starts load them.
It runs in an esper world of its own, deleted afterwards, so a game's world is left as it was.

From the command line it shows a progress bar (``tqdm``) of the kernels compiled so far, with
its estimate of the time left, and ``--report`` lists what each kernel cost to compile.
"""

from __future__ import annotations

import argparse
import sys
import threading
import time
from collections.abc import Callable

import esper
from numba.core import event

import gait_systems
from engine.maths import compiled
from engine.terrain import flat_profile, hills_heightfield, midpoint_displacement_profile

WORLD = "gait_systems_warmup"
"""The esper world the warm-up walks in."""


def _terrains() -> list:
    return [flat_profile(), midpoint_displacement_profile(0.3, seed=2, length=60.0, start=-10.0),
            hills_heightfield((40.0, 12.0), 0.5, roughness=0.6, seed=3, origin=(-10.0, -6.0))]


def warm_up(seconds: float = 2.0) -> None:
    """Walk the workload once (every kernel compiled or loaded from the cache on the way)."""
    from assets import character_path
    from engine.assets import load_model

    model = load_model(character_path("adult"))
    before = esper.current_world
    names = sorted(gait_systems.presets)
    try:
        for t, terrain in enumerate(_terrains()):
            esper.switch_world(WORLD)
            gait_systems.install_gait_systems(terrain)
            walkers = [gait_systems.spawn_walker(model, gait_systems.presets[names[k % len(names)]],
                                                 position=(0.5 * k, 1.5 * k - 1.5), heading=0.1 * k)
                       for k in range(3)]
            esper.add_component(walkers[1], gait_systems.WalkIntent(speed=1.6, heading=0.4))
            esper.add_component(walkers[2], gait_systems.PathFollower(waypoints=[(4.0, 2.0), (8.0, -1.0)]))
            if t == len(_terrains()) - 1:
                gait_systems.set_lod(gait_systems.LodSettings(near_distance=1.0), listener=(0.0, 0.0))
            for _ in range(int(seconds * 60)):
                esper.process(1.0 / 60.0)
                gait_systems.walker_poses()
            gait_systems.probe(walkers[0])
            gait_systems.footstep_events()
            esper.switch_world(before)
            esper.delete_world(WORLD)
    finally:
        if esper.current_world != before:
            esper.switch_world(before)


def warm_up_in_background(done: Callable[[BaseException | None], None]) -> threading.Thread:
    """Run :func:`warm_up` in a daemon thread and call ``done(error or None)`` at its end (for a loading
    screen that keeps drawing meanwhile; :func:`engine.maths.compiled.compiled_kernels` is the progress)."""

    def work() -> None:
        try:
            warm_up()
        except BaseException as exc:  # handed to the caller, who decides
            done(exc)
        else:
            done(None)

    thread = threading.Thread(target=work, name="gait-warmup", daemon=True)
    thread.start()
    return thread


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
    thread = warm_up_in_background(errors.append)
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
    print(f"gait_systems.warmup: {done} of {total} kernels ready in {time.perf_counter() - started:.1f} s "
          f"(cache {compiled.cache_dir('gait_systems')})", file=sys.stderr)
    if args.report:
        for label, seconds in sorted(times.seconds.items(), key=lambda kv: -kv[1]):
            print(f"{seconds:7.2f} s  {label}")
        print(f"{sum(times.seconds.values()):7.2f} s  in all (numba's compile events, nested ones apart)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
