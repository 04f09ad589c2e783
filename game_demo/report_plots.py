"""The gait report's figures (matplotlib, a test extra, imported only when they are drawn).

:func:`plot_lab_angles` draws the seven lab-measured angles' mean cycle over the normative mean +- 1 SD
band at the walk's own speed; :func:`plot_movement_profile` the Movement Analysis Profile (Baker et al.
2009: one bar per Gait Variable Score and the Gait Profile Score); :func:`plot_walk` the engineering
plots (pelvis, swing heel height before and after terrain adaptation, slip per step); :func:`plot_run_angles`
a run's sagittal angles over people's running band and landmark ranges.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from engine.maths.bezier import y_at_x
from gait_systems import metrics
from gait_systems.gait_lab import LabReport, ProbeTrace, lab_angles, resample_cycles
from gait_systems.normative import VARIABLES
from gait_systems.recording import Recording

HEALTHY_PROFILE = 5.0
"""About a healthy person's Gait Profile Score, degrees (Baker et al. 2009)."""

TITLES = {
    "knee_flexion": "knee flexion", "ankle_dorsiflexion": "ankle dorsiflexion",
    "thigh_inclination": "thigh (hip flexion - pelvic tilt)", "pelvic_obliquity": "pelvic obliquity",
    "pelvic_rotation": "pelvic rotation", "hip_adduction": "hip adduction",
    "foot_progression": "foot progression (toes in +)",
}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_lab_angles(report: LabReport, path: Path, title: str) -> Path:
    """The seven angles' mean cycle (ours) over the normative mean +- 1 SD band, one panel each."""
    plt = _pyplot()
    pct = np.linspace(0.0, 100.0, 51)
    fig, axes = plt.subplots(4, 2, figsize=(10, 11), sharex=True)
    for ax, name in zip(axes.ravel(), VARIABLES, strict=False):
        ref = report.reference[name]
        ax.fill_between(pct, ref.mean - ref.sd, ref.mean + ref.sd, color="0.85", label="people: mean +- 1 SD")
        ax.plot(pct, ref.mean, color="0.45", lw=1)
        ax.plot(pct, report.curves[name], color="C0", lw=2, label=f"ours (GVS {report.scores[name]:.1f} deg)")
        ax.axvline(report.foot_off_pct, color="0.5", ls=":", lw=1)
        ax.set_title(TITLES[name], fontsize=10)
        ax.set_ylabel("deg")
        ax.legend(fontsize=7, loc="best")
    axes[-1, -1].axis("off")
    axes[-1, -1].text(0.0, 0.5, f"{title}\n{report.reference['knee_flexion'].source}\n"
                      f"speed {report.speed:.2f} m/s, {report.cycles} cycles\n"
                      f"Gait Profile Score {report.profile_score:.1f} deg\n(dotted: our toe off)", fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel("gait cycle (%), heel strike to heel strike")
    fig.suptitle(f"Lab-measured joint angles - {title}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


RUN_ANGLES = {"knee_flexion": (("knee_contact_deg", 0.0), ("knee_stance_peak_deg", None),
                                ("knee_swing_peak_deg", None)),
              "ankle_dorsiflexion": (("ankle_stance_dorsiflexion_peak_deg", None),),
              "thigh_inclination": ()}
"""The running angles plotted, with the landmark ranges drawn on each (at the % of the cycle given, or
as two dashed lines across it)."""

RUN_TITLES = {"thigh_inclination": "thigh from vertical (people: hip flexion from standing)"}
"""Running panel titles where the people's variable differs from the walk's (gait_systems.run_scores)."""


def plot_run_angles(trace: ProbeTrace, report: LabReport, marks: dict[str, float],
                    bounds: dict[str, tuple[float, float]], path: Path, title: str, leg: int = 0,
                    skip_s: float = 2.0) -> Path:
    """A runner's knee, ankle and thigh mean cycle (contact to contact, every cycle thin) over people's
    running mean +- 1 SD band (``report``, :func:`gait_systems.run_scores.run_scores`) with its Gait
    Variable Score, people's landmark ranges (``bounds``, :data:`gait_systems.run_landmarks.RUN_BOUNDS`)
    and our stance end."""
    plt = _pyplot()
    spans = trace.spans(leg, skip_s)
    angles = lab_angles(trace, leg)
    pct = np.linspace(0.0, 100.0, 51)
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))
    for ax, (name, marked) in zip(axes, RUN_ANGLES.items(), strict=True):
        ref = report.reference[name]
        ax.fill_between(pct, ref.mean - ref.sd, ref.mean + ref.sd, color="0.85", zorder=0,
                        label="people: mean +- 1 SD")
        ax.plot(pct, ref.mean, color="0.45", lw=1)
        for cycle in resample_cycles(angles[name], spans):
            ax.plot(pct, cycle, color="C0", lw=0.5, alpha=0.3)
        ax.plot(pct, report.curves[name], color="C0", lw=2, label=f"ours (GVS {report.scores[name]:.1f} deg)")
        for key, at in marked:
            lo, hi = bounds[key]
            if at is None:
                ax.plot([1.0, 99.0], [lo, lo], color="C3", lw=0.8, ls="--")
                ax.plot([1.0, 99.0], [hi, hi], color="C3", lw=0.8, ls="--")
            else:
                ax.plot([at, at], [lo, hi], color="C3", lw=6, alpha=0.5, solid_capstyle="butt")
            ax.text(1.0, hi, f"people: {key} {lo:g}-{hi:g}", fontsize=7, va="bottom", color="C3")
        ax.axvline(marks["stance_pct"], color="0.5", ls=":", lw=1)
        ax.set_title(RUN_TITLES.get(name, TITLES[name]), fontsize=10)
        ax.set_xlabel("running cycle (%), contact to contact (dotted: our toe off)")
        ax.set_ylabel("deg")
        ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(f"Running joint angles - {title} ({report.speed:.2f} m/s, {report.cycles} cycles; "
                 f"{report.reference['knee_flexion'].source}; sagittal profile score "
                 f"{report.profile_score:.1f} deg)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_movement_profile(reports: dict[str, LabReport], path: Path) -> Path:
    """The Movement Analysis Profile: per walk, one bar per Gait Variable Score and the profile score."""
    plt = _pyplot()
    names = list(VARIABLES) + ["GPS"]
    fig, ax = plt.subplots(figsize=(11, 4.5))
    width = 0.8 / max(len(reports), 1)
    for k, (label, r) in enumerate(reports.items()):
        values = [r.scores[n] for n in VARIABLES] + [r.profile_score]
        ax.bar(np.arange(len(names)) + (k - (len(reports) - 1) / 2) * width, values, width, label=label)
    ax.axhline(HEALTHY_PROFILE, color="C3", ls="--", lw=1, label="about a healthy person's score (5 deg)")
    ax.set_xticks(np.arange(len(names)), [TITLES.get(n, n).split(" (")[0] for n in names], rotation=20,
                  fontsize=8)
    ax.set_ylabel("Gait Variable Score (deg)")
    ax.set_title("Movement Analysis Profile: RMS difference from people's mean cycle at the same speed")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_walk(rec: Recording, out: Path, title: str) -> list[Path]:
    """Pelvis, swing heel height (planned and adapted) and planted-foot slip of walker 0."""
    plt = _pyplot()
    paths = []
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
    fig.savefig(paths[-1], dpi=100)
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
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
