"""``python -m game_demo.report`` (the ``pyglet-gait-report`` command): simulate walkers, measure them
as a gait laboratory would and write PNG plots to look at.

Each walk is measured from :func:`gait_systems.probe` alone (:mod:`gait_systems.gait_lab`): the seven
angles' mean cycle against normative data at the walk's own speed (plotted over the people's mean +- 1 SD
band), each Gait Variable Score and the Gait Profile Score, the landmarks clinicians read
(:mod:`gait_systems.gait_landmarks`; beside each one the walk misses, people's bounds and their own mean
curve's value, which misses some of them too), the pelvis's vertical travel, mid-swing toe clearance and the
thigh's range; a Movement Analysis Profile (one bar per variable) of every walk. The engineering plots of
the first walk follow: pelvis, the swing heel-height curve before and after terrain adaptation,
planted-foot slip per step, with its figures. A run (a ``jog``, ``run`` or ``sprint`` preset, or any past
the run speed) is scored against people's running curves instead (:mod:`gait_systems.run_scores`: each
sagittal angle's Gait Variable Score) and measured against people's running landmarks
(:mod:`gait_systems.run_landmarks`), its knee, ankle and thigh plotted over both. Terrains: flat,
stairs, rough (``H0.3``, ``H0.1``) and ramps (``up10``, ``up20``, ``down10``, ``down20``: degrees, from
x = 2 m). matplotlib is a test extra, imported only for the plots.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import esper
import numpy as np

import gait_systems as gs
from assets import character_path
from engine.assets import Model, load_model
from engine.terrain import flat_profile, midpoint_displacement_profile, profile_from_samples, stairs_profile
from engine.terrain.profile import HeightProfile
from gait_systems import metrics
from gait_systems.gait_lab import LabReport, ProbeTrace, gait_scores
from gait_systems.gait_landmarks import (
    LANDMARK_BOUNDS,
    landmarks,
    mid_swing_toe_clearance,
    pelvis_travel,
    peoples_landmarks,
    thigh_range,
)
from gait_systems.normative import VARIABLES
from gait_systems.recording import Recording, record_walk
from gait_systems.rig import build_gait_rig
from gait_systems.run_landmarks import RUN_BOUNDS, running_landmarks
from gait_systems.run_scores import run_scores

RAMP_START = 2.0
"""Where the report's ramps start (m); the walker starts at 0."""

LANE = 3.0
"""Metres between the walkers of one report, side by side along z."""


def ramp_profile(angle_deg: float, length: float = 60.0) -> HeightProfile:
    """Level ground, then an even incline of ``angle_deg`` (negative: down) from :data:`RAMP_START`."""
    rise = np.tan(np.radians(angle_deg)) * length
    return profile_from_samples(np.array([-1000.0, RAMP_START, RAMP_START + length]),
                                np.array([0.0, 0.0, rise]))


TERRAINS = {
    "flat": lambda seed: flat_profile(),
    "stairs": lambda seed: stairs_profile(0.12, 0.35, start=2.0, count=60),
    "H0.3": lambda seed: midpoint_displacement_profile(0.3, seed),
    "H0.1": lambda seed: midpoint_displacement_profile(0.1, seed),
    **{f"{way}{angle}": (lambda seed, a=sign * angle: ramp_profile(a))
       for way, sign in (("up", 1.0), ("down", -1.0)) for angle in (10, 20)},
}


def _load_model(name: str) -> Model:
    return load_model(name if Path(name).suffix else character_path(name))


def summary(rec: Recording, terrain, rest_hips: float) -> dict[str, float]:
    """The engineering figures of walker 0 of one recording.

    ``rest_hips`` is the walker's standing hips height above the sole (m): the pelvis's lowest and
    highest point are given as percentages of it (how crouched the walk is; flat ground).
    """
    height, swing = metrics.clearance(rec, terrain)
    stance, double = metrics.stance_and_double_support(rec)
    vert, lat = metrics.pelvis_peak_to_peak(rec)
    speed = metrics.average_speed(rec)
    settled = int(round(2.0 / rec.dt))
    return {
        "slip_max_mm": float(metrics.planted_slip(rec).max() * 1000),
        "stance_min_mm": float(height[:, :1][~swing[:, :1]].min() * 1000),
        "swing_min_mm": float(height[:, :1][swing[:, :1]].min() * 1000),
        "stance_pct": float(stance[0].mean() * 100),
        "double_support_pct": float(double[0] * 100),
        "speed_error_pct": float((speed[0] / (rec.stride_len[0] / rec.cycle_s[0]) - 1) * 100),
        "pelvis_vertical_cm": float(vert[0] * 100),
        "pelvis_lateral_cm": float(lat[0] * 100),
        "joint_step_max_deg": float(np.degrees(metrics.joint_angle_steps(rec)[:, 0].max())),
        "pelvis_lowest_pct_of_rest": float(rec.pelvis_wf[settled:, 0, 1].min() / rest_hips * 100),
        "pelvis_highest_pct_of_rest": float(rec.pelvis_wf[settled:, 0, 1].max() / rest_hips * 100),
    }


def lab_figures(report: LabReport, trace: ProbeTrace, terrain) -> dict[str, float]:
    """The lab's figures of one walk: each Gait Variable Score, the profile score, the landmarks and the
    whole body's measures (degrees, % of the cycle, metres)."""
    out = {f"gvs_{name}": report.scores[name] for name in VARIABLES}
    out["gait_profile_score"] = report.profile_score
    out.update(landmarks(report))
    out["pelvis_travel_cm"] = pelvis_travel(trace) * 100
    out["mid_swing_toe_clearance_cm"] = mid_swing_toe_clearance(trace, terrain) * 100
    out["thigh_range_deg"] = thigh_range(report)
    out["speed_m_s"] = report.speed
    out["foot_off_pct"] = report.foot_off_pct
    return out


def simulate(model, walks: dict[str, gs.GaitParams], terrain, seconds: float) -> tuple[Recording,
                                                                                       dict[str, ProbeTrace]]:
    """Walk ``walks`` (label -> parameters) side by side on ``terrain`` for ``seconds``; the recording and
    each walker's probes."""
    esper.switch_world("gait-report")
    gs.install_gait_systems(terrain)
    entities = {label: gs.spawn_walker(model, p, position=(0.0, LANE * k)) for k, (label, p) in
                enumerate(walks.items())}
    probes: dict[str, list] = {label: [] for label in walks}

    def take(frame: int) -> None:
        if frame:
            for label, e in entities.items():
                probes[label].append(gs.probe(e))

    rec = record_walk(int(seconds * 60), on_frame=take)
    take(1)
    esper.switch_world("default")
    esper.delete_world("gait-report")
    return rec, {label: ProbeTrace.from_probes(p, rec.dt) for label, p in probes.items()}


def _walks(args: argparse.Namespace) -> dict[str, gs.GaitParams]:
    names = args.presets.split(",") if args.presets else [args.preset]
    every = gs.presets | gs.run_presets
    unknown = [n for n in names if n not in every]
    if unknown:
        raise KeyError(f"no gait preset {unknown}; presets are {sorted(every)}")
    return {n: (every[n] if args.speed is None else gs.preset_for_speed(n, args.speed)) for n in names}


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``pyglet-gait-report``; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="gait_report", help="output folder for the PNGs")
    parser.add_argument("--preset", default="normal", choices=sorted(gs.presets | gs.run_presets))
    parser.add_argument("--presets", default=None, help="comma-separated presets walked side by side "
                        "(instead of --preset), e.g. stroll,normal,brisk")
    parser.add_argument("--speed", type=float, default=None, help="derive the preset(s) at this speed (m/s)")
    parser.add_argument("--terrain", default="flat", choices=sorted(TERRAINS))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--model", default="adult", help="shipped character name or a model file")
    args = parser.parse_args(argv)
    try:
        from game_demo import report_plots
    except ImportError:
        print("gait report: matplotlib is not installed (pip install 'pyglet-gait[test]')", file=sys.stderr)
        return 2
    try:
        model = _load_model(args.model)
        walks = _walks(args)
    except (OSError, ValueError, KeyError) as exc:
        print(f"gait report: cannot load model {args.model!r} or presets: {exc}", file=sys.stderr)
        return 2
    terrain = TERRAINS[args.terrain](args.seed)
    rig = build_gait_rig(model)
    rec, traces = simulate(model, walks, terrain, args.seconds)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    reports = {}
    for label, trace in traces.items():
        if walks[label].runs:  # a run: scored against people's running curves, and its landmarks
            marks, scored = running_landmarks(trace), run_scores(trace, rig.hip_height)
            title = f"{label} on {args.terrain}"
            path = report_plots.plot_run_angles(trace, scored, marks, RUN_BOUNDS,
                                                out / f"run_angles_{label}.png", title)
            print(f"wrote {path}")
            print(f"-- {title}: {scored.reference['knee_flexion'].source}")
            for name, score in scored.scores.items():
                print(f"{'gvs_' + name:36s} {score:8.2f}")
            print(f"{'run_profile_score':36s} {scored.profile_score:8.2f}")
            for key, value in marks.items():
                bounds = RUN_BOUNDS.get(key)
                miss = "" if bounds is None or bounds[0] <= value <= bounds[1] else f"  (people: {bounds})"
                print(f"{key:36s} {value:8.2f}{miss}")
            continue
        reports[label] = report = gait_scores(trace, rig.hip_height)
        title = f"{label} on {args.terrain}"
        print(f"wrote {report_plots.plot_lab_angles(report, out / f'joint_angles_{label}.png', title)}")
        print(f"-- {title}: {report.reference['knee_flexion'].source}")
        theirs = peoples_landmarks(report)
        for key, value in lab_figures(report, trace, terrain).items():
            bounds = LANDMARK_BOUNDS.get(key)
            miss = "" if bounds is None or bounds[0] <= value <= bounds[1] \
                else f"  (people: {bounds}; their mean curve: {theirs[key]:.1f})"
            print(f"{key:30s} {value:8.2f}{miss}")
    if reports:
        print(f"wrote {report_plots.plot_movement_profile(reports, out / 'movement_profile.png')}")
    first = next(iter(walks))
    for path in report_plots.plot_walk(rec, out, f"{first} on {args.terrain}"):
        print(f"wrote {path}")
    for key, value in summary(rec, terrain, rig.standing_hips_height).items():
        print(f"{key:30s} {value:8.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
