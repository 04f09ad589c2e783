"""A bot that plays the beacon game with the keys a person has: the proof that the game can be won.

The bot looks at what a player sees (where its walker is and faces, and the way to the lit beacon the
HUD's arrow shows, the session's :class:`game_demo.route.Guide`) and presses and lets go of keys
through :meth:`game_demo.session.Session.press` / ``release``, the path every key of the window
takes: no teleporting, no calls into the game. It holds Left / Right to aim at a point a little way
along the way, holds Up to walk (with Shift on the straights), Down to walk slowly round bends and
neither to turn on the spot at sharp corners.

``python -m game_demo.bot --shots DIR`` plays a game in an off-screen window and saves screenshots of
its start, the first beacon reached and the result screen (the README's series).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from game_demo import play
from game_demo.game import heading_toward, wrap_angle
from game_demo.route import point_along
from game_demo.session import Session

Point = tuple[float, float]

LOOK_AHEAD = 1.2
"""How far along its way (m) the bot aims."""
AIM_TOLERANCE = math.radians(5.0)
"""Aim errors under this are left alone (no turn key)."""
WALK_CONE = math.radians(25.0)
"""The bot walks while its walker faces within this of the way, walks slowly (Down) within
:data:`SLOW_CONE` (short steps turn tightly), and beyond that turns on the spot."""
SLOW_CONE = math.radians(60.0)
BRISK_CONE = math.radians(15.0)
"""Shift is held while the aim is within this of the way and the way runs straight on."""
STUCK_S = 4.0
"""Walking this long without getting 0.4 m on, the bot backs off: it turns aside for a second."""


@dataclass
class Bot:
    """Plays :attr:`session`'s game (see the module docstring).

    Attributes:
        session: the session whose keys it presses.
        held: key names held down now.
    """

    session: Session
    held: set[str] = field(default_factory=set)
    _anchor: Point = (0.0, 0.0)
    _still_s: float = 0.0
    _dodge_s: float = 0.0

    def act(self, dt: float) -> None:
        """Look and press or let go of keys for the next ``dt`` seconds."""
        game = self.session.state.game
        if game is None or game.run.over or game.player not in self.session.state.walkers:
            self._keys(set())
            return
        here = play.player_xz(game)
        way = self.session.guide.way  # the way the HUD's arrow shows
        if not way:
            self._keys(set())
            return
        self._watch_progress(here, dt)
        goal = point_along(here, way, LOOK_AHEAD)
        toward = heading_toward(here, goal)
        aim_error = wrap_angle(toward - game.steering.heading)
        facing_error = wrap_angle(toward - float(_walker_heading(game)))
        keys = set()
        if self._dodge_s > 0.0:
            self._dodge_s -= dt
            keys.add("RIGHT")
        elif aim_error > AIM_TOLERANCE:
            keys.add("LEFT")
        elif aim_error < -AIM_TOLERANCE:
            keys.add("RIGHT")
        if abs(facing_error) < WALK_CONE:
            keys.add("UP")
            if abs(aim_error) < BRISK_CONE and _straight(here, way) and math.dist(here, goal) > 0.8:
                keys.add("LSHIFT")
        elif abs(facing_error) < SLOW_CONE:
            keys.add("DOWN")
        self._keys(keys)

    def _watch_progress(self, here: Point, dt: float) -> None:
        if not self.held & {"UP", "DOWN"} or math.dist(here, self._anchor) > 0.4:
            self._anchor, self._still_s = here, 0.0
            return
        self._still_s += dt
        if self._still_s > STUCK_S:
            self._dodge_s, self._still_s = 1.0, 0.0
            self.session.guide.forget()

    def _keys(self, wanted: set[str]) -> None:
        """Press what is wanted and not held, let go of what is held and not wanted."""
        for name in sorted(self.held - wanted):
            self.session.release(name)
        for name in sorted(wanted - self.held):
            self.session.press(name)
        self.held = set(wanted)


def _walker_heading(game: play.Game) -> float:
    from gait_systems import probe

    return float(probe(game.player).heading)


def _straight(here: Point, way: list[Point], distance: float = 3.0) -> bool:
    """True when the next ``distance`` m of ``way`` keep within 20 degrees of one heading."""
    ahead = [p for p in way if math.dist(here, p) <= distance]
    if len(ahead) < 2:
        return False
    first = heading_toward(here, ahead[0])
    return all(abs(wrap_angle(heading_toward(here, p) - first)) < math.radians(20.0) for p in ahead[1:])


def play_game(session: Session, seconds: float, beacons: int, dt: float = 1.0 / 60.0, on_frame=None) -> float:
    """Let a :class:`Bot` play ``session``'s game until ``beacons`` are reached, the game is over or
    ``seconds`` of game time have passed; returns the game time played. ``on_frame(bot)`` runs after
    every step (pictures)."""
    bot = Bot(session)
    played = 0.0
    run = session.state.game.run
    while played < seconds and run.reached < beacons and not run.over:
        bot.act(dt)
        session.clock.advance(dt)
        played += dt
        if on_frame is not None:
            on_frame(bot)
        run = session.state.game.run
    bot._keys(set())
    return played


def main(argv: list[str] | None = None) -> int:
    """``python -m game_demo.bot``: play a game off-screen; ``--shots DIR`` saves ``game_start.png``,
    ``game_beacon.png`` (the first beacon reached) and ``game_over.png``."""
    import argparse
    import os

    from game_demo.gui_backend import configure_headless

    p = argparse.ArgumentParser(prog="python -m game_demo.bot", description=main.__doc__.splitlines()[0])
    p.add_argument("--shots", metavar="DIR", help="save the three screenshots into this folder")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--size", default="1280x720")
    p.add_argument("--every", type=int, default=10, help="draw every N-th frame (the camera follows)")
    a = p.parse_args(argv)
    configure_headless()
    from game_demo import state as actions
    from game_demo.app import DemoApp
    from game_demo.options import parse_options

    options = parse_options(["--frames", "1", "--play", "--size", a.size, "--seed", str(a.seed)])
    state = actions.new_state(options.model, options.terrain, options.seed, walkers=options.walkers)
    state.game = play.start_game(state.walkers, state.arena, options.seed, state.layout)
    state.camera_mode = options.camera
    app = DemoApp(options, state)
    shots = {}

    def shoot(name: str) -> None:
        app.window.switch_to()
        app.draw()
        if a.shots:
            os.makedirs(a.shots, exist_ok=True)
            app.save_frame(os.path.join(a.shots, f"{name}.png"))
        app.window.flip()
        shots[name] = True

    for _ in range(30):
        app.clock.advance(app.clock.step_s)
    shoot("game_start")
    frame = [0]

    def on_frame(bot: Bot) -> None:
        frame[0] += 1
        run = app.state.game.run
        if run.reached == 1 and "game_beacon" not in shots and run.beacon_age > 0.3:
            shoot("game_beacon")
        elif frame[0] % a.every == 0:
            app.window.switch_to()
            app.draw()
            app.window.flip()

    played = play_game(app.session, 600.0, 10_000, on_frame=on_frame)
    for _ in range(60):
        app.clock.advance(app.clock.step_s)
    shoot("game_over")
    run = app.state.game.run
    print(f"bot: {run.reached} beacons, score {run.score}, best streak x{run.best_streak}, "
          f"{played:.0f} s played")
    app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
