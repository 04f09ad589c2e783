"""The gait lab (gait_systems.gait_lab, .normative, .gait_landmarks): angles measured as a lab would,
cycles cut at heel strikes, scores against normative data, on hand-built traces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gait_systems import normative
from gait_systems.gait_lab import (
    ProbeTrace,
    cycles,
    gait_scores,
    heel_strikes,
    lab_angles,
    mean_cycle,
    resample_cycles,
)
from gait_systems.gait_landmarks import LANDMARK_BOUNDS, landmarks, out_of_bounds, peoples_landmarks

L = 0.43  # thigh and shin


def _leg_trace(thigh_deg, knee_deg, foot_pitch_deg, heading=0.0, frames=1):
    """One-frame (or repeated) trace of a left leg with its hip at (0, 0.9, -0.09) in a walker frame turned
    ``heading``: thigh inclined forward ``thigh_deg``, knee flexed ``knee_deg``, the heel-to-toe line
    pitched ``foot_pitch_deg`` toes up; the right hip level beside it."""
    th, kn, fp = (math.radians(a) for a in (thigh_deg, knee_deg, foot_pitch_deg))
    sh = th - kn
    fwd = np.array([math.cos(heading), 0.0, -math.sin(heading)])
    right = np.array([math.sin(heading), 0.0, math.cos(heading)])
    up = np.array([0.0, 1.0, 0.0])
    hip = 0.9 * up - 0.09 * right
    knee = hip + L * (math.sin(th) * fwd - math.cos(th) * up)
    ankle = knee + L * (math.sin(sh) * fwd - math.cos(sh) * up)
    heel = ankle - 0.07 * up
    toe = heel + 0.2 * (math.cos(fp) * fwd + math.sin(fp) * up)
    joints = {"thigh.L": hip, "shin.L": knee, "foot.L": ankle, "thigh.R": hip + 0.18 * right,
              "hips": 0.9 * up}
    return ProbeTrace(dt=1 / 60, joints={k: np.tile(v, (frames, 1)) for k, v in joints.items()},
                      heel=np.tile(np.stack([heel, heel]), (frames, 1, 1)),
                      toe=np.tile(np.stack([toe, toe]), (frames, 1, 1)),
                      contact=np.ones((frames, 2), dtype=bool), heading=np.full(frames, heading))


@pytest.mark.parametrize("heading", [0.0, 1.1, -2.5])
def test_sagittal_angles_are_the_built_ones(heading) -> None:
    a = lab_angles(_leg_trace(20.0, 35.0, 10.0, heading), leg=0)
    assert a["knee_flexion"][0] == pytest.approx(35.0, abs=1e-6)
    assert a["thigh_inclination"][0] == pytest.approx(20.0, abs=1e-6)
    # the shank leans 15 deg forward over the ankle (the knee ahead of it): dorsiflexion = 15 + 10
    assert a["ankle_dorsiflexion"][0] == pytest.approx(25.0, abs=1e-6)


def test_standing_straight_reads_zero() -> None:
    a = lab_angles(_leg_trace(0.0, 0.0, 0.0), leg=0)
    for name in ("knee_flexion", "ankle_dorsiflexion", "thigh_inclination", "pelvic_obliquity",
                 "pelvic_rotation", "hip_adduction", "foot_progression"):
        assert a[name][0] == pytest.approx(0.0, abs=1e-6), name


def test_frontal_and_transverse_signs() -> None:
    tr = _leg_trace(0.0, 0.0, 0.0)
    left, right = tr.joints["thigh.L"], tr.joints["thigh.R"]
    tr.joints["thigh.L"] = left + np.array([0.02, 0.01, 0.0])  # the left hip up and forward
    a = lab_angles(tr, leg=0)
    assert a["pelvic_obliquity"][0] > 0 and a["pelvic_rotation"][0] > 0
    # with the hip up and the thigh still hanging from it, the left hip is adducted by the obliquity
    assert a["hip_adduction"][0] == pytest.approx(a["pelvic_obliquity"][0], abs=0.5)
    tr = _leg_trace(0.0, 0.0, 0.0)
    tr.toe[:, 0] = tr.heel[:, 0] + 0.2 * np.array([math.cos(0.2), 0.0, -math.sin(0.2)])  # toes out (left)
    assert lab_angles(tr, leg=0)["foot_progression"][0] == pytest.approx(-math.degrees(0.2), abs=1e-6)
    del right


def test_cycles_are_cut_at_heel_strikes() -> None:
    contact = np.array([1, 1, 0, 0, 1, 1, 1, 0, 1, 1, 0, 0, 0, 1], dtype=bool)
    assert heel_strikes(contact).tolist() == [4, 8, 13]
    assert cycles(contact) == [(4, 8), (8, 13)]
    assert cycles(contact, skip=5) == [(8, 13)]
    values = np.arange(contact.size, dtype=float)
    # each cycle resampled from its heel strike to the next, inclusive
    assert resample_cycles(values, [(4, 8)], points=5).tolist() == [[4.0, 5.0, 6.0, 7.0, 8.0]]
    assert mean_cycle(values, contact, skip=0)[0] == pytest.approx(6.0)
    with pytest.raises(ValueError, match="no whole gait cycle"):
        mean_cycle(values, np.ones(5, dtype=bool))


def test_normative_curves_follow_the_speed_groups() -> None:
    groups = normative.speed_groups()
    free = normative.normative_curve("knee_flexion", groups["free"]["dimensionless_speed_mean"])
    slow = normative.normative_curve("knee_flexion", groups["slow"]["dimensionless_speed_mean"])
    between = normative.normative_curve("knee_flexion", 0.5 * (groups["free"]["dimensionless_speed_mean"]
                                                               + groups["slow"]["dimensionless_speed_mean"]))
    assert np.allclose(between.mean, 0.5 * (free.mean + slow.mean))
    assert free.mean.shape == free.sd.shape == (51,) and np.all(free.sd > 0)
    # people's knee peaks higher in swing the faster they walk, from very slow to fast
    peaks = [normative.normative_curve("knee_flexion", groups[g]["dimensionless_speed_mean"]).mean.max()
             for g in ("very_slow", "slow", "free", "fast")]
    assert peaks == sorted(peaks)
    # beyond the groups' speeds the nearest group holds
    assert np.allclose(normative.normative_curve("knee_flexion", 5.0).mean,
                       normative.normative_curve("knee_flexion", 10.0).mean)
    # the thigh is hip flexion minus pelvic tilt: about 24 deg forward at heel strike
    assert normative.normative_curve("thigh_inclination", 0.43).mean[0] == pytest.approx(23.7, abs=1.0)
    pinzone = normative.normative_curve("knee_flexion")
    assert "Pinzone" in pinzone.source and pinzone.mean.shape == (51,)
    with pytest.raises(KeyError, match="variables are"):
        normative.normative_curve("elbow")
    assert normative.dimensionless_speed(1.3, 0.92) == pytest.approx(1.3 / math.sqrt(9.81 * 0.92))


def _walking_trace(knee_offset_deg: float, cycles_n: int = 6, frames_per_cycle: int = 60) -> ProbeTrace:
    """A left leg walking through people's free-speed knee and thigh course (shank and foot from the
    normative ankle), plus ``knee_offset_deg``, heel strike every ``frames_per_cycle`` frames."""
    ref = {n: normative.normative_curve(n, 0.43).mean for n in ("knee_flexion", "thigh_inclination",
                                                                "ankle_dorsiflexion")}
    f = cycles_n * frames_per_cycle + 1
    phase = (np.arange(f) % frames_per_cycle) / frames_per_cycle
    grid = np.linspace(0.0, 1.0, 51)
    th = np.interp(phase, grid, ref["thigh_inclination"])
    kn = np.interp(phase, grid, ref["knee_flexion"]) + knee_offset_deg
    ank = np.interp(phase, grid, ref["ankle_dorsiflexion"])
    traces = [_leg_trace(t, k, a + (t - k)) for t, k, a in zip(th, kn, ank, strict=True)]
    out = ProbeTrace(dt=1 / 60, joints={k: np.concatenate([tr.joints[k] for tr in traces])
                                        for k in traces[0].joints},
                     heel=np.concatenate([tr.heel for tr in traces]),
                     toe=np.concatenate([tr.toe for tr in traces]),
                     contact=np.zeros((f, 2), dtype=bool), heading=np.zeros(f))
    out.contact[:, 0] = phase < 0.6
    out.contact[:, 1] = ((phase + 0.5) % 1.0) < 0.6
    speed = 1.3
    out.joints["hips"] = out.joints["hips"] + np.arange(f)[:, None] * [speed / 60, 0.0, 0.0]
    return out


def test_scores_are_the_rms_difference_from_people() -> None:
    exact = gait_scores(_walking_trace(0.0), leg_length=0.92, skip_s=0.0)
    shifted = gait_scores(_walking_trace(5.0), leg_length=0.92, skip_s=0.0)
    assert exact.speed == pytest.approx(1.3, rel=1e-6)
    assert exact.scores["knee_flexion"] < 0.5 and exact.scores["thigh_inclination"] < 0.5
    assert shifted.scores["knee_flexion"] == pytest.approx(5.0, abs=0.5)
    assert exact.foot_off_pct == pytest.approx(60.0, abs=2.0)
    profile = math.sqrt(np.mean(np.square(list(shifted.scores.values()))))
    assert shifted.profile_score == pytest.approx(profile)


def test_landmarks_of_people_are_in_people_bounds() -> None:
    report = gait_scores(_walking_trace(0.0), leg_length=0.92, skip_s=0.0)
    marks = landmarks(report)
    assert set(LANDMARK_BOUNDS) <= set(marks)
    missed = out_of_bounds(marks)
    # the people's mean itself: every landmark in bounds but its toe-off ones (the trace's toe off is ours)
    assert not set(missed) - {"knee_toe_off", "ankle_toe_off"}, missed
    crouched = landmarks(gait_scores(_walking_trace(20.0), leg_length=0.92, skip_s=0.0))
    assert {"knee_heel_strike", "knee_stance_min"} <= set(out_of_bounds(crouched))


def test_peoples_own_landmarks_are_read_at_their_foot_off() -> None:
    """People's mean cycle at their foot off (59 % at free speed): its knee there, 30.9 deg, is under the
    bounds' 35-45, whatever the walk measured."""
    report = gait_scores(_walking_trace(0.0), leg_length=0.92, skip_s=0.0)
    theirs = peoples_landmarks(report)
    off = normative.normative_events(report.speed_hat)["foot_off_pct"]
    assert off == pytest.approx(59.0, abs=0.5)
    knee = report.reference["knee_flexion"].mean
    assert theirs["knee_toe_off"] == pytest.approx(np.interp(off, np.linspace(0.0, 100.0, knee.size), knee))
    assert theirs["knee_toe_off"] < LANDMARK_BOUNDS["knee_toe_off"][0]
    assert peoples_landmarks(gait_scores(_walking_trace(20.0), leg_length=0.92, skip_s=0.0)) == theirs
