"""A walk measured as a gait laboratory would, from :func:`gait_systems.probe` alone, and scored
against normative data (:mod:`gait_systems.normative`).

:class:`ProbeTrace` records a walker's probes frame by frame. :func:`lab_angles` turns them into the
seven scored angles of one leg, by the definitions of the Conventional Gait Model (degrees):

* knee flexion: the angle between thigh (hip -> knee) and shank (knee -> ankle);
* ankle dorsiflexion: the shank's forward tilt plus the heel-to-toe line's toes-up pitch (0 standing);
* thigh inclination: the thigh's angle from vertical in the walking plane, forward positive
  (scored against hip flexion minus pelvic tilt);
* pelvic obliquity (that side's hip up positive) and rotation (that side's hip forward positive),
  from the two hip joints;
* hip adduction: the thigh's inclination toward the midline in the frontal plane, against the
  pelvis (so plus the obliquity);
* foot progression: the heel-to-toe line against the walking direction, toes in positive.

The walking plane is the walker's heading. :func:`mean_cycle` cuts the trace at heel strikes by the
probe's contact flag and resamples each cycle to 51 points; :func:`gait_scores` gives each
variable's Gait Variable Score (RMS difference from the normative mean, Baker et al. 2009) and their
RMS, the Gait Profile Score; :func:`score_trace` does the same against any reference (a run's).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from gait_systems import normative
from gait_systems.normative import POINTS, VARIABLES, NormativeCurve, normative_curve

Array = np.ndarray

SIDES = ("L", "R")


@dataclass
class ProbeTrace:
    """One walker's probes over ``F`` frames (world space, metres, radians).

    Attributes:
        dt: seconds per frame.
        joints: canonical joint name -> ``(F, 3)``.
        heel, toe: ``(F, 2, 3)`` left then right.
        contact: ``(F, 2)`` bool.
        heading: ``(F,)``.
    """

    dt: float
    joints: dict[str, Array] = field(default_factory=dict)
    heel: Array = field(default_factory=lambda: np.zeros((0, 2, 3)))
    toe: Array = field(default_factory=lambda: np.zeros((0, 2, 3)))
    contact: Array = field(default_factory=lambda: np.zeros((0, 2), dtype=bool))
    heading: Array = field(default_factory=lambda: np.zeros(0))

    @classmethod
    def from_probes(cls, probes: list, dt: float) -> ProbeTrace:
        """A trace of :class:`gait_systems.WalkerProbe` snapshots taken every ``dt`` seconds."""
        names = probes[0].joints_ws.keys()
        return cls(dt=dt, joints={n: np.array([p.joints_ws[n] for p in probes]) for n in names},
                   heel=np.array([p.heel_ws for p in probes]), toe=np.array([p.toe_ws for p in probes]),
                   contact=np.array([p.contact for p in probes]),
                   heading=np.array([p.heading for p in probes]))

    @property
    def frames(self) -> int:
        """Number of frames recorded."""
        return self.heading.size

    def spans(self, leg: int = 0, skip_s: float = 2.0) -> list[tuple[int, int]]:
        """Whole cycles of ``leg`` (:func:`cycles`) that start ``skip_s`` seconds or more in."""
        return cycles(self.contact[:, leg], int(round(skip_s / self.dt)))


def _walker_axes(heading: Array) -> tuple[Array, Array]:
    """Forward and right unit vectors ``(F, 3)`` of the walking plane (heading about +Y, 0 = +X)."""
    c, s = np.cos(heading), np.sin(heading)
    forward = np.stack([c, np.zeros_like(c), -s], axis=-1)
    right = np.stack([s, np.zeros_like(c), c], axis=-1)
    return forward, right


def _dot(a: Array, b: Array) -> Array:
    return np.sum(a * b, axis=-1)


def lab_angles(trace: ProbeTrace, leg: int) -> dict[str, Array]:
    """The seven scored angles ``(F,)`` of leg ``leg`` (0 left, 1 right), degrees (module docstring)."""
    side = SIDES[leg]
    j = trace.joints
    hip, knee, ankle = j[f"thigh.{side}"], j[f"shin.{side}"], j[f"foot.{side}"]
    other_hip = j[f"thigh.{SIDES[1 - leg]}"]
    forward, right = _walker_axes(trace.heading)
    medial = right if leg == 0 else -right  # the left leg's midline lies to its right
    up = np.array([0.0, 1.0, 0.0])
    thigh, shank = knee - hip, ankle - knee
    cos_knee = _dot(thigh, shank) / (np.linalg.norm(thigh, axis=-1) * np.linalg.norm(shank, axis=-1))
    knee_flex = np.arccos(np.clip(cos_knee, -1.0, 1.0))
    thigh_incl = np.arctan2(_dot(thigh, forward), -_dot(thigh, up))
    shank_tilt = np.arctan2(-_dot(shank, forward), -_dot(shank, up))  # knee ahead of the ankle: positive
    foot = trace.toe[:, leg] - trace.heel[:, leg]
    foot_pitch = np.arctan2(_dot(foot, up), _dot(foot, forward))
    across = hip - other_hip  # from the other hip to this one: lateral for this side
    width = np.maximum(np.hypot(_dot(across, right), 1e-9), 1e-9)
    obliquity = np.arctan2(_dot(across, up), np.abs(_dot(across, right)))
    rotation = np.arctan2(_dot(across, forward), width)
    adduction = np.arctan2(_dot(thigh, medial), -_dot(thigh, up)) + obliquity
    progression = np.arctan2(_dot(foot, medial), _dot(foot, forward))
    return {name: np.degrees(v) for name, v in (
        ("knee_flexion", knee_flex), ("ankle_dorsiflexion", shank_tilt + foot_pitch),
        ("thigh_inclination", thigh_incl), ("pelvic_obliquity", obliquity), ("pelvic_rotation", rotation),
        ("hip_adduction", adduction), ("foot_progression", progression))}


def heel_strikes(contact: Array) -> Array:
    """Frame indices ``(K,)`` where ``contact`` ``(F,)`` turns True (a heel strike)."""
    c = np.asarray(contact, dtype=bool)
    return np.nonzero(c[1:] & ~c[:-1])[0] + 1


def cycles(contact: Array, skip: int = 0) -> list[tuple[int, int]]:
    """Frame spans ``[a, b)`` from one heel strike to the next, those starting at or after ``skip``."""
    strikes = heel_strikes(contact)
    strikes = strikes[strikes >= skip]
    return list(zip(strikes[:-1], strikes[1:], strict=True))


def resample_cycles(values: Array, spans: list[tuple[int, int]], points: int = POINTS) -> Array:
    """``(cycles, points)``: ``values`` ``(F,)`` over each span, from its heel strike to the next
    (inclusive), resampled at 0 .. 100 %."""
    grid = np.linspace(0.0, 1.0, points)
    return np.array([np.interp(grid, np.linspace(0.0, 1.0, b - a + 1), values[a:b + 1]) for a, b in spans])


def mean_cycle(values: Array, contact: Array, skip: int = 0) -> Array:
    """The mean ``(51,)`` of ``values`` ``(F,)`` over the cycles of :func:`cycles`.

    Raises:
        ValueError: fewer than one whole cycle after ``skip``.
    """
    spans = cycles(contact, skip)
    if not spans:
        raise ValueError("mean_cycle: no whole gait cycle (heel strike to heel strike) in the trace")
    return resample_cycles(values, spans).mean(axis=0)


@dataclass(frozen=True)
class LabReport:
    """One leg's mean cycles, their normative references and scores (degrees).

    Attributes:
        speed: measured walking speed, m/s; speed_hat: dimensionless (``v / sqrt(g L)``).
        cycles: whole cycles averaged.
        curves: variable -> mean cycle ``(51,)``.
        reference: variable -> :class:`gait_systems.normative.NormativeCurve`.
        scores: variable -> Gait Variable Score; ``profile_score``: their RMS (Gait Profile Score).
        foot_off_pct: mean toe off, % of the cycle.
    """

    speed: float
    speed_hat: float
    cycles: int
    curves: dict[str, Array]
    reference: dict[str, NormativeCurve]
    scores: dict[str, float]
    profile_score: float
    foot_off_pct: float


def walking_speed(trace: ProbeTrace, spans: list[tuple[int, int]]) -> float:
    """Mean horizontal speed (m/s) of the hips over the whole cycles ``spans``."""
    hips = trace.joints["hips"]
    a, b = spans[0][0], spans[-1][1]
    d = hips[b] - hips[a]
    return float(np.hypot(d[0], d[2]) / ((b - a) * trace.dt))


def score_trace(trace: ProbeTrace, leg_length: float,
                references: Callable[[float], dict[str, NormativeCurve]], leg: int = 0,
                skip_s: float = 2.0, what: str = "gait_scores") -> LabReport:
    """Score leg ``leg`` of ``trace`` against ``references(speed_hat)`` (variable -> people's curve, at the
    trace's own dimensionless speed): each variable's mean cycle from contact to contact, its Gait
    Variable Score and their RMS. :func:`gait_scores` (a walk) and
    :func:`gait_systems.run_scores.run_scores` (a run) are this with their references.

    Raises:
        ValueError: no whole cycle after ``skip_s`` (the message starts with ``what``).
    """
    contact = trace.contact[:, leg]
    spans = trace.spans(leg, skip_s)
    if not spans:
        raise ValueError(f"{what}: no whole gait cycle after the skipped start")
    speed = walking_speed(trace, spans)
    speed_hat = normative.dimensionless_speed(speed, leg_length)
    angles = lab_angles(trace, leg)
    reference = references(speed_hat)
    curves = {name: resample_cycles(angles[name], spans).mean(axis=0) for name in reference}
    scores = {name: float(np.sqrt(np.mean((curves[name] - reference[name].mean) ** 2))) for name in reference}
    offs = [np.argmax(~contact[a:b]) / (b - a) * 100.0 for a, b in spans]
    return LabReport(speed, speed_hat, len(spans), curves, reference, scores,
                     float(np.sqrt(np.mean(np.square(list(scores.values()))))), float(np.mean(offs)))


def gait_scores(trace: ProbeTrace, leg_length: float, leg: int = 0, skip_s: float = 2.0,
                speed_matched: bool = True) -> LabReport:
    """Score leg ``leg`` of ``trace`` against normative data at its own dimensionless speed.

    Args:
        trace: the walker's probes (a level, straight walk).
        leg_length: the walker's standing hip-joint height above its soles, m (the speed's scale).
        leg: 0 left, 1 right.
        skip_s: seconds at the start left out (gait initiation).
        speed_matched: Schwartz et al. 2008 at the measured speed; else Pinzone et al. 2014 (free speed).
    """
    return score_trace(trace, leg_length, lambda speed_hat: {
        name: normative_curve(name, speed_hat if speed_matched else None) for name in VARIABLES}, leg, skip_s)
