"""The two step planners called directly on one walker row (issue 21 item 5): ``plan_steps`` places the
foothold and the pelvis keys around its landing, ``plan_swings`` the swing and its pace; outcomes
asserted on flat ground, at a stair's edge and for a closing step (no simulation runs)."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile, profile_from_samples
from gait_systems.kernels import clock, planning
from gait_systems.kernels.footholds import EDGE_LIMIT, flat_foot
from gait_systems.kernels.hip_geometry import hip_offsets, pelvis_angles
from gait_systems.kernels.pelvis import RING, key_time
from gait_systems.kernels.planning import PELVIS_DUE, PLANNED, SWING_DUE, THIGHS
from gait_systems.kernels.reach import REACH_MARGIN
from gait_systems.kernels.steering import MIN_STEP
from gait_systems.kernels.step_share import steered_step

from .conftest import canonical_model

RIGHT = 1
"""The leg a freshly spawned walker plans first: it stands in heel-off at cycle time 0."""


def _walker(terrain, position=(0.0, 0.0)):
    """A fresh world with one walker; returns its GaitWorld, rows and effective parameters."""
    esper.switch_world("plan-steps")
    gait = gs.install_gait_systems(terrain)
    gs.spawn_walker(canonical_model(), position=position)
    rows = np.array([0])
    return gait, rows, gait.effective_params(rows)


@pytest.fixture(autouse=True)
def _own_world():
    yield
    if esper.current_world == "plan-steps":  # a test that made one (:func:`_walker`)
        esper.switch_world("default")
        esper.delete_world("plan-steps")


def _plan(gait, rows, eff) -> tuple[dict, int]:
    a = gait.pool.a
    assert a["phase"][0, RIGHT] == clock.HEEL_OFF and a["plan_stage"][0, RIGHT] == PELVIS_DUE
    planning.plan_steps(a, rows, np.array([RIGHT]), eff, gait.ground_wf(rows))
    tau_land = a["tau"][0] + 1.0 - np.mod(a["tau"][0] + clock.LEG_OFFSETS[RIGHT], 1.0)
    return a, int(np.rint(4.0 * tau_land))


def _ms_hip_to_ankle(a, k_ms: int) -> float:
    """Distance from the right hip at mid-stance key ``k_ms`` to its planned flat foot's ankle."""
    angles = pelvis_angles(a["curves"][:1], key_time(np.array([[k_ms]])))
    hip = a["keys"][0, k_ms % RING] + hip_offsets(angles, a["rest_rel_ms"][:1, THIGHS[RIGHT]])[0, 0]
    ground = lambda x, z: np.zeros_like(x)  # noqa: E731 - flat ground in the walker frame
    ankle, _, _ = flat_foot(a["foothold_wf"][:1, RIGHT], a["foothold_yaw"][:1, RIGHT],
                            a["heel_off_ms"][:1, RIGHT], a["toe_off_ms"][:1, RIGHT], ground)
    return float(np.linalg.norm(hip - ankle[0]))


def test_flat_ground_puts_the_foot_a_step_ahead_and_the_pelvis_over_it() -> None:
    gait, rows, eff = _walker(flat_profile())
    base_before = gait.pool.a["ho_base"][0, RIGHT]
    left_nominal = gait.pool.a["foothold_nominal_x"][0, 0]
    a, k_ds = _plan(gait, rows, eff)
    hold = a["foothold_wf"][0, RIGHT]
    assert a["foothold_nominal_x"][0, RIGHT] == pytest.approx(left_nominal + eff["step"][0])
    assert hold == pytest.approx([left_nominal + eff["step"][0], 0.0, 0.5 * eff["width"][0]])
    assert a["foothold_yaw"][0, RIGHT] == pytest.approx(-eff["fpa"][0])  # toes out, right side
    assert a["plan_stage"][0, RIGHT] == SWING_DUE
    assert a["ho_base"][0, RIGHT] == base_before  # the heel-off under way keeps its least rise
    ms_before, ds, ms_new = (a["keys"][0, k % RING] for k in (k_ds - 1, k_ds, k_ds + 1))
    assert ms_new[0] == pytest.approx(hold[0] + eff["offset"][0])
    assert ms_new[2] == pytest.approx(0.5 * eff["lateral"][0])
    assert ms_new[1] <= eff["height"][0] + 1e-12
    share = (ds[0] - ms_before[0]) / (ms_new[0] - ms_before[0])
    assert planning.DS_SPAN[0] - 1e-9 <= share <= planning.DS_SPAN[1] + 1e-9
    assert ds[1] < min(ms_before[1], ms_new[1])  # the pelvis dips between the two mid-stances
    assert ds[2] == 0.0
    leg = a["thigh_len"][0, RIGHT] + a["shin_len"][0, RIGHT]
    assert _ms_hip_to_ankle(a, k_ds + 1) <= leg * REACH_MARGIN + 1e-9


def test_a_foothold_over_a_stair_edge_moves_onto_one_tread_and_the_pelvis_climbs() -> None:
    gait, rows, eff = _walker(flat_profile())
    left = gait.pool.a["foothold_nominal_x"][0, 0]
    edge = left + eff["step"][0] + 0.08  # the nominal foot would stand across the riser, ahead of both feet
    stairs = profile_from_samples(np.array([-50.0, edge, edge + 0.01, 50.0]),
                                  np.array([0.0, 0.0, 0.12, 0.12]))
    gs.install_gait_systems(stairs)  # the same walker, the ground swapped under its next step
    flat_ms = gait.pool.a["keys"][0, :, 1].max()
    a, k_ds = _plan(gait, rows, eff)
    hold = a["foothold_wf"][0, RIGHT]
    heel, toe_tip = hold[0] - 0.01, hold[0] + a["toe_off_ms"][0, RIGHT, 0] + a["toe_len"][0, RIGHT] + 0.01
    under = stairs.height(np.linspace(heel, toe_tip, 12), np.zeros(12))
    assert np.ptp(under) < EDGE_LIMIT  # the whole foot on one level
    assert hold[0] != pytest.approx(left + eff["step"][0])
    assert hold[1] == pytest.approx(under[0])
    assert hold[1] == pytest.approx(0.12)  # the cheaper shift is forward, onto the upper tread
    assert a["keys"][0, (k_ds + 1) % RING, 1] > flat_ms  # and the next mid-stance is higher
    assert np.all(np.isfinite(a["keys"][0]))


def test_a_closing_step_sets_the_foot_beside_the_other() -> None:
    gait, rows, eff = _walker(flat_profile())
    left = gait.pool.a["foothold_nominal_x"][0, 0]
    eff = {**eff, "step": np.zeros(1)}
    a, k_ds = _plan(gait, rows, eff)
    assert a["foothold_wf"][0, RIGHT, 0] == pytest.approx(left)
    assert a["keys"][0, (k_ds + 1) % RING, 0] == pytest.approx(left + eff["offset"][0])
    assert np.all(np.isfinite(a["keys"][0])) and np.all(np.isfinite(a["foothold_wf"][0]))


def test_the_swing_planning_finishes_the_step_with_a_pace_from_lift_to_landing() -> None:
    gait, rows, eff = _walker(flat_profile())
    a, _ = _plan(gait, rows, eff)
    planning.plan_swings(a, rows, np.array([RIGHT]), eff, gait.ground_wf(rows))
    assert a["plan_stage"][0, RIGHT] == PLANNED
    timing = a["swing_timing"][0, RIGHT]
    assert timing[0] == 0.0 and timing[-1] == 0.0 and np.all(np.isfinite(timing))
    height = a["swing_height"][0, RIGHT]
    assert np.all(np.diff(height[:, 0]) >= -1e-12)  # the height curve runs forward through the swing
    assert height[:, 1].max() > 0.0  # the heel rises over the ground on its way
    assert np.all(np.isfinite(a["swing_rotation"][0, RIGHT]))


def test_a_steered_step_is_its_share_and_never_passes_a_target() -> None:
    step = np.full(4, 0.7)
    share = np.array([1.0, 0.5, 1.0, 1.0])
    aimed = np.array([False, False, True, True])
    target = np.array([[0.0, 0.0], [0.0, 0.0], [3.4, 0.0], [3.0 + 0.5 * MIN_STEP, 0.0]])  # world x, z
    out, closing = steered_step(step, share, aimed, target, np.zeros((4, 2)), np.zeros(4), np.full(4, 3.0))
    assert out == pytest.approx([0.7, 0.35, 0.4, 0.0])  # the third ends at its target, 0.4 ahead
    assert closing.tolist() == [False, False, False, True]  # shorter than MIN_STEP: feet together


def test_the_planning_stage_marks_a_landed_legs_next_step_due() -> None:
    gait, rows, eff = _walker(flat_profile())
    a = gait.pool.a
    a["plan_stage"][0] = (PLANNED, SWING_DUE)
    a["crossed"][0] = (True, False)  # the left leg has just landed (loading response)
    assert a["phase"][0, 0] == clock.LOADING
    planner = next(stage for stage in gait.stages if stage.stage == "planning")
    gait.pool.sub_dt, gait.pool.step_dt = 1 / 60, np.full(1, 1 / 60)
    planner.step()
    assert a["plan_stage"][0, 0] == PELVIS_DUE
