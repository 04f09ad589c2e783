"""``python -m gait_systems.report``: simulate a walker and write PNG plots to look at.

Plots (next to normal human gait, GAIT_SPEC §15): hip, knee and ankle
sagittal angles over the normalised cycle; pelvis displacement and
rotations; the swing heel-height curve before and after terrain adaptation;
planted-foot slip per step. Also prints the measured figures. Terrains: flat, stairs,
rough (``H0.3``, ``H0.1``) and ramps (``up10``, ``up20``, ``down10``, ``down20``: degrees, from
x = 2 m). matplotlib is a test extra, imported only here.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import esper
import numpy as np

import gait_systems as gs
from engine.maths.bezier import y_at_x
from engine.terrain import flat_profile, midpoint_displacement_profile, profile_from_samples, stairs_profile
from engine.terrain.profile import HeightProfile
from gait_systems import metrics
from gait_systems.kernels.clock import LOADING, PHASE_STARTS, SWING
from gait_systems.recording import Recording, record_walk
from gait_systems.rig import build_gait_rig

TOE_OFF_PCT = int(round(PHASE_STARTS[SWING] * 100))
"""Our toe off in % of the cycle (normal gait: about 60-62 %)."""

RAMP_START = 2.0
"""Where the report's ramps start (m); the walker starts at 0."""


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


def _load_model(name: str):
    from engine.assets import load_model

    if Path(name).suffix:
        return load_model(name)
    from assets import character_path

    return load_model(character_path(name))


def cycles_of(rec: Recording, leg: int = 0) -> list[tuple[int, int]]:
    """Frame ranges ``[a, b)`` from one heel strike of ``leg`` to its next (walker 0)."""
    ph = rec.phase[:, 0, leg]
    strikes = np.nonzero((ph[1:] == LOADING) & (ph[:-1] == SWING))[0] + 1
    return list(zip(strikes[:-1], strikes[1:], strict=True))


def normalised(values: np.ndarray, spans: list[tuple[int, int]], points: int = 101) -> np.ndarray:
    """``(cycles, points)`` resampling of ``values`` ``(F,)`` over each span at 0..100 %."""
    grid = np.linspace(0.0, 1.0, points)
    return np.array([np.interp(grid, np.linspace(0.0, 1.0, b - a), values[a:b]) for a, b in spans])


def summary(rec: Recording, terrain, rest_hips: float) -> dict[str, float]:
    """The measured figures of one recording (walker 0's cycles for the angles).

    ``rest_hips`` is the walker's standing hips height above the sole (m): the pelvis's lowest and
    highest point are given as percentages of it (how crouched the walk is; flat ground).
    """
    angles = np.degrees(metrics.leg_angles(rec))
    spans = cycles_of(rec)[1:]
    knee = normalised(angles[:, 0, 1], spans)
    ankle = normalised(angles[:, 0, 2], spans)
    hip = normalised(angles[:, 0, 0], spans)
    height, swing = metrics.clearance(rec, terrain)
    stance, double = metrics.stance_and_double_support(rec)
    vert, lat = metrics.pelvis_peak_to_peak(rec)
    speed = metrics.average_speed(rec)
    return {
        "slip_max_mm": float(metrics.planted_slip(rec).max() * 1000),
        "stance_min_mm": float(height[~swing].min() * 1000),
        "swing_min_mm": float(height[swing].min() * 1000),
        "stance_pct": float(stance[0].mean() * 100),
        "double_support_pct": float(double[0] * 100),
        "speed_error_pct": float((speed[0] / (rec.stride_len[0] / rec.cycle_s[0]) - 1) * 100),
        "pelvis_vertical_cm": float(vert[0] * 100),
        "pelvis_lateral_cm": float(lat[0] * 100),
        "knee_loading_peak_deg": float(knee[:, :25].max(axis=1).mean()),
        "knee_swing_peak_deg": float(knee[:, 55:].max(axis=1).mean()),
        "knee_midstance_deg": float(knee[:, 25:36].mean()),
        "knee_toe_off_deg": float(knee[:, TOE_OFF_PCT].mean()),
        "ankle_toe_off_deg": float(ankle[:, TOE_OFF_PCT].mean()),
        "ankle_stance_peak_deg": float(ankle[:, :TOE_OFF_PCT].max(axis=1).mean()),
        "hip_heel_strike_deg": float(hip[:, 0].mean()),
        "hip_min_deg": float(hip.min(axis=1).mean()),
        "joint_step_max_deg": float(np.degrees(metrics.joint_angle_steps(rec).max())),
        "pelvis_lowest_pct_of_rest": float(rec.pelvis_wf[spans[0][0]:, 0, 1].min() / rest_hips * 100),
        "pelvis_highest_pct_of_rest": float(rec.pelvis_wf[spans[0][0]:, 0, 1].max() / rest_hips * 100),
    }


def write_plots(rec: Recording, out: Path, title: str) -> list[Path]:
    """Write the four PNGs into ``out`` and return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    paths = []
    angles = np.degrees(metrics.leg_angles(rec))
    spans = cycles_of(rec)[1:]
    pct = np.linspace(0, 100, 101)
    fig, axes = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    normal = {
        "hip": ([0, 50], [25, -10], "normal: 20-30 flexion at contact, ~10 extension near 50 %"),
        "knee": ([12, 62, 72], [17.5, 40, 60], "normal: 15-20 at 12 %, ~40 at toe off, ~60 at 72 %"),
        "ankle": ([62, 48], [-15, 10], "normal: 10-20 plantar flexion at toe off, ~10 dorsi late stance"),
    }
    for k, (ax, name) in enumerate(zip(axes, ("hip", "knee", "ankle"), strict=True)):
        curves = normalised(angles[:, 0, k], spans)
        for c in curves:
            ax.plot(pct, c, color="0.75", lw=0.7)
        ax.plot(pct, curves.mean(axis=0), color="C0", lw=2, label="ours (left leg, mean of cycles)")
        xs, ys, text = normal[name]
        ax.plot(xs, ys, "o", color="C3", label=text)
        ax.axvline(TOE_OFF_PCT, color="0.5", ls=":", lw=1)
        ax.set_ylabel(f"{name} (deg)")
        ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("gait cycle (%), heel strike to heel strike; dotted: toe off")
    fig.suptitle(f"Sagittal joint angles - {title}")
    paths.append(out / "joint_angles.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    time = np.arange(rec.pelvis_wf.shape[0]) * rec.dt
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(time, (rec.pelvis_wf[:, 0, 1] - rec.pelvis_wf[:, 0, 1].mean()) * 100, label="vertical")
    axes[0].plot(time, rec.pelvis_wf[:, 0, 2] * 100, label="lateral (+ right)")
    axes[0].set_ylabel("pelvis displacement (cm)")
    axes[0].legend(fontsize=8)
    for k, name in enumerate(("rotation", "list", "tilt")):
        axes[1].plot(time, np.degrees(rec.pelvis_angles[:, 0, k]), label=name)
    axes[1].set_ylabel("pelvis angle (deg)")
    axes[1].set_xlabel("time (s)")
    axes[1].legend(fontsize=8)
    axes[0].set_xlim(time[-1] - 4, time[-1])
    fig.suptitle(f"Pelvis - {title}")
    paths.append(out / "pelvis.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    u = np.linspace(0, 1, 101)
    for leg, sfx in enumerate("LR"):
        ax.plot(u, y_at_x(rec.swing_height_raw[0, leg], u), ls="--", color=f"C{leg}",
                label=f"{sfx} planned (before adaptation)")
        ax.plot(u, y_at_x(rec.swing_height[0, leg], u), color=f"C{leg}", label=f"{sfx} adapted")
    paths.append(_finish(plt, fig, ax, ("swing progress", "heel height above starting foothold (m)"),
                         f"Swing heel-height curve of the last planned steps - {title}",
                         out / "heel_height.png"))

    slip = metrics.planted_slip(rec) * 1000
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.bar(np.arange(slip.size), slip)
    ax.axhline(3.0, color="C3", ls="--", label="3 mm limit")
    paths.append(_finish(plt, fig, ax, ("stance (step)", "planted-foot slip (mm)"),
                         f"Planted-foot slip per step - {title}", out / "slip.png"))
    return paths


def _finish(plt, fig, ax, labels: tuple[str, str], title: str, path: Path) -> Path:
    """Label a one-axes figure, save it to ``path`` and close it."""
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``pyglet-gait-report``; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="gait_report", help="output folder for the PNGs")
    parser.add_argument("--preset", default="normal", choices=sorted(gs.presets))
    parser.add_argument("--speed", type=float, default=None, help="derive the preset at this speed (m/s)")
    parser.add_argument("--terrain", default="flat", choices=sorted(TERRAINS))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--model", default="adult", help="shipped character name or a model file")
    args = parser.parse_args(argv)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("gait report: matplotlib is not installed (pip install 'pyglet-gait[test]')", file=sys.stderr)
        return 2
    try:
        model = _load_model(args.model)
    except (OSError, ValueError, KeyError) as exc:
        print(f"gait report: cannot load model {args.model!r}: {exc}", file=sys.stderr)
        return 2
    params = gs.presets[args.preset] if args.speed is None else gs.preset_for_speed(args.preset, args.speed)
    terrain = TERRAINS[args.terrain](args.seed)
    esper.switch_world("gait-report")
    gs.install_gait_systems(terrain)
    gs.spawn_walker(model, params)
    rec = record_walk(int(args.seconds * 60))
    title = f"{args.preset} on {args.terrain}"
    for path in write_plots(rec, Path(args.out), title):
        print(f"wrote {path}")
    rest_hips = build_gait_rig(model).standing_hips_height
    for key, value in summary(rec, terrain, rest_hips).items():
        print(f"{key:24s} {value:8.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
