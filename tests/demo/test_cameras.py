"""The chase camera (issue 17): it turns with the player's aim without lagging far behind a held turn or
swinging past the aim once the key is let go."""

from __future__ import annotations

import math

import numpy as np

from engine.render.camera import OrbitCamera
from game_demo.cameras import chase_camera, place_camera
from game_demo.game import TURN_RATE

STEP = 1.0 / 60.0


def test_the_chase_camera_keeps_up_with_a_held_turn_and_never_swings_past_the_aim():
    camera = OrbitCamera()
    ground = np.zeros(3)
    place_camera(camera, "chase", ground, 0.0)
    offset = camera.yaw  # the chase placement's yaw at heading 0
    heading, lags, past = 0.0, [], []
    for frame in range(240):  # a turn key held 1 s, then let go for 3 s
        if frame < 60:
            heading += TURN_RATE * STEP
        chase_camera(camera, ground, heading, STEP)
        behind = heading + offset - camera.yaw
        (lags if frame < 60 else past).append(behind)
    assert max(lags) < math.radians(12.0), f"lags a held turn by {math.degrees(max(lags)):.1f} deg"
    assert min(past) >= 0.0, "the view swung past the aim after the key was let go"
    assert abs(past[-1]) < math.radians(0.1), "the view settles on the aim"
