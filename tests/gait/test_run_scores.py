"""Running scored against people's running curves (issue 22 item 2): the derived table is the data set's
(46 runners at 2.5 m/s, 51 points a cycle, people's landmarks where running studies put them), and a run
measured from :func:`gait_systems.probe` alone scores at most what it does today (a deterministic
simulation; the bounds are today's scores plus a margin, so a change that moves the run away from people's
curves fails here)."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems.gait_lab import ProbeTrace, lab_angles
from gait_systems.params import GaitParams
from gait_systems.rig import build_gait_rig
from gait_systems.run_landmarks import RUN_BOUNDS, running_landmarks
from gait_systems.run_scores import RUN_VARIABLES, reference_speed, run_scores, running_curve

from .conftest import canonical_model
from .test_gait_lab import _leg_trace

SECONDS = 7.0
"""Simulated seconds at 60 Hz; the first 2 s are left out (as the report does)."""

SCORE_BOUNDS: dict[float, dict[str, float]] = {
    2.5: {"knee_flexion": 18.4, "ankle_dorsiflexion": 10.4, "thigh_inclination": 15.2, "profile": 15.0},
    3.5: {"knee_flexion": 11.4, "ankle_dorsiflexion": 10.1, "thigh_inclination": 13.7, "profile": 11.8},
}
"""Speed (m/s) -> the most each Gait Variable Score (degrees) and their RMS may be: today's (17.7, 9.7,
14.4, 14.3 at 2.5 m/s; 10.7, 9.3, 12.9, 11.1 at 3.5 m/s) plus 0.7-0.8 degrees. Before the run's heel rose
from the push-off's start, at 14 % of the cycle (the stance ankle's peak 32.3 -> 28.3 deg at 3.5 m/s):
17.3, 9.0, 14.7, 14.1 and 10.1, 9.7, 13.3, 11.1; before the swing's terrain check followed the toes' tips
(which went 1.6 mm into the ground just after toe off; keeping them out raises the early swing, and the
knee with it) and the swing foot pitched -0.85 / 0.8: 15.3, 11.4, 13.8, 13.6 and 9.3, 12.1, 13.3, 11.7;
with the walk's swing foot pitch handles: 16.0, 17.5, 14.5, 16.1 and 10.9, 19.8, 13.7, 15.3; before
``for_speed`` derived the presets' heel kick: 20.2, 21.2, 18.0, 19.8 and 17.2, 23.4, 16.4, 19.3."""


SPRINT_STEP_MAX = 15.0
"""Degrees a 60 Hz frame no sagittal joint of the sprint may turn."""

PRESET_PROFILE = {"jog": 12.2, "run": 11.8, "sprint": 19.6}
"""The most each running preset's three scores' RMS may be: today's (11.5, 11.0, 18.8) plus 0.7-0.8 deg
(14.2 the jog's before its hips passed 12 cm beyond the heel at mid-stance; before the run's heel
rose from the push-off's start: 14.1, 11.1; the sprint's 18.7 before its pelvis
travel came into people's range; before the tips were followed and the
run's swing foot pitched -0.85 / 0.8: 13.7, 11.6, 18.7; with the walk's swing foot pitch handles 16.4,
15.2, 22.5; with the derived heel kick, and the sprint with the run's shape row: 19.9 at 2.5 m/s, 19.3,
26.8)."""

SWING_ANKLE_MAX = 20.0
"""Degrees the swing ankle may dorsiflex at most (people's peak 10-20; with the walk's swing foot pitch
handles the presets' reached 25-46)."""


def test_the_running_table_is_the_data_sets_people() -> None:
    assert reference_speed() == pytest.approx(2.5, abs=0.01)
    knee, ankle, thigh = (running_curve(n) for n in RUN_VARIABLES)
    for curve in (knee, ankle, thigh):
        assert curve.mean.shape == curve.sd.shape == (51,) and np.all(curve.sd > 0)
        assert "46 runners" in curve.source
    lo, hi = RUN_BOUNDS["knee_contact_deg"]
    assert lo <= knee.mean[0] <= hi
    stance_peak, swing_peak = knee.mean[:20].max(), knee.mean[20:].max()
    assert RUN_BOUNDS["knee_stance_peak_deg"][0] <= stance_peak <= RUN_BOUNDS["knee_stance_peak_deg"][1]
    assert RUN_BOUNDS["knee_swing_peak_deg"][0] <= swing_peak <= RUN_BOUNDS["knee_swing_peak_deg"][1]
    assert 55 <= 2 * int(np.argmax(knee.mean)) <= 80  # the swing peak past mid-cycle
    assert RUN_BOUNDS["ankle_stance_dorsiflexion_peak_deg"][0] <= ankle.mean[:20].max() <= 30.0
    assert ankle.mean[18:30].min() < -10.0  # plantarflexed after toe off
    assert thigh.mean[:5].mean() > 15.0  # flexed at the landing
    assert thigh.mean[15:25].min() < -5.0  # extended at the push off
    with pytest.raises(KeyError, match="pelvic_rotation"):
        running_curve("pelvic_rotation")


def _people_trace(knee_offset_deg: float, cycles_n: int = 6, frames: int = 43) -> ProbeTrace:
    """A left leg running through people's knee, thigh and ankle curves (plus ``knee_offset_deg`` at the
    knee), landing every ``frames`` frames (167 steps/min), on the ground 36 % of the cycle, at 3 m/s."""
    ref = {n: running_curve(n).mean for n in RUN_VARIABLES}
    f = cycles_n * frames + 1
    phase = (np.arange(f) % frames) / frames
    grid = np.linspace(0.0, 1.0, 51)
    th, kn, ank = (np.interp(phase, grid, ref[n]) for n in ("thigh_inclination", "knee_flexion",
                                                           "ankle_dorsiflexion"))
    kn = kn + knee_offset_deg
    legs = [_leg_trace(t, k, a + t - k) for t, k, a in zip(th, kn, ank, strict=True)]
    joints = {k: np.concatenate([tr.joints[k] for tr in legs]) for k in legs[0].joints}
    out = ProbeTrace(dt=1 / 60, joints=joints, **{n: np.concatenate([getattr(tr, n) for tr in legs])
                                                  for n in ("heel", "toe", "contact", "heading")})
    out.contact[:, 0] = phase < 0.36
    out.contact[:, 1] = ((phase + 0.5) % 1.0) < 0.36
    out.joints["hips"] = out.joints["hips"] + np.arange(f)[:, None] * [3.0 / 60, 0.0, 0.0]
    return out


def test_people_score_zero_and_an_offset_scores_itself() -> None:
    exact = run_scores(_people_trace(0.0), leg_length=0.92, skip_s=0.0)
    shifted = run_scores(_people_trace(6.0), leg_length=0.92, skip_s=0.0)
    assert exact.speed == pytest.approx(3.0, rel=1e-6) and exact.cycles == 5
    assert max(exact.scores.values()) < 1.0  # resampling a 43-frame cycle to 51 points
    assert shifted.scores["knee_flexion"] == pytest.approx(6.0, abs=0.6)
    assert shifted.scores["ankle_dorsiflexion"] < 1.0 and shifted.scores["thigh_inclination"] < 1.0
    assert exact.foot_off_pct == pytest.approx(36.0, abs=2.5)
    with pytest.raises(ValueError, match="run_scores: no whole"):
        run_scores(_people_trace(0.0, cycles_n=1), leg_length=0.92, skip_s=0.0)


def _trace(params: GaitParams) -> ProbeTrace:
    name = f"run-scores-{params.speed}"
    esper.switch_world(name)
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(), params)
    probes = []
    for _ in range(int(SECONDS * 60)):
        esper.process(1 / 60)
        probes.append(gs.probe(entity))
    esper.switch_world("default")
    esper.delete_world(name)
    return ProbeTrace.from_probes(probes, 1 / 60)


@pytest.mark.parametrize("speed", sorted(SCORE_BOUNDS))
def test_a_run_scores_within_todays_bounds(speed: float) -> None:
    report = run_scores(_trace(GaitParams.for_speed(speed)), build_gait_rig(canonical_model()).hip_height)
    assert report.speed == pytest.approx(speed, rel=0.03) and report.cycles >= 5
    assert set(report.scores) == set(RUN_VARIABLES)
    bounds = SCORE_BOUNDS[speed]
    for name, score in report.scores.items():
        assert 0.0 < score <= bounds[name], (name, score)
        rms = np.sqrt(np.mean((report.curves[name] - report.reference[name].mean) ** 2))
        assert score == pytest.approx(rms)
    assert report.profile_score <= bounds["profile"]
    assert RUN_BOUNDS["stance_pct"][0] <= report.foot_off_pct <= RUN_BOUNDS["stance_pct"][1]


def test_the_sprint_lands_and_pushes_off_in_peoples_ranges() -> None:
    """The sprint preset (4.5 m/s, the sprint's own table and shape row, a stance knee of 40.5 deg, the hips
    20 cm past the heel at mid-stance): the knee lands 10-25 deg bent (21.6 today) and peaks 35-50 in stance
    (48.6), the ankle dorsiflexes 15-30 deg in stance (28.5), the pelvis travels 5-10 cm (5.2) and no sagittal
    joint turns 15 deg in a 60 Hz frame (13.3). With the run's row and the derived stance knee (46) it landed
    at 27.6 deg, dorsiflexed 33.0 and turned the knee 17.2 deg a frame; with a stance knee of 42, the hips
    the derived 18 cm past the heel and the foot flat to 14 % of the cycle it travelled 4.5 cm: the flight's
    top is as high as the landing leg reaches, and the heel landing 2 cm nearer the hips lets it reach
    higher."""
    trace = _trace(gs.run_presets["sprint"])
    marks = running_landmarks(trace)
    assert marks["speed_m_s"] == pytest.approx(4.5, rel=0.03)
    for key in ("knee_contact_deg", "knee_stance_peak_deg", "knee_swing_peak_deg",
                "ankle_stance_dorsiflexion_peak_deg", "flights_per_cycle", "pelvis_travel_cm"):
        lo, hi = RUN_BOUNDS[key]
        assert lo <= marks[key] <= hi, (key, marks[key])
    settled = int(round(1.5 * 60))
    for leg in (0, 1):
        angles = lab_angles(trace, leg)
        for name in RUN_VARIABLES:
            assert np.abs(np.diff(angles[name][settled:])).max() < SPRINT_STEP_MAX, (leg, name)


@pytest.mark.parametrize("name", sorted(PRESET_PROFILE))
def test_the_running_presets_score_within_todays_bounds(name: str) -> None:
    """Each preset's RMS within today's bound, its swing ankle within people's peak and its stance ankle and
    knee peaks and pelvis travel in people's ranges (jog / run / sprint: ankle 24.2 / 28.3 / 28.5 deg, knee
    47.5 / 48.4 / 48.6, travel 6.2 / 5.4 / 5.2 cm; the run's ankle was 32.3 with its foot flat to 17 % of the
    cycle, the jog's travel 4.2 with its hips 7.9 cm beyond the heel at mid-stance, not 12)."""
    trace = _trace(gs.run_presets[name])
    report = run_scores(trace, build_gait_rig(canonical_model()).hip_height)
    assert report.profile_score <= PRESET_PROFILE[name], report.scores
    marks = running_landmarks(trace)
    for key in ("ankle_stance_dorsiflexion_peak_deg", "knee_stance_peak_deg", "pelvis_travel_cm"):
        lo, hi = RUN_BOUNDS[key]
        assert lo <= marks[key] <= hi, (key, marks[key])
    settled = int(round(2.0 * 60))
    for leg in (0, 1):
        swing = ~trace.contact[settled:, leg]
        ankle = lab_angles(trace, leg)["ankle_dorsiflexion"][settled:]
        assert ankle[swing].max() <= SWING_ANKLE_MAX, (leg, ankle[swing].max())
