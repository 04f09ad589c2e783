"""Landmarks of a lab-measured walk (:mod:`gait_systems.gait_lab`): the values clinicians read off the
mean cycle, and the whole body's measures the curves do not show (pelvis travel, toe clearance).

The bounds the walk is held to (issue 16, from the normative literature) are :data:`LANDMARK_BOUNDS`;
:func:`landmarks` measures them, :func:`out_of_bounds` lists the ones a walk misses.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from gait_systems.gait_lab import LabReport, ProbeTrace
from gait_systems.normative import normative_events

Array = np.ndarray

LANDMARK_BOUNDS: dict[str, tuple[float, float]] = {
    "knee_heel_strike": (-5.0, 8.0),
    "knee_loading_peak": (12.0, 25.0),
    "knee_loading_peak_pct": (8.0, 16.0),
    "knee_stance_min": (-5.0, 10.0),
    "knee_toe_off": (35.0, 45.0),
    "knee_swing_peak": (55.0, 65.0),
    "knee_swing_peak_pct": (68.0, 76.0),
    "knee_before_contact": (-5.0, 10.0),
    "ankle_heel_strike": (-5.0, 5.0),
    "ankle_dorsiflexion_peak": (8.0, 15.0),
    "ankle_dorsiflexion_peak_pct": (40.0, 50.0),
    "ankle_toe_off": (-22.0, -12.0),
}
"""Landmark -> (low, high) of people's (degrees, % of the cycle), for the three speeds of free walking:
knee at most 8 deg at heel strike, a loading-response peak of 12-25 deg at 8-16 %, at most 10 deg at its
mid/late-stance minimum, 35-45 at toe off, a swing peak of 55-65 deg at 68-76 % and back under 10 before
the next contact; ankle near 0 at contact, a dorsiflexion peak of 8-15 deg at 40-50 %, 12-22 deg plantar
flexion at toe off (Perry; Schwartz et al. 2008)."""


def _pct(i: int, points: int) -> float:
    return 100.0 * i / (points - 1)


def landmarks(report: LabReport) -> dict[str, float]:
    """The landmarks of :data:`LANDMARK_BOUNDS` read off ``report``'s mean knee and ankle cycles, plus
    ``ankle_loading_min`` (the least ankle angle in loading response, plantar flexion negative)."""
    knee, ankle = report.curves["knee_flexion"], report.curves["ankle_dorsiflexion"]
    n = knee.size
    pct = np.linspace(0.0, 100.0, n)
    off = report.foot_off_pct
    in_ = lambda lo, hi: (pct >= lo) & (pct <= hi)  # noqa: E731
    loading = in_(0.0, 20.0)
    k_lr = int(np.argmax(np.where(loading, knee, -np.inf)))
    stance_late = in_(20.0, off - 5.0)
    swing = in_(off, 100.0)
    k_sw = int(np.argmax(np.where(swing, knee, -np.inf)))
    a_peak = int(np.argmax(np.where(in_(20.0, off), ankle, -np.inf)))
    return {
        "knee_heel_strike": float(knee[0]),
        "knee_loading_peak": float(knee[k_lr]),
        "knee_loading_peak_pct": _pct(k_lr, n),
        "knee_stance_min": float(knee[stance_late].min()),
        "knee_toe_off": float(np.interp(off, pct, knee)),
        "knee_swing_peak": float(knee[k_sw]),
        "knee_swing_peak_pct": _pct(k_sw, n),
        "knee_before_contact": float(knee[in_(90.0, 100.0)].min()),
        "ankle_heel_strike": float(ankle[0]),
        "ankle_loading_min": float(ankle[loading].min()),
        "ankle_dorsiflexion_peak": float(ankle[a_peak]),
        "ankle_dorsiflexion_peak_pct": _pct(a_peak, n),
        "ankle_toe_off": float(np.interp(off, pct, ankle)),
    }


def peoples_landmarks(report: LabReport) -> dict[str, float]:
    """:func:`landmarks` of people's own mean cycles, ``report``'s references, read at people's foot off
    at its speed (:func:`gait_systems.normative.normative_events`): the normative mean, which the Gait
    Variable Scores pull the walk toward, misses some of :data:`LANDMARK_BOUNDS` itself (Schwartz et al.
    2008's mean knee at their foot off: 34.7 / 30.9 / 29.5 deg at slow / free / fast speed, the bounds'
    35-45; the free mean ankle -10.3, the bounds' -12 to -22), so a walk on the mean misses them too."""
    curves = {name: report.reference[name].mean for name in ("knee_flexion", "ankle_dorsiflexion")}
    off = normative_events(report.speed_hat)["foot_off_pct"]
    return landmarks(replace(report, curves=curves, foot_off_pct=off))


def out_of_bounds(marks: dict[str, float]) -> dict[str, tuple[float, tuple[float, float]]]:
    """Landmarks of ``marks`` outside :data:`LANDMARK_BOUNDS`: name -> (value, bounds)."""
    return {k: (marks[k], b) for k, b in LANDMARK_BOUNDS.items() if not b[0] <= marks[k] <= b[1]}


def pelvis_travel(trace: ProbeTrace, leg: int = 0, skip_s: float = 2.0) -> float:
    """Median peak-to-peak vertical travel (m) of the hips over the whole cycles of ``leg``."""
    y = trace.joints["hips"][:, 1]
    return float(np.median([np.ptp(y[a:b + 1]) for a, b in trace.spans(leg, skip_s)]))


def thigh_range(report: LabReport) -> float:
    """Range (degrees) of the mean thigh inclination over the cycle."""
    return float(np.ptp(report.curves["thigh_inclination"]))


def mid_swing_toe_clearance(trace: ProbeTrace, ground, leg: int = 0, skip_s: float = 2.0,
                            window: tuple[float, float] = (0.3, 0.7)) -> float:
    """Median over cycles of the least height (m) of ``leg``'s toe point over the ground ``ground``
    (a terrain with ``height(x, z)``) within ``window`` of the swing (as shares of it): the minimum toe
    clearance gait labs report at mid-swing (Winter 1992: 1.3 cm)."""
    contact = trace.contact[:, leg]
    toe = trace.toe[:, leg]
    out = []
    for a, b in trace.spans(leg, skip_s):
        swing = np.nonzero(~contact[a:b])[0]
        if swing.size < 3:
            continue
        s0, s1 = a + swing[0], a + swing[-1]
        lo, hi = s0 + int(window[0] * (s1 - s0)), s0 + int(np.ceil(window[1] * (s1 - s0)))
        pts = toe[lo:hi + 1]
        out.append(float(np.min(pts[:, 1] - ground.height(pts[:, 0], pts[:, 2]))))
    return float(np.median(out))
