"""A runner's landmarks, as running studies report them, and people's ranges (issue 22 item 2).

From a :class:`gait_systems.gait_lab.ProbeTrace` of a straight run on level ground: each foot's share of
the cycle on the ground, the flights, the step rate, the knee at contact and its stance and swing peaks,
the ankle's stance dorsiflexion peak, the pelvis's vertical travel and where in the stance it is lowest
(the lab's angles, :func:`gait_systems.gait_lab.lab_angles`). :data:`RUN_BOUNDS` are people's at 2.5-4.5
m/s (Novacheck 1998, Gait & Posture 7:77-95; Fukuchi, Fukuchi & Duarte 2017, PeerJ 5:e3298).
"""

from __future__ import annotations

import numpy as np

from gait_systems.gait_lab import ProbeTrace, lab_angles
from gait_systems.gait_landmarks import pelvis_travel

Array = np.ndarray

RUN_BOUNDS: dict[str, tuple[float, float]] = {
    "stance_pct": (30.0, 42.0),
    "flights_per_cycle": (2.0, 2.0),
    "double_support_pct": (0.0, 0.0),
    "steps_per_min": (150.0, 190.0),
    "knee_contact_deg": (10.0, 25.0),
    "knee_stance_peak_deg": (35.0, 50.0),
    "knee_swing_peak_deg": (80.0, 130.0),
    "ankle_stance_dorsiflexion_peak_deg": (15.0, 30.0),
    "pelvis_travel_cm": (5.0, 10.0),
    "pelvis_lowest_pct_of_stance": (30.0, 70.0),
}
"""People's running landmarks at 2.5-4.5 m/s (the module docstring's sources, as issue 22 gives them)."""


def running_landmarks(trace: ProbeTrace, leg: int = 0, skip_s: float = 2.0) -> dict[str, float]:
    """The landmarks of :data:`RUN_BOUNDS` (medians over the whole cycles of ``leg`` after ``skip_s``), and
    ``speed_m_s``.

    Raises:
        ValueError: no whole cycle after ``skip_s``.
    """
    spans = trace.spans(leg, skip_s)
    if not spans:
        raise ValueError("running_landmarks: no whole cycle (contact to contact) after the skipped start")
    angles = lab_angles(trace, leg)
    knee, ankle = angles["knee_flexion"], angles["ankle_dorsiflexion"]
    contact, y = trace.contact, trace.joints["hips"][:, 1]
    rows: dict[str, list[float]] = {k: [] for k in RUN_BOUNDS}
    for a, b in spans:
        mine, both, none = contact[a:b, leg], contact[a:b].all(axis=1), ~contact[a:b].any(axis=1)
        stance = np.nonzero(mine)[0]
        rows["stance_pct"].append(100.0 * mine.mean())
        rows["flights_per_cycle"].append(float(np.count_nonzero(np.diff(none.astype(int)) == 1) + none[0]))
        rows["double_support_pct"].append(100.0 * both.mean())
        rows["steps_per_min"].append(2.0 * 60.0 / ((b - a) * trace.dt))
        rows["knee_contact_deg"].append(float(knee[a]))
        rows["knee_stance_peak_deg"].append(float(knee[a:b][mine].max()))
        rows["knee_swing_peak_deg"].append(float(knee[a:b][~mine].max()))
        rows["ankle_stance_dorsiflexion_peak_deg"].append(float(ankle[a:b][mine].max()))
        rows["pelvis_lowest_pct_of_stance"].append(100.0 * np.argmin(y[a + stance]) / max(stance.size - 1, 1))
    out = {k: float(np.median(v)) for k, v in rows.items() if v}
    out["pelvis_travel_cm"] = 100.0 * pelvis_travel(trace, leg, skip_s)
    hips = trace.joints["hips"]
    a, b = spans[0][0], spans[-1][1]
    out["speed_m_s"] = float(np.hypot(*(hips[b] - hips[a])[::2]) / ((b - a) * trace.dt))
    return out


def out_of_bounds(marks: dict[str, float]) -> dict[str, tuple[float, tuple[float, float]]]:
    """Landmarks of ``marks`` outside :data:`RUN_BOUNDS`: name -> (value, bounds)."""
    return {k: (marks[k], b) for k, b in RUN_BOUNDS.items() if k in marks and not b[0] <= marks[k] <= b[1]}
