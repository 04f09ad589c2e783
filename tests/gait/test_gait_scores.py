"""The walk scored against people (issue 16): Gait Variable Scores from the public probe.

The simulation is deterministic, so these are tests, not benchmarks. The frontal and transverse bounds
are the issue's (people's own variation); the sagittal ones are the issue's goal of 5 degrees, which
every walk here meets, and today's figures with under a degree of room for the slow and free walks'
knees, a guard against the walk getting further from people (the README's "How close to people" table
has today's figures, and ``python -m game_demo.report --presets stroll,normal,brisk`` draws them).
"""

from __future__ import annotations

import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems.gait_lab import gait_scores
from gait_systems.normative import VARIABLES
from gait_systems.rig import build_gait_rig
from game_demo.report import lab_figures, simulate

SECONDS = 14.0
WALKS = {**{name: gs.presets[name] for name in ("stroll", "normal", "brisk")},
         **{f"v{v}": gs.GaitParams.for_speed(v) for v in (0.8, 1.1, 1.4, 1.7)}}

SAGITTAL_MOST = {"knee_flexion": 5.0, "ankle_dorsiflexion": 5.0, "thigh_inclination": 5.0}
"""Largest sagittal Gait Variable Score of any walk and either leg, degrees: the issue's 5 (today's worst
over these 14 s: the knee 4.9, ``brisk``'s, the ankle 4.4, ``brisk``'s, the thigh 4.3, ``brisk``'s). Before
the level walk's fit (:data:`gait_systems.kernels.gait_shape.LEVEL_FIT`) they were 8.2, 5.1 and 5.4; with
its first values, 5.9, 5.1 and 4.6 (the trailing leg's reach checked from 0.44 of the cycle at the heel's
floor, :func:`gait_systems.kernels.reach.trailing_heel_off`)."""
KNEE_MOST = {"stroll": 4.6, "v0.8": 4.6, "normal": 3.5, "v1.1": 3.0, "v1.4": 3.5}
"""Largest knee Gait Variable Score of the slow and free walks, either leg (today's 4.1, 4.1, 2.9, 2.4 and
2.9; 7.4, 7.4, 7.1, 6.7 and 6.7 before the level walk's fit)."""
OTHER_MOST = 4.0
"""Largest frontal or transverse Gait Variable Score (the issue's bound; today's worst 3.6)."""
PROFILE_MOST = 4.0
"""Largest Gait Profile Score, the RMS of the seven (today's worst 3.4, ``stroll``'s and ``brisk``'s; 4.6
before the level walk's fit)."""

STRIKE_MOST = 10.5
"""Largest knee flexion at heel strike of either leg, degrees (people's: at most 8; the slow walks struck
at 26 and ``normal``'s right leg at 18 before the double-support key moved back for the landing leg,
:func:`gait_systems.kernels.reach.strike_limit_x`; today's 6.6-9.8, 8-13 before the level walk's fit)."""


@pytest.fixture(scope="module")
def both_legs(adult_character) -> dict[str, tuple[dict[str, float], dict[str, float]]]:
    """Each walk's lab figures of its left and its right leg (a lab scores both sides: a walk may limp)."""
    terrain = flat_profile()
    rig = build_gait_rig(adult_character)
    _, traces = simulate(adult_character, WALKS, terrain, SECONDS)
    return {label: tuple(lab_figures(gait_scores(trace, rig.hip_height, leg=leg), trace, terrain)
                         for leg in (0, 1))
            for label, trace in traces.items()}


@pytest.fixture(scope="module")
def figures(both_legs) -> dict[str, dict[str, float]]:
    """The left leg's figures of each walk."""
    return {label: legs[0] for label, legs in both_legs.items()}


@pytest.mark.parametrize("label", WALKS)
def test_gait_variable_scores_are_bounded(both_legs, label) -> None:
    for side, f in zip("LR", both_legs[label], strict=True):
        for name in VARIABLES:
            most = KNEE_MOST.get(label, SAGITTAL_MOST[name]) if name == "knee_flexion" \
                else SAGITTAL_MOST.get(name, OTHER_MOST)
            score = f[f"gvs_{name}"]
            assert score <= most, f"{label} {side}: {name} scores {score:.1f} deg (> {most})"
        assert f["gait_profile_score"] <= PROFILE_MOST, \
            f"{label} {side}: profile score {f['gait_profile_score']:.1f}"


@pytest.mark.parametrize("label", WALKS)
def test_both_legs_strike_nearly_straight(both_legs, label) -> None:
    """Both legs land with the knee nearly straight, the slow walks' short steps too."""
    for side, f in zip("LR", both_legs[label], strict=True):
        assert f["knee_heel_strike"] <= STRIKE_MOST, \
            f"{label} {side}: the knee strikes at {f['knee_heel_strike']:.1f} deg"


def test_scores_are_measured_at_each_walks_own_speed(figures) -> None:
    """The lab's speed is the probe's, and the walks keep their order of speed."""
    speeds = [figures[f"v{v}"]["speed_m_s"] for v in (0.8, 1.1, 1.4, 1.7)]
    assert speeds == sorted(speeds)
    assert all(abs(s - v) < 0.1 * v for s, v in zip(speeds, (0.8, 1.1, 1.4, 1.7), strict=True)), speeds


@pytest.mark.parametrize("label", WALKS)
def test_the_swing_knee_and_toes_stay_near_peoples(figures, label) -> None:
    """The swing knee peaks within people's 55-65 deg (a degree over) and the toes clear level ground
    at mid-swing by people's 1-2.5 cm (the first natural walk: 71 deg and 5.4 cm, its foot held high and
    toes up through mid-swing; then 61-66 deg and 3 cm; today's 55-65 deg, 1.5 cm)."""
    f = figures[label]
    assert f["knee_swing_peak"] <= 66.0, f"{label}: swing knee peak {f['knee_swing_peak']:.1f} deg"
    assert 1.0 <= f["mid_swing_toe_clearance_cm"] <= 2.5, \
        f"{label}: toes {f['mid_swing_toe_clearance_cm']:.1f} cm over the ground at mid-swing"
