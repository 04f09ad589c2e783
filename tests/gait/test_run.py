"""Running (issue 22): a gait table the walk's stages read, a runner on level ground measured from
:func:`gait_systems.probe` (stance share, two flights a cycle, no double support, step rate, the knee's
course, the pelvis lowest at mid-stance; no slip, no penetration, no NaN, bounded joint steps)."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile
from gait_systems import metrics
from gait_systems.kernels import gait_shape
from gait_systems.kernels.gaits import AIRBORNE, DASH_GAIT, GAITS, RUN, RUN_PLANNER, TABLES, WALK, foot_modes
from gait_systems.params import GaitParams
from gait_systems.recording import record_walk

from .conftest import canonical_model

FRAMES, SETTLE = 330, 90
"""Frames simulated at 60 Hz, and those left out at the start."""

SPEEDS = (2.5, 3.5)


def test_the_run_is_a_table_with_flights_and_no_double_support() -> None:
    assert GAITS.index(RUN) == 1 and TABLES.planner[1] == RUN_PLANNER
    stance = RUN.phase_starts[RUN.foot.index(3)]
    assert 0.30 <= stance <= 0.42
    # the other leg lands half a cycle later, so a stance under half a cycle leaves two flights
    assert RUN.leg_offsets[1] - RUN.leg_offsets[0] == 0.5 and stance < 0.5
    assert gait_shape.SHAPES.shape == (len(GAITS), len(gait_shape.NAMES))
    assert np.array_equal(gait_shape.TABLE, gait_shape.WALK.as_array())
    assert WALK.plan_window == (0.35, 0.55)


def test_params_at_a_running_speed_are_a_run_and_keep_their_hysteresis() -> None:
    assert not GaitParams.for_speed(1.9).runs and GaitParams.for_speed(2.0).runs
    assert gs.params.gait_for(GaitParams.for_speed(1.9), running=True)  # between walk and run speeds
    assert not gs.params.gait_for(GaitParams.for_speed(1.7), running=True)
    assert not gs.params.gait_for(GaitParams.for_speed(1.9, run_hysteresis=0.05), running=True)
    for v in (2.5, 3.5, 4.5, 5.5):
        p = GaitParams.for_speed(v)
        assert 2.0 * p.step_length / p.cycle_duration == pytest.approx(v)
        assert 150.0 <= 120.0 / p.cycle_duration <= 190.0


def _run(speed: float) -> dict[str, np.ndarray]:
    name = f"run-{speed}"
    esper.switch_world(name)
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(), GaitParams.for_speed(speed))
    rec: dict[str, list] = {k: [] for k in ("contact", "knee", "root", "heel", "toe", "phase", "thigh",
                                            "shin", "foot", "gait")}
    for _ in range(FRAMES):
        esper.process(1 / 60)
        pr = gs.probe(entity)
        rec["contact"].append(pr.contact.copy())
        rec["knee"].append(np.degrees(pr.knee_flexion))
        rec["root"].append(pr.root_ws.copy())
        rec["heel"].append(pr.heel_ws.copy())
        rec["toe"].append(pr.toe_ws.copy())
        rec["phase"].append([p[0] for p in pr.phase])
        rec["gait"].append(pr.gait)
        for part, (a, b) in (("thigh", ("thigh", "shin")), ("shin", ("shin", "foot")),
                             ("foot", ("foot", "toe"))):
            rec[part].append([pr.joint_ws(f"{b}.{s}") - pr.joint_ws(f"{a}.{s}") for s in "LR"])
    esper.switch_world("default")
    esper.delete_world(name)
    return {k: np.array(v)[SETTLE:] for k, v in rec.items()}


@pytest.fixture(scope="module", params=SPEEDS)
def run(request) -> tuple[float, dict[str, np.ndarray]]:
    return request.param, _run(request.param)


def _landings(contact: np.ndarray, leg: int) -> np.ndarray:
    return np.nonzero(contact[1:, leg] & ~contact[:-1, leg])[0] + 1


def test_a_runner_runs_with_two_flights_a_cycle_and_no_double_support(run) -> None:
    speed, rec = run
    assert set(rec["gait"]) == {"run"}
    contact = rec["contact"]
    assert not np.any(contact.all(axis=1)), "double support in a run"
    assert 0.30 <= contact.mean() <= 0.42  # each foot's share of the time on the ground
    land = _landings(contact, 0)
    for a, b in zip(land[:-1], land[1:], strict=False):  # each stride: two flights
        flight = ~contact[a:b].any(axis=1)
        assert np.count_nonzero(np.diff(flight.astype(int)) == 1) == 2
    steps_per_min = 2 * 60.0 * 60.0 / np.diff(land).mean()
    assert 150.0 <= steps_per_min <= 190.0
    forward = (rec["root"][-1, 0] - rec["root"][0, 0]) / ((len(rec["root"]) - 1) / 60.0)
    assert forward == pytest.approx(speed, rel=0.05)


def test_a_runners_knee_follows_peoples_course(run) -> None:
    _, rec = run
    contact, knee = rec["contact"], rec["knee"]
    for leg in (0, 1):
        land = _landings(contact, leg)
        assert np.all((knee[land, leg] >= 10.0) & (knee[land, leg] <= 25.0)), knee[land, leg]
        for a, b in zip(land[:-1], land[1:], strict=False):
            stance = contact[a:b, leg]
            assert 35.0 <= knee[a:b][stance, leg].max() <= 50.0
            assert 80.0 <= knee[a:b][~stance, leg].max() <= 135.0


def test_a_runners_pelvis_is_lowest_at_mid_stance_and_highest_in_flight(run) -> None:
    _, rec = run
    y, contact = rec["root"][:, 1], rec["contact"]
    land = _landings(contact, 0)
    for a, b in zip(land[:-1], land[1:], strict=False):
        low, high = a + np.argmin(y[a:b]), a + np.argmax(y[a:b])
        assert contact[low].any() and not contact[high].any()
        assert 0.03 <= y[a:b].max() - y[a:b].min() <= 0.10


def test_a_runner_neither_slips_nor_sinks_and_turns_no_joint_too_fast(run) -> None:
    _, rec = run
    assert all(np.all(np.isfinite(v)) for k, v in rec.items() if k not in ("phase", "gait"))
    assert min(rec["heel"][..., 1].min(), rec["toe"][..., 1].min()) > -0.005  # level ground at 0
    phase = rec["phase"]
    for leg in (0, 1):
        flat = (phase[1:, leg] == "mid_stance") & (phase[:-1, leg] == "mid_stance")
        for point in ("heel", "toe"):
            slip = np.linalg.norm(np.diff(rec[point][:, leg], axis=0), axis=-1)[flat]
            assert slip.max() < 0.003
        strike = (phase[1:, leg] == "foot_strike") & (phase[:-1, leg] == "foot_strike")
        assert np.linalg.norm(np.diff(rec["heel"][:, leg], axis=0), axis=-1)[strike].max() < 0.003

    def angle(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        cos = np.sum(u * v, axis=-1) / (np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1))
        return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))

    down = np.array([0.0, -1.0, 0.0])
    joints = np.stack([angle(rec["thigh"], down), rec["knee"], angle(rec["shin"], rec["foot"])], axis=-1)
    assert np.abs(np.diff(joints, axis=0)).max() < 15.0


def test_the_running_presets_are_data_files_that_run_and_the_fastest_sprints() -> None:
    assert set(gs.run_presets) == {"jog", "run", "sprint"}
    assert all(p.runs for p in gs.run_presets.values())
    assert not any(p.runs for p in gs.presets.values())  # the walks stay walks
    speeds = sorted(gs.run_presets.values(), key=lambda p: p.speed)
    assert [gs.params.run_table(p.speed) for p in speeds] == ["run", "run", "sprint"]
    assert gs.preset_for_speed("jog", 3.0).speed == 3.0
    assert {"run_speed", "run_hysteresis", "stance_knee", "swing_heel"} <= set(gs.param_ranges())


def test_a_sprinter_across_half_second_frames_keeps_its_feet_on_the_ground_and_its_pace() -> None:
    """A frame's sub-steps are short enough for the sprint's landing (5 % of its 0.66 s cycle at 5 m/s):
    0.5 s frames cut into 0.038 s sub-steps stepped over it, the landing was never replanned, and the
    runner lifted its foot with its old foothold (its feet 140 mm into the ground, 83.5 m run of 100)."""
    esper.switch_world("sprint-long-frames")
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(), GaitParams.for_speed(5.0))
    lowest, start = 0.0, gs.probe(entity).root_ws[0]
    for _ in range(40):
        esper.process(0.5)
        pr = gs.probe(entity)
        lowest = min(lowest, float(pr.heel_ws[:, 1].min()), float(pr.toe_ws[:, 1].min()))
    travelled = gs.probe(entity).root_ws[0] - start
    esper.switch_world("default")
    esper.delete_world("sprint-long-frames")
    assert lowest > -0.005
    assert travelled == pytest.approx(5.0 * 20.0, rel=0.02)


@pytest.mark.parametrize("speed", [5.0, 5.5])
def test_the_fastest_runs_take_the_dash_table_and_turn_no_joint_too_fast(speed: float) -> None:
    """From 5 m/s a run takes the dash's table, a stance of 26 % of the cycle (people's at 5-6 m/s): at the
    sprint's 30 % the pushing knee straightened to 5 deg and folded 21-27 deg a 60 Hz frame into the
    swing (every joint's local rotation, :func:`gait_systems.metrics.joint_angle_steps`)."""
    assert gs.params.run_table(speed) == "dash" and gs.params.run_table(4.9) == "sprint"
    esper.switch_world(f"dash-{speed}")
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(), GaitParams.for_speed(speed))
    rec = record_walk(FRAMES)
    assert (gs.probe(entity).gait, gs.probe(entity).gait_table) == ("sprint", "dash")
    esper.switch_world("default")
    esper.delete_world(f"dash-{speed}")
    modes = foot_modes(rec.phase[SETTLE:, 0], np.full(FRAMES - SETTLE, DASH_GAIT))
    assert 0.24 <= np.mean(modes != AIRBORNE) <= 0.28
    assert np.degrees(metrics.joint_angle_steps(rec)[SETTLE:]).max() < 15.0
    assert metrics.planted_slip(rec).max() < 0.003
    assert min(rec.heel_ws[..., 1].min(), rec.toe_ws[..., 1].min()) > -0.005
