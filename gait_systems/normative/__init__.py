"""Published normative gait kinematics, matched to a walking speed (see ``README.md`` beside this file).

The seven variables a walk is scored on (:data:`VARIABLES`) are read from Schwartz et al. 2008
(five speed groups of typically developing children) and interpolated linearly in the
dimensionless speed ``v / sqrt(g * leg length)`` between the groups' mean speeds (held at the
slowest and fastest group beyond them); Pinzone et al. 2014 gives the free-speed curves of two
more laboratories. Every curve has 51 points, 0 to 100 % of the cycle from heel strike.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

Array = np.ndarray

DATA_DIR = Path(__file__).resolve().parent

GRAVITY = 9.81
"""m/s^2, for the dimensionless speed."""

POINTS = 51
"""Samples of a normalised cycle (0, 2, ..., 100 %)."""

VARIABLES: dict[str, tuple[tuple[str, str], ...]] = {
    "knee_flexion": (("knee", "sagittal"),),
    "ankle_dorsiflexion": (("ankle", "sagittal"),),
    "thigh_inclination": (("hip", "sagittal"), ("pelvis", "sagittal")),
    "pelvic_obliquity": (("pelvis", "frontal"),),
    "pelvic_rotation": (("pelvis", "transverse"),),
    "hip_adduction": (("hip", "frontal"),),
    "foot_progression": (("foot_progression", "transverse"),),
}
"""Scored variable -> the normative (angle, plane) rows it is made of. The thigh's inclination from
vertical in the walking plane is hip flexion minus pelvic tilt (its sd is the hip's)."""

SAGITTAL = ("knee_flexion", "ankle_dorsiflexion", "thigh_inclination")
"""The sagittal variables (the walk's crouch shows here)."""

SPEED_GROUPS = ("very_slow", "slow", "free", "fast", "very_fast")


@dataclass(frozen=True)
class NormativeCurve:
    """Mean and sd ``(51,)`` degrees of one variable over the cycle, and where they come from."""

    mean: Array
    sd: Array
    source: str


def dimensionless_speed(speed: float, leg_length: float) -> float:
    """``speed / sqrt(g * leg_length)`` (m/s, m): the speed measure of Schwartz et al. 2008."""
    return speed / math.sqrt(GRAVITY * leg_length)


@cache
def _rows(name: str) -> dict[tuple[str, str, str], tuple[Array, Array]]:
    """(angle, plane, group or centre) -> (mean, sd) ``(51,)`` of a kinematics CSV."""
    key = "speed_group" if name.startswith("schwartz") else "centre"
    table: dict[tuple[str, str, str], list[tuple[float, float, float]]] = {}
    with (DATA_DIR / name).open(encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            table.setdefault((row["angle"], row["plane"], row[key]), []).append(
                (float(row["percent_cycle"]), float(row["mean_deg"]), float(row["sd_deg"])))
    out = {}
    for k, values in table.items():
        values.sort()
        arr = np.array(values)
        if arr.shape[0] != POINTS:
            raise ValueError(f"{DATA_DIR / name}: {k} has {arr.shape[0]} points, expected {POINTS}")
        out[k] = (arr[:, 1], arr[:, 2])
    return out


@cache
def speed_groups() -> dict[str, dict[str, float]]:
    """Schwartz et al. 2008's speed groups: name -> dimensionless speed mean and sd, cycle events (%)."""
    with (DATA_DIR / "schwartz2008_speed_groups.csv").open(encoding="utf-8", newline="") as f:
        return {row.pop("speed_group"): {k: float(v) for k, v in row.items()} for row in csv.DictReader(f)}


def _combine(rows: dict, parts: tuple[tuple[str, str], ...], group: str) -> tuple[Array, Array]:
    mean, sd = rows[(*parts[0], group)]
    for angle_plane in parts[1:]:
        mean = mean - rows[(*angle_plane, group)][0]
    return mean, sd


def normative_curve(variable: str, speed_hat: float | None = None) -> NormativeCurve:
    """Normative mean and sd of ``variable`` (one of :data:`VARIABLES`) at dimensionless speed
    ``speed_hat`` (Schwartz et al. 2008, interpolated between speed groups), or for free speed in
    both laboratories of Pinzone et al. 2014 (their mean; the larger sd) when ``speed_hat`` is None.

    Raises:
        KeyError: an unknown variable (the message lists them).
    """
    if variable not in VARIABLES:
        raise KeyError(f"no normative variable {variable!r}; variables are {list(VARIABLES)}")
    parts = VARIABLES[variable]
    if speed_hat is None:
        rows = _rows("pinzone2014_kinematics.csv")
        curves = [_combine(rows, parts, centre) for centre in ("centreOne", "centreTwo")]
        return NormativeCurve(0.5 * (curves[0][0] + curves[1][0]), np.maximum(curves[0][1], curves[1][1]),
                              "Pinzone et al. 2014, free speed, two laboratories")
    rows = _rows("schwartz2008_kinematics.csv")
    groups = speed_groups()
    speeds = np.array([groups[g]["dimensionless_speed_mean"] for g in SPEED_GROUPS])
    k = int(np.clip(np.searchsorted(speeds, speed_hat) - 1, 0, len(speeds) - 2))
    f = float(np.clip((speed_hat - speeds[k]) / (speeds[k + 1] - speeds[k]), 0.0, 1.0))
    lo, hi = (_combine(rows, parts, SPEED_GROUPS[i]) for i in (k, k + 1))
    return NormativeCurve((1 - f) * lo[0] + f * hi[0], (1 - f) * lo[1] + f * hi[1],
                          f"Schwartz et al. 2008 at dimensionless speed {speed_hat:.3f}")


def normative_events(speed_hat: float) -> dict[str, float]:
    """Cycle events (% of the cycle: foot off, double support, ...) at ``speed_hat``, interpolated
    as :func:`normative_curve`."""
    groups = speed_groups()
    speeds = np.array([groups[g]["dimensionless_speed_mean"] for g in SPEED_GROUPS])
    keys = [k for k in groups["free"] if k.endswith("_pct")]
    return {k: float(np.interp(speed_hat, speeds, [groups[g][k] for g in SPEED_GROUPS])) for k in keys}
