"""The beacon game: keys steer the player, beacons score and move on, the clock runs out, wanderers wander."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import esper
import numpy as np
import pytest

import gait_systems
from game_demo import game as rules
from game_demo import play
from game_demo import state as actions
from game_demo.options import parse_options
from game_demo.terrains import COURSE, COURSE_RAMP_ANGLE, STEP_HEIGHT, course_terrain

STEP = 1.0 / 60.0


def run_game(state: actions.DemoState, seconds: float) -> None:
    """Simulate ``seconds`` as the demo does: the gait, then the game's step."""
    for _ in range(int(round(seconds / STEP))):
        esper.process(STEP)
        play.game_step(state.game, state.walkers, STEP)


@pytest.fixture
def course_game():
    state = actions.new_state("adult", "course", walkers=3)
    state.game = play.start_game(state.walkers, state.arena, 4, state.layout)
    return state


def test_held_keys_give_the_walk_speed_and_cruise_control_keeps_one():
    steer = rules.PlayerSteering(0.3)
    assert steer.speed(rules.SteerKeys()) == 0.0, "nothing held: stand"
    assert steer.speed(rules.SteerKeys(forward=True)) == rules.WALK_SPEED
    assert steer.speed(rules.SteerKeys(forward=True, brisk=True)) == rules.RUN_SPEED
    assert steer.speed(rules.SteerKeys(back=True)) == rules.SLOW_SPEED
    steer, keys = rules.PlayerSteering(0.3, cruise_control=True), rules.SteerKeys(forward=True)
    for _ in range(60):
        steer.update(keys, STEP, walker_heading=0.3)
    assert steer.cruise == pytest.approx(rules.MIN_WALK_SPEED + rules.SPEED_RATE, abs=1e-9)
    assert steer.speed(rules.SteerKeys(brisk=True)) == rules.RUN_SPEED
    keys = rules.SteerKeys(left=True)
    steer.update(keys, 0.2, walker_heading=0.3)
    assert steer.heading == pytest.approx(0.3 + 0.2 * rules.TURN_RATE), "left turns toward positive heading"
    for _ in range(120):
        steer.update(keys, STEP, walker_heading=0.3)
    assert steer.heading == pytest.approx(0.3 + rules.TURN_LEAD), "the wish runs only so far ahead"
    steer.update(rules.SteerKeys(right=True), 0.1, walker_heading=0.3 + rules.TURN_LEAD)
    assert steer.heading == pytest.approx(0.3 + rules.TURN_LEAD - 0.1 * rules.TURN_RATE)
    for _ in range(200):
        steer.update(rules.SteerKeys(back=True), STEP, walker_heading=0.0)
    assert steer.cruise == 0.0 and steer.speed(rules.SteerKeys()) == 0.0, "below the slowest walk: stand"


@pytest.fixture
def lone_player():
    state = actions.new_state("adult", "course", walkers=1)
    state.game = play.start_game(state.walkers, state.arena, 4, state.layout)
    return state


def test_held_keys_steer_the_players_walker(lone_player):
    course_game = lone_player
    game = course_game.game
    intent = esper.component_for_entity(game.player, gait_systems.WalkIntent)
    start = gait_systems.probe(game.player)
    heading0 = float(start.heading)
    game.keys.forward = True
    run_game(course_game, 1.5)
    assert intent.speed > 1.0, "holding up speeds the walk up"
    run_game(course_game, 1.0)
    moved = gait_systems.probe(game.player).root_ws - start.root_ws
    forward = np.array([math.cos(heading0), 0.0, -math.sin(heading0)])
    assert float(moved @ forward) > 1.5, f"the walker walked ahead, moved {moved}"
    game.keys.left = True
    run_game(course_game, 1.5)
    game.keys.left = False
    assert intent.heading > heading0 + 0.5, "holding left turns the wish left"
    middle = gait_systems.probe(game.player)
    run_game(course_game, 2.5)
    end = gait_systems.probe(game.player)
    assert rules.wrap_angle(end.heading - heading0) > 0.5, "the walker turned left"
    leftward = np.array([-math.sin(heading0), 0.0, -math.cos(heading0)])
    assert float((end.root_ws - middle.root_ws) @ leftward) > 0.8, "and walks off to its left"


def test_the_mouse_mode_faces_the_cursor_while_the_keys_move_the_walker(lone_player):
    """M's mode: the walker turns to face the ground under the cursor and walks where the keys say
    relative to the camera (here up: along the view), sideways to its facing."""
    game = lone_player.game
    start = gait_systems.probe(game.player)
    heading0 = float(start.heading)
    x0, z0 = float(start.root_ws[0]), float(start.root_ws[2])
    left = (x0 - 20.0 * math.sin(heading0), z0 - 20.0 * math.cos(heading0))  # far off to its left
    game.mouse.on, game.mouse.look_at, game.mouse.view_heading = True, left, heading0
    run_game(lone_player, 4.0)
    intent = esper.component_for_entity(game.player, gait_systems.WalkIntent)
    assert intent.look_at == left and intent.speed == 0.0, "standing, it only looks"
    now = gait_systems.probe(game.player)
    toward = rules.heading_toward((float(now.root_ws[0]), float(now.root_ws[2])), left)
    assert abs(rules.wrap_angle(now.heading - toward)) < math.radians(10.0), "it turned on the spot"
    assert abs(rules.wrap_angle(now.heading - heading0 - math.pi / 2)) < math.radians(12.0)
    game.keys.forward = True
    middle = gait_systems.probe(game.player)
    run_game(lone_player, 4.0)
    end = gait_systems.probe(game.player)
    moved = end.root_ws - middle.root_ws
    ahead = np.array([math.cos(heading0), 0.0, -math.sin(heading0)])
    assert float(moved @ ahead) > 1.2, f"up walks along the view (to the walker's right), moved {moved}"
    toward = rules.heading_toward((float(end.root_ws[0]), float(end.root_ws[2])), left)
    assert abs(rules.wrap_angle(end.heading - toward)) < math.radians(15.0), "still facing the cursor"
    game.mouse.on = False
    run_game(lone_player, 0.5)
    assert intent.look_at is None and intent.facing is None, "the keys' mode faces where it walks again"


def press_keys_toward(game: play.Game, goal: tuple[float, float]) -> None:
    """Hold left or right to face ``goal`` and up to walk (a player's thumbs)."""
    probe = gait_systems.probe(game.player)
    error = rules.wrap_angle(rules.heading_toward((probe.root_ws[0], probe.root_ws[2]), goal) - probe.heading)
    game.keys.left, game.keys.right = error > 0.1, error < -0.1
    game.keys.forward = True


def test_keys_take_the_player_up_the_stair_hill_to_its_beacon():
    state = actions.new_state("adult", "course", walkers=1)
    state.game = game = play.start_game(state.walkers, state.arena, 1, state.layout)
    assert game.run.beacon == COURSE.stairs_top(), "the first beacon is on the stair hill"
    x0, z0, x1, z1 = COURSE.stairs_rect()
    route = [(x0 - 1.5, 0.5 * (z0 + z1)), game.run.beacon]  # round to the foot of the stairs, then up
    highest = -np.inf
    for _ in range(int(25.0 / STEP)):
        here = gait_systems.probe(game.player).root_ws
        highest = max(highest, float(here[1] - state.terrain.height(np.array(x0 - 3.0), np.array(z0))))
        if len(route) > 1 and math.dist((here[0], here[2]), route[0]) < 0.6:
            route.pop(0)
        press_keys_toward(game, route[0])
        esper.process(STEP)
        if play.game_step(game, state.walkers, STEP):
            break
    assert game.run.reached == 1 and game.run.score > rules.POINTS_PER_BEACON, "reached within par"
    assert game.run.beacon != COURSE.stairs_top(), "the next beacon is elsewhere"
    hips = gait_systems.probe(game.player).root_ws
    assert hips[1] - state.terrain.height(np.array(hips[0]), np.array(hips[2])) > 0.6, "standing on the top"
    assert highest > 0.6 + 4 * STEP_HEIGHT, "the hips rose with the stairs"


def scripted_run(spots: list[tuple[float, float]]) -> rules.BeaconRun:
    return rules.BeaconRun(iter(spots), player_start=(0.0, 0.0))


def test_reaching_a_beacon_scores_and_lights_the_next():
    run = scripted_run([(5.0, 0.0), (5.0, 8.0), (-3.0, 8.0), (0.0, 0.0)])
    assert (run.beacon, run.upcoming) == ((5.0, 0.0), (5.0, 8.0))
    assert not run.update((3.0, 0.0), 1.0), "two metres short is not there"
    assert run.score == 0 and run.time_left == pytest.approx(rules.START_TIME_S - 1.0)
    assert run.update((5.0, 0.5), 1.0)
    par = 5.0 / rules.PAR_SPEED + rules.PAR_SLACK_S
    assert run.last_points == round(rules.POINTS_PER_BEACON + rules.POINTS_PER_SECOND * (par - 2.0))
    assert run.score == run.last_points and run.reached == 1 and run.streak == 1
    assert (run.beacon, run.upcoming) == ((5.0, 8.0), (-3.0, 8.0)), "the next beacon is lit, another shown"
    assert run.time_left == pytest.approx(rules.START_TIME_S - 2.0 + rules.BEACON_TIME_S)
    assert f"+{run.last_points}!" in run.hud_line(), "the points show for a moment"
    run.update((0.0, 0.0), rules.NOTICE_S)
    assert "!" not in run.hud_line()
    first = run.score
    assert run.update((5.0, 8.0), 1.0)
    assert run.streak == 2 and run.score > first + 2 * rules.POINTS_PER_BEACON, "a streak doubles the points"


def test_a_slow_beacon_breaks_the_streak_and_earns_no_bonus():
    run = scripted_run([(2.0, 0.0), (4.0, 0.0), (60.0, 0.0), (0.0, 0.0), (1.0, 1.0)])
    run.update((2.0, 0.0), 0.5)
    run.update((4.0, 0.0), 0.5)
    assert run.streak == 2
    run.update((10.0, 0.0), run.par_s + 1.0)
    assert run.update((4.0, 0.0), 0.0) is False, "the beacon moved on: the old place scores nothing"
    assert run.update((60.0, 0.0), 0.0)
    assert run.streak == 1 and run.last_points == rules.POINTS_PER_BEACON


def test_the_clock_runs_out_and_the_player_stops(course_game):
    game = course_game.game
    game.keys.forward = True
    game.run.time_left = 0.5
    run_game(course_game, 0.6)
    assert game.run.over and game.run.time_left == 0.0
    assert "TIME UP" in game.run.hud_line()
    score = game.run.score
    assert not game.run.update(game.run.beacon, 1.0), "nothing scores after the clock ran out"
    assert game.run.score == score
    assert esper.component_for_entity(game.player, gait_systems.WalkIntent).speed == 0.0


def test_wanderers_receive_paths_and_new_ones_when_done(course_game):
    game = course_game.game
    wanderers = [e for e in course_game.walkers if e != game.player]
    assert not esper.has_component(game.player, gait_systems.PathFollower), "the player is steered by keys"
    paths = {e: esper.component_for_entity(e, gait_systems.PathFollower) for e in wanderers}
    pieces = [COURSE.stairs_rect(), COURSE.ramp_rect()]
    (x0, x1), (z0, z1) = COURSE.x_range, COURSE.z_range
    for follower in paths.values():
        assert len(follower.waypoints) >= 2 and not follower.loop
        for x, z in follower.waypoints:
            assert x0 < x < x1 and z0 < z < z1, "waypoints stay on the course"
            assert rules.segment_clear((x, z), (x, z), pieces, 0.5), "no waypoint by a piece's side"
    run_game(course_game, 4.0)  # time to turn round toward a waypoint behind
    for e in wanderers:
        probe = gait_systems.probe(e)
        toward = rules.heading_toward(play._xz(e), paths[e].waypoints[paths[e].index])
        assert abs(rules.wrap_angle(toward - probe.heading)) < 0.5, "wanderers turn to walk their paths"
    done = wanderers[0]
    paths[done].done = True
    assert play.give_paths(game, course_game.walkers) == [done]
    assert esper.component_for_entity(done, gait_systems.PathFollower) is not paths[done]


def test_a_wanderer_that_makes_no_headway_gets_a_new_path():
    watch = rules.StuckWatch()
    steps = int(rules.STUCK_S / 0.5)
    for i in range(steps):
        assert watch.update({1: (0.01 * i, 0.0), 2: (0.3 * i, 0.0)}, 0.5) == [], "not yet / walking on"
    assert watch.update({1: (0.1, 0.0), 2: (0.3 * steps, 0.0)}, 0.5) == [1], "marking time for STUCK_S"
    assert watch.update({2: (0.3 * steps, 0.0)}, 0.5) == [] and 1 not in watch.anchors, "gone: forgotten"


def test_beacons_visit_the_stairs_the_ramp_and_open_hills():
    arena = actions.new_state("adult", "course", walkers=0).arena
    spots = rules.CourseSpots(arena, np.random.default_rng(0), COURSE).beacons()
    places = [next(spots) for _ in range(12)]
    assert places[0] == COURSE.stairs_top() and places[2] == COURSE.ramp_top_point()
    assert places[4] == COURSE.stairs_top()
    hills = places[1::2]
    pieces = [COURSE.stairs_rect(), COURSE.ramp_rect()]
    assert all(rules.segment_clear(p, p, pieces) for p in hills)
    assert len(set(hills)) == len(hills), "each hill beacon is a new place"
    for i in range(1, len(places), 2):
        assert math.dist(places[i - 1], places[i]) >= rules.BEACON_SPACING, "hill beacons lie well apart"


def test_course_has_a_stair_hill_and_a_ramp_that_meet_level_ground():
    terrain = course_terrain(seed=3, roughness=0.6)
    top_x, top_z = COURSE.stairs_top()
    assert terrain.height(np.array(top_x), np.array(top_z)) == pytest.approx(5 * STEP_HEIGHT)
    rx, rz = COURSE.ramp_top_point()
    rise = math.tan(COURSE_RAMP_ANGLE) * COURSE.ramp_length
    assert terrain.height(np.array(rx), np.array(rz)) == pytest.approx(rise)
    x0, z0, x1, z1 = COURSE.stairs_rect()
    ends = terrain.height(np.array([x0 - 0.3, x1 + 0.3]), np.array([top_z, top_z]))
    assert np.abs(ends).max() < 0.02, "the stairs start and end on level ground"
    ramp_ends = terrain.height(np.array([rx, rx]), np.array([COURSE.ramp_rect()[1] - 0.3,
                                                             COURSE.ramp_rect()[3] + 0.3]))
    assert np.abs(ramp_ends).max() < 0.02, "so does the ramp"
    xs, zs = np.meshgrid(np.linspace(*COURSE.x_range, 50), np.linspace(*COURSE.z_range, 40))
    assert np.ptp(terrain.height(xs, zs)) > 0.3, "the rest is hills"


def test_play_is_the_default_without_frames():
    interactive = parse_options([])
    assert interactive.play and interactive.terrain == "course" and interactive.camera == "chase"
    headless = parse_options(["--frames", "3"])
    assert not headless.play and headless.terrain == "flat" and headless.camera == "follow"
    assert parse_options(["--frames", "3", "--play"]).play
    with pytest.raises(ValueError, match="--walkers"):
        parse_options(["--play", "--walkers", "0"])


@pytest.mark.gl
def test_the_game_window_steers_with_keys_and_draws_beacons_and_the_hud(gl_window):
    from pyglet.window import key

    from engine.app import run
    from engine.render.gpu import read_pixels_rgba
    from game_demo.app import DemoApp
    from game_demo.panel import PANEL_WIDTH

    options = parse_options(["--frames", "30", "--walkers", "2", "--play", "--size", "960x360"])
    state = actions.new_state(options.model, options.terrain, options.seed, walkers=options.walkers)
    state.game = play.start_game(state.walkers, state.arena, options.seed, state.layout)
    state.camera_mode = options.camera
    app = DemoApp(options, state)
    app.on_key_press(key.UP, 0)
    app.on_key_press(key.A, 0)
    assert state.game.keys.forward and state.game.keys.left
    app.on_key_release(key.A, 0)
    assert not state.game.keys.left
    app.on_key_press(key.LSHIFT, 0)
    app.on_deactivate()
    assert not state.game.keys.brisk and not state.game.keys.forward, "focus lost: no key stays held"
    app.on_key_press(key.W, 0)
    shots = []
    run(app.window, app.clock, app.draw, frames=options.frames,
        after_frame=lambda f: shots.append(read_pixels_rgba(960, 360)) if f == options.frames - 1 else None)
    assert esper.component_for_entity(state.game.player, gait_systems.WalkIntent).speed > 0.5
    width, height = app.window.get_framebuffer_size()
    app.window.switch_to()
    app.renderer.draw(gait_systems.walker_poses(), app.camera, width, height)
    plain = read_pixels_rgba(width, height)
    changed = np.abs(shots[0][..., :3].astype(int) - plain[..., :3].astype(int)).sum(axis=-1) > 30
    assert changed[:40, PANEL_WIDTH + 10:].sum() > 100, "the HUD line is drawn at the top, beside the panel"
    beacon = app.camera.project(np.array([*state.game.run.beacon[:1], 1.5, state.game.run.beacon[1]]), width,
                                height)
    col, row = int(beacon[0]), int(height - 1 - beacon[1])
    assert 0 <= col < width and 40 <= row < height, "the first beacon is in view ahead"
    assert changed[row - 3:row + 4, col - 3:col + 4].all(), "the beacon pillar is drawn"
    app.close()


@pytest.mark.gl
def test_the_command_line_plays_headless_and_saves_a_screenshot(tmp_path):
    shot = tmp_path / "game.png"
    env = dict(os.environ, PYGLET_HEADLESS="true", PYOPENGL_PLATFORM="egl")
    result = subprocess.run([sys.executable, "-m", "game_demo", "--play", "--frames", "3", "--walkers", "2",
                             "--size", "320x200", "--no-panel", "--screenshot", str(shot)],
                            cwd=Path(__file__).resolve().parents[2], env=env, capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert shot.stat().st_size > 1000


def test_game_over_draws_no_beacons_instead_of_failing(course_game):
    game = course_game.game
    assert len(play.beacon_markers(game, course_game.terrain).base_ws) == 3, "lit pillar, its ring, next"
    game.run.time_left = 0.0
    markers = play.beacon_markers(game, course_game.terrain)
    assert markers.base_ws.shape == (0, 3) and markers.color.shape == (0, 4), "time up: nothing to draw"


@pytest.mark.gl
def test_the_window_draws_through_game_over(gl_window):
    from engine.app import run
    from game_demo.app import DemoApp

    options = parse_options(["--frames", "6", "--walkers", "1", "--play", "--size", "320x200"])
    state = actions.new_state(options.model, options.terrain, options.seed, walkers=options.walkers)
    state.game = play.start_game(state.walkers, state.arena, options.seed, state.layout)
    state.game.started = True  # (the clock runs from the player's first step)
    state.game.run.time_left = 2 * STEP  # the clock runs out on the window's third frame
    app = DemoApp(options, state)
    run(app.window, app.clock, app.draw, frames=options.frames)
    assert state.game.run.over
    app.close()


def test_a_looking_wanderer_faces_each_way_in_turn_then_walks_on():
    look = rules.LookAround.from_heading(0.5)
    assert look.step(0.1) == pytest.approx(rules.wrap_angle(0.5 + rules.LOOK_TURNS[0]))
    assert look.step(rules.LOOK_S) == pytest.approx(rules.wrap_angle(0.5 + rules.LOOK_TURNS[1]))
    assert look.step(rules.LOOK_S) == pytest.approx(0.5)
    assert look.step(rules.LOOK_S) is None


def test_wanderers_sometimes_stop_and_look_around_between_paths(course_game, monkeypatch):
    monkeypatch.setattr(play, "LOOK_CHANCE", 1.0)
    game = course_game.game
    wanderer = course_game.walkers[1]
    esper.component_for_entity(wanderer, gait_systems.PathFollower).done = True
    heading = float(gait_systems.probe(wanderer).heading)
    run_game(course_game, STEP)
    assert wanderer in game.looking and not esper.has_component(wanderer, gait_systems.PathFollower)
    intent = esper.component_for_entity(wanderer, gait_systems.WalkIntent)
    assert intent.speed == 0.0
    assert intent.facing == pytest.approx(rules.wrap_angle(heading + rules.LOOK_TURNS[0]))
    run_game(course_game, rules.LOOK_S - 0.2)  # it stopped, then turned to look left
    turned = float(gait_systems.probe(wanderer).heading)
    assert abs(rules.wrap_angle(turned - heading - rules.LOOK_TURNS[0])) < math.radians(15.0), turned
    run_game(course_game, 2 * rules.LOOK_S + 0.5)
    assert wanderer not in game.looking, "done looking"
    assert esper.has_component(wanderer, gait_systems.PathFollower), "it walks on along a new path"
    assert not esper.has_component(wanderer, gait_systems.WalkIntent)
