"""How a runner takes stairs (issue 22 item 4): the figures for the demo's 12 x 35 cm stairs and a
building's 17 x 28 cm, up, down and as flights of ten with 2 m landings.

Run: ``python -m benchmarks.run_stairs`` (``--speeds 3.0 2.5``, ``--seconds 10``, ``--model adult``). One
runner per lane; it prints the largest joint turn in one 60 Hz frame (every joint's local rotation; the
bound is 15 deg) and where, the planted feet's slip, how far heel and ball and, apart, the toes' tips
reach into the ground (treads and risers; negative: below it), the swinging heel and ball's least
clearance, the knee's range (sagittal, from the joints), the largest rise a step took and the treads the
steps span on the flights (the median step over the tread). Bounds (tests/gait/test_run_terrain.py): slip
< 3 mm, no point 5 mm into the ground, swinging heel and ball above it, the knee above 0. ``--switch``
measures a walker asked to run on the flight and to walk again instead (the game's Shift on stairs; the
walk's own figures count too: its tips are not held out of the risers).
"""

from __future__ import annotations

import argparse

import esper
import numpy as np

import gait_systems as gs
from engine.assets import Model
from engine.terrain import stair_flights_profile, stairs_profile
from gait_systems import metrics
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.gaits import AIRBORNE, FLAT, RUN_GAIT, foot_modes
from gait_systems.recording import record_walk
from game_demo.state import resolve_model

START = 4.0
"""x (m) of the first riser; the runner starts at 0 on the flat."""

LANES = {"up 12x35": (0.12, 0.35), "down 12x35": (-0.12, 0.35), "flights 12x35": (0.12, 0.35),
         "up 17x28": (0.17, 0.28), "down 17x28": (-0.17, 0.28), "flights 17x28": (0.17, 0.28)}
"""Riser (m, negative down) x tread of each lane."""

SETTLE = 30
"""Frames left out of the joint steps (the start from standing)."""


def lane_terrain(name: str) -> object:
    """The profile of lane ``name``: a long flight (60 risers) or flights of ten with 2 m landings."""
    rise, tread = LANES[name]
    if name.startswith("flights"):
        return stair_flights_profile(rise, tread, start=START, length=60.0)
    return stairs_profile(rise, tread, start=START, count=60)


SWITCH_AT = (2.5, 7.5)
"""Seconds at which ``--switch`` asks the walker's WalkIntent for the run's speed, and for its walk again."""


def measure(model: Model, name: str, speed: float, seconds: float, switch: bool = False) -> dict:
    """One runner at ``speed`` m/s on lane ``name`` for ``seconds``: the figures the docstring lists; with
    ``switch`` a walker (the normal preset) whose WalkIntent asks for ``speed`` at :data:`SWITCH_AT` on the
    flight, and for its walking speed again later."""
    terrain = lane_terrain(name)
    esper.switch_world("run-stairs")
    esper.clear_database()
    gs.install_gait_systems(terrain)
    walker = gs.spawn_walker(model, gs.presets["normal"] if switch else gs.GaitParams.for_speed(speed))
    intent = gs.WalkIntent(speed=gs.presets["normal"].speed)
    if switch:
        esper.add_component(walker, intent)

    def ask(frame: int) -> None:
        if switch and frame in (round(SWITCH_AT[0] * 60), round(SWITCH_AT[1] * 60)):
            intent.speed = speed if frame == round(SWITCH_AT[0] * 60) else gs.presets["normal"].speed

    rec = record_walk(int(round(seconds * 60)), on_frame=ask)
    esper.switch_world("default")
    esper.delete_world("run-stairs")
    heel, toe, tip = rec.heel_ws[:, 0], rec.toe_ws[:, 0], rec.tip_ws[:, 0]
    modes = np.stack([foot_modes(ph, np.full(1, RUN_GAIT))[0] for ph in rec.phase])
    swing = modes == AIRBORNE
    flat = (modes[1:] == FLAT) & (modes[:-1] == FLAT)

    def above(p: np.ndarray) -> np.ndarray:
        return p[..., 1] - terrain.height(p[..., 0], p[..., 2])

    steps = np.degrees(metrics.joint_angle_steps(rec)[SETTLE:, 0])
    frame, joint = np.unravel_index(np.argmax(steps), steps.shape)
    knee = np.degrees(metrics.leg_angles(rec, 0)[SETTLE:, :, 1])
    strikes = [metrics.heel_strikes(rec, 0, leg, 1.0) for leg in range(2)]
    landed = np.concatenate([h for _, h in strikes])[np.argsort(np.concatenate([t for t, _ in strikes]))]
    on_stairs = (landed[1:, 0] > START) & (np.abs(np.diff(landed[:, 1])) > 1e-3)
    step = np.diff(landed[:, 0])[on_stairs]
    return dict(name=name, speed=speed, step=float(steps.max()), where=f"{list(CJ)[joint]} f{frame + SETTLE}",
                slip=max(float(np.linalg.norm(np.diff(p, axis=0), axis=-1)[flat].max()) for p in (heel, toe)),
                sole=float(min(above(heel).min(), above(toe).min())), tip=float(above(tip).min()),
                clear=float(min(above(heel)[swing].min(), above(toe)[swing].min())),
                knee=(float(knee.min()), float(knee.max())), rise=float(np.abs(np.diff(landed[:, 1])).max()),
                treads=float(np.median(step) / LANES[name][1]) if step.size else 0.0,
                distance=float(heel[-1, :, 0].min()))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", default="adult", help="shipped character name or a model path")
    parser.add_argument("--speeds", nargs="+", type=float, default=[3.0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--lanes", nargs="+", default=list(LANES), choices=list(LANES))
    parser.add_argument("--switch", action="store_true",
                        help="a walker asked to run on the flight (at 2.5 s) and to walk again (at 7.5 s)")
    args = parser.parse_args(argv)
    model = resolve_model(args.model)
    print(f"{'lane':14s} {'m/s':>4s} {'joint step':>22s} {'slip':>7s} {'heel/ball':>9s} {'tip':>8s} "
          f"{'clear':>7s} {'knee':>11s} {'rise':>6s} {'treads':>6s} {'reached':>7s}")
    for speed in args.speeds:
        for name in args.lanes:
            r = measure(model, name, speed, args.seconds, args.switch)
            print(f"{r['name']:14s} {speed:4.1f} {r['step']:5.1f} deg {r['where']:>12s} "
                  f"{r['slip'] * 1e3:4.1f} mm {r['sole'] * 1e3:6.1f} mm {r['tip'] * 1e3:5.1f} mm "
                  f"{r['clear'] * 1e3:4.1f} mm "
                  f"{r['knee'][0]:4.0f}..{r['knee'][1]:3.0f} {r['rise'] * 100:4.0f} cm {r['treads']:6.1f} "
                  f"{r['distance']:5.1f} m")


if __name__ == "__main__":
    main()
