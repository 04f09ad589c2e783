"""Avoidance scenarios and their measures (issue 18): the tests' and ``python -m benchmarks.crowd_scenarios``.

Four standard crowd situations, each walker sent by a :class:`gait_systems.WalkIntent` target:

* ``crossing``: two groups (default 200 each, 10 abreast) crossing at right angles;
* ``corridor``: two groups (default 100 each, 4 abreast) head on in a 6 m corridor between walls (the
  ground rises 1 m beyond it, a wall face the walkers' look-ahead stops or steers them at);
* ``circle``: walkers on a circle (default 30, 1.5 m apart) each sent to the opposite point;
* ``shared``: 20 walkers sent to one shared point (they settle round it).

:func:`run_scenario` simulates one with the walkers of the gait (hip centres, body headings and feet
recorded every frame); :func:`measure` gives the issue's figures: the closest two hip centres ever
came, the share of close pair-frames (pairs within :data:`CLOSE_PAIR` m of each other that frame)
under 0.5 m apart, each walker's time to its goal over its straight walking time (distance at its
own speed), heading-change reversals (the most within any second: more than 2 is jitter) and the
planted feet's slip, and which of the issue's bounds a run breaks (:func:`broken`). :mod:`benchmarks.orca`
runs the same scenarios with ORCA's ideal disc agents.

Run: ``python -m benchmarks.crowd_scenarios [--only crossing corridor circle shared] [--scale 1.0]
[--orca]``, or ``--sweep`` for the small crowds at several seeds each (:data:`SWEEP`).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass, field

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import flat_heightfield, heightfield_from_grid
from gait_systems.kernels.clock import HEEL_OFF, LOADING, MIDSTANCE
from gait_systems.kernels.neighbours import nearest_neighbours
from gait_systems.recording import toe_tips

Array = np.ndarray
DT = 1.0 / 60.0
CLOSE_PAIR = 2.0
"""Pairs of walkers closer than this (m) in a frame are the pair-frames the share under 0.5 m counts."""
CONTACT, TOUCH = 0.35, 0.5
"""The issue's bounds: hip centres never closer than CONTACT (m), under TOUCH in at most 1 %."""
TIME_FACTOR = 1.6
"""Every walker reaches its goal within this many times its straight walking time."""
CORRIDOR_HALF = 3.0
"""Half the corridor's width (m)."""
GROUP_GAP = 8.0
"""Distance (m) of a group's front row from the middle of the crossing or the corridor at the start."""


@dataclass
class Scenario:
    """Walkers' starts ``(W, 2)``, headings ``(W,)`` and goals ``(W, 2)`` on ``terrain``, for ``seconds``."""

    name: str
    start: Array
    heading: Array
    goal: Array
    terrain: object
    seconds: float
    shared_goal: bool = False


@dataclass
class ScenarioRun:
    """What :func:`run_scenario` recorded: hips ``(F, W, 2)``, body headings ``(F, W)``, whether each
    walker has reached its goal ``(F, W)`` (hips within 0.35 m of it; sent to a shared point: standing),
    its own speed ``(W,)`` (m/s), and the feet (world ``x, z`` of heel, toe point and toes' tip
    ``(F, W, 2, 2)``, phases ``(F, W, 2)``); ``cpu_s``: CPU seconds of the simulation."""

    scenario: Scenario
    hips: Array
    heading: Array
    arrived: Array
    own_speed: Array
    heel: Array
    toe: Array
    tip: Array
    phase: Array
    cpu_s: float
    extra: dict = field(default_factory=dict)


def _grid(rows: int, cols: int, spacing: float) -> Array:
    """``(rows * cols, 2)`` points of a grid centred on 0 (rows along x, columns along z)."""
    x = (np.arange(rows) - 0.5 * (rows - 1)) * spacing
    z = (np.arange(cols) - 0.5 * (cols - 1)) * spacing
    return np.stack(np.meshgrid(x, z, indexing="ij"), axis=-1).reshape(-1, 2)


def _jitter(points: Array, rng: np.random.Generator, amount: float = 0.15) -> Array:
    return points + rng.uniform(-amount, amount, points.shape)


def crossing(per_group: int = 200, spacing: float = 1.3, seed: int = 0) -> Scenario:
    """Two groups of ``per_group`` (10 abreast, :data:`GROUP_GAP` m from the crossing's middle, out of
    each other's way) crossing at right angles, each walking on until its last row has crossed."""
    rng = np.random.default_rng(seed)
    deep = int(np.ceil(per_group / 10))
    depth = (deep - 1) * spacing
    block = _grid(deep, 10, spacing)[:per_group] - (0.5 * depth, 0.0)  # front row at x = 0, rows behind
    travel = 2 * GROUP_GAP + depth + 2.0
    a = _jitter(block - (GROUP_GAP, 0.0), rng)  # walks +x
    b = _jitter(block[:, ::-1] * (1.0, -1.0) + (0.0, GROUP_GAP), rng)  # walks -z
    start = np.concatenate([a, b])
    heading = np.concatenate([np.zeros(len(a)), np.full(len(b), 0.5 * np.pi)])
    goal = np.concatenate([a + (travel, 0.0), b - (0.0, travel)])
    half = GROUP_GAP + depth + travel + 4.0
    terrain = flat_heightfield((2 * half, 2 * half), 2.0, origin=(-half, -half))
    return Scenario("crossing", start, heading, goal, terrain, 2.5 * travel / 1.25)


def corridor(per_side: int = 100, seed: int = 0) -> Scenario:
    """``per_side`` walkers (4 abreast, 1.2 m apart) from each end of a 6 m corridor, their front rows
    2 x :data:`GROUP_GAP` m apart, each walking on until its last row has passed the other's start."""
    rng = np.random.default_rng(seed)
    deep = int(np.ceil(per_side / 4))
    depth = (deep - 1) * 1.2
    block = _grid(deep, 4, 1.2)[:per_side] - (0.5 * depth, 0.0)  # front row at x = 0, rows behind
    travel = 2 * GROUP_GAP + 2 * depth + 1.0
    a = _jitter(block - (GROUP_GAP, 0.0), rng, 0.1)
    b = _jitter(-block + (GROUP_GAP, 0.0), rng, 0.1)
    start = np.concatenate([a, b])
    heading = np.concatenate([np.zeros(len(a)), np.full(len(b), np.pi)])
    goal = np.concatenate([a + (travel, 0.0), b - (travel, 0.0)])
    length = 2 * (GROUP_GAP + depth + travel) + 10.0
    cell = 0.25
    nx, nz = int(length / cell) + 1, int(4 * CORRIDOR_HALF / cell) + 1
    z = -2 * CORRIDOR_HALF + cell * np.arange(nz)
    heights = np.where(np.abs(z) > CORRIDOR_HALF, 1.0, 0.0)[:, None] * np.ones(nx)
    terrain = heightfield_from_grid(heights, cell, (-0.5 * length, -2 * CORRIDOR_HALF),
                                    interpolation="linear")
    return Scenario("corridor", start, heading, goal, terrain, 2.5 * travel / 1.25)


def circle(count: int = 30, gap: float = 1.5) -> Scenario:
    """``count`` walkers ``gap`` m apart on a circle, each sent to the opposite point."""
    radius = count * gap / (2 * np.pi)
    angle = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    start = radius * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    heading = np.arctan2(start[:, 1], -start[:, 0])  # toward the centre (direction (cos h, -sin h))
    half = radius + 8.0
    return Scenario("circle", start, heading, -start, flat_heightfield((2 * half, 2 * half), 2.0,
                                                                      origin=(-half, -half)), 40.0)


def shared(count: int = 20, seed: int = 0) -> Scenario:
    """``count`` walkers 7-11 m round one point, all sent to it."""
    rng = np.random.default_rng(seed)
    angle = np.linspace(0.0, 2 * np.pi, count, endpoint=False) + rng.uniform(-0.1, 0.1, count)
    radius = rng.uniform(7.0, 11.0, count)
    start = radius[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    heading = np.arctan2(start[:, 1], -start[:, 0])
    return Scenario("shared", start, heading, np.zeros_like(start),
                    flat_heightfield((40.0, 40.0), 2.0, origin=(-20.0, -20.0)), 30.0, shared_goal=True)


SCENARIOS = {"crossing": crossing, "corridor": corridor, "circle": circle, "shared": shared}


def run_scenario(scenario: Scenario, model=None) -> ScenarioRun:
    """Simulate ``scenario`` (the test skeleton by default) in a world of its own, recording each frame."""
    from tests.gait.conftest import canonical_model

    model = canonical_model() if model is None else model
    world = f"scenario-{scenario.name}"
    esper.switch_world(world)
    esper.clear_database()
    try:
        gait = gs.install_gait_systems(scenario.terrain)
        entities = []
        for (x, z), h, goal in zip(scenario.start, scenario.heading, scenario.goal, strict=True):
            e = gs.spawn_walker(model, position=(float(x), float(z)), heading=float(h))
            esper.add_component(e, gs.WalkIntent(target=(float(goal[0]), float(goal[1])), arrive_radius=0.1))
            entities.append(e)
        frames = int(round(scenario.seconds / DT))
        w = len(entities)
        hips, heading = np.empty((frames, w, 2)), np.empty((frames, w))
        arrived = np.zeros((frames, w), dtype=bool)
        heel, toe, tip = (np.empty((frames, w, 2, 2)) for _ in range(3))
        phase = np.empty((frames, w, 2), dtype=np.int8)
        own = None
        cpu = 0.0
        for f in range(frames):
            c0 = time.process_time()
            esper.process(DT)
            cpu += time.process_time() - c0
            p = gait.pool
            order = np.argsort(p.view("entity"))  # entities were spawned in order: rows by entity
            t = gs.walker_transforms()
            hips[f], heading[f] = t.root_ws[order][:, ::2], t.heading[order]
            near = np.hypot(*(hips[f] - scenario.goal).T) < 0.35
            arrived[f] = near | (p.view("steer_hold")[order] & scenario.shared_goal)  # there, or settled
            heel[f] = gait.to_world(p.view("heel_wf"))[order][..., ::2]
            toe[f] = gait.to_world(p.view("toe_wf"))[order][..., ::2]
            tip[f] = gait.to_world(toe_tips(p.view("toe_wf"), p.view("foot_yaw"),
                                            p.view("foot_pitch") + p.view("toe_bend"),
                                            p.view("toe_len")))[order][..., ::2]
            phase[f] = p.view("phase")[order]
            if own is None:
                own = p.view("steer_speed")[order].copy()  # a fresh walker starts at its own speed
        return ScenarioRun(scenario, hips, heading, arrived, own, heel, toe, tip, phase, cpu)
    finally:
        esper.switch_world("default")
        esper.delete_world(world)


def pair_figures(hips: Array) -> tuple[float, float, int]:
    """The closest two hip centres ever came (m), the share of close pair-frames (pairs within
    :data:`CLOSE_PAIR`) under :data:`TOUCH`, and how many such pair-frames there were."""
    closest, under, close = np.inf, 0, 0
    for f in range(hips.shape[0]):
        _, dist = nearest_neighbours(hips[f], np.arange(hips.shape[1]), CLOSE_PAIR, 12)
        d = dist[np.isfinite(dist)]
        closest = min(closest, float(d.min(initial=np.inf)))
        under += int(np.sum(d < TOUCH))
        close += d.size
    return closest, under / max(close, 1), close // 2


def reversals_per_second(heading: Array, dt: float = DT) -> Array:
    """The most heading-change reversals ``(W,)`` each walker made within any one second: a turn one
    way followed by one the other way (changes under 0.01 degrees a frame count as none)."""
    step = np.diff(np.unwrap(heading, axis=0), axis=0)
    sign = np.where(np.abs(step) > np.radians(0.01), np.sign(step), 0.0)
    window = int(round(1.0 / dt))
    out = np.zeros(heading.shape[1], dtype=int)
    for w in range(heading.shape[1]):
        s = sign[:, w][sign[:, w] != 0.0]
        frames = np.nonzero(sign[:, w])[0]
        flips = frames[1:][s[1:] != s[:-1]]
        if flips.size:
            counts = np.searchsorted(flips, flips + window, side="left") - np.arange(flips.size)
            out[w] = int(counts.max())
    return out


def goal_times(run: ScenarioRun) -> Array:
    """Each walker's time to its goal over its straight walking time (inf: never got there)."""
    sc = run.scenario
    distance = np.hypot(*(sc.goal - sc.start).T)
    there = np.argmax(run.arrived, axis=0).astype(float)
    there[~np.any(run.arrived, axis=0)] = np.inf
    return (there + 1) * DT / (distance / run.own_speed)


def planted_slip(run: ScenarioRun) -> float:
    """The most any planted contact slid within its phase (m; as :func:`gait_systems.metrics.planted_slip`:
    the heel in loading response, heel and toe point in mid-stance, the toes' tip in heel-off (the foot
    rolls onto it late in heel-off, lifting the ball), each against its place in the phase's first
    frame), over every walker and stance."""
    frames = np.arange(run.phase.shape[0])[:, None, None]
    changed = np.ones(run.phase.shape, dtype=bool)
    changed[1:] = run.phase[1:] != run.phase[:-1]
    first = np.maximum.accumulate(np.where(changed, frames, 0), axis=0)  # first frame of each phase
    worst = 0.0
    for phase, parts in ((LOADING, (run.heel,)), (MIDSTANCE, (run.heel, run.toe)), (HEEL_OFF, (run.tip,))):
        held = (run.phase == phase) & (first > 0)  # phases begun inside the recording
        for pts in parts:
            start = np.take_along_axis(pts, first[..., None], axis=0)
            slide = np.linalg.norm(pts - start, axis=-1)
            worst = max(worst, float(np.max(np.where(held, slide, 0.0))))
    return worst


def measure(run: ScenarioRun) -> dict[str, float]:
    """The issue's figures of one run (see the module docstring)."""
    closest, touching, pairs = pair_figures(run.hips)
    times = goal_times(run)
    jitter = reversals_per_second(run.heading)
    return {"walkers": run.hips.shape[1], "closest_m": closest, "under_0.5_share": touching,
            "close_pair_frames": pairs, "worst_time_factor": float(times.max()),
            "mean_time_factor": float(np.mean(times[np.isfinite(times)])) if np.any(np.isfinite(times))
            else np.inf,
            "reached": int(np.sum(np.isfinite(times) & (times <= TIME_FACTOR))),
            "most_reversals_1s": int(jitter.max()), "planted_slip_m": planted_slip(run),
            "cpu_ms_per_frame": 1000.0 * run.cpu_s / run.hips.shape[0]}


BOUNDS = ("contact", "touch", "late", "jitter", "slip")
"""The issue's bounds by name (:func:`broken`): hips never under :data:`CONTACT`, under :data:`TOUCH`
in at most 1 % of close pair-frames, every walker at its goal within :data:`TIME_FACTOR`, no more than
2 heading reversals in any second, planted feet sliding under 3 mm."""


def broken(m: dict) -> list[str]:
    """The names of :data:`BOUNDS` the figures ``m`` (:func:`measure`) break, in that order."""
    fails = (m["closest_m"] < CONTACT, m["under_0.5_share"] > 0.01, m["reached"] < m["walkers"],
             m["most_reversals_1s"] > 2, m["planted_slip_m"] >= 0.003)
    return [name for name, fail in zip(BOUNDS, fails, strict=True) if fail]


def scaled(name: str, scale: float) -> Scenario:
    """Scenario ``name`` with its walker count times ``scale`` (the tests run smaller crowds)."""
    if name == "crossing":
        return crossing(max(10, int(200 * scale)))
    if name == "corridor":
        return corridor(max(4, int(100 * scale)))
    if name == "circle":
        return circle(max(6, int(30 * scale)))
    return shared(max(4, int(20 * scale)))


SWEEP = {"corridor": (lambda seed: corridor(8, seed=seed), range(8)),
         "crossing": (lambda seed: crossing(12, seed=seed), range(4)),
         "shared": (lambda seed: shared(20, seed=seed), range(4))}
"""The small crowds' seed sweep (``--sweep``): scenario name -> (its crowd at a seed, the seeds). Their
outcome is chaotic in the walk's details, so a change of the avoidance is judged over these seeds (the
2 x 8 corridor's are ``tests/gait/test_crowd_avoidance.py``'s), not on one run."""


def sweep_summary(rows: list[tuple[str, int, dict]]) -> dict[str, dict[str, list[int]]]:
    """The seeds at which each scenario broke each of :data:`BOUNDS`, from ``(name, seed, figures)`` rows
    (:func:`measure`): ``{name: {bound: [seeds]}}``, bounds no seed broke left out."""
    out: dict[str, dict[str, list[int]]] = {}
    for name, seed, figures in rows:
        bounds = out.setdefault(name, {})
        for bound in broken(figures):
            bounds.setdefault(bound, []).append(seed)
    return out


def _print_row(name: str, who: str, m: dict, keys: tuple[str, ...]) -> None:
    cells = (f"{m[k]:>17.3f}" if isinstance(m[k], float) else f"{m[k]:>17}" for k in keys)
    print(f"{name:10} {who:7} " + " ".join(cells) + f"  {', '.join(broken(m)) or 'none'}", flush=True)


def main(argv: list[str] | None = None) -> int:
    """Run the scenarios and print each one's figures (and ORCA's with ``--orca``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", choices=sorted(SCENARIOS), default=list(SCENARIOS))
    parser.add_argument("--scale", type=float, default=1.0, help="walker counts times this")
    parser.add_argument("--orca", action="store_true", help="also ORCA's disc agents (benchmarks.orca)")
    parser.add_argument("--sweep", action="store_true", help="the small crowds' seed sweep (SWEEP) instead")
    args = parser.parse_args(argv)
    keys = ("walkers", "closest_m", "under_0.5_share", "worst_time_factor", "mean_time_factor", "reached",
            "most_reversals_1s", "planted_slip_m", "cpu_ms_per_frame")
    print("scenario   who     " + " ".join(f"{k:>17}" for k in keys) + "  bounds broken")
    if args.sweep:
        rows = []
        for name, (make, seeds) in SWEEP.items():
            for seed in seeds:
                rows.append((name, seed, measure(run_scenario(make(seed)))))
                _print_row(name, f"seed {seed}", rows[-1][2], keys)
        for name, bounds in sweep_summary(rows).items():
            print(f"{name}: " + ("; ".join(f"{b} at seeds {seeds}" for b, seeds in bounds.items()) or "none"))
        return 0
    for name in args.only:
        scenario = scaled(name, args.scale)
        runs = [("walkers", run_scenario(scenario))]
        if args.orca:
            from benchmarks.orca import run_orca

            runs.append(("orca", run_orca(scenario)))
        for who, run in runs:
            _print_row(name, who, measure(run), keys)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
