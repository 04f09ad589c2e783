"""Steered crowd benchmark (issue 18): CPU time per 60 Hz frame, per stage, across crowd densities.

Run: ``python -m benchmarks.steered_crowd [--count 1000 ...] [--densities 0.1 0.5 1 2] [--frames 120]
[--unsteered] [--threads N] [--plot docs/images/steered_cost.png]`` (also ``python -m benchmarks.crowd
--steered``).

``--count`` walkers (the shipped adult, or the test skeleton without the assets) on the random 2-D
hills of :mod:`benchmarks.crowd`, spread uniformly over a square of ``count / density`` m^2: half
with a :class:`gait_systems.WalkIntent` toward a random point of the square, half with a looping
:class:`gait_systems.PathFollower` round four random points of it, all steered round each other.
After :data:`WARMUP_FRAMES` frames, each of ``--frames`` frames is timed (process CPU time, which
leaves out what other processes on a shared machine take) and, inside it, each gait stage; prints
the median frame and the median of each stage, in ms; after the steering stage, in brackets, the
medians of its neighbour search (``search``) and avoidance kernel (``avoid``), the rest of it being
the wishes, the walls ahead and the pace. ``--unsteered`` times :mod:`benchmarks.crowd`'s crowd
(walkers that only walk straight) of each ``--count`` the same way instead, to see which stages cost
the same at any count.
``--threads N`` runs in the threaded mode (:func:`gait_systems.set_threads`); the process's CPU time
then counts every thread's, so the wall-clock medians are printed too (meaningful only on cores
nobody else uses). ``--plot PATH`` draws the frame's, the steering stage's and its parts' medians
against density (the first ``--count``), with the unsteered crowd's frame and steering stage of that
count timed the same way beside them.
"""

from __future__ import annotations

import argparse
import functools
import math
import time
from collections.abc import Callable
from pathlib import Path

import esper
import numpy as np

import gait_systems as gs
from benchmarks.crowd import FRAME_DT, spawn_crowd
from benchmarks.gait_frame import _model
from engine.terrain import hills_heightfield
from gait_systems.kernels import avoidance, neighbours

Array = np.ndarray
WARMUP_FRAMES = 60


def spawn_steered(count: int, density: float, model, seed: int = 0) -> float:
    """A fresh world ``steered-<count>`` of ``count`` steered walkers at ``density`` per m^2; returns
    the side (m) of the square they walk in."""
    name = f"steered-{count}"
    if name in esper.list_worlds():
        esper.switch_world("default")
        esper.delete_world(name)
    esper.switch_world(name)
    side = math.sqrt(count / density)
    half = 0.5 * side + 15.0
    gs.install_gait_systems(hills_heightfield((2 * half, 2 * half), 1.0, roughness=0.8, seed=8, amplitude=1.5,
                                              origin=(-half, -half)))
    rng = np.random.default_rng(seed)
    start = rng.uniform(-0.5 * side, 0.5 * side, (count, 2))
    presets = list(gs.presets.values())
    for i in range(count):
        e = gs.spawn_walker(model, presets[i % len(presets)], position=tuple(map(float, start[i])),
                            heading=float(rng.uniform(-np.pi, np.pi)))
        points = rng.uniform(-0.5 * side, 0.5 * side, (4, 2))
        if i % 2 == 0:
            esper.add_component(e, gs.WalkIntent(target=tuple(map(float, points[0]))))
        else:
            loop = [tuple(map(float, p)) for p in points]
            esper.add_component(e, gs.PathFollower(waypoints=loop, loop=True))
    return side


PARTS = {"search": (neighbours, "nearest_neighbours"), "avoid": (avoidance, "avoid")}
"""The steering stage's parts timed inside it (printed after it): the neighbour search and the avoidance
kernel (the rest of the stage: the wishes, the walls ahead, the pace and the frame turns)."""


def _timed(inner: Callable, name: str, spent: dict[str, list[float]],
           spent_wall: dict[str, list[float]]) -> Callable:
    """``inner`` adding its CPU and wall-clock seconds to the last entry of ``spent[name]`` and
    ``spent_wall[name]``."""
    @functools.wraps(inner)
    def timed(*args, **kwargs):
        t0, c0 = time.perf_counter(), time.process_time()
        out = inner(*args, **kwargs)
        spent[name][-1] += time.process_time() - c0
        spent_wall[name][-1] += time.perf_counter() - t0
        return out

    return timed


def time_stages(frames: int) -> tuple[Array, dict[str, Array], Array, dict[str, Array]]:
    """CPU seconds ``(frames,)`` of each frame and of each gait stage within it (by class name, summed
    over the frame's sub-steps; the steering's :data:`PARTS` after it), and the same in wall-clock
    seconds."""
    spent: dict[str, list[float]] = {}
    spent_wall: dict[str, list[float]] = {}
    stages = gs.gait_world().stages
    names = []  # (in pipeline order)
    for stage in stages:
        name = type(stage).__name__
        names.append(name)
        stage.step = _timed(stage.step, name, spent, spent_wall)
        if stage.stage == "steering":  # (its parts are timed inside it)
            names.extend(PARTS)
    for part, (module, attr) in PARTS.items():
        setattr(module, attr, _timed(getattr(module, attr), part, spent, spent_wall))
    total, wall = np.empty(frames), np.empty(frames)
    for f in range(frames):
        for name in names:
            spent.setdefault(name, []).append(0.0)
            spent_wall.setdefault(name, []).append(0.0)
        t0, c0 = time.perf_counter(), time.process_time()
        esper.process(FRAME_DT)
        total[f], wall[f] = time.process_time() - c0, time.perf_counter() - t0
    for stage in stages:
        del stage.step
    for module, attr in PARTS.values():
        setattr(module, attr, getattr(module, attr).__wrapped__)
    return (total, {k: np.asarray(v) for k, v in spent.items()}, wall,
            {k: np.asarray(v) for k, v in spent_wall.items()})


def measure(count: int, density: float | None, frames: int, model) -> dict[str, float]:
    """Median CPU ms of the frame (``frame``) and of each stage (by class name) for ``count`` steered
    walkers at ``density`` (None: :func:`benchmarks.crowd.spawn_crowd`'s unsteered crowd, warmed up as
    that benchmark's), and the wall-clock medians (``wall``, ``<stage> wall``)."""
    if density is None:
        spawn_crowd(count, model)
        world = f"crowd-{count}"
    else:
        spawn_steered(count, density, model)
        world = f"steered-{count}"
        for _ in range(WARMUP_FRAMES):
            esper.process(FRAME_DT)
    total, stages, wall, stages_wall = time_stages(frames)
    out = {"frame": 1000.0 * float(np.median(total)), "wall": 1000.0 * float(np.median(wall))}
    out.update({k: 1000.0 * float(np.median(v)) for k, v in stages.items()})
    out.update({f"{k} wall": 1000.0 * float(np.median(v)) for k, v in stages_wall.items()})
    esper.switch_world("default")
    esper.delete_world(world)
    return out


def stage_text(ms: dict[str, float]) -> str:
    """The stages' medians ``ms`` (by class name, the steering's :data:`PARTS` after it) as printed:
    ``Steering 5.10 (search 1.20, avoid 2.70), TerrainQuery 0.70, ...``."""
    out, parts = [], list(PARTS)
    for k, v in ms.items():
        if k in PARTS:
            out[-1] += f"{' (' if k == parts[0] else ', '}{k} {v:.2f}{')' if k == parts[-1] else ''}"
        else:
            out.append(f"{k.removesuffix('Processor')} {v:.2f}")
    return ", ".join(out)


def plot_densities(rows: list[tuple[float, dict[str, float]]], unsteered: dict[str, float], count: int,
                   path: Path) -> None:
    """The frame's, the steering stage's and its :data:`PARTS`' CPU medians (ms, :func:`measure`) against
    density ``rows`` to ``path`` (PNG), the ``unsteered`` crowd's frame and steering stage as lines."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    density = [d for d, _ in rows]
    fig, ax = plt.subplots(figsize=(9.5, 4.4))
    for key, label, marker in (("frame", "frame", "o"), ("SteeringProcessor", "steering stage", "s"),
                               ("search", "its neighbour search", "v"),
                               ("avoid", "its avoidance kernel", "^")):
        ax.plot(density, [m[key] for _, m in rows], marker=marker, label=f"{label}, steered (ms)")
    ax.axhline(unsteered["frame"], color="C0", linestyle="--", label="frame, unsteered (ms)")
    ax.axhline(unsteered["SteeringProcessor"], color="C1", linestyle="--",
               label="steering stage, unsteered (ms)")
    ax.axhline(8.0, color="red", linestyle=":", label="issue 18's frame (8 ms)")
    ax.axhline(1.0, color="purple", linestyle=":", label="issue 18's steering (1 ms)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(density, [f"{d:g}" for d in density])
    ax.set_xlabel("walkers per m^2")
    ax.set_ylabel("CPU time per 60 Hz frame (ms, median)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.set_title(f"pyglet-gait: {count:,} steered walkers on random hills (half to a point, half looping a "
                 "path),\nCPU time on a shared 2-core machine, one thread", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Print the frame and stage medians of each density."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, nargs="+", default=[1000])
    parser.add_argument("--densities", type=float, nargs="+", default=[0.1, 0.5, 1.0, 2.0])
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--unsteered", action="store_true",
                        help="time benchmarks.crowd's unsteered crowd of each --count instead")
    parser.add_argument("--threads", type=int, default=1, help="the threaded mode's threads (gs.set_threads)")
    parser.add_argument("--plot", type=Path, default=None,
                        help="draw the steered medians against density (PNG)")
    args = parser.parse_args(argv)
    if min(args.count) < 2 or args.frames < 1 or any(d <= 0 for d in args.densities):
        parser.error("--count must be >= 2, --frames >= 1 and every density > 0")
    try:
        gs.set_threads(args.threads)
    except ValueError as e:
        parser.error(str(e))
    model = _model()
    rows: list[tuple[float, dict[str, float]]] = []
    for count in args.count:
        for density in [None] if args.unsteered else args.densities:
            m = measure(count, density, args.frames, model)
            if count == args.count[0] and density is not None:
                rows.append((density, m))
            crowd = "unsteered walkers" if density is None else f"steered walkers at {density:g}/m^2"
            for kind, suffix in (("CPU", ""), ("wall-clock", " wall"))[:1 + (args.threads > 1)]:
                stages = stage_text({k.removesuffix(suffix): v for k, v in m.items()
                                     if k not in ("frame", "wall") and k.endswith(" wall") == bool(suffix)})
                frame = m["wall" if suffix else "frame"]
                print(f"{count} {crowd}, {args.threads} thread(s): frame {frame:.2f} ms {kind} median; "
                      f"stages (ms): {stages}", flush=True)
    if args.plot is not None and rows:
        unsteered = measure(args.count[0], None, args.frames, model)
        print(f"{args.count[0]} unsteered walkers (the plot's lines): frame {unsteered['frame']:.2f} ms CPU "
              f"median, steering {unsteered['SteeringProcessor']:.2f}")
        plot_densities(rows, unsteered, args.count[0], args.plot)
        print(f"plot: {args.plot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
