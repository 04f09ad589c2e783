"""Swing retiming (gait_systems.kernels.swing_timing): the planned swing's path walked at a pace that
spreads its joint motion, never faster-turning than the even pace, never out of reach where the even
pace is within it, the same for a step whatever shares its planning batch (issue 4's joint jumps)."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import stairs_profile
from gait_systems.kernels import curves, planning
from gait_systems.kernels.swing_timing import REACH_SLACK, joint_turns, swing_pace, timing_table
from tests.gait.conftest import canonical_model


@pytest.fixture(scope="module")
def planned():
    """Every ``swing_pace`` call (arguments, result) of brisk and normal walkers climbing a building's stairs
    (15 x 30 cm: 106 swings of 80 calls retimed; on 12 x 35 cm only 4 since the fast walk's earlier toe off
    left brisk's swings even there, 42 before)."""
    calls = []
    real = planning.swing_pace

    def spy(*args):
        out = real(*args)
        calls.append((args, out))
        return out

    mp = pytest.MonkeyPatch()
    mp.setattr(planning, "swing_pace", spy)
    esper.switch_world("swing-timing")
    gs.install_gait_systems(stairs_profile(step_height=0.15, step_depth=0.30, start=1.0))
    model = canonical_model()
    for i, name in enumerate(("brisk", "normal", "confident") * 4):
        gs.spawn_walker(model, gs.presets[name], position=(0.1 * i, 0.4 * i))
    for _ in range(300):
        esper.process(1.0 / 60.0)
    esper.switch_world("default")
    esper.delete_world("swing-timing")
    mp.undo()
    return calls


def _legs(args, progress):
    """Swing rows, the hips at the pace's samples (every k-th planned one) and the legs' arrays."""
    rows, hip_wf, *legs, _ = args  # the last: the swings' durations
    return rows, hip_wf[:, ::(hip_wf.shape[1] - 1) // (progress.shape[1] - 1)], legs


def test_the_pace_runs_from_push_off_to_landing_and_never_back(planned) -> None:
    assert len(planned) >= 10
    for args, progress in planned:
        assert 21 <= progress.shape[1] <= args[1].shape[1]  # about a frame a sample, at most the plan's
        assert np.all(progress[:, 0] == 0.0) and np.allclose(progress[:, -1], 1.0)
        assert np.all(np.diff(progress, axis=1) > 0.0)


def test_retimed_steps_turn_no_joint_faster_and_stay_in_reach(planned) -> None:
    retimed, gain = 0, []
    for args, progress in planned:
        rows, hip_wf, legs = _legs(args, progress)
        even = np.broadcast_to(np.linspace(0.0, 1.0, progress.shape[1]), progress.shape)
        even_turn, even_over = joint_turns(rows, hip_wf, even, *legs)
        turn, over = joint_turns(rows, hip_wf, progress, *legs)
        assert np.all(turn.max(axis=1) <= even_turn.max(axis=1) + 1e-12)
        assert np.all(over <= np.maximum(even_over, 0.0) + REACH_SLACK + 1e-12)
        moved = np.any(np.abs(progress - even) > 1e-9, axis=1)
        retimed += int(moved.sum())
        gain.extend(turn.max(axis=1)[moved] / even_turn.max(axis=1)[moved])
    # stairs make many swings uneven; the retiming takes a real share off their fastest joint
    assert retimed >= 10
    assert np.median(gain) < 0.85


def test_a_step_gets_the_pace_it_gets_alone(planned) -> None:
    shared = [c for c in planned if c[1].shape[0] > 1]
    assert shared
    for args, progress in shared:
        rows, hip_wf, *legs = args
        for r in range(progress.shape[0]):
            alone = swing_pace({k: v[r:r + 1] for k, v in rows.items()}, hip_wf[r:r + 1],
                               *(a[r:r + 1] for a in legs))
            np.testing.assert_allclose(progress[r], alone[0], rtol=0.0, atol=1e-12)


def _read(table: np.ndarray, s: np.ndarray, out: np.ndarray) -> None:
    """The feet kernel's reading of a table (the compiled helper called from Python: a kernel of this
    test package would be cached by the tests' sources, not gait_systems', and could inline a stale
    copy of it)."""
    for i in range(s.size):
        out[i] = curves.timed_progress(table, s[i])


def test_the_stored_table_reads_back_the_pace(planned) -> None:
    args, progress = max(planned, key=lambda c: np.abs(c[1] - np.linspace(0, 1, c[1].shape[1])).max())
    times = np.linspace(0.0, 1.0, progress.shape[1])
    table = timing_table(progress[:1])[0]
    got = np.empty(times.size)
    _read(table, times, got)
    # the table's knots are the pace's samples: the feet walk exactly the pace found
    assert np.abs(got - progress[0]).max() < 1e-12
    assert got[0] == 0.0 and got[-1] == 1.0 and np.all(np.diff(got) > 0.0)
    _read(np.zeros_like(table), times, got)
    np.testing.assert_array_equal(got, times)  # a zeroed table (a new walker's) is the even pace
