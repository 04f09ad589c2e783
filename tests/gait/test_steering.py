"""Steering kernels and components (issue 6): neighbour search, frame re-anchoring, wishes, avoidance."""

from __future__ import annotations

import esper
import numpy as np
import pytest

import gait_systems as gs
from engine.terrain import flat_heightfield
from gait_systems.kernels import avoid_query, avoidance, neighbours, safe_speed, steering
from gait_systems.kernels.spaces import WF_POINT
from gait_systems.pool import TURNED_COLUMNS, columns_in
from gait_systems.recording import record_walk
from tests.gait.conftest import canonical_model


@pytest.fixture
def world(request: pytest.FixtureRequest):
    name = f"steer-{request.node.name}"
    esper.switch_world(name)
    gait = gs.install_gait_systems(flat_heightfield((60.0, 60.0), 1.0, origin=(-30.0, -30.0)))
    yield gait
    esper.switch_world("default")
    esper.delete_world(name)


@pytest.mark.parametrize("side", [3.0, 12.0, 80.0])  # dense (33 per m^2), crowd-like, sparse
def test_nearest_neighbours_match_a_brute_force_search(side: float) -> None:
    rng = np.random.default_rng(2)
    pos = rng.uniform(-side / 2, side / 2, size=(300, 2))
    pos[:5] = pos[5]  # coincident points count as neighbours, never as their own
    pos[6] = (1e5, -3e5)  # one far from everyone: bigger cells, same answers
    query = np.arange(0, 300, 3)
    idx, dist = neighbours.nearest_neighbours(pos, query, 4.0, 7)
    d = np.linalg.norm(pos[query, None] - pos[None], axis=-1)
    d[np.arange(query.size), query] = np.inf
    want = np.sort(np.where(d < 4.0, d, np.inf), axis=1)[:, :7]
    assert np.array_equal(np.isinf(dist), np.isinf(want)) and np.array_equal(idx < 0, np.isinf(want))
    assert np.allclose(dist[~np.isinf(want)], want[~np.isinf(want)])
    got = np.take_along_axis(d, np.maximum(idx, 0), axis=1)
    assert np.allclose(np.where(idx < 0, np.inf, got), dist)  # the rows named are at those distances
    assert neighbours.nearest_neighbours(pos[:1], [0], 4.0, 7)[0].tolist() == [[-1] * 7]


def test_wrap_angle_and_heading_to_follow_the_engine_convention() -> None:
    assert np.allclose(steering.wrap_angle([3 * np.pi, -3 * np.pi + 0.1]), [-np.pi, -np.pi + 0.1])
    # heading 0 walks toward +X; +pi/2 toward -Z (left is -Z, heading turns about +Y).
    h = steering.heading_to(np.zeros((2, 2)), np.array([[1.0, 0.0], [0.0, -1.0]]))
    assert np.allclose(h, [0.0, np.pi / 2])


def test_desired_motion_slows_near_a_target_and_for_sharp_turns() -> None:
    pos = np.zeros((3, 2))
    target = np.array([[5.0, 0.0], [0.5, 0.0], [0.0, 5.0]])
    h, v = steering.desired_motion(pos, pos, np.zeros(3), np.zeros(3), np.full(3, 1.3), target,
                                   np.ones(3, dtype=bool), np.full(3, 0.1))
    assert v[0] == pytest.approx(1.3)
    assert v[1] == pytest.approx(steering.ARRIVE_GAIN * 0.4)
    assert h[2] == pytest.approx(-np.pi / 2) and v[2] == pytest.approx(1.3 * steering.TURN_SLOWEST)


def test_step_scale_closes_below_the_stop_speed_and_shortens_turning_steps() -> None:
    share = steering.step_scale(np.array([0.05, 1.3, 1.3, 9.0]), np.full(4, 1.3),
                                np.array([0.0, 0.0, steering.MAX_TURN, 0.0]))
    assert share[0] == 0.0 and share[1] == pytest.approx(1.0)
    assert share[2] == pytest.approx(1.0 - steering.TURN_SHORTEN)
    assert share[3] == pytest.approx(steering.MAX_STEP_SCALE)


def test_reanchor_keeps_every_world_position(world) -> None:
    e = gs.spawn_walker(canonical_model(), position=(1.0, 2.0), heading=0.4)
    for _ in range(40):
        esper.process(1 / 60)
    a, rows = world.pool.a, np.array([0])
    before = {name: world.to_world(a[name][rows].reshape(1, -1, 3)).copy() for name in columns_in(WF_POINT)}
    yaw_before = a["foot_yaw"][0] + a["heading"][0]
    body_before = gs.probe(e).heading
    steering.reanchor(a, rows, np.array([0.3]), np.array([0.5]), TURNED_COLUMNS)
    assert a["heading"][0] == pytest.approx(0.7)
    for name in columns_in(WF_POINT):
        assert np.allclose(world.to_world(a[name][rows].reshape(1, -1, 3)), before[name]), name
    assert np.allclose(a["foot_yaw"][0] + a["heading"][0], yaw_before)
    assert gs.probe(e).heading == pytest.approx(body_before)  # the body keeps its yaw for now


def test_pelvis_turned_by_zero_is_the_plain_pelvis() -> None:
    from gait_systems.kernels.pelvis import pelvis_position

    rng = np.random.default_rng(0)
    keys = rng.normal(size=(4, 8, 3))
    tau = rng.uniform(0, 3, size=4)
    assert np.allclose(pelvis_position(tau, keys, np.zeros(4)), pelvis_position(tau, keys))


def test_components_refuse_bad_values_naming_the_field() -> None:
    with pytest.raises(ValueError, match="speed"):
        gs.WalkIntent(speed=-1.0)
    with pytest.raises(ValueError, match="heading"):
        gs.WalkIntent(heading=float("nan"))
    with pytest.raises(ValueError, match="target"):
        gs.WalkIntent(target=(1.0,))
    with pytest.raises(ValueError, match="at least one"):
        gs.PathFollower(waypoints=[])
    with pytest.raises(ValueError, match=r"waypoints\[1\]"):
        gs.PathFollower(waypoints=[(0.0, 0.0), ("x", 1.0)])
    with pytest.raises(ValueError, match="index"):
        gs.PathFollower(waypoints=[(0.0, 0.0)], index=3)


def test_a_walker_without_a_component_walks_straight_as_before(world) -> None:
    e = gs.spawn_walker(canonical_model(), position=(0.0, 0.0), heading=0.3)
    rec = record_walk(240)
    assert np.all(rec.heading == 0.3) and gs.probe(e).heading == 0.3
    pelvis = rec.joints_ws[:, 0, 0]
    lateral = (pelvis[:, 0] * np.sin(0.3) + pelvis[:, 2] * np.cos(0.3))
    assert np.abs(lateral).max() < 0.05


def test_the_body_heading_turns_smoothly_toward_the_wish(world) -> None:
    e = gs.spawn_walker(canonical_model(), position=(0.0, 0.0))
    esper.add_component(e, gs.WalkIntent(speed=1.2, heading=1.2))
    headings = []
    for _ in range(240):
        esper.process(1 / 60)
        headings.append(gs.probe(e).heading)
    steps = np.abs(np.diff(headings))
    assert steps.max() < np.radians(3.0), np.degrees(steps.max())
    assert headings[-1] == pytest.approx(1.2, abs=0.05)


def test_the_body_starts_turning_within_half_a_cycle_of_a_heading_change(world) -> None:
    """Heading wishes changed at ten moments spread over a step: the frame turns at the next landing
    and the body follows from there (it used to wait for the trailing toe off: 0.38 s on average,
    0.60 s at worst)."""
    model = canonical_model()
    walkers = [gs.spawn_walker(model, position=(0.0, 4.0 * k)) for k in range(10)]
    for e in walkers:
        esper.add_component(e, gs.WalkIntent(speed=1.3, heading=0.0))
    frames = [240 + 7 * k for k in range(10)]  # 70 frames: more than half a 1.1 s cycle
    headings = []
    for i in range(frames[-1] + 60):
        for e, f in zip(walkers, frames, strict=True):
            if i == f:
                esper.component_for_entity(e, gs.WalkIntent).heading = 0.6
        esper.process(1 / 60)
        headings.append([gs.probe(e).heading for e in walkers])
    headings = np.array(headings)
    latency = np.array([np.argmax(np.abs(headings[f:, k]) > np.radians(1.0)) / 60
                        for k, f in enumerate(frames)])
    assert np.all(latency > 0) and latency.max() <= 0.5 * 1.1 + 2 / 60, latency
    assert latency.mean() < 0.3, latency
    assert np.abs(np.diff(headings, axis=0)).max() < np.radians(3.0)  # no snap


def test_segment_distance_measures_to_the_nearest_point_of_the_stretch() -> None:
    start, end = np.zeros((3, 2)), np.tile([2.0, 0.0], (3, 1))
    point = np.array([[1.0, 0.5], [-1.0, 0.0], [3.0, 1.0]])
    assert np.allclose(steering.segment_distance(point, start, end), [0.5, 1.0, np.sqrt(2.0)])
    assert steering.segment_distance(point[:1], start[:1], start[:1])[0] == pytest.approx(np.hypot(1.0, 0.5))


def test_avoidance_keeps_two_walkers_sent_through_each_other_apart(world) -> None:
    model = canonical_model()
    a = gs.spawn_walker(model, position=(-4.0, 0.0), heading=0.0)
    b = gs.spawn_walker(model, position=(4.0, 0.05), heading=np.pi)
    esper.add_component(a, gs.WalkIntent(speed=1.2, target=(4.0, 0.0)))
    esper.add_component(b, gs.WalkIntent(speed=1.2, target=(-4.0, 0.0)))
    rec = record_walk(600)
    rows = [int(np.nonzero(rec.entities == e)[0][0]) for e in (a, b)]
    gap = np.linalg.norm(rec.joints_ws[:, rows[0], 0, ::2] - rec.joints_ws[:, rows[1], 0, ::2], axis=-1)
    assert gap.min() > 0.5, f"pelvises came {gap.min():.2f} m apart"
    for e, goal in ((a, 4.0), (b, -4.0)):
        assert abs(gs.probe(e).root_ws[0] - goal) < 0.6  # both still get where they were sent


def test_a_held_avoidance_answer_is_asked_again_when_it_walks_into_someone_or_slows_for_nobody() -> None:
    """Between its asks a walker keeps the avoidance's last answer while it passes the velocity tests
    against its nearest and does not slow the walker where the way it wishes is clear."""
    pos = np.array([[0.0, 0.0], [1.5, 0.0]])  # walker 0 walks +x; walker 1 stands 1.5 m ahead of it
    motion = dict(heading=np.zeros(2), speed=np.array([1.2, 0.0]), clearance=np.ones(2),
                  pool=np.array([[1], [-1]]), rows=np.array([0]))

    def holds(h: float, v: float, wish_h: float, wish_v: float) -> bool:
        return bool(safe_speed.still_clear(pos, asked_h=np.array([h, 0.0]), asked_v=np.array([v, 0.0]),
                                           wish_h=np.array([wish_h, 0.0]), wish_v=np.array([wish_v, 0.0]),
                                           **motion)[0])

    assert not holds(0.0, 1.2, 0.0, 1.2)  # on into it: within 0.55 m in 0.8 s, under the 1 s headway
    assert holds(np.pi / 2, 1.2, np.pi / 2, 1.2)  # stepping aside past it
    assert holds(0.0, 0.0, 0.0, 1.2)  # standing for it, its wish blocked
    assert not holds(np.pi / 2, 0.4, np.pi / 2, 1.2)  # slowed, its wish clear: it asks again
    # and it asks every third 60 Hz sub-step, or at once where a foot lands (walker 1, the first)
    age, landed, dt = np.zeros(2), np.array([False, True]), np.full(2, 1.0 / 60.0)
    due = [avoid_query.avoid_due(landed if f == 0 else np.zeros(2, dtype=bool), dt, age) for f in range(4)]
    assert [d.tolist() for d in due] == [[False, True], [False, False], [True, False], [False, True]]


def test_path_follower_walks_its_waypoints_and_reports_done(world) -> None:
    e = gs.spawn_walker(canonical_model(), position=(0.0, 0.0))
    path = gs.PathFollower(waypoints=[(2.5, 0.0), (2.5, 2.5)], arrive_radius=0.5, speed=1.2)
    esper.add_component(e, path)
    for _ in range(600):
        esper.process(1 / 60)
    root = gs.probe(e).root_ws
    assert path.index == 1 and path.done
    assert np.hypot(root[0] - 2.5, root[2] - 2.5) < 0.3


def test_the_threaded_mode_steers_exactly_as_one_thread() -> None:
    """gs.set_threads: the neighbour search and the avoidance share their rows among threads, each row
    worked out as on one thread, so a dense crowd's asked headings and speeds are the same bit for bit."""
    import numba

    rng = np.random.default_rng(5)
    n = 600
    pos = rng.uniform(0.0, 17.0, (n, 2))  # about 2 walkers per m^2
    wish_h, now_h = rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)
    wish_v, now_v = rng.uniform(0.0, 1.8, n), rng.uniform(0.0, 1.6, n)
    steered, has_target = rng.uniform(size=n) < 0.8, rng.uniform(size=n) < 0.5
    target = rng.uniform(0.0, 17.0, (n, 2))

    def steer() -> tuple[np.ndarray, ...]:
        h, v = avoid_query.avoid_neighbours(pos, wish_h, wish_v, steered, 1.0, now_heading=now_h,
                                         now_speed=now_v, target_xz=target, has_target=has_target)
        return h, v, neighbours.nearest_neighbours(pos, np.arange(n), 6.0, 24)[0]

    one = steer()
    assert np.any(one[1][steered] < wish_v[steered] - 0.1) and np.any(one[0][steered] != wish_h[steered])
    if numba.config.NUMBA_NUM_THREADS < 2:  # a one-core machine has no threaded mode to compare
        with pytest.raises(ValueError, match="set_threads: count"):
            gs.set_threads(2)
        return
    try:
        gs.set_threads(2)
        two = steer()
    finally:
        gs.set_threads(1)
    for a, b in zip(one, two, strict=True):
        assert np.array_equal(a, b)
    for kernel in (neighbours._nearest_rows, avoidance._avoid_rows):  # cached apart (the plain version
        plain, threaded = kernel.plain, kernel.threaded[0]  # once loaded the threaded one from the cache)
        assert plain.py_func.__qualname__ != threaded.py_func.__qualname__
        files = [getattr(getattr(k._cache, "_cache_file", None), "_index_name", None)
                 for k in (plain, threaded)]
        assert files[0] != files[1] or files[0] is None  # (None: no cache where nothing is writable)


@pytest.mark.parametrize("count", [0, -1, 2.0, True, 10_000])
def test_set_threads_refuses_a_bad_count_naming_it(count) -> None:
    with pytest.raises(ValueError, match="set_threads: count must be a whole number"):
        gs.set_threads(count)
