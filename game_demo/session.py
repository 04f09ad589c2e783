"""The demo as a player meets it, without a window: the simulation clock and step, and the keys.

:class:`Session` runs the fixed-step simulation (the gait, then the game) and turns key presses
into actions; :class:`game_demo.app.DemoApp` gives it the window's keys by name (pyglet's
``key.symbol_string``), so a test or a bot pressing keys here plays exactly as a person at the
keyboard does. The window itself keeps what needs a picture: spawning under the cursor, the camera.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

import esper

from engine.app import FixedStepClock
from game_demo import play, plots
from game_demo import state as actions
from game_demo.game import SteerKeys
from game_demo.route import Guide

CATCH_UP_STEPS = 15
"""Most simulation steps one tick of the clock runs (a quarter second at 60 Hz): a slow frame is
caught up in simulated time, so the game clock keeps to real time down to about 4 frames a second."""

STEER_KEYS = {"UP": "forward", "W": "forward", "DOWN": "back", "S": "back", "LEFT": "left", "A": "left",
              "RIGHT": "right", "D": "right", "LSHIFT": "brisk", "RSHIFT": "brisk"}
"""Key names that steer the player while playing -> the :class:`game_demo.game.SteerKeys` field they hold."""

WALK_KEYS = ("UP", "W")
"""Keys that close the help screen of a new game (the player starts walking)."""

DISPLAY_KEYS = {"_1": "skin", "_2": "skeleton", "_3": "both"}

SPEED_WINDOW_S = 3.0
"""Real seconds over which :attr:`Session.clock_share` is measured."""


class Session:
    """The demo's simulation, game and keys (see the module docstring).

    Attributes:
        state: the demo state (walkers, terrain, the game or None).
        clock: the fixed-step clock; its ``process`` is :meth:`step`.
        help: show the help screen (a new game starts with it, a walking key or H closes it; opened by H
            while the clock runs, it pauses the game until closed).
        panel_open: show the parameter panel (closed while playing, Tab opens it).
        best_score: the best score of this session's finished games.
        best_before: the best score before the latest finished game (its result screen compares).
        focus: world ``(x, z)`` the level of detail centres on (the window sets the camera's look-at).
        on_step: called with ``dt`` after every simulation step (the window's orbit camera).
        guide: the way from the player to the lit beacon (the HUD's arrow points along it).
        sim_ms: smoothed time per simulation step, milliseconds; total_sim_s, steps: over the run.
    """

    def __init__(self, state: actions.DemoState, on_step: Callable[[float], None] | None = None) -> None:
        self.state = state
        self.clock = FixedStepClock(process=self.step, max_steps=CATCH_UP_STEPS)
        self.help = state.game is not None
        self._help_paused = False
        self.panel_open = state.game is None
        self.best_score = self.best_before = 0
        self.focus: tuple[float, float] | None = None
        self.on_step = on_step
        self.guide = Guide()
        self.sim_ms: float | None = None
        self.total_sim_s = 0.0
        self.steps = 0
        self._shares: deque[tuple[float, float]] = deque()

    # --- simulation ---------------------------------------------------------------------------------
    def step(self, dt: float) -> None:
        """One simulation step of ``dt`` seconds: level of detail, the gait, the game (or the watched
        walkers' wrap at the course end), the plots."""
        state = self.state
        actions.update_lod(state, self.focus or self._player_xz())
        start = time.perf_counter()
        esper.process(dt)
        spent = time.perf_counter() - start
        ms = 1000.0 * spent
        self.sim_ms = ms if self.sim_ms is None else self.sim_ms + 0.1 * (ms - self.sim_ms)
        self.total_sim_s += spent
        self.steps += 1
        state.sim_time += dt
        game = state.game
        if game is None:
            actions.wrap_walkers(state)
        elif game.player in state.walkers:
            was_over = game.run.over
            play.game_step(game, state.walkers, dt)
            if not game.run.over:
                self.guide.update(game.arena, play.player_xz(game), game.run.beacon, dt)
            if game.run.over and not was_over:
                self.best_before, self.best_score = self.best_score, max(self.best_score, game.run.score)
        elif state.walkers:  # a model or terrain switch made new walkers: a new game with them
            self.new_game(game.seed)
        plots.record_plots(state)
        if self.on_step is not None:
            self.on_step(dt)

    def _player_xz(self) -> tuple[float, float]:
        game = self.state.game
        if game is not None and game.player in self.state.walkers:
            return play.player_xz(game)
        return (0.0, 0.0)

    def measure_clock(self, real_s: float, sim_s: float) -> None:
        """Account one frame: ``real_s`` seconds passed, ``sim_s`` of them were simulated (not paused)."""
        if self.clock.paused or real_s <= 0.0:
            return
        self._shares.append((real_s, sim_s))
        while sum(r for r, _ in self._shares) - self._shares[0][0] > SPEED_WINDOW_S:
            self._shares.popleft()

    @property
    def clock_share(self) -> float | None:
        """Simulated seconds per real second over the last :data:`SPEED_WINDOW_S` (None before a second
        of frames): under 1 where the computer cannot keep up or the time scale slows the game."""
        real = sum(r for r, _ in self._shares)
        return None if real < 1.0 else sum(s for _, s in self._shares) / real

    # --- the game -------------------------------------------------------------------------------------
    def new_game(self, seed: int) -> None:
        """A new game with the present walkers (the first is the player) and seed ``seed``."""
        old = self.state.game
        cruise = old.steering.cruise_control if old is not None else False
        self.state.game = play.start_game(self.state.walkers, self.state.arena, seed, self.state.layout,
                                          cruise_control=cruise)
        self.guide.forget()

    def play_again(self) -> None:
        """Every walker back at the start, a new game with the next seed (help stays as it is)."""
        seed = self.state.game.seed + 1 if self.state.game is not None else self.state.seed
        actions.restart_crowd(self.state)
        self.new_game(seed)

    # --- keys ---------------------------------------------------------------------------------------
    def press(self, name: str) -> str | None:
        """A key pressed (pyglet's ``key.symbol_string``: ``"UP"``, ``"W"``, ``"LSHIFT"``, ``"_1"``...).

        Returns what only the window can do (``"spawn"`` under the cursor, ``"camera"`` to cycle it,
        ``"close"``), else None.
        """
        game, state = self.state.game, self.state
        if game is not None and name in STEER_KEYS:
            setattr(game.keys, STEER_KEYS[name], True)
            if self.help and name in WALK_KEYS:
                self._show_help(False)
        elif name == "R" and game is not None and state.walkers:
            self.play_again()
        elif name == "K" and game is not None:
            game.steering.cruise_control = not game.steering.cruise_control
            game.steering.cruise = 0.0
        elif name == "M" and game is not None:
            game.mouse.on = not game.mouse.on
            state.message = "facing the mouse cursor: the keys move" if game.mouse.on else "keys steer"
        elif name == "H":
            self._show_help(not self.help)
        elif name == "TAB":
            self.panel_open = not self.panel_open
        elif name == "SPACE":
            self.clock.paused, self._help_paused = not self.clock.paused, False
        elif name == "PERIOD":
            self.clock.single_step()
        elif name == "D":  # when watching (playing, D turns right)
            state.skinning = "dqs" if state.skinning == "lbs" else "lbs"
        elif name in DISPLAY_KEYS:
            state.display = DISPLAY_KEYS[name]
        else:
            return {"N": "spawn", "C": "camera", "ESCAPE": "close"}.get(name)
        return None

    def _show_help(self, shown: bool) -> None:
        """Open or close the help screen; opened while the game's clock runs, it pauses until closed."""
        game = self.state.game
        self.help = shown
        if shown and game is not None and game.started and not game.run.over and not self.clock.paused:
            self.clock.paused = self._help_paused = True
        elif not shown and self._help_paused:
            self.clock.paused = self._help_paused = False

    def release(self, name: str) -> None:
        """A key let go."""
        if self.state.game is not None and name in STEER_KEYS:
            setattr(self.state.game.keys, STEER_KEYS[name], False)

    def release_all(self) -> None:
        """Let go of every steering key (the window lost the keyboard: its releases will not come)."""
        if self.state.game is not None:
            self.state.game.keys = SteerKeys()
