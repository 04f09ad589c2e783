"""Where the step planning's time goes (issue 18 item 3): each planner's cost per call and per leg, and
how often a crowd calls it, and what the planning stage spends around them.

Run: ``python -m benchmarks.planning_cost [--count 1000] [--lod] [--repeats 25] [--frames 200]``.

The crowd of :mod:`benchmarks.crowd` (``--lod``: with its :data:`benchmarks.crowd.RECOMMENDED_LOD`) walks
its warm-up; the first call of each planner (:func:`gait_systems.kernels.planning.plan_steps` along the
facing, :func:`~gait_systems.kernels.planning.plan_swings`) with at least :data:`LEAST_LEGS` legs is
captured (the pool's columns copied) and replayed ``--repeats`` times on fresh copies with its legs
repeated 1, 4 and 16 times. The thread's CPU time per call (median of the repeats) against the legs
fits a fixed cost per call plus a cost per leg (least squares): what compiling the planners' numpy glue
(the fixed part, mostly) or their kernels (the per-leg part, mostly) could save. Then ``--frames``
frames count, per frame, the planner calls and the legs each plans, how many of those legs were
already in the air (planned late, out of their turn: :meth:`StepPlanningProcessor._plan`'s fallback), and
the thread CPU time of the whole planning stage and of the planner calls in it. With ``--lod`` only those
counts (a narrowed pool's captured call does not replay on the whole pool).
"""

from __future__ import annotations

import argparse
import contextlib
import time
from collections import Counter
from collections.abc import Callable, Iterator

import esper
import numpy as np

from benchmarks.crowd import FRAME_DT, RECOMMENDED_LOD, spawn_crowd
from benchmarks.gait_frame import _model
from gait_systems import processors
from gait_systems.kernels import planning
from gait_systems.kernels.gaits import AIRBORNE, TABLES
from gait_systems.state import GaitWorld

Array = np.ndarray

LEAST_LEGS = 10
"""Legs a planner call needs to be the one captured."""

REPEATS = (1, 4, 16)
"""How many times the captured call's legs are repeated in the replays."""


class PlannerCalls:
    """Every planner call of the frames run while :meth:`watching`: its frame, name, legs and legs
    airborne, and the first call of each planner with at least :data:`LEAST_LEGS` legs (``captured``:
    name -> ``(columns copied, walkers, legs, eff)``)."""

    def __init__(self) -> None:
        self.frame = 0
        self.calls: list[tuple[int, str, int, int]] = []
        self.seconds = Counter()  # "planners" / "stage": thread CPU seconds over the frames counted
        self.captured: dict[str, tuple[dict[str, Array], Array, Array, dict[str, Array]]] = {}

    def _wrap(self, name: str, plan: Callable[..., None]) -> Callable[..., None]:
        def watched(s, walkers, legs, eff, ground, *rest) -> None:
            airborne = TABLES.foot[s["gait"][walkers], s["phase"][walkers, legs]] == AIRBORNE
            self.calls.append((self.frame, name, int(walkers.size), int(np.count_nonzero(airborne))))
            along = name != "plan_steps" or not rest or rest[0] is None  # (steps along the facing only)
            if name not in self.captured and walkers.size >= LEAST_LEGS and along:
                self.captured[name] = ({k: np.array(v) for k, v in s.items()}, walkers.copy(), legs.copy(),
                                       {k: np.array(v) for k, v in eff.items()})
            t0 = time.thread_time()
            plan(s, walkers, legs, eff, ground, *rest)
            self.seconds["planners"] += time.thread_time() - t0
        return watched

    def _timed_stage(self, step: Callable[[processors.StepPlanningProcessor], None]) -> Callable[..., None]:
        def timed(stage: processors.StepPlanningProcessor) -> None:
            t0 = time.thread_time()
            step(stage)
            self.seconds["stage"] += time.thread_time() - t0
        return timed

    @contextlib.contextmanager
    def watching(self) -> Iterator[None]:
        """Route the planning stage's planner calls through this record (and back afterwards)."""
        steps, table, stage = planning.plan_steps, processors.PLANNERS, processors.StepPlanningProcessor.step
        planning.plan_steps = self._wrap("plan_steps", steps)  # (the walk's step planning calls it by name)
        processors.PLANNERS = ((planning.plan_steps, self._wrap("plan_swings", table[0][1])), *table[1:])
        processors.StepPlanningProcessor.step = self._timed_stage(stage)
        try:
            yield
        finally:
            planning.plan_steps, processors.PLANNERS = steps, table
            processors.StepPlanningProcessor.step = stage


def replay_costs(gait: GaitWorld, captured: tuple, plan: Callable[..., None], repeats: int,
                 extra: tuple = ()) -> list[tuple[int, float]]:
    """``(legs, median thread CPU seconds)`` of ``plan`` on the captured call's legs repeated
    :data:`REPEATS` times, each run on a fresh copy of the captured columns."""
    columns, walkers, legs, eff = captured
    out = []
    for times in REPEATS:
        idx = np.tile(np.arange(walkers.size), times)
        e = {k: (v[idx] if v.shape[:1] == walkers.shape else v) for k, v in eff.items()}
        ground = gait.ground_wf(walkers[idx])
        spent = []
        for _ in range(repeats):
            s = {k: v.copy() for k, v in columns.items()}
            t0 = time.thread_time()
            plan(s, walkers[idx], legs[idx], e, ground, *extra)
            spent.append(time.thread_time() - t0)
        out.append((int(idx.size), float(np.median(spent))))
    return out


def fit_fixed_and_per_leg(points: list[tuple[int, float]]) -> tuple[float, float]:
    """Least-squares ``(fixed seconds per call, seconds per leg)`` through ``(legs, seconds)`` points."""
    legs, secs = np.array(points, dtype=float).T
    per_leg, fixed = np.polyfit(legs, secs, 1)
    return float(fixed), float(per_leg)


def schedule(calls: list[tuple[int, str, int, int]], frames: int) -> dict[str, float]:
    """Per frame: how many frames call no planner, one or both; legs planned a frame; the share of
    them planned in the air."""
    per_frame = Counter(frame for frame, _, _, _ in calls)
    kinds = Counter(len({n for f, n, _, _ in calls if f == frame}) for frame in range(frames))
    legs = sum(n for _, _, n, _ in calls)
    late = sum(a for _, _, _, a in calls)
    return {"frames_none": kinds[0], "frames_one": kinds[1], "frames_both": kinds[2],
            "calls_per_frame": sum(per_frame.values()) / frames, "legs_per_frame": legs / frames,
            "airborne_share": late / legs if legs else 0.0}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=1000, help="walkers (default 1000)")
    parser.add_argument("--lod", action="store_true", help="with benchmarks.crowd's recommended LOD")
    parser.add_argument("--repeats", type=int, default=25, help="replays of each captured call per size")
    parser.add_argument("--frames", type=int, default=200, help="frames whose planner calls are counted")
    args = parser.parse_args(argv)
    record = PlannerCalls()
    with record.watching():
        gait = spawn_crowd(args.count, _model(), lod=RECOMMENDED_LOD if args.lod else None)
        record.calls.clear()
        record.seconds.clear()
        for frame in range(args.frames):
            record.frame = frame
            esper.process(FRAME_DT)
    print(f"{args.count} walkers{' with LOD' if args.lod else ''}, planner calls over {args.frames} frames:")
    for key, value in schedule(record.calls, args.frames).items():
        print(f"  {key:16s} {value:.3g}")
    print(f"  planning stage {1e3 * record.seconds['stage'] / args.frames:.2f} ms a frame (thread CPU), of "
          f"which the planner calls {1e3 * record.seconds['planners'] / args.frames:.2f}")
    if args.lod:
        return 0
    for name, plan, extra in (("plan_steps", planning.plan_steps, (None,)),
                              ("plan_swings", planning.plan_swings, ())):
        if name not in record.captured:
            print(f"{name}: no call with {LEAST_LEGS} legs or more to replay")
            continue
        points = replay_costs(gait, record.captured[name], plan, args.repeats, extra)
        fixed, per_leg = fit_fixed_and_per_leg(points)
        shown = ", ".join(f"{n} legs {1e3 * s:.2f} ms" for n, s in points)
        print(f"{name}: {shown} -> {1e3 * fixed:.2f} ms a call + {1e6 * per_leg:.0f} us a leg")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
