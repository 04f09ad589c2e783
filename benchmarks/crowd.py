"""Crowd benchmark (issue 8): simulation cost per 60 Hz frame for 1 / 10 / 100 / 1000 walkers, and rendering.

Run: ``python -m benchmarks.crowd [--frames 300] [--counts 1 10 100 1000] [--render 100 1000]
[--lod] [--lod-near M] [--lod-update N] [--lod-swing S] [--lod-also] [--no-render] [--runners SHARE]
[--plot docs/images/crowd_cost.png]``; ``--steered`` runs :mod:`benchmarks.steered_crowd` instead
(steered walkers across densities, time per stage).

Walkers (the shipped adult, or the test skeleton when the assets are
missing) stand at random places and headings on random 2-D hills
(:func:`engine.terrain.hills_heightfield`), all presets mixed, and are spawned
over one second so their cycles are at spread phases, as in a game where
people come and go. After two seconds of warm-up, each of ``--frames``
frames is timed (``esper.process(1 / 60)``). Prints per count: median, 95th
percentile and slowest frame (ms, wall clock), slowest / median, microseconds per walker
(median / count), the same three of the process's CPU time (what the frames cost where
other processes share the cores), pool bytes per walker and the traced peak of all memory
the walkers and their frames allocate, per walker (tracemalloc, a separate
pass, not timed). ``--lod`` installs :class:`gait_systems.lod.LodSettings`
(``--lod-near``: near distance, m; ``--lod-update``: far walkers simulated every N frames;
``--lod-swing``: their swing samples; the others at their defaults; all three default to
:data:`RECOMMENDED_LOD`) with the listener at the crowd's centre (the crowd's radius is about
31 m at 1,000 walkers); ``--lod-also`` measures the counts again with those settings after the
main run (its CPU medians go into the plot too), so ``python -m benchmarks.crowd --lod-also``
compares full quality with the recommended level of detail.
Then, with a GL context (pyglet headless EGL without a display), frames per second of the
renderer for the ``--render`` counts, walking poses, and the plot of cost against count.
"""

from __future__ import annotations

import argparse
import math
import time
import tracemalloc
from pathlib import Path

import esper
import numpy as np

import gait_systems as gs
from benchmarks.gait_frame import _model
from engine.terrain import hills_heightfield
from gait_systems.lod import LodSettings, set_lod

Array = np.ndarray
FRAME_DT = 1.0 / 60.0
RECOMMENDED_LOD = LodSettings(near_distance=10.0)
"""The level of detail the README's figures recommend for big crowds: full detail within 10 m of the
listener (about one walker in ten of this crowd at 1,000), far walkers simulated at most every 8th
frame (a brisk walker every 5th: its sub-step carries no more), their swings on all terrain samples
(fewer would cost a second planning call most frames, more than the samples save): the defaults of
:class:`LodSettings` but for the near distance."""
SPAWN_FRAMES = 60
WARMUP_FRAMES = 120


def crowd_terrain(count: int):
    """Random hills (seed 8) wide enough for ``count`` walkers and a few seconds of walking."""
    half = 20.0 + crowd_radius(count)
    return hills_heightfield((2 * half, 2 * half), 1.0, roughness=0.8, seed=8, amplitude=1.5,
                             origin=(-half, -half))


def crowd_radius(count: int) -> float:
    """Radius (m) of the disc the crowd starts in: about 3 m^2 per walker."""
    return max(2.0, math.sqrt(3.0 * count / math.pi))


def spawn_crowd(count: int, model, seed: int = 0, lod: LodSettings | None = None,
                runners: float = 0.0) -> gs.GaitWorld:
    """A fresh esper world ``crowd-<count>`` with ``count`` walkers spawned over :data:`SPAWN_FRAMES`.

    Places are uniform in a disc of :func:`crowd_radius`, headings uniform,
    presets in turn. ``lod``: level of detail with these settings, centred on the crowd. ``runners``:
    the share of them (drawn at random) given the running presets in turn instead.
    """
    name = f"crowd-{count}"
    if name in esper.list_worlds():
        esper.switch_world("default")
        esper.delete_world(name)
    esper.switch_world(name)
    gait = gs.install_gait_systems(crowd_terrain(count))
    if lod is not None:
        set_lod(lod, listener=(0.0, 0.0))
    rng = np.random.default_rng(seed)
    radius = crowd_radius(count) * np.sqrt(rng.uniform(0.0, 1.0, count))
    angle = rng.uniform(-np.pi, np.pi, count)
    headings = rng.uniform(-np.pi, np.pi, count)
    presets = list(gs.presets.values())
    runs = list(gs.run_presets.values())
    running = rng.uniform(0.0, 1.0, count) < runners
    per_frame = math.ceil(count / SPAWN_FRAMES)
    for i in range(count):
        gs.spawn_walker(model, runs[i % len(runs)] if running[i] else presets[i % len(presets)],
                        position=(float(radius[i] * np.cos(angle[i])), float(radius[i] * np.sin(angle[i]))),
                        heading=float(headings[i]))
        if (i + 1) % per_frame == 0:
            esper.process(FRAME_DT)
    for _ in range(WARMUP_FRAMES):
        esper.process(FRAME_DT)
    return gait


def time_frames(frames: int) -> tuple[Array, Array]:
    """Wall-clock and process CPU seconds ``(frames,)`` each of ``frames`` calls of
    ``esper.process(1 / 60)`` in the current world (CPU time leaves out the time other processes
    on a shared machine take the core away)."""
    wall, cpu = np.empty(frames), np.empty(frames)
    for i in range(frames):
        t0, c0 = time.perf_counter(), time.process_time()
        esper.process(FRAME_DT)
        wall[i], cpu[i] = time.perf_counter() - t0, time.process_time() - c0
    return wall, cpu


def traced_peak_per_walker(count: int, model, lod: LodSettings | None) -> float:
    """Peak bytes per walker that spawning ``count`` walkers and 30 of their frames allocate (tracemalloc)."""
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    spawn_crowd(count, model, seed=1, lod=lod)
    for _ in range(30):
        esper.process(FRAME_DT)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return (peak - base) / count


def measure_simulation(count: int, frames: int, model, lod: LodSettings | None = None,
                       runners: float = 0.0) -> dict[str, float]:
    """Frame-time figures of ``count`` walkers, a share ``runners`` of them running (module docstring)."""
    gait = spawn_crowd(count, model, lod=lod, runners=runners)
    wall, cpu = time_frames(frames)
    ms, cpu_ms = wall * 1000.0, cpu * 1000.0
    pool = gait.pool
    pool_bytes = sum(a.nbytes for a in pool.a.values()) / pool.a["entity"].shape[0]
    med = float(np.median(ms))
    return {"median_ms": med, "p95_ms": float(np.percentile(ms, 95)), "max_ms": float(ms.max()),
            "max_over_median": float(ms.max() / med), "us_per_walker": 1000.0 * med / count,
            "cpu_median_ms": float(np.median(cpu_ms)), "cpu_p95_ms": float(np.percentile(cpu_ms, 95)),
            "cpu_max_ms": float(cpu_ms.max()), "pool_bytes": pool_bytes,
            "peak_bytes": traced_peak_per_walker(count, model, lod)}


def measure_rendering(counts: list[int], model, frames: int,
                      lod: LodSettings | None) -> list[tuple[int, dict[str, float]]]:
    """Renderer frame time of walking crowds of each count, 1280 x 720 off-screen."""
    from benchmarks.render import measure_render, open_headless_window

    width, height = 1280, 720
    window = open_headless_window(width, height)
    from engine.render.camera import OrbitCamera
    from engine.render.scene import DrawBatch, SceneRenderer

    results = []
    for count in counts:
        gait = spawn_crowd(count, model, lod=lod)
        renderer = SceneRenderer()
        r = crowd_radius(count) + 5.0
        renderer.set_terrain(gait.terrain, (-r, r), (-r, r), spacing=(0.5, 0.5))
        camera = OrbitCamera(target=np.array([0.0, 0.5, 0.0]), yaw=0.6, pitch=0.5, distance=2.2 * r)
        camera.far = max(camera.far, 6.0 * r)
        batches = [DrawBatch(b.model, b.joint_ws) for b in gs.walker_poses()]
        results.append((count, measure_render(renderer, batches, camera, width, height, frames)))
    window.close()
    return results


def plot_cost(rows: list[tuple[int, dict[str, float]]], path: Path,
              lod_rows: list[tuple[int, dict[str, float]]] | None = None,
              lod: LodSettings | None = None) -> None:
    """Median / p95 / slowest frame and microseconds per walker against walker count (log-log) to
    ``path``; with ``lod_rows`` also their median CPU time (level of detail ``lod``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    counts = [c for c, _ in rows]
    fig, ax = plt.subplots(figsize=(9.5, 4.4))
    for key, label in (("median_ms", "median"), ("p95_ms", "95th percentile"), ("max_ms", "slowest"),
                       ("cpu_median_ms", "median CPU time")):
        ax.plot(counts, [r[key] for _, r in rows], marker="o", label=f"{label} frame (ms)")
    if lod_rows is not None:
        label = (f"median CPU time, LOD: near {lod.near_distance:g} m,\n"
                 f"far simulated at most every {lod.far_update_interval} frames")
        ax.plot([c for c, _ in lod_rows], [r["cpu_median_ms"] for _, r in lod_rows], marker="^",
                color="purple", label=label)
    ax.axhline(1000.0 / 60.0, color="grey", linestyle=":", label="60 Hz frame (16.7 ms)")
    ax.axhline(8.0, color="red", linestyle=":", label="target median at 1,000 (8 ms)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("walkers")
    ax.set_ylabel("simulation time per frame (ms)")
    per = ax.twinx()
    per.plot(counts, [r["us_per_walker"] for _, r in rows], color="black", linestyle="--", marker="s",
             label="per walker (us, right)")
    per.set_yscale("log")
    per.set_ylabel("microseconds per walker")
    lines = ax.get_legend_handles_labels()[0] + per.get_legend_handles_labels()[0]
    labels = ax.get_legend_handles_labels()[1] + per.get_legend_handles_labels()[1]
    ax.legend(lines, labels, fontsize=8, loc="upper left", bbox_to_anchor=(1.12, 1.0))
    ax.set_title("pyglet-gait: simulation cost per 60 Hz frame (one process, random hills, mixed presets;\n"
                 "wall clock on a shared 2-core machine, CPU time: the process's own)", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def simulate_counts(counts: list[int], frames: int, model, lod: LodSettings | None,
                    runners: float = 0.0) -> list[tuple[int, dict]]:
    """Measure and print (one line per count) the simulation figures of each count."""
    print(f"simulation, {frames} frames of 1/60 s each, lod {lod if lod else 'off'}, running share {runners}")
    print(f"{'walkers':>7} {'median':>8} {'p95':>8} {'max':>8} {'max/med':>7} {'us/walker':>9} "
          f"{'cpu med':>8} {'cpu p95':>8} {'cpu max':>8} {'pool KB/w':>9} {'peak KB/w':>9}")
    rows = []
    for count in counts:
        r = measure_simulation(count, frames, model, lod, runners)
        rows.append((count, r))
        print(f"{count:7d} {r['median_ms']:8.2f} {r['p95_ms']:8.2f} {r['max_ms']:8.2f} "
              f"{r['max_over_median']:7.2f} {r['us_per_walker']:9.1f} {r['cpu_median_ms']:8.2f} "
              f"{r['cpu_p95_ms']:8.2f} {r['cpu_max_ms']:8.2f} {r['pool_bytes'] / 1024:9.1f} "
              f"{r['peak_bytes'] / 1024:9.1f}", flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    """Print the simulation and rendering figures and write the plot."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--counts", type=int, nargs="+", default=[1, 10, 100, 1000])
    parser.add_argument("--render", type=int, nargs="*", default=[100, 1000])
    parser.add_argument("--render-frames", type=int, default=5)
    parser.add_argument("--no-render", action="store_true", help="skip the rendering benchmark")
    parser.add_argument("--lod", action="store_true", help="level of detail on (listener at the centre)")
    parser.add_argument("--lod-near", type=float, default=RECOMMENDED_LOD.near_distance,
                        help="near distance, m")
    parser.add_argument("--lod-update", type=int, default=RECOMMENDED_LOD.far_update_interval,
                        help="far walkers simulated every N frames")
    parser.add_argument("--lod-swing", type=int, default=RECOMMENDED_LOD.far_swing_samples,
                        help="far walkers' swing samples")
    parser.add_argument("--lod-also", action="store_true",
                        help="then the same counts with the --lod-* settings, also in the plot")
    parser.add_argument("--plot", type=Path, default=None, help="write the cost plot here (PNG)")
    parser.add_argument("--runners", type=float, default=0.0,
                        help="share of the crowd running (the jog / run / sprint presets), 0-1")
    parser.add_argument("--steered", action="store_true",
                        help="instead: steered walkers across densities (benchmarks.steered_crowd; "
                             "its own options after --)")
    args, rest = parser.parse_known_args(argv)
    if args.steered:
        from benchmarks import steered_crowd

        return steered_crowd.main([a for a in rest if a != "--"])
    if rest:
        parser.error(f"unrecognised arguments: {' '.join(rest)}")
    if args.frames < 1 or any(c < 1 for c in args.counts):
        parser.error("--frames and --counts must be >= 1")
    settings = LodSettings(near_distance=args.lod_near, far_update_interval=args.lod_update,
                           far_swing_samples=args.lod_swing)
    settings.validate()
    lod = settings if args.lod else None
    model = _model()
    rows = simulate_counts(args.counts, args.frames, model, lod, args.runners)
    lod_rows = simulate_counts(args.counts, args.frames, model, settings) if args.lod_also else None
    if args.plot is not None:
        plot_cost(rows, args.plot, lod_rows, settings)
        print(f"plot: {args.plot}")
    if not args.no_render and args.render:
        print("rendering, 1280x720 off-screen, linear blend skinning, walking poses")
        for count, r in measure_rendering(args.render, model, args.render_frames, lod):
            print(f"{count:7d} walkers: {r['ms']:8.1f} ms per frame ({r['fps']:6.1f} fps), "
                  f"{r['draw_calls']:.0f} draw calls, {r['palette_uploads']:.0f} palette upload")
    esper.switch_world("default")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
