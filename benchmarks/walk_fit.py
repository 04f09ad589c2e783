"""Fit the walk's shape table to people's joint angles under the walking bounds (issue 16). A measuring
script, not a timed test.

Run: ``python -m benchmarks.walk_fit [--set pelvis_fall=0.14 ...] [--search pelvis_fall,forward_1]``.

Scores a :class:`gait_systems.kernels.gait_shape.WalkShape` (the walk's row, changed in place by
:func:`gait_systems.kernels.gait_shape.use_shape`, so no recompilation) as the lab does
(:mod:`gait_systems.gait_lab`): the knee, ankle and thigh Gait Variable Scores of the worse leg of the
seven walks of ``tests/gait/test_gait_scores.py`` on flat ground (16 s), and the worst joint step in a
60 Hz frame of every preset on the stairs and rough lanes of ``tests/gait/test_measures.py`` (30 s; the
bound there is under 10 degrees). ``--search`` walks the named fields by coordinate steps (10 % of each
value, halved when no step helps) and keeps a step only where it lowers the objective: the scores'
fourth-power mean plus 20 per degree by which a lane's worst step passes ``--limit``. Angle fields are
given in degrees. Each evaluation takes 20-30 s on one core.

The lab's numbers move with the walk's whole shape; the lanes are what a fit most often breaks (a later
pelvis fall bends brisk walkers' trailing knees fast on rough ground and down stairs), and what else a
change moves (the chaotic corridor of ``tests/gait/test_crowd_avoidance.py``, the swing retiming's gain)
only the test suite says.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import asdict, fields, replace

import esper
import numpy as np

import gait_systems as gs
from assets import character_path
from engine.assets import load_model
from engine.terrain import flat_profile
from gait_systems import metrics
from gait_systems.gait_lab import gait_scores
from gait_systems.kernels import gait_shape
from gait_systems.recording import record_walk
from gait_systems.rig import build_gait_rig
from game_demo.report import simulate
from tests.gait import test_gait_scores as scored
from tests.gait import test_measures as measured

VARIABLES = ("knee_flexion", "ankle_dorsiflexion", "thigh_inclination")
LANES = ("stairs", "H0.3-s1", "H0.3-s2", "H0.3-s3", "H0.1-s1", "H0.1-s2", "H0.1-s3")
ANGLES = {"knee_terminal", "knee_toe_off", "landing_knee", "trim_slope", "early_knee", "lift_rate"}
"""Fields in radians (or rad/s), given and shown in degrees."""


def shape_with(values: dict[str, float]) -> gait_shape.WalkShape:
    """The walk's row with ``values`` (field -> value; :data:`ANGLES` in degrees)."""
    names = {f.name for f in fields(gait_shape.WalkShape)}
    unknown = sorted(set(values) - names)
    if unknown:
        raise SystemExit(f"walk_fit: no WalkShape field {unknown}; fields are {sorted(names)}")
    return replace(gait_shape.WALK, **{k: math.radians(v) if k in ANGLES else v for k, v in values.items()})


def lab_scores(model, seconds: float = 16.0) -> dict[str, list[float]]:
    """Walk label -> the worse leg's knee, ankle and thigh scores (degrees), flat ground."""
    rig = build_gait_rig(model)
    _, traces = simulate(model, scored.WALKS, flat_profile(), seconds)
    out = {}
    for label, trace in traces.items():
        reports = [gait_scores(trace, rig.hip_height, leg=leg) for leg in (0, 1)]
        out[label] = [max(r.scores[v] for r in reports) for v in VARIABLES]
    return out


def lane_steps(model, seconds: float = 30.0) -> dict[str, float]:
    """Lane -> the worst joint step (degrees a 60 Hz frame) of every preset walking it."""
    esper.switch_world("walk-fit")
    terrain = measured.LaneTerrain([measured.LANES[lane] for lane in LANES])
    gs.install_gait_systems(terrain)
    rows = []
    for k, lane in enumerate(LANES):
        for j, name in enumerate(gs.presets):
            gs.spawn_walker(model, gs.presets[name], position=(0.0, k * measured.LANE_WIDTH + 0.35 * j + 0.3))
            rows.append(lane)
    rec = record_walk(int(seconds * 60))
    esper.switch_world("default")
    esper.delete_world("walk-fit")
    worst = np.degrees(metrics.joint_angle_steps(rec).max(axis=(0, 2)))
    return {lane: float(max(w for w, r in zip(worst, rows, strict=True) if r == lane)) for lane in LANES}


def evaluate(model, values: dict[str, float], limit: float) -> tuple[float, dict, dict]:
    """The objective of the walk shaped by ``values`` (see the module docstring), its scores and steps."""
    gait_shape.use_shape(shape_with(values))
    try:
        scores, steps = lab_scores(model), lane_steps(model)
    finally:
        gait_shape.use_shape(gait_shape.WALK)
    table = np.array(list(scores.values()))
    over = sum(max(0.0, s - limit) for s in steps.values())
    return float(np.mean(table**4) ** 0.25) + 20.0 * over, scores, steps


def show(values: dict[str, float], objective: float, scores: dict, steps: dict) -> None:
    """Print one evaluation."""
    print(f"-- {values or 'the shipped walk'}: objective {objective:.3f}")
    for label, (knee, ankle, thigh) in scores.items():
        print(f"   {label:7s} knee {knee:5.2f}  ankle {ankle:5.2f}  thigh {thigh:5.2f}")
    print("   worst joint step " + "  ".join(f"{lane} {s:.2f}" for lane, s in steps.items()), flush=True)


def search(model, start: dict[str, float], names: list[str], limit: float, sweeps: int) -> dict[str, float]:
    """Coordinate steps over ``names`` from ``start`` (module docstring); the best values found."""
    base = {k: (math.degrees(v) if k in ANGLES else v) for k, v in asdict(gait_shape.WALK).items()}
    values = {**{n: base[n] for n in names}, **start}
    best, *rest = evaluate(model, values, limit)
    show(values, best, *rest)
    steps = {n: abs(values[n]) * 0.1 or 0.05 for n in names}
    for _ in range(sweeps):
        moved = False
        for name in names:
            for sign in (1.0, -1.0):
                trial = {**values, name: values[name] + sign * steps[name]}
                objective, *rest = evaluate(model, trial, limit)
                if objective < best - 1e-3:
                    values, best, moved = trial, objective, True
                    show(values, best, *rest)
                    break
        if not moved:
            steps = {n: s / 2.0 for n, s in steps.items()}
    return values


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", nargs="*", default=[], metavar="FIELD=VALUE", help="WalkShape values")
    parser.add_argument("--search", default="", help="comma-separated WalkShape fields to fit")
    parser.add_argument("--limit", type=float, default=10.0, help="joint step (deg) a lane may reach free")
    parser.add_argument("--sweeps", type=int, default=3)
    args = parser.parse_args(argv)
    try:
        values = {k: float(v) for k, v in (item.split("=", 1) for item in args.set)}
    except ValueError:
        parser.error(f"--set takes FIELD=NUMBER items, got {args.set}")
    shape_with(values)
    model = load_model(character_path("adult"))
    if args.search:
        print("best:", search(model, values, args.search.split(","), args.limit, args.sweeps))
    else:
        show(values, *evaluate(model, values, args.limit))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
