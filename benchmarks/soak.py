"""Soak: many walkers for a long simulated time with random parameter changes; watch what goes wrong.

Run: ``python -m benchmarks.soak --hours 1`` (the issue-9 hour: 50 walkers,
random parameters over their whole ranges every simulated second, 60 Hz
frames with an odd long or zero frame now and then, on 2-D random hills;
walkers that reach the end of the hills are despawned and spawned again at
the start). Prints the deepest foot point below the ground, the largest slide
of a planted (mid-stance) heel between frames, any non-finite pose, the
resident memory after the first simulated minute and at the end, and exits 1
when a limit of :data:`LIMITS` is broken. ``--spawn-cycles N`` instead spawns
and despawns N walkers and prints the traced memory before and after.
The tests run short versions (``tests/robustness/test_gait_soak.py``).
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
from dataclasses import dataclass, field

import esper
import numpy as np

import gait_systems as gs
from engine.assets import Model, load_model
from engine.terrain import hills_heightfield
from engine.terrain.base import Terrain
from gait_systems.kernels.clock import PHASE_NAMES

LIMITS = {"penetration_m": 0.01, "planted_drift_m": 0.001, "rss_growth_mb": 20.0}
"""Limits the soak must stay under (metres; resident megabytes gained after the first minute). A
planted heel slid up to 5.8 mm in a frame until the planner read the pelvis curves a parameter change
brings in (``hip_geometry.pelvis_angles``' ``later``, ``keep_planned_stance_in_reach``); it measures
0.000 mm since, so 1 mm is issue 9's "no drift" with room for rounding."""

MID_STANCE = PHASE_NAMES.index("mid_stance")

HILLS = (120.0, 40.0)
"""Extent (x, z) of the soak's hills, metres; walkers walk +-x and restart 10 m from the ends."""


@dataclass
class GaitWatch:
    """Worst figures over the frames :meth:`check` saw (world metres), vectorised over the pool.

    Attributes:
        penetration: deepest heel or toe point below the terrain.
        planted_drift: largest move of a heel between two frames while its leg stayed in
            mid-stance (the foot is flat there and must not slide).
        non_finite: the first non-finite pose seen, described, or None.
        frames: frames checked.
    """

    penetration: float = 0.0
    planted_drift: float = 0.0
    non_finite: str | None = None
    frames: int = 0
    _last: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    def check(self, terrain: Terrain) -> None:
        """Read the current world's pool and poses after a frame and update the worst figures."""
        gait = gs.gait_world()
        pool = gait.pool
        self.frames += 1
        for batch in gs.walker_poses():
            if self.non_finite is None and not np.all(np.isfinite(batch.joint_ws)):
                self.non_finite = f"frame {self.frames}: non-finite joint matrices of {batch.model.path}"
        heel_wf, toe_wf = pool.view("heel_wf").copy(), pool.view("toe_wf")
        points = gait.to_world(np.concatenate([heel_wf, toe_wf], axis=1))
        if not np.all(np.isfinite(points)):
            self.non_finite = self.non_finite or f"frame {self.frames}: non-finite foot points"
            return
        depth = terrain.height(points[..., 0], points[..., 2]) - points[..., 1]
        self.penetration = max(self.penetration, float(np.max(depth, initial=0.0)))
        entities, planted = pool.view("entity").copy(), pool.view("phase") == MID_STANCE
        if self._last is not None:
            last_entities, last_planted, last_heel = self._last
            if last_entities.shape == entities.shape:
                same = (last_entities == entities)[:, None] & last_planted & planted
                slide = np.linalg.norm(heel_wf - last_heel, axis=-1)[same]
                self.planted_drift = max(self.planted_drift, float(np.max(slide, initial=0.0)))
        self._last = (entities, planted, heel_wf)


@dataclass
class SoakResult:
    """What a soak saw.

    Attributes:
        watch: the worst penetration, planted-foot slide and any non-finite pose.
        simulated_s: simulated seconds.
        wall_s: wall-clock seconds.
        rss_mb: resident memory ``(minute, MB)`` sampled once per simulated minute.
        respawns: walkers despawned at the hills' end and spawned again.
        param_changes: ``set_params`` calls.
    """

    watch: GaitWatch
    simulated_s: float
    wall_s: float
    rss_mb: list[tuple[int, float]]
    respawns: int
    param_changes: int


def resident_mb() -> float:
    """Resident memory of this process, megabytes (Linux ``/proc/self/statm``; 0 elsewhere)."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
    except OSError:
        return 0.0
    import resource

    return pages * resource.getpagesize() / 2**20


def random_params(rng: np.random.Generator) -> gs.GaitParams:
    """Every parameter drawn uniformly over its whole range."""
    ranges = gs.param_ranges()
    return gs.GaitParams(**{name: float(rng.uniform(low, high)) for name, (low, high) in ranges.items()})


def soak_model() -> Model:
    """The shipped adult character."""
    from assets import character_path

    return load_model(character_path("adult"))


def run_soak(model: Model, walkers: int = 50, seconds: float = 3600.0, seed: int = 0,
             report_every: float | None = None) -> SoakResult:
    """Walk ``walkers`` walkers of ``model`` for ``seconds`` simulated seconds (see the module docstring).

    Args:
        model: the walkers' model.
        walkers: how many walk at once.
        seconds: simulated duration, seconds.
        seed: random seed of terrain, spawn places, parameters and frame lengths.
        report_every: print progress every this many simulated seconds (None: quiet).
    """
    rng = np.random.default_rng(seed)
    terrain = hills_heightfield(HILLS, 0.5, roughness=0.8, seed=seed, amplitude=1.5,
                                origin=(-HILLS[0] / 2, -HILLS[1] / 2))
    world = f"soak-{seed}"
    esper.switch_world(world)
    gs.install_gait_systems(terrain)
    ends = HILLS[0] / 2 - 10.0

    def spawn() -> int:
        heading = float(rng.choice([0.0, np.pi]) + rng.uniform(-0.2, 0.2))
        x = -np.cos(heading) * ends
        return gs.spawn_walker(model, random_params(rng), position=(float(x), float(rng.uniform(-15, 15))),
                               heading=heading)

    alive = [spawn() for _ in range(walkers)]
    watch = GaitWatch()
    rss, respawns, changes = [], 0, 0
    started, sim, next_second, next_minute = time.perf_counter(), 0.0, 1.0, 60.0
    try:
        while sim < seconds:
            roll = rng.random()
            dt = 0.5 if roll < 0.001 else 0.0 if roll < 0.002 else 1 / 60
            esper.process(dt)
            sim += dt
            watch.check(terrain)
            if sim >= next_second:
                next_second += 1.0
                for entity in alive:
                    if rng.random() < 0.5:
                        gs.set_params(entity, random_params(rng))
                        changes += 1
                roots = np.array([gs.probe(e).root_ws[0] for e in alive])
                for i in np.nonzero(np.abs(roots) > ends + 1.0)[0]:
                    gs.despawn_walker(alive[i])
                    alive[i] = spawn()
                    respawns += 1
                watch._last = None  # slots moved
            if sim >= next_minute:
                rss.append((int(round(next_minute / 60)), resident_mb()))
                next_minute += 60.0
                if report_every and next_minute % report_every < 60.0:
                    print(f"  {sim / 60:5.1f} min: {watch}", flush=True)
    finally:
        esper.switch_world("default")
        esper.delete_world(world)
    return SoakResult(watch, sim, time.perf_counter() - started, rss, respawns, changes)


def spawn_cycles(model: Model, cycles: int, alive: int = 20) -> tuple[float, float, int, int]:
    """Spawn and despawn ``cycles`` walkers beside ``alive`` others, a frame every 50 cycles.

    Returns:
        ``(traced_mb_after_warmup, traced_mb_at_end, pool_capacity_after_warmup,
        pool_capacity_at_end)``; the warm-up is the first tenth of the cycles.
    """
    world = "soak-spawn"
    esper.switch_world(world)
    try:
        from engine.terrain import flat_profile

        gs.install_gait_systems(flat_profile())
        pool = gs.gait_world().pool
        walkers = [gs.spawn_walker(model, position=(float(i), 0.0)) for i in range(alive)]
        tracemalloc.start()
        warm = max(cycles // 10, 1)
        first = cap_first = 0
        for i in range(cycles):
            walkers.append(gs.spawn_walker(model, position=(float(i % 7), 1.0), heading=0.1 * (i % 13)))
            gs.despawn_walker(walkers.pop(0))
            if i % 50 == 0:
                esper.process(1 / 60)
                gs.footstep_events()
            if i == warm - 1:
                first, cap_first = tracemalloc.get_traced_memory()[0], pool.a["entity"].shape[0]
        last = tracemalloc.get_traced_memory()[0]
        tracemalloc.stop()
        return first / 2**20, last / 2**20, cap_first, pool.a["entity"].shape[0]
    finally:
        esper.switch_world("default")
        esper.delete_world(world)


def main(argv: list[str] | None = None) -> int:
    """Command line (see the module docstring); exit 1 when a limit is broken."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=1.0, help="simulated hours (default 1)")
    ap.add_argument("--walkers", type=int, default=50)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--spawn-cycles", type=int, default=0, help="only spawn/despawn this many walkers")
    args = ap.parse_args(argv)
    model = soak_model()
    if args.spawn_cycles:
        first, last, cap0, cap1 = spawn_cycles(model, args.spawn_cycles)
        print(f"{args.spawn_cycles} spawn/despawn cycles: traced {first:.2f} MB after the first tenth, "
              f"{last:.2f} MB at the end; pool capacity {cap0} -> {cap1}")
        return 0 if last - first < 1.0 and cap1 == cap0 else 1
    result = run_soak(model, args.walkers, args.hours * 3600.0, args.seed, report_every=600.0)
    w = result.watch
    growth = result.rss_mb[-1][1] - result.rss_mb[0][1] if len(result.rss_mb) > 1 else 0.0
    print(f"{args.walkers} walkers, {result.simulated_s / 3600:.2f} simulated h in {result.wall_s:.0f} s "
          f"wall, {w.frames} frames, {result.param_changes} parameter changes, {result.respawns} respawns")
    print(f"deepest foot point below ground {w.penetration * 1000:.2f} mm, planted heel slide "
          f"{w.planted_drift * 1000:.3f} mm/frame, non-finite: {w.non_finite or 'none'}")
    if result.rss_mb:
        print(f"resident memory {result.rss_mb[0][1]:.1f} MB after minute 1, "
              f"{result.rss_mb[-1][1]:.1f} MB at minute {result.rss_mb[-1][0]} (growth {growth:+.1f} MB)")
    broken = [name for name, value in (("penetration_m", w.penetration), ("planted_drift_m", w.planted_drift),
                                       ("rss_growth_mb", growth)) if value >= LIMITS[name]]
    if w.non_finite or broken:
        print(f"FAILED: {broken} {w.non_finite or ''}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
