"""The game as a player's keys drive it, without a window (issue 17): hold to walk, turns that stop,
play again from the start, the clock kept to real time, and a bot that wins with the same keys."""

from __future__ import annotations

import math

import esper
import numpy as np
import pytest

import gait_systems
from game_demo import game as rules
from game_demo import play
from game_demo import state as actions
from game_demo.bot import play_game
from game_demo.session import CATCH_UP_STEPS, Session

STEP = 1.0 / 60.0


def new_session(walkers: int = 1, terrain: str = "course", seed: int = 1) -> Session:
    state = actions.new_state("adult", terrain, walkers=walkers)
    state.game = play.start_game(state.walkers, state.arena, seed, state.layout)
    return Session(state)


def advance(session: Session, seconds: float) -> None:
    for _ in range(int(round(seconds / STEP))):
        session.clock.advance(STEP)


def test_the_walker_walks_while_up_is_held_and_stands_when_it_is_not():
    session = new_session()
    game = session.state.game
    intent = esper.component_for_entity(game.player, gait_systems.WalkIntent)
    assert session.help, "a new game starts with the help screen"
    session.press("UP")
    assert not session.help, "walking closes it"
    advance(session, 2.0)
    assert intent.speed == rules.WALK_SPEED
    session.press("LSHIFT")
    advance(session, 0.1)
    assert intent.speed == rules.RUN_SPEED
    session.release("LSHIFT")
    advance(session, 1.5)
    session.release("UP")
    start = play.player_xz(game)
    advance(session, 2.5)
    assert intent.speed == 0.0
    advance(session, 1.5)
    assert math.dist(start, play.player_xz(game)) < 2.0, "stopped within three steps of letting go"
    session.press("K")
    assert game.steering.cruise_control, "K: cruise control"
    session.press("UP")
    advance(session, 1.0)
    session.release("UP")
    advance(session, 0.5)
    assert intent.speed > rules.MIN_WALK_SPEED, "cruising on without the key"


def test_turning_stops_when_the_key_is_let_go():
    session = new_session()
    game = session.state.game
    session.press("UP")
    advance(session, 1.5)
    aim0 = game.steering.heading
    session.press("LEFT")
    advance(session, 0.8)
    session.release("LEFT")
    aim1 = game.steering.heading
    assert aim1 - aim0 > math.radians(30.0), "holding left turns the aim"
    advance(session, 1.5)
    assert game.steering.heading == pytest.approx(aim1, abs=1e-9), "let go: the aim stays"
    walker = float(gait_systems.probe(game.player).heading)
    assert abs(rules.wrap_angle(walker - aim1)) < math.radians(8.0), "the walker faces the aim, no further"


def test_r_brings_every_walker_back_to_the_start_with_a_new_game():
    session = new_session(walkers=3)
    state = session.state
    start = play.player_xz(state.game)
    session.press("UP")
    advance(session, 3.0)
    assert math.dist(start, play.player_xz(state.game)) > 2.0
    seed = state.game.seed
    session.press("R")
    assert state.game.seed == seed + 1 and state.game.run.score == 0
    assert math.dist(start, play.player_xz(state.game)) < 0.05, "the player is back at the start"
    assert len(state.walkers) == 3


def test_help_opened_during_a_game_stops_its_clock_until_closed():
    session = new_session()
    run = session.state.game.run
    advance(session, 1.0)
    assert run.time_left == play.START_TIME_S and not session.clock.paused, "before the first step"
    session.press("UP")
    advance(session, 1.0)
    session.press("H")
    left = run.time_left
    advance(session, 2.0)
    assert session.help and session.clock.paused and run.time_left == left, "reading the help costs no time"
    session.press("H")
    advance(session, 1.0)
    assert not session.clock.paused and run.time_left < left, "H closes it and the clock runs on"
    session.press("H")
    session.press("SPACE")
    assert not session.clock.paused, "Space plays on under the help"
    session.press("H")
    assert not session.help and not session.clock.paused, "closing the help leaves the play running"


def test_whole_games_through_game_over_and_play_again(monkeypatch):
    """Three games of a short clock, each played to its end and started again with R."""
    session = new_session(walkers=3)
    for game_number in range(3):
        game = session.state.game
        game.run.time_left = 3.0
        session.press("UP")
        session.press("LEFT")
        advance(session, 3.5)
        assert game.run.over and esper.component_for_entity(game.player, gait_systems.WalkIntent).speed == 0.0
        assert session.best_score >= game.run.score
        advance(session, 1.0)  # the result screen stays, nothing moves the player
        session.release("LEFT")
        session.release("UP")
        session.press("R")
        assert not session.state.game.run.over, f"game {game_number + 2} runs"
    assert session.state.game.seed == 4


def test_slow_frames_are_caught_up_in_game_time():
    session = new_session()
    session.clock.advance(0.2)  # one frame of 0.2 s (5 frames a second)
    assert session.clock.steps == 12, "every step of it simulated"
    session.clock.advance(1.0)
    assert session.clock.steps == 12 + CATCH_UP_STEPS, "a stall longer than that is not caught up"
    for _ in range(30):
        session.measure_clock(0.1, 0.05)
    assert session.clock_share == pytest.approx(0.5), "and the share of real time is said"


def test_a_terrain_switch_while_paused_shows_the_new_walkers_at_once():
    session = new_session(walkers=2, terrain="flat")
    session.press("SPACE")
    actions.switch_terrain(session.state, "stairs")
    shown = np.concatenate([b.entities for b in gait_systems.walker_poses()]).tolist()
    assert sorted(shown) == sorted(session.state.walkers)
    advance(session, 0.5)
    assert session.clock.steps == 0, "still paused"


def test_a_bot_with_the_players_keys_reaches_five_beacons_within_three_minutes():
    """Issue 17's proof that the game can be won: the default course, the default crowd."""
    session = new_session(walkers=5, seed=1)
    played = play_game(session, 180.0, 5)
    run = session.state.game.run
    assert run.reached >= 5, f"{run.reached} beacons in {played:.0f} s, score {run.score}"
    assert not run.over and played < 180.0
