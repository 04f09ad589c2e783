"""Level of detail with far walkers simulated every N frames (issue 8, ``far_update_interval``).

Near walkers must come out as without level of detail; far ones keep walking at the world's pace in
N-frame steps (no NaN, feet planted and above the ground, the same footsteps) and are drawn
interpolated between their updates; each frame simulates the near walkers and one N-th of the far.
"""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_profile, hills_heightfield
from gait_systems.kernels import clock
from gait_systems.lod import LodSettings, set_lod
from gait_systems.processors import LegsProcessor
from gait_systems.recording import toe_tips
from tests.gait.conftest import canonical_model

FRAMES = 180
INTERVAL = 4
INTERVALS = (4, 8)
"""Update intervals the far walkers are checked at (8: the crowd benchmark's recommended setting)."""
NEAR = 10.0
# (x, z), heading, preset: four walkers around the listener at (0, 0), eight 30-45 m away.
CROWD = [((0.0, 0.0), 0.3, "normal"), ((2.0, 1.0), 2.0, "brisk"), ((-1.5, 2.0), -1.0, "elderly"),
         ((1.0, -2.5), 3.0, "stroll"), ((40.0, 0.0), 1.0, "normal"), ((41.0, 3.0), -2.0, "weary"),
         ((38.0, -3.0), 0.0, "confident"), ((0.0, 42.0), -0.6, "brisk"), ((-35.0, 5.0), 2.5, "stroll"),
         ((-30.0, -30.0), 0.8, "elderly"), ((5.0, -40.0), -2.2, "normal"), ((30.0, 30.0), 1.7, "weary")]
N_NEAR = 4


def _drawn() -> dict[int, np.ndarray]:
    """Entity -> drawn joint matrices ``(J, 4, 4)`` of the last frame."""
    return {int(e): m for b in gs.walker_poses() for e, m in zip(b.entities, b.joint_ws, strict=True)}


def _toe_tips_ws(gait) -> dict[int, np.ndarray]:
    """Entity -> the toes' tips ``(2, 3)`` in the world (the contact a heel-off foot rolls onto), as
    :func:`gait_systems.recording.record_walk` records them."""
    p = gait.pool
    toes_pitch = p.view("foot_pitch") + p.view("toe_bend")
    tips = gait.to_world(toe_tips(p.view("toe_wf"), p.view("foot_yaw"), toes_pitch, p.view("toe_len")))
    return dict(zip(p.view("entity").tolist(), tips, strict=True))


def simulate(terrain, interval: int = INTERVAL) -> tuple[dict, int, dict[int, int]]:
    """Per LOD off / on (far walkers simulated every ``interval`` frames): per entity per frame drawn
    joint matrices, probed heel and toe heights above the ground, heel, toe and toes' tip points, leg
    phases and canonical joints; footstep events; rows simulated per frame; the pool's time debts. And the
    hips joint's index and each entity's update interval at the end (frames: ``interval``, fewer for a
    walker whose sub-step cannot carry that many frames)."""
    model = canonical_model()
    out = {}
    for lod in (False, True):
        esper.switch_world("lod-update-test")
        gait = gs.install_gait_systems(terrain)
        if lod:
            set_lod(LodSettings(near_distance=NEAR, far_update_interval=interval), listener=(0.0, 0.0))
        legs = next(s for s in gait.stages if isinstance(s, LegsProcessor))
        simulated = []
        step = legs.step
        legs.step = lambda seen=simulated, pool=gait.pool, step=step: (seen.append(pool.count), step())
        entities = [gs.spawn_walker(model, gs.presets[p], position=xz, heading=h) for xz, h, p in CROWD]
        poses, feet, events = {e: [] for e in entities}, {e: [] for e in entities}, []
        for _ in range(FRAMES):
            esper.process(1 / 60)
            drawn = _drawn()
            tips = _toe_tips_ws(gait)
            for e in entities:
                poses[e].append(drawn[e].copy())
                pr = gs.probe(e)
                pts = np.concatenate([pr.heel_ws, pr.toe_ws, tips[e]])
                phase = [clock.PHASE_NAMES.index(name) for name, _ in pr.phase]
                feet[e].append(np.concatenate([pts[:4, 1] - terrain.height(pts[:4, 0], pts[:4, 2]),
                                               pts.ravel(), phase, *pr.joints_ws.values()]))
            events += [(ev.entity, ev.foot, ev.kind, ev.time, *ev.position_ws) for ev in gs.footstep_events()]
        debt = gait.pool.view("lod_debt_s").copy()
        if lod:
            own = gait.lod.update_intervals(gait.pool.view("cycle_s"), 1 / 60)
            intervals = dict(zip(gait.pool.view("entity").tolist(), own.tolist(), strict=True))
        esper.switch_world("default")
        esper.delete_world("lod-update-test")
        out[lod] = ({e: np.array(p) for e, p in poses.items()}, {e: np.array(f) for e, f in feet.items()},
                    events, np.array(simulated), debt)
    return out, model.skeleton.names.index("hips"), intervals


@pytest.fixture(scope="module", params=INTERVALS, ids=lambda n: f"every{n}")
def runs(request):
    """:func:`simulate` on random hills, far walkers simulated every 4 and every 8 frames."""
    return simulate(hills_heightfield((120.0, 120.0), 1.0, roughness=0.7, seed=11, amplitude=1.2,
                                      origin=(-60.0, -60.0)), request.param)


@pytest.fixture(scope="module")
def flat_runs():
    """:func:`simulate` on flat ground."""
    return simulate(flat_profile())


def test_near_walkers_are_unchanged_on_flat_ground(flat_runs):
    _assert_near_walkers_unchanged(flat_runs)


def test_near_walkers_are_unchanged_on_hills(runs):
    """Where swing adaptation lifts: each step stops lifting on its own, so level of detail changing
    who shares a near walker's planning batch changes nothing."""
    _assert_near_walkers_unchanged(runs)


def _assert_near_walkers_unchanged(run) -> None:
    off, on = run[0][False], run[0][True]
    for e in list(off[0])[:N_NEAR]:
        # Simulated state (float64 probes: feet, canonical joints) to rounding (every root search
        # and swing adaptation stops per row, whoever shares the batch; numpy may round batches of
        # other sizes differently, 1e-9 seen), drawn float32 poses to their last bit.
        np.testing.assert_allclose(on[1][e], off[1][e], rtol=0.0, atol=1e-8, err_msg=f"near walker {e}")
        np.testing.assert_allclose(on[0][e], off[0][e], rtol=2e-7, atol=2e-7, err_msg=f"near walker {e}")


def test_each_frame_simulates_the_near_walkers_and_a_share_of_the_far(runs):
    simulated, intervals = runs[0][True][3], runs[2]
    far = len(CROWD) - N_NEAR
    assert simulated.size == FRAMES
    # After the first frame (everyone is posed once) a frame simulates the near walkers and the far
    # walkers whose turn it is (by entity, each every its interval frames).
    assert np.all(simulated[1:] >= N_NEAR)
    assert np.all(simulated[1:] < N_NEAR + far)
    per_frame = sum(1.0 / intervals[e] for e in list(intervals)[N_NEAR:])
    assert np.sum(simulated[1:] - N_NEAR) == pytest.approx((FRAMES - 1) * per_frame, abs=far)


def test_far_walkers_keep_the_pace_and_step_where_they_did(runs):
    (ev_off, ev_on), debt, intervals = (runs[0][False][2], runs[0][True][2]), runs[0][True][4], runs[2]
    assert np.all(debt < np.array(list(intervals.values())) / 60 + 1e-9)  # at most one update behind
    for e in list(runs[0][False][0])[N_NEAR:]:
        interval = intervals[e]
        off = [ev for ev in ev_off if ev[0] == e and ev[2] == "heel_strike"]
        on = [ev for ev in ev_on if ev[0] == e and ev[2] == "heel_strike"]
        assert len(off) >= 4 and abs(len(on) - len(off)) <= 1, f"far walker {e}: {len(on)} vs {len(off)}"
        n = min(len(on), len(off))
        assert [ev[1] for ev in on[:n]] == [ev[1] for ev in off[:n]]
        # The same heel strikes, at most one update late, within 3 cm.
        lag = np.array([a[3] - b[3] for a, b in zip(on[:n], off[:n], strict=True)])
        assert np.all(lag > -1e-9) and np.all(lag < interval / 60 + 1e-9), f"far walker {e}: {lag}"
        where = np.array([np.subtract(a[4:], b[4:]) for a, b in zip(on[:n], off[:n], strict=True)])
        assert np.max(np.hypot(where[:, 0], where[:, 2])) < 0.03, f"far walker {e}"


def test_far_walkers_feet_are_planted_and_above_the_ground(runs):
    feet_off, feet_on = runs[0][False][1], runs[0][True][1]
    for e in list(feet_off)[N_NEAR:]:
        on, off = feet_on[e], feet_off[e]
        assert np.all(np.isfinite(on))
        # Heel and toe points no lower under the ground than in full detail (+ 5 mm).
        assert np.min(on[:, :4]) > min(np.min(off[:, :4]), 0.0) - 0.005, f"far walker {e}"
        points, phase = on[:, 4:22].reshape(-1, 3, 2, 3), on[:, 22:24]
        for side in (0, 1):
            # The heel stays where it landed until heel off, then the toes' tip until toe off (1 mm): the
            # heel rises about the ball, then the foot rolls on onto the tip, lifting the ball.
            for point, phases in ((0, (clock.LOADING, clock.MIDSTANCE)), (2, (clock.HEEL_OFF,))):
                held = np.isin(phase[1:, side], phases) & (phase[1:, side] == phase[:-1, side])
                moved = np.linalg.norm(np.diff(points[:, point, side], axis=0), axis=1)[held]
                assert moved.size > 10 and np.max(moved) < 1e-3, f"far walker {e} foot {side} point {point}"


def test_far_walkers_are_drawn_between_their_updates(runs):
    (off, on), hips, intervals = (runs[0][False][0], runs[0][True][0]), runs[1], runs[2]
    for e in list(off)[N_NEAR:]:
        n = intervals[e]
        assert np.all(np.isfinite(on[e]))
        # The drawn hips move on every frame (interpolated), not in N-frame jumps...
        step = np.linalg.norm(np.diff(on[e][n:, hips, :3, 3], axis=0), axis=1)
        assert np.all(step > 1e-4) and np.max(step) < 3.0 * np.median(step), f"far walker {e}"
        # ...about N frames behind where the full simulation has them.
        lagged = on[e][2 * n:, hips, :3, 3] - off[e][n:-n, hips, :3, 3]
        assert np.max(np.linalg.norm(lagged, axis=1)) < 0.05, f"far walker {e}"


def test_bad_update_interval_names_the_field():
    esper.switch_world("lod-update-bad")
    gs.install_gait_systems(hills_heightfield((4.0, 4.0), 1.0, roughness=0.5, seed=1))
    try:
        for bad in (0, 2.0, True):
            with pytest.raises(ValueError, match="far_update_interval"):
                set_lod(LodSettings(far_update_interval=bad))
    finally:
        esper.switch_world("default")
        esper.delete_world("lod-update-bad")


def test_steered_far_walkers_reach_their_goals():
    """Far walkers with a WalkIntent target or a PathFollower get there in N-frame steps, and near
    ones steer around each other as without level of detail (the far ones are obstacles)."""
    esper.switch_world("lod-update-steer")
    gs.install_gait_systems(flat_profile())
    try:
        set_lod(LodSettings(near_distance=NEAR, far_update_interval=INTERVAL), listener=(0.0, 0.0))
        model = canonical_model()
        goals = {}
        for i, (x, z) in enumerate([(30.0, 0.0), (0.0, 35.0), (-32.0, 4.0), (20.0, -25.0)]):
            e = gs.spawn_walker(model, gs.presets["normal"], position=(x, z), heading=0.5 * i)
            goals[e] = (x + 3.0, z - 2.0)
            esper.add_component(e, gs.WalkIntent(target=goals[e], arrive_radius=0.2))
        path = gs.PathFollower(waypoints=[(42.0, 0.0), (42.0, 3.0)], speed=1.2)
        follower = gs.spawn_walker(model, gs.presets["brisk"], position=(38.0, 0.0), heading=0.0)
        esper.add_component(follower, path)
        near = [gs.spawn_walker(model, gs.presets["normal"], position=(-2.0 * s, 0.0), heading=0.0 if s > 0
                                else np.pi) for s in (1.0, -1.0)]
        for e, s in zip(near, (1.0, -1.0), strict=True):
            esper.add_component(e, gs.WalkIntent(target=(2.0 * s, 0.0), arrive_radius=0.2))
        for _ in range(600):
            esper.process(1 / 60)
        for e, goal in goals.items():
            assert np.hypot(*(gs.probe(e).root_ws[::2] - goal)) < 0.6, f"far walker {e}"
        assert path.done
        assert np.hypot(*(gs.probe(follower).root_ws[::2] - (42.0, 3.0))) < 0.6
        for e, s in zip(near, (1.0, -1.0), strict=True):
            assert np.hypot(*(gs.probe(e).root_ws[::2] - (2.0 * s, 0.0))) < 0.6, f"near walker {e}"
    finally:
        esper.switch_world("default")
        esper.delete_world("lod-update-steer")


def test_spawn_and_despawn_keep_the_drawn_crowd_whole_and_smooth():
    """Walkers come and go while far ones are drawn between updates (and a long frame and an empty
    one pass): every live walker is drawn, finite, and a far one's drawn hips do not jump when the
    rows around it move."""
    esper.switch_world("lod-update-churn")
    gs.install_gait_systems(flat_profile())
    try:
        set_lod(LodSettings(near_distance=NEAR, far_update_interval=3), listener=(0.0, 0.0))
        model = canonical_model()
        spots = [(0.0, 0.0), (30.0, 0.0), (0.0, 30.0), (-30.0, 2.0), (2.0, 2.0), (25.0, -25.0)]
        alive = [gs.spawn_walker(model, gs.presets["normal"], position=xz, heading=0.4 * i)
                 for i, xz in enumerate(spots)]
        hips = model.skeleton.names.index("hips")
        last, dts = {}, []
        for frame in range(90):
            if frame == 30:
                gs.despawn_walker(alive.pop(1))  # a far walker: the last row moves into its slot
                gs.despawn_walker(alive.pop(3))  # a near one
            if frame == 50:
                alive.append(gs.spawn_walker(model, gs.presets["brisk"], position=(-20.0, -28.0)))
            dts.append({60: 0.1, 61: 0.0}.get(frame, 1 / 60))
            esper.process(dts[-1])
            # A far walker updates every 3 frames and is drawn between its last two updates over the
            # next 3: a frame draws at most the motion of the longest of the last 7 frames.
            reach = 0.03 + 2.0 * max(dts[-7:])  # m, at 2 m/s
            drawn = _drawn()
            assert sorted(drawn) == sorted(alive)
            for e, m in drawn.items():
                assert np.all(np.isfinite(m))
                if e in last:
                    assert np.linalg.norm(m[hips, :3, 3] - last[e]) < reach, f"walker {e} at frame {frame}"
                last[e] = m[hips, :3, 3].copy()
        assert np.hypot(*(last[alive[-1]][::2] - (-20.0, -28.0))) < 1.5
    finally:
        esper.switch_world("default")
        esper.delete_world("lod-update-churn")
