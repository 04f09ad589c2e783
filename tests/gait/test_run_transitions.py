"""Walk-run transitions (issue 22 item 3): parameters past the run speed, or a WalkIntent asking for a
speed past it, make a walker run within a stride, and back (with hysteresis), with no joint turning more
than 15 deg a 60 Hz frame, no pelvis jump, no slip; footstep events at every contact and push-off. On
stairs too (the game's Shift on a flight): walking up or down, running, and walking again."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from benchmarks import run_stairs
from engine.terrain import flat_profile
from gait_systems.components import Walker
from gait_systems.params import GaitParams
from game_demo.state import resolve_model

from .conftest import canonical_model

RUN_AT, WALK_AT, FRAMES = 120, 330, 560
"""Frames at which the runner's and the walker's parameters are set, and frames simulated."""


def _angle(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    cos = np.sum(u * v, axis=-1) / (np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1))
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def _record(asked_by: str) -> dict[str, np.ndarray]:
    """The walker asked to run at :data:`RUN_AT` and to walk at :data:`WALK_AT`, by its parameters or by
    the speed of its WalkIntent."""
    name = "run-transitions"
    esper.switch_world(name)
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(), gs.presets["normal"])
    intent = gs.WalkIntent(speed=gs.presets["normal"].speed)
    if asked_by == "intent":
        esper.add_component(entity, intent)
    queue = gs.footstep_queue()
    rec: dict[str, list] = {k: [] for k in ("gait", "contact", "root", "knee", "hip", "ankle", "heel", "toe",
                                            "phase", "cycle", "pace")}
    events = []
    for frame in range(FRAMES):
        if frame == RUN_AT and asked_by == "intent":
            intent.speed = 3.0
        elif frame == RUN_AT:
            gs.set_params(entity, GaitParams.for_speed(3.0))
        if frame == WALK_AT and asked_by == "intent":
            intent.speed = gs.presets["normal"].speed
        elif frame == WALK_AT:
            gs.set_params(entity, gs.presets["normal"])
        esper.process(1 / 60)
        pr = gs.probe(entity)
        rec["gait"].append(pr.gait)
        rec["contact"].append(pr.contact.copy())
        rec["root"].append(pr.root_ws.copy())
        rec["knee"].append(np.degrees(pr.knee_flexion))
        legs = [[pr.joint_ws(f"{j}.{s}") for j in ("thigh", "shin", "foot", "toe")] for s in "LR"]
        legs = np.array(legs)
        rec["hip"].append(_angle(legs[:, 1] - legs[:, 0], np.array([0.0, -1.0, 0.0])))
        rec["ankle"].append(_angle(legs[:, 2] - legs[:, 1], legs[:, 3] - legs[:, 2]))
        rec["heel"].append(pr.heel_ws.copy())
        rec["toe"].append(pr.toe_ws.copy())
        rec["phase"].append([p[0] for p in pr.phase])
        a = gs.gait_world().pool.a
        rec["cycle"].append(a["cycle_s"][0])
        rec["pace"].append(a["steer_speed"][0] * a["time_scale"][0] / a["len_scale"][0])  # reference leg
        events += [(frame, e.foot, e.kind) for e in queue.read()]
    esper.switch_world("default")
    esper.delete_world(name)
    out = {k: np.array(v) for k, v in rec.items()}
    out["events"] = np.array(events, dtype=object)
    # asked to walk: at once by parameters; by an intent once its pace has come down to walking (a runner
    # slows, then walks: intent_gaits.py)
    slow = GaitParams.run_speed - GaitParams.run_hysteresis
    slowed = WALK_AT + int(np.argmax(out["pace"][WALK_AT:] <= slow))
    out["walk_asked"] = WALK_AT if asked_by == "params" else slowed
    return out


@pytest.fixture(scope="module", params=["params", "intent"])
def record(request) -> dict[str, np.ndarray]:
    return _record(request.param)


def _switch(rec: dict[str, np.ndarray], frm: str, to: str, after: int) -> int:
    gait = rec["gait"]
    frames = [f for f in range(after, FRAMES) if gait[f] == to and gait[f - 1] == frm]
    assert frames, f"no switch from {frm} to {to} after frame {after}"
    return frames[0]


def test_a_walker_runs_within_a_stride_of_its_run_parameters_and_walks_again(record) -> None:
    run_from = _switch(record, "walk", "run", RUN_AT)
    walk_from = _switch(record, "run", "walk", WALK_AT)
    assert (run_from - RUN_AT) / 60.0 < record["cycle"][RUN_AT]  # within one stride
    asked = record["walk_asked"]
    assert WALK_AT <= asked < WALK_AT + 120  # an intent's runner slows to a walking pace within 2 s
    assert 0 <= (walk_from - asked) / 60.0 < record["cycle"][asked]
    contact = record["contact"]
    assert not np.any(contact[run_from + 30:walk_from].all(axis=1))  # running: no double support
    assert np.any(~contact[run_from:walk_from].any(axis=1))  # flights
    assert not np.any(~contact[walk_from:].any(axis=1))  # walking: a foot always down
    assert np.any(contact[walk_from:].all(axis=1))


def test_the_transitions_turn_no_joint_too_fast_nor_move_the_pelvis_by_a_jump(record) -> None:
    for joint in ("hip", "knee", "ankle"):
        step = np.abs(np.diff(record[joint], axis=0))
        assert step.max() < 15.0, (joint, step.max(), np.unravel_index(step.argmax(), step.shape))
    root = record["root"]
    assert np.abs(np.diff(root[:, 1])).max() < 0.012  # height, m a frame (running: 6 mm)
    assert np.linalg.norm(np.diff(root, axis=0), axis=1).max() < 5.0 / 60.0  # no faster than 5 m/s
    assert all(np.all(np.isfinite(record[k])) for k in ("root", "knee", "heel", "toe"))


def test_planted_feet_hold_through_the_transitions(record) -> None:
    phase = record["phase"]
    assert min(record["heel"][..., 1].min(), record["toe"][..., 1].min()) > -0.005
    for leg in (0, 1):
        flat = (phase[1:, leg] == "mid_stance") & (phase[:-1, leg] == "mid_stance")
        for point in ("heel", "toe"):
            slip = np.linalg.norm(np.diff(record[point][:, leg], axis=0), axis=-1)[flat]
            assert slip.max() < 0.003


def test_footstep_events_come_at_every_contact_and_push_off(record) -> None:
    contact = record["contact"]
    events = record["events"]
    for leg, foot in ((0, "L"), (1, "R")):
        landings = np.nonzero(contact[1:, leg] & ~contact[:-1, leg])[0] + 1
        lifts = np.nonzero(~contact[1:, leg] & contact[:-1, leg])[0] + 1
        strikes = [f for f, ft, kind in events if ft == foot and kind == "heel_strike"]
        offs = [f for f, ft, kind in events if ft == foot and kind == "toe_off"]
        assert sorted(strikes) == landings.tolist()
        assert sorted(offs) == lifts.tolist()


def test_between_the_speeds_a_walker_keeps_its_gait() -> None:
    from gait_systems.params import gait_for
    between = GaitParams.for_speed(1.9)  # under run_speed 2.0, over 2.0 - run_hysteresis 0.2
    assert gait_for(between, running=True) and not gait_for(between, running=False)


def test_an_intent_runs_at_its_speed_and_gives_back_the_walkers_own_parameters() -> None:
    esper.switch_world("intent-run")
    gs.install_gait_systems(flat_profile())
    brisk, stroll = gs.presets["brisk"], gs.presets["stroll"]
    entity = gs.spawn_walker(canonical_model(), brisk)
    intent = gs.WalkIntent(speed=3.2)
    esper.add_component(entity, intent)

    def run_for(seconds: float) -> float:
        """Simulate; the hips' mean speed over the last second (m/s)."""
        xs = []
        for _ in range(int(seconds * 60)):
            esper.process(1 / 60)
            xs.append(gs.probe(entity).root_ws[[0, 2]])
        return float(np.linalg.norm(xs[-1] - xs[-61]))

    params = esper.component_for_entity(entity, gs.GaitParamsComponent)
    try:
        assert run_for(4.0) == pytest.approx(3.2, abs=0.25)
        assert gs.probe(entity).gait == "run" and params.params.runs
        intent.speed = 1.9  # within the hysteresis: it keeps running
        run_for(2.0)
        assert gs.probe(entity).gait == "run"
        intent.speed = 1.2
        assert run_for(4.0) == pytest.approx(1.2, abs=0.15)
        probe = gs.probe(entity)
        # brisk walks by the fast walk's table, and is still a walk to a game reading probe().gait
        assert probe.gait == "walk" and probe.gait_table == "walk_fast" and params.params is brisk
        intent.speed = 3.2
        run_for(2.0)
        gs.set_params(entity, stroll)  # a game's walking parameters: what the run now comes back to
        run_for(2.0)
        assert gs.probe(entity).gait == "run"
        intent.speed = None  # its own speed: the running parameters' (it runs on)
        assert run_for(2.0) == pytest.approx(3.2, abs=0.25)
        intent.speed = 0.8
        assert run_for(4.0) == pytest.approx(0.8, abs=0.15)
        assert params.params is stroll
        jog = gs.run_presets["jog"]
        gs.set_params(entity, jog)  # a game's running parameters are left as they are
        intent.speed = 1.0
        run_for(2.0)
        assert params.params is jog and gs.probe(entity).gait == "run"
    finally:
        esper.switch_world("default")
        esper.delete_world("intent-run")


def test_an_intent_runner_whose_walker_component_is_removed_is_forgotten() -> None:
    esper.switch_world("intent-run-removed")
    gs.install_gait_systems(flat_profile())
    entity = gs.spawn_walker(canonical_model(), gs.presets["normal"])
    gs.spawn_walker(canonical_model(), gs.presets["normal"], position=(0.0, 3.0))  # one walks on
    esper.add_component(entity, gs.WalkIntent(speed=3.2))
    try:
        for _ in range(30):
            esper.process(1 / 60)
        assert esper.component_for_entity(entity, gs.GaitParamsComponent).params.runs
        esper.remove_component(entity, Walker)  # a game's own despawn: the entity stays
        for _ in range(3):
            esper.process(1 / 60)
        assert gs.gait_world().pool.count == 1
    finally:
        esper.switch_world("default")
        esper.delete_world("intent-run-removed")


@pytest.mark.parametrize(("lane", "reach"), [("up 12x35", 15.0), ("down 12x35", 15.0), ("down 17x28", 9.0),
                                             ("flights 17x28", 10.0)])
def test_a_walker_runs_and_walks_again_on_stairs_within_the_bounds(lane: str, reach: float) -> None:
    """A walker asked to run at 3 m/s as it reaches the flight and to walk again on it
    (:func:`benchmarks.run_stairs.measure`, adult): every joint under 15 deg a frame (up 12 x 35 cm the
    first walking toe off after a two-tread running step snapped the knee 54 deg; down 17 x 28 cm the first
    running landing, on the walk's foothold by the nose, 44), planted feet still, heel and ball out of the
    ground, the swinging ones above it, no backward knee; it runs on at the run's pace (``reach``, m: up 12
    x 35 cm two treads a step, 17.0 m; a tread a step after the switch reached 11.4). On the 17 x 28 cm
    flights the run pushing off the last tread of the first turned a knee 15.3 deg a frame (14.0 since
    ``run_planning.TOE_OFF_KNEE`` is 40 deg)."""
    r = run_stairs.measure(resolve_model("adult"), lane, 3.0, 12.0, switch=True)
    assert r["step"] < 15.0, (r["step"], r["where"])
    assert r["slip"] < 0.003
    assert r["sole"] > -0.005
    assert r["clear"] > 0.0
    assert r["knee"][0] > 0.0
    assert r["distance"] > reach  # (the switches at 2.5 and 7.5 s)
