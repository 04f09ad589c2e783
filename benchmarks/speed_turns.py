"""Figures of steered speed and turns (issues 4 and 6): cadence and stride per wished speed, turn latency,
and the arrive radius a zig-zag needs. A measuring script, not a timed test.

Run: ``python -m benchmarks.speed_turns [--radii 0.1 0.25 0.4 0.6]``.

Prints, for the test skeleton with the default parameters on flat ground:
cadence, stride and achieved speed for WalkIntent speeds 0.5-1.8 m/s (and the
per-stride speed of a walker whose wish goes from 0.8 to 1.6 m/s at 6 s);
the time from a heading wish of 0 -> 0.6 rad (given at ten moments spread over
a step) until the body heading has moved 1 degree; and, per arrive radius, how
a PathFollower zig-zag (3 m spacing, +-0.8 m) ends: time to stand at its end,
miss there, farthest swing past the waypoints' line, largest walk back along x.
"""

from __future__ import annotations

import argparse

import esper
import numpy as np

import gait_systems as gs
from engine.terrain import flat_heightfield
from gait_systems import metrics
from gait_systems.recording import record_walk
from tests.gait.conftest import canonical_model

DT = 1.0 / 60.0


def _fresh_world(name: str) -> None:
    esper.switch_world(name)
    gs.install_gait_systems(flat_heightfield((100.0, 100.0), 1.0, origin=(-20.0, -50.0)))


def _drop_world(name: str) -> None:
    esper.switch_world("default")
    esper.delete_world(name)


def speeds(wishes: tuple[float, ...] = (0.5, 0.8, 1.1, 1.4, 1.8)) -> None:
    """Cadence, stride and speed per wished speed, and a mid-walk change from 0.8 to 1.6 m/s."""
    _fresh_world("bench-speeds")
    model = canonical_model()
    intents = [gs.WalkIntent(speed=v) for v in (*wishes, 0.8)]
    for k, intent in enumerate(intents):
        esper.add_component(gs.spawn_walker(model, position=(0.0, 3.0 * k - 40.0)), intent)
    changer = intents[-1]

    def on_frame(i: int) -> None:
        if i == 360:
            changer.speed = 1.6

    rec = record_walk(840, DT, on_frame)
    for row, v in enumerate(wishes):
        cadence, stride, speed = metrics.cadence_stride_speed(rec, row, 6.0)
        print(f"wish {v:.2f} m/s: cadence {cadence:6.1f} steps/min, stride {stride:.3f} m, "
              f"walked {speed:.3f} m/s")
    t, at = metrics.heel_strikes(rec, len(wishes), 0)
    per = np.linalg.norm(np.diff(at[:, ::2], axis=0), axis=1) / np.diff(t)
    print("0.8 -> 1.6 m/s at 6.0 s, per stride (end s: m/s):",
          ", ".join(f"{end:.2f}: {v:.3f}" for end, v in zip(t[1:], per, strict=True)))
    print(f"worst planted slip {metrics.planted_slip(rec).max() * 1000:.2f} mm, worst joint step "
          f"{np.degrees(metrics.joint_angle_steps(rec).max()):.1f} deg/frame")
    _drop_world("bench-speeds")


def latency() -> None:
    """Time from a heading wish 0 -> 0.6 rad until the body heading moves 1 degree, over a step's phases."""
    _fresh_world("bench-latency")
    model = canonical_model()
    walkers = [gs.spawn_walker(model, position=(0.0, 4.0 * k - 40.0)) for k in range(10)]
    intents = [gs.WalkIntent(speed=1.3) for _ in walkers]
    for e, intent in zip(walkers, intents, strict=True):
        esper.add_component(e, intent)
    starts = 240 + 7 * np.arange(len(walkers))
    headings = []
    for i in range(int(starts[-1]) + 60):
        for intent, start in zip(intents, starts, strict=True):
            intent.heading = 0.6 if i >= start else 0.0
        esper.process(DT)
        headings.append([gs.probe(e).heading for e in walkers])
    moved = np.abs(np.array(headings)) > np.radians(1.0)
    lat = np.array([np.argmax(moved[start:, k]) * DT for k, start in enumerate(starts)])
    print(f"turn latency: mean {lat.mean():.3f} s, worst {lat.max():.3f} s; body-heading step at most "
          f"{np.degrees(np.abs(np.diff(headings, axis=0)).max()):.2f} deg/frame")
    _drop_world("bench-latency")


def zigzag(radius: float) -> None:
    """How a zig-zag PathFollower with ``radius`` ends (see the module docstring)."""
    name = f"bench-zigzag-{radius}"
    _fresh_world(name)
    points = [(3.0 * k, 0.8 if k % 2 else -0.8) for k in range(1, 5)]
    e = gs.spawn_walker(canonical_model(), position=(0.0, 0.0))
    path = gs.PathFollower(waypoints=points, arrive_radius=radius)
    esper.add_component(e, path)
    done = []
    rec = record_walk(1200, DT, lambda i: done.append(path.done))
    pelvis = rec.joints_ws[:, int(np.nonzero(rec.entities == e)[0][0]), 0]
    end = gs.probe(e).root_ws
    at = f"{np.argmax(done) * DT:.1f} s" if any(done) else "not within 20 s"
    back = np.max(np.maximum.accumulate(pelvis[:, 0]) - pelvis[:, 0])
    swing = np.abs(pelvis[:, 2]).max() - 0.8
    print(f"zig-zag radius {radius:.2f} m: stands at its end after {at}, "
          f"{np.hypot(end[0] - 12.0, end[2] + 0.8):.3f} m off; swings {swing:.2f} m "
          f"past the waypoints' line, walks back {back:.2f} m")
    _drop_world(name)


def main() -> None:
    """Print all figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--radii", type=float, nargs="+", default=[0.1, 0.25, 0.4, 0.6])
    args = parser.parse_args()
    speeds()
    latency()
    for radius in args.radii:
        zigzag(radius)


if __name__ == "__main__":
    main()
