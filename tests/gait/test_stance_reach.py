"""The legs stage's net under the planning: a planted leg is never stretched off its foot.

``ik.drop_into_reach`` (pure) and the legs stage that lowers the pelvis with it: a pelvis pushed
higher than the planted legs reach (as a parameter change or curved ground could) leaves planted
heels where they are.
"""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems.kernels.clock import HEEL_OFF, SWING
from gait_systems.kernels.ik import drop_into_reach
from gait_systems.kernels.stance_limits import STANCE_REACH
from tests.gait.conftest import canonical_model

SOFT = 0.001


def test_drop_is_zero_inside_the_reach_and_the_excess_beyond_it() -> None:
    target = np.zeros((5, 3))
    heights = np.array([0.5, 0.8, 0.9, 0.95, 1.0])
    root = np.stack([np.full(5, 0.3), heights, np.zeros(5)], axis=-1)
    drop = drop_into_reach(root, target, np.full(5, 0.9), SOFT)
    highest = np.sqrt(0.9**2 - 0.3**2)
    assert drop[0] == pytest.approx(0.0, abs=1e-12) and drop[1] < 1e-6
    np.testing.assert_allclose(drop[3:], heights[3:] - highest, atol=1e-5)
    after = np.linalg.norm((root - drop[:, None] * [0, 1, 0]) - target, axis=-1)
    assert np.all(after <= 0.9 + 1e-12)


def test_drop_eases_in_continuously_and_asks_nothing_where_lowering_cannot_help() -> None:
    y = np.linspace(0.7, 1.0, 3001)
    root = np.stack([np.full_like(y, 0.3), y, np.zeros_like(y)], axis=-1)
    drop = drop_into_reach(root, np.zeros_like(root), np.full_like(y, 0.9), SOFT)
    assert np.all(np.diff(drop) >= 0.0) and np.max(np.abs(np.diff(drop))) <= np.diff(y)[0] + 1e-12
    far = drop_into_reach(np.array([[1.2, 0.5, 0.0]]), np.zeros((1, 3)), np.array([0.9]), SOFT)
    assert far[0] == 0.0


def test_a_pelvis_pushed_too_high_leaves_planted_heels_in_place() -> None:
    esper.switch_world("stance-reach")
    try:
        gait = gs.install_gait_systems(flat_profile())
        gs.spawn_walker(canonical_model(), gs.presets["normal"])
        for _ in range(120):
            esper.process(1 / 60)
        pool = gait.pool
        pool.view("keys")[..., 1] += 0.06  # every pelvis key 6 cm higher than the legs reach
        last = None
        worst, stretched = 0.0, 0.0
        for _ in range(90):
            esper.process(1 / 60)
            heel, phase = pool.view("heel_wf")[0].copy(), pool.view("phase")[0].copy()
            hips = gs.probe(1)
            for leg, side in enumerate("LR"):
                if phase[leg] == SWING:
                    continue
                span = np.linalg.norm(hips.joint_ws(f"thigh.{side}") - hips.joint_ws(f"foot.{side}"))
                length = pool.view("thigh_len")[0, leg] + pool.view("shin_len")[0, leg]
                stretched = max(stretched, span / length)
                if last is not None and last[1][leg] == phase[leg] != HEEL_OFF:  # flat: heel anchored
                    worst = max(worst, float(np.linalg.norm(heel[leg] - last[0][leg])))
            last = (heel, phase)
        assert worst < 1e-4, f"a planted heel moved {worst * 1000:.2f} mm in a frame"
        assert STANCE_REACH - 0.002 < stretched <= STANCE_REACH + 1e-6  # the net held the legs there
    finally:
        esper.switch_world("default")
        esper.delete_world("stance-reach")
