"""A WalkIntent's speed drives cadence and stride together (issues 4 and 6), measured on flat ground.

One module-scoped simulation: walkers asked for several speeds side by side (3 m apart, so they
never meet), one that changes its wish mid-walk from 0.8 to 1.6 m/s, and a preset walker whose
intent asks for its own parameter speed. Heel strikes give cadence, stride and the achieved speed.
"""

from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_heightfield
from gait_systems import metrics
from gait_systems.components import Walker
from gait_systems.kernels import steering
from gait_systems.recording import Recording, record_walk
from tests.gait.conftest import canonical_model

SPEEDS = (0.5, 0.8, 1.1, 1.4, 1.8)
CHANGE_FRAME, CHANGE_FROM, CHANGE_TO = 360, 0.8, 1.6
FRAMES = 840
DT = 1.0 / 60.0
SETTLE_S = 6.0
"""Seconds after which the constant-speed walkers are measured (start-up and tempo change done)."""


@dataclasses.dataclass
class SpeedWalk:
    rec: Recording
    rows: dict[str, int]


def test_tempo_keeps_the_own_cycle_at_the_own_speed_and_scales_the_cadence_with_speed() -> None:
    wish = np.array([1.3, 1.3 * 1.44, 0.3, 0.05, 1.3 * 2.25])
    tempo = steering.tempo_for_speed(wish, np.full(5, 1.3), np.full(5, 1.4), np.full(5, 0.9))
    assert tempo[0] == 1.0
    assert tempo[1] == pytest.approx(1.0 / 1.2)  # cadence x sqrt(1.44), steps x 1.2
    assert tempo[2] == pytest.approx(np.sqrt(1.3 / steering.CADENCE_FLOOR))
    assert tempo[3] == 0.9  # a stop wish keeps the rhythm it has
    assert tempo[4] == pytest.approx(steering.MAX_STEP_SCALE / 2.25)  # the cadence takes what steps cannot


@pytest.fixture(scope="module")
def walk() -> SpeedWalk:
    esper.switch_world("speed-intents")
    esper.clear_database()
    gs.install_gait_systems(flat_heightfield((80.0, 60.0), 1.0, origin=(-10.0, -30.0)))
    model = canonical_model()
    entities = {}
    for k, v in enumerate(SPEEDS):
        entities[v] = gs.spawn_walker(model, position=(0.0, 3.0 * k))
        esper.add_component(entities[v], gs.WalkIntent(speed=v, heading=0.0))
    entities["change"] = gs.spawn_walker(model, position=(0.0, -3.0))
    esper.add_component(entities["change"], gs.WalkIntent(speed=CHANGE_FROM, heading=0.0))
    stroll = gs.presets["stroll"]
    entities["own"] = gs.spawn_walker(model, params=stroll, position=(0.0, -6.0))
    scale = gs.gait_world().pool.a["len_scale"][esper.component_for_entity(entities["own"], Walker).slot]
    own_speed = 2.0 * stroll.step_length * scale / (stroll.cycle_duration * np.sqrt(scale))
    esper.add_component(entities["own"], gs.WalkIntent(speed=own_speed, heading=0.0))
    entities["plain"] = gs.spawn_walker(model, params=stroll, position=(0.0, -9.0))

    def on_frame(i: int) -> None:
        if i == CHANGE_FRAME:
            esper.component_for_entity(entities["change"], gs.WalkIntent).speed = CHANGE_TO

    rec = record_walk(FRAMES, DT, on_frame)
    rows = {key: int(np.nonzero(rec.entities == e)[0][0]) for key, e in entities.items()}
    esper.switch_world("default")
    esper.delete_world("speed-intents")
    return SpeedWalk(rec, rows)


def test_achieved_speed_is_within_5_percent_of_the_wish(walk) -> None:
    for v in SPEEDS:
        got = metrics.cadence_stride_speed(walk.rec, walk.rows[v], SETTLE_S)[2]
        assert got == pytest.approx(v, rel=0.05), f"asked {v} m/s, walked {got:.3f} m/s"


def test_cadence_and_stride_both_rise_with_speed(walk) -> None:
    """Roughly the human relation (about 90 / 110 / 125 steps/min at 0.7 / 1.3 / 1.8 m/s)."""
    figures = np.array([metrics.cadence_stride_speed(walk.rec, walk.rows[v], SETTLE_S)[:2] for v in SPEEDS])
    cadence, stride = figures.T
    assert np.all(np.diff(cadence) > 2.0), cadence
    assert np.all(np.diff(stride) > 0.03), stride
    walked = np.array(SPEEDS) >= 0.7
    human = np.interp(np.array(SPEEDS)[walked], (0.7, 1.3, 1.8), (90.0, 110.0, 125.0))
    assert np.all(np.abs(cadence[walked] - human) < 0.1 * human), (cadence, human)


def test_no_slip_and_no_joint_jumps(walk) -> None:
    assert metrics.all_finite(walk.rec)
    slip = metrics.planted_slip(walk.rec)
    assert slip.size > 50 and slip.max() < 0.003, f"worst planted slip {slip.max() * 1000:.2f} mm"
    worst = np.degrees(metrics.joint_angle_steps(walk.rec).max())
    assert worst < 10.0, f"a joint turned {worst:.1f} degrees in one frame"


def test_a_mid_walk_speed_change_reaches_the_new_speed_within_2_s(walk) -> None:
    row = walk.rows["change"]
    before = metrics.cadence_stride_speed(walk.rec, row, 2.0)
    t, at = metrics.heel_strikes(walk.rec, row, 0, 0.0)
    strides = np.linalg.norm(np.diff(at[:, ::2], axis=0), axis=1) / np.diff(t)
    change_s = CHANGE_FRAME * DT
    pre = strides[t[1:] <= change_s]
    assert pre[-2:] == pytest.approx(CHANGE_FROM, rel=0.05), pre
    # Every stride that ends 2 s after the change or later walks the new speed.
    post = strides[t[:-1] >= change_s + 2.0 - (t[1:] - t[:-1])]
    assert post.size >= 3 and np.all(np.abs(post / CHANGE_TO - 1.0) < 0.05), (before, post)


def test_an_intent_at_the_walkers_own_speed_keeps_its_preset_gait(walk) -> None:
    """A stroll preset asked for its own speed (its parameters' speed on its legs) walks as the same
    preset with no intent."""
    own, plain = walk.rows["own"], walk.rows["plain"]
    assert walk.rec.cycle_s[own] == pytest.approx(walk.rec.cycle_s[plain], abs=1e-9)
    joints = walk.rec.joints_ws
    apart = joints[:, own] - joints[:, plain] - np.array([0.0, 0.0, 3.0])
    assert np.abs(apart).max() < 1e-6
