"""A run scored against people's running curves, measured as the walk is (issue 22 item 2).

The reference is :file:`normative/fukuchi_running_kinematics.csv` (46 treadmill runners at 2.5 m/s,
Fukuchi et al.; see the README beside it): mean and SD of the right leg's hip flexion, knee flexion and
ankle dorsiflexion at 0, 2, ..., 100 % of the cycle from touchdown, each relative to the runner's standing
posture. Our curves are :func:`gait_systems.gait_lab.lab_angles` from :func:`gait_systems.probe` alone,
cut at contacts and resampled to 51 points by :func:`gait_systems.gait_lab.score_trace`, as a walk is;
each Gait Variable Score is the RMS difference from the people's mean (Baker et al. 2009).

Our thigh inclination (from vertical, 0 standing) is scored against the people's hip flexion from
standing: the pelvis's tilt away from its standing tilt (a few degrees in running) is not removed, as the
data set gives no pelvis angles. The table holds one speed (:func:`reference_speed`); a run at another
speed is scored against it, and each reference curve's ``source`` says the speed.
"""

from __future__ import annotations

import csv
from functools import cache

import numpy as np

from gait_systems.gait_lab import LabReport, ProbeTrace, score_trace
from gait_systems.normative import DATA_DIR, POINTS, NormativeCurve

Array = np.ndarray

TABLE = "fukuchi_running_kinematics.csv"

RUN_VARIABLES: dict[str, str] = {
    "knee_flexion": "knee_flexion",
    "ankle_dorsiflexion": "ankle_dorsiflexion",
    "thigh_inclination": "hip_flexion",
}
"""Our scored sagittal angle (:func:`gait_systems.gait_lab.lab_angles`) -> the table's variable."""


@cache
def _table() -> dict[str, tuple[float, int, Array, Array]]:
    """Table variable -> (speed m/s, runners, mean ``(51,)``, sd ``(51,)``)."""
    rows: dict[str, list[dict[str, str]]] = {}
    with (DATA_DIR / TABLE).open(encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            rows.setdefault(row["variable"], []).append(row)
    out = {}
    for name, values in rows.items():
        values.sort(key=lambda r: float(r["percent_cycle"]))
        if len(values) != POINTS:
            raise ValueError(f"{DATA_DIR / TABLE}: {name} has {len(values)} points, expected {POINTS}")
        out[name] = (float(values[0]["speed_m_s"]), int(values[0]["runners"]),
                     np.array([float(r["mean_deg"]) for r in values]),
                     np.array([float(r["sd_deg"]) for r in values]))
    return out


def running_curve(variable: str) -> NormativeCurve:
    """People's running mean and SD ``(51,)`` of our ``variable`` (one of :data:`RUN_VARIABLES`).

    Raises:
        KeyError: an unknown variable (the message lists them).
    """
    if variable not in RUN_VARIABLES:
        raise KeyError(f"no running variable {variable!r}; variables are {list(RUN_VARIABLES)}")
    speed, runners, mean, sd = _table()[RUN_VARIABLES[variable]]
    return NormativeCurve(mean, sd, f"Fukuchi et al., {runners} runners at {speed:.1f} m/s (treadmill)")


def reference_speed() -> float:
    """The speed (m/s) the running table was measured at."""
    return next(iter(_table().values()))[0]


def run_scores(trace: ProbeTrace, leg_length: float, leg: int = 0, skip_s: float = 2.0) -> LabReport:
    """Score leg ``leg`` of a straight, level run ``trace`` against :func:`running_curve`
    (:func:`gait_systems.gait_lab.score_trace`; ``leg_length`` as there, for ``speed_hat``). The report's
    ``profile_score`` is the RMS of the three sagittal scores only (not the walk's nine-variable Gait
    Profile Score) and its ``foot_off_pct`` our stance, % of the cycle.

    Raises:
        ValueError: no whole cycle (contact to contact) after ``skip_s``.
    """
    reference = {name: running_curve(name) for name in RUN_VARIABLES}
    return score_trace(trace, leg_length, lambda _speed_hat: reference, leg, skip_s, what="run_scores")
