"""The steering's per-row kernels on hand-built rows (issue 21 item 3: the policy out of the processor):
the wishes laid into rows (:mod:`gait_systems.kernels.wishes`), the decisions after the pace
(:mod:`gait_systems.kernels.steer_holds`) and the look-ahead's tracks (:func:`obstacles.track_points`)."""

from __future__ import annotations

import math

import numpy as np

from gait_systems.kernels import clock, obstacles, steer_holds, steering, wishes
from gait_systems.kernels.gaits import WALK_FAST_GAIT, WALK_GAIT

NAN = math.nan


def test_wish_rows_lay_intents_then_paths_over_them_and_leave_the_others_unsteered() -> None:
    heading, own = np.array([0.1, 0.2, 0.3, 0.4]), np.array([1.0, 1.1, 1.2, 1.3])
    # row 0: an intent to a point at its own speed; row 1: an intent and a path (the path wins);
    # row 3: an intent facing a point at 0.5 m/s; row 2: neither
    intents = np.array([[0.5, NAN, 0.2, 3.0, 4.0, NAN, NAN, NAN],
                        [0.7, 0.9, 0.3, NAN, NAN, 1.0, NAN, NAN],
                        [0.9, 0.5, 0.1, NAN, NAN, NAN, 2.0, 2.0]])
    paths = np.array([[5.0, 6.0, 0.4, NAN, 1.0, NAN, NAN, NAN]])  # on the last waypoint of an open path
    steered, wish_h, wish_v, target, has_target, radius, faces, by_intent, looks = wishes.wish_rows(
        heading, own, np.array([0, 1, 3]), intents, np.array([1]), paths, np.array([-1.5]))
    assert steered.tolist() == [True, True, False, True] and by_intent.tolist() == [True, False, False, True]
    assert wish_h.tolist() == [0.5, -1.5, 0.3, 0.9] and wish_v.tolist() == [1.0, 1.1, 1.2, 0.5]
    assert has_target.tolist() == [True, True, False, False]
    assert target[:2].tolist() == [[3.0, 4.0], [5.0, 6.0]] and target[2:].tolist() == [[0.0, 0.0]] * 2
    assert radius.tolist() == [0.2, wishes.FINAL_ARRIVE, 0.0, 0.1]
    assert np.isnan(faces[:3]).all() and np.isnan(faces[3, 0]) and faces[3, 1:].tolist() == [2.0, 2.0]
    assert looks
    assert not wishes.wish_rows(heading, own, np.array([0]), intents[:1], np.array([], dtype=np.int64),
                                paths[:0], np.zeros(0))[-1]  # nobody faces a point


def _turn_columns(n: int) -> dict[str, np.ndarray]:
    return {"steer_speed": np.zeros(n), "steer_hold": np.ones(n, dtype=bool),
            "phase": np.full((n, 2), clock.HEEL_OFF, dtype=np.int8), "steer_closing": np.zeros((n, 2), bool),
            "steer_spot": np.zeros(n, dtype=bool), "steer_replan": np.zeros((n, 2), dtype=bool)}


def test_turning_turns_landing_walkers_and_standing_pivots_on_the_spot() -> None:
    # 0: walking, a foot lands; 1: a pivot walker braked to a stand, not yet held: its planned step is
    # planned again; 2: a pivot walker standing held with its heading 30 degrees off: turns at once, on
    # the spot; 3: the same within the tolerance: stands as it is (its step planned again); 4: unsteered
    a = _turn_columns(5)
    a["steer_speed"][:] = [1.0, 0.05, 0.0, 0.0, 1.0]
    a["steer_hold"][:] = [False, False, True, True, False]
    landing = np.array([True, False, False, False, True])
    pivot = np.array([False, True, True, True, False])
    err = np.radians([10.0, 90.0, 30.0, 4.0, 10.0])
    turns, squaring = steer_holds.turning(np.array([True] * 4 + [False]), landing, np.zeros(5, bool), pivot,
                                          np.zeros(5, bool), err, a)
    assert turns.tolist() == [True, False, True, False, False]
    assert a["steer_spot"].tolist() == [False, False, True, False, False]
    assert a["steer_replan"][:, 0].tolist() == [False, True, False, True, False]  # braked, not turning yet
    assert squaring.tolist() == [False, True, True, True, False]  # steered, slow, no target


def test_hold_halts_a_stopping_walkers_clock_once_its_closing_foot_is_down() -> None:
    n = 3
    hold_t = steering.HOLD_T[WALK_GAIT]
    a = {"steer_speed": np.zeros(n), "steer_yaw_rate": np.full(n, 0.5),
         "steer_yaw_offset": np.array([0.2, -0.001, 0.0]),
         "phase": np.full((n, 2), clock.LOADING, dtype=np.int8), "t": np.full((n, 2), hold_t - 0.01),
         "tau": np.full(n, 3.0), "steer_closing": np.array([[True, False], [False, False], [True, True]]),
         "steer_hold": np.zeros(n, dtype=bool), "steer_hold_tau": np.zeros(n),
         "gait": np.full(n, WALK_GAIT, dtype=np.int8)}
    a["t"][2] = [hold_t - 0.03, hold_t - 0.02]
    square = np.array([True, True, False])  # walker 2's feet are not square yet
    steer_holds.hold(np.ones(n, bool), np.zeros(n), np.zeros(n, bool), square, np.full(n, 0.1), a)
    assert a["steer_yaw_offset"].tolist() == [0.2 - 0.05, 0.0, 0.0]  # eased by rate x dt, no further
    assert a["steer_hold"].tolist() == [True, False, False]  # walker 1 has no closing foot down
    assert a["steer_hold_tau"][0] == 3.0 - (hold_t - 0.01) + hold_t
    a["steer_speed"][0] = 1.0  # walking off: the hold ends
    steer_holds.hold(np.ones(n, bool), np.zeros(n), np.zeros(n, bool), square, np.full(n, 0.1), a)
    assert not a["steer_hold"][0]


def test_track_points_lie_along_each_fan_heading_left_to_right() -> None:
    pts = obstacles.track_points(np.array([[1.0, 2.0]]), np.array([0.0]), np.array([0.2]), np.array([2.3]))
    assert pts.shape == (1, obstacles.FAN.size, obstacles.TRACKS, obstacles.SAMPLES, 2)
    ahead = pts[0, 0, obstacles.TRACKS // 2]  # the middle track of the wished heading: +x from the start
    assert np.allclose(ahead[:, 1], 2.0) and np.allclose(ahead[[0, -1], 0], [1.0, 3.3])
    assert np.allclose(pts[0, 0, [0, -1], 0], [[1.0, 1.8], [1.0, 2.2]])  # left is -z at heading 0
    h = obstacles.FAN[3]  # 40 degrees left: the track's end along (cos h, -sin h)
    assert np.allclose(pts[0, 3, obstacles.TRACKS // 2, -1], [1.0 + 2.3 * np.cos(h), 2.0 - 2.3 * np.sin(h)])


def test_a_fast_walker_holds_before_its_other_foot_lifts() -> None:
    """The fast walk's other foot lifts earlier (its toe off at 57.5 % of the cycle): its clock halts
    earlier, with both feet still down."""
    walk, fast = steering.HOLD_T[WALK_GAIT], steering.HOLD_T[WALK_FAST_GAIT]
    for gait, held in ((WALK_GAIT, walk), (WALK_FAST_GAIT, fast)):
        other = held + 0.5  # the other leg's time when the clock halts
        assert clock.phase_of(np.array([[held, other]]), np.array([gait]))[0].tolist() == [clock.LOADING,
                                                                                   clock.HEEL_OFF]
    assert fast < walk
