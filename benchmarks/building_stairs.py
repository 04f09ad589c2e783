"""How the walk takes a building's stairs (issue 16 item 4): the figures for flights steeper than the
tests' 12 cm risers on 35 cm treads.

Run: ``python -m benchmarks.building_stairs`` (``--stairs 0.17x0.28 0.15x0.30 0.18x0.25``,
``--seconds 20``). Every preset walks flights of ten risers up, a 2 m landing, ten down, for each
riser x tread; it prints per walker the largest joint turn in one 60 Hz frame (the walking measures'
bound is 10 deg), the knee's flexion in stance (95th percentile and peak) and in swing (peak), from the
joints as a lab would (thigh hip -> knee against shank knee -> ankle), how far it got and the largest
rise a step took. People climbing 17 cm steps land at about 60 deg and peak near 95 in swing (Riener,
Rabuffetti & Frigo 2002); a walker stopped at the foot of a flight has a short distance and rise 0.
"""

from __future__ import annotations

import argparse

import esper
import numpy as np

import gait_systems as gs
from engine.assets import Model
from engine.terrain import stair_flights_profile
from gait_systems import metrics
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.gaits import AIRBORNE, foot_modes
from gait_systems.recording import Recording, record_walk
from game_demo.state import resolve_model

LANE = 3.0
"""Width (m) of each stairs' lane; the presets walk side by side inside it."""


class Lanes:
    """The stairs side by side along z, one lane each."""

    def __init__(self, profiles: list) -> None:
        self.profiles = profiles

    def height(self, x: np.ndarray, z: np.ndarray) -> np.ndarray:
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        lane = np.clip(np.floor(z / LANE), 0, len(self.profiles) - 1).astype(int)
        out = np.empty(x.shape)
        for k, profile in enumerate(self.profiles):
            out[lane == k] = profile.height(x[lane == k])
        return out


def knee_flexion(rec: Recording) -> np.ndarray:
    """``(F, W, 2)`` knee flexion (deg) between thigh and shank, from the joint positions."""
    out = []
    for side in "LR":
        hip, knee, ankle = (rec.joints_ws[:, :, CJ[f"{j}.{side}"]] for j in ("thigh", "shin", "foot"))
        a, b = knee - hip, ankle - knee
        cos = np.sum(a * b, -1) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
        out.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return np.stack(out, -1)


def largest_step_rise(rec: Recording, walker: int) -> float:
    """Largest height change (m) between consecutive heel strikes of ``walker`` after 2 s."""
    strikes = [metrics.heel_strikes(rec, walker, leg, 2.0) for leg in range(2)]
    times = np.concatenate([t for t, _ in strikes])
    heights = np.concatenate([h for _, h in strikes])
    if times.size < 2:
        return 0.0
    return float(np.abs(np.diff(heights[np.argsort(times), 1])).max())


def measure(model: Model, stairs: list[tuple[float, float]], seconds: float) -> list[dict]:
    """One row per (stairs, preset): the figures the module docstring lists."""
    esper.switch_world("building-stairs")
    esper.clear_database()
    gs.install_gait_systems(Lanes([stair_flights_profile(rise, tread, length=60.0)
                                   for rise, tread in stairs]))
    labels = []
    for k, rise_tread in enumerate(stairs):
        for j, name in enumerate(gs.presets):
            gs.spawn_walker(model, gs.presets[name], position=(0.0, k * LANE + 0.4 * j + 0.3))
            labels.append((rise_tread, name))
    rec = record_walk(int(round(seconds * 60)))
    steps = np.degrees(metrics.joint_angle_steps(rec)).max(axis=(0, 2))
    knee = knee_flexion(rec)[60:]
    gait = np.zeros(rec.phase.shape[1], dtype=np.int64)
    rows = []
    for w, (rise_tread, name) in enumerate(labels):
        stance = np.stack([foot_modes(ph, gait)[w] for ph in rec.phase[60:]]) != AIRBORNE
        k = knee[:, w]
        hips_x = rec.joints_ws[:, w, CJ["hips"], 0]
        rows.append(dict(stairs=rise_tread, preset=name, step=float(steps[w]),
                         stance_p95=float(np.percentile(k[stance], 95)), stance_max=float(k[stance].max()),
                         swing_max=float(k[~stance].max()), distance=float(hips_x[-1] - hips_x[0]),
                         rise=largest_step_rise(rec, w)))
    esper.switch_world("default")
    esper.delete_world("building-stairs")
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", default="adult", help="shipped character name or a model path")
    parser.add_argument("--stairs", nargs="+", default=["0.17x0.28", "0.15x0.30", "0.18x0.25"],
                        help="riser x tread, metres")
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args(argv)
    stairs = [tuple(float(v) for v in s.split("x")) for s in args.stairs]
    rows = measure(resolve_model(args.model), stairs, args.seconds)
    print(f"{'riser x tread':>14s} {'preset':10s} {'joint step':>10s} {'stance knee p95/max':>20s} "
          f"{'swing knee':>10s} {'distance':>9s} {'step rise':>9s}")
    for r in rows:
        rise, tread = r["stairs"]
        print(f"{rise * 100:5.0f} x {tread * 100:3.0f} cm {r['preset']:10s} {r['step']:8.1f} deg "
              f"{r['stance_p95']:9.0f} / {r['stance_max']:3.0f} deg {r['swing_max']:6.0f} deg "
              f"{r['distance']:7.1f} m {r['rise'] * 100:6.1f} cm")


if __name__ == "__main__":
    main()
