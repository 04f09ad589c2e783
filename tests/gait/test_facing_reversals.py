"""Issue 23 item 1: a walker facing apart from its travel changes direction without a jump.

Walking with a facing, a new intent can reverse the travel (back off from walking ahead, side-step the
other way) or stop it with the facing turned round. The velocity blends through the speeds between
(``travel.blend_velocity``); as it passes near zero its direction swung up to 0.9 rad in a frame, and the
pelvis keys, interpolated along the travel, moved the hips 7-9 cm in a frame and a knee 13.9-24.6
degrees (``python -m benchmarks.random_intents``: 4 walker-frames of 35,980 at 10 degrees or more, none
now, 9.6 at the most). The walking heading now turns at most ``travel.TRAVEL_TURN_RATE``: the hips move at
most :data:`HIPS_STEP_MAX` a frame and the joints keep the walking bound.
"""

from __future__ import annotations

import math

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems import metrics
from gait_systems.recording import record_walk

from .test_measures import JUMP_MAX, SLIP_MAX

HIPS_STEP_MAX = 0.025
"""Largest move of the hips (m) in a 60 Hz frame from the second intent on: 1.5 m/s, three times the
fastest speed asked here (2.0 cm at the most, slant to slant; 2.8 side-stepping the other way and 5.9
slant to slant before the heading's turn was bounded)."""

ASK_S, SECONDS = 1.5, 5.0
"""When the second intent comes, and the run's length (s)."""

CASES = {  # (first heading, facing, speed), (second heading, facing, speed): radians, m/s
    "back off": ((0.0, 0.0, 0.5), (math.pi, 0.0, 0.5)),
    "stop facing round": ((0.0, 0.0, 0.5), (-1.13, math.pi, 0.0)),
    "slow, wheel round": ((0.0, 0.0, 0.5), (2.0, 0.5, 0.3)),
    "side step the other way": ((math.pi / 2, 0.0, 0.5), (-math.pi / 2, 0.0, 0.5)),
    "slant to slant": ((0.8, 0.0, 0.5), (-2.4, 0.0, 0.5)),
}


@pytest.fixture(scope="module")
def reversals(adult_character):
    """The recording of one walker per case on flat ground (lanes 3 m apart), ``CASES``' order."""
    esper.switch_world("facing-reversals")
    gs.install_gait_systems(flat_profile())
    intents = []
    for k, (first, second) in enumerate(CASES.values()):
        e = gs.spawn_walker(adult_character, gs.presets["normal"], position=(0.0, 3.0 * k))
        intents.append((gs.WalkIntent(speed=first[2], heading=first[0], facing=first[1]), second))
        esper.add_component(e, intents[-1][0])

    def ask(i: int) -> None:
        if i == int(ASK_S * 60):
            for intent, (heading, facing, speed) in intents:
                intent.heading, intent.facing, intent.speed = heading, facing, speed

    rec = record_walk(int(SECONDS * 60), on_frame=ask)
    esper.switch_world("default")
    esper.delete_world("facing-reversals")
    return rec


@pytest.mark.parametrize("case", range(len(CASES)), ids=list(CASES))
def test_a_reversing_walker_keeps_its_hips_and_joints_smooth(reversals, case: int) -> None:
    """From the second intent on (the first frames' hips move from where the walker was spawned)."""
    ask = int(ASK_S * 60)
    hips = reversals.joints_ws[ask - 1:, case, 0]
    moves = np.linalg.norm(np.diff(hips, axis=0), axis=-1)
    steps = metrics.joint_angle_steps(reversals)[ask - 1:, case].max()
    assert moves.max() < HIPS_STEP_MAX, f"hips moved {moves.max():.3f} m in frame {ask + int(moves.argmax())}"
    assert steps < JUMP_MAX, f"a joint turned {np.degrees(steps):.1f} degrees in a frame"


def test_reversing_walkers_do_not_slide(reversals) -> None:
    assert metrics.planted_slip(reversals).max() < SLIP_MAX


def test_a_reversing_walker_goes_its_new_way(reversals) -> None:
    """Over the last second each walker moves along its second intent's heading at about its speed
    (standing where the speed is 0)."""
    last = reversals.joints_ws[-60:, :, 0, ::2]
    for case, (_, (heading, _, speed)) in enumerate(CASES.values()):
        d = last[-1, case] - last[0, case]
        if speed == 0.0:
            assert np.hypot(*d) < 0.05, f"{list(CASES)[case]}: moved {np.hypot(*d):.2f} m standing"
        else:
            along = d[0] * math.cos(heading) - d[1] * math.sin(heading)
            assert along > 0.6 * speed, f"{list(CASES)[case]}: {along:.2f} m along its heading in 1 s"
