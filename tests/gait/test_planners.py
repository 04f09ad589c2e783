"""The step planners on hand-built inputs (issue 21 item 5): foothold choice, the double-support drop and
the reach rule, each outcome asserted, degenerate cases included (no simulation)."""

from __future__ import annotations

import numpy as np

from gait_systems.kernels.footholds import EDGE_LIMIT, FOOT_MARGIN, FOOTHOLD_SHIFTS, foothold_shift
from gait_systems.kernels.gaits import WALK
from gait_systems.kernels.pelvis import build_periodic_curves, key_start, key_time, pelvis_position
from gait_systems.kernels.reach import double_support_drop
from gait_systems.kernels.safety import MAX_RISE_SHARE, within_reach

HEEL_TO_TOE = np.array([0.17, 0.0, 0.0])
"""Heel to toe point (the ball) of a foot facing +x, model space (m): the adult's is about this."""
TOE_LEN = 0.075
"""The toes beyond the toe point (m), the adult's."""
BACK, FRONT = -FOOT_MARGIN, HEEL_TO_TOE[0] + TOE_LEN + FOOT_MARGIN
"""The ground a foothold is judged by, from the heel (m): a margin behind it to one past the toes' tip."""


def _ground(step_at: float | None = None, rise: float = 0.12, slope: float = 0.0):
    """Ground heights at walker-frame ``(x, z)``: level (or an even ``slope``), a ``rise`` m step up at
    ``step_at``."""
    def ground(x, z):
        x = np.asarray(x, dtype=float)
        h = slope * x
        return h + rise * (x >= step_at) if step_at is not None else h
    return ground


def _shift(heel_x, ground, prev_shift=0.0, toe_len=TOE_LEN) -> np.ndarray:
    heel_x = np.atleast_1d(np.asarray(heel_x, dtype=float))
    n = heel_x.size
    return foothold_shift(heel_x, np.zeros(n), np.zeros(n), np.tile(HEEL_TO_TOE, (n, 1)), np.full(n, toe_len),
                          ground, np.full(n, prev_shift))


def test_even_ground_keeps_the_nominal_foothold() -> None:
    assert np.all(_shift(np.linspace(0.0, 3.0, 7), _ground()) == 0.0)
    assert np.all(_shift(np.linspace(0.0, 3.0, 7), _ground(slope=0.2)) == 0.0)  # alike under every shift


def test_a_foot_over_a_step_edge_is_moved_onto_one_level() -> None:
    ground = _ground(step_at=1.0)
    heels = np.array([0.76, 0.84, 0.92, 1.0])  # the toes' tip, the ball or the heel over the edge
    assert np.all((heels + BACK < 1.0) & (heels + FRONT > 1.0))
    shift = _shift(heels, ground)
    assert np.all(np.isin(shift, FOOTHOLD_SHIFTS)) and np.all(shift != 0.0)
    back, front = heels + shift + BACK, heels + shift + FRONT
    assert np.all(np.abs(ground(front, 0.0) - ground(back, 0.0)) < EDGE_LIMIT), (back, front)


def test_the_foothold_is_judged_by_the_foot_from_heel_to_toes_tip() -> None:
    """An edge just beyond the toes' tip (and its margin) or just behind the heel leaves the foothold
    alone; just inside either end it moves it; the toes beyond the toe point count: without them the
    same edge lies past the foot."""
    ground = _ground(step_at=1.0)
    short_of, past = 1.0 - FRONT - 0.005, 1.0 - BACK + 0.005
    assert np.all(_shift([short_of, past], ground) == 0.0)
    assert np.all(_shift([short_of + 0.01, past - 0.01], ground) != 0.0)
    assert _shift(short_of + 0.01, ground, toe_len=0.0)[0] == 0.0


def test_the_least_shift_that_clears_the_edge_wins() -> None:
    """Of the shifts that put the foot on one level, the smallest is taken (nothing lengthens the step
    when the stance foot is unshifted); checked against every shift by brute force."""
    ground = _ground(step_at=1.0)
    for heel in (0.80, 0.9, 0.98):
        got = _shift(heel, ground)[0]
        clear = [s for s in FOOTHOLD_SHIFTS
                 if np.ptp(ground(np.linspace(heel + s + BACK, heel + s + FRONT, 41), 0.0)) < EDGE_LIMIT]
        assert abs(got) <= min(abs(s) for s in clear) + 0.04 + 1e-12, (heel, got, clear)


def test_a_stance_foot_set_back_keeps_the_next_step_from_growing() -> None:
    """With the stance foot set back 0.12 m, a forward shift lengthens the step and costs more: where
    the edge can be cleared either way, the foot goes back."""
    ground = _ground(step_at=1.0)
    ahead, back = _shift(0.9, ground, prev_shift=0.0)[0], _shift(0.9, ground, prev_shift=-0.12)[0]
    assert back <= ahead


def test_a_foot_on_every_shift_over_an_edge_still_gets_one() -> None:
    """Ground changing everywhere under the foot (steep ripples): no shift is free, the result is
    still one of the shifts, finite, and the same for the same input."""
    def ripples(x, z):
        return 0.2 * np.sin(np.asarray(x) * 40.0)
    a, b = _shift(np.linspace(0.0, 1.0, 5), ripples), _shift(np.linspace(0.0, 1.0, 5), ripples)
    assert np.all(np.isin(a, FOOTHOLD_SHIFTS)) and np.array_equal(a, b)


def _level_walk(n: int, step: float = 0.7, height: float = 0.9) -> np.ndarray:
    """Key rings ``(n, 8, 3)`` of a level walk: key k at x = k step / 2, height ``height`` (mid-stance)
    and ``height - 0.04`` (double support)."""
    k = np.arange(8)
    keys = np.zeros((n, 8, 3))
    keys[:, :, 0] = 0.5 * step * k
    keys[:, :, 1] = np.where(k % 2 == 0, height - 0.04, height)
    return keys


def _drop(keys, land_ankle, trail_ankle, reach=0.86) -> np.ndarray:
    n = keys.shape[0]
    zero = np.zeros(n)
    periodic = build_periodic_curves(zero, zero, zero, zero, zero)
    return double_support_drop(keys, np.full(n, 4), periodic, np.zeros((n, 3)), np.zeros((n, 3)),
                               land_ankle, trail_ankle, np.full(n, reach),
                               np.full(trail_ankle.shape[:2], reach), np.full(n, WALK.phase_starts[-1]))


def test_no_drop_when_both_legs_reach() -> None:
    keys = _level_walk(2)
    pelvis = keys[:, 4]
    near = pelvis - np.array([0.0, 0.6, 0.0])  # 0.6 m under the pelvis at the key
    trail = np.repeat(near[:, None], 9, axis=1)
    assert np.all(_drop(keys, near, trail) == 0.0)


def test_the_drop_is_what_the_landing_leg_needs_at_heel_strike() -> None:
    """A landing ankle straight under the pelvis at heel strike, ``miss`` beyond reach: lowered by the
    drop, the key brings the hips just within reach there (no less would), and nothing when nothing is
    missed; the trailing leg, in reach, asks nothing."""
    keys = _level_walk(3)
    strike = key_time(np.full(3, 4)) - key_start()
    pelvis = pelvis_position(strike, keys)
    miss = np.array([0.0, 0.02, 0.07])
    land = pelvis - np.stack([np.zeros(3), 0.86 + miss, np.zeros(3)], 1)
    trail = np.repeat((pelvis - np.array([0.0, 0.5, 0.0]))[:, None], 9, axis=1)
    drop = _drop(keys, land, trail)

    def reach_after(lowered: np.ndarray) -> np.ndarray:
        moved = keys.copy()
        moved[:, 4, 1] -= lowered
        return np.linalg.norm(pelvis_position(strike, moved) - land, axis=1)

    # the miss over the share of the key's height the pelvis shows at heel strike (1 where the strike
    # falls on the key): never less than the miss, to rounding
    share = (reach_after(np.zeros(3)) - reach_after(np.full(3, 1e-3))) / 1e-3
    assert np.all((share > 0.0) & (share <= 1.0 + 1e-9))
    assert drop[0] == 0.0
    np.testing.assert_allclose(drop[1:], miss[1:] / share[1:], rtol=1e-6)

    np.testing.assert_allclose(reach_after(drop)[1:], 0.86, atol=1e-9)
    assert np.all(reach_after(0.9 * drop)[1:] > 0.86)


def test_a_trailing_foot_out_of_reach_lowers_the_key() -> None:
    keys = _level_walk(1)
    pelvis = pelvis_position(key_time(np.full(1, 4)), keys)
    land = pelvis - np.array([0.0, 0.5, 0.0])
    far = pelvis + np.array([-0.6, -0.8, 0.0])  # 1.0 m from the hips at the key: beyond a 0.86 m leg
    drop = _drop(keys, land, np.repeat(far[:, None], 9, axis=1))
    assert drop[0] > 0.05


def test_a_foothold_within_half_a_leg_above_or_below_is_in_reach() -> None:
    leg = np.full(5, 0.86)
    rise = MAX_RISE_SHARE * leg * np.array([-1.01, -0.99, 0.0, 0.99, 1.01])
    assert within_reach(rise, leg).tolist() == [False, True, True, True, False]
