"""A bot that plays the beacon game with the keys a person has: the proof that the game can be won.

The bot looks at what a player sees (where its walker is and faces, where the lit beacon is, the
ground's walls and ledges, here the arena's reachable ground) and presses and lets go of keys through
:meth:`game_demo.session.Session.press` / ``release``, the path every key of the window takes: no
teleporting, no calls into the game. It plans a way over the reachable ground (A* on the arena's grid,
keeping away from walls), holds Left / Right to aim at a point a little way along it, holds Up to walk
(with Shift on the straights), Down to walk slowly round bends and neither to turn on the spot at
sharp corners.

``python -m game_demo.bot --shots DIR`` plays a game in an off-screen window and saves screenshots of
its start, the first beacon reached and the result screen (the README's series).
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from game_demo import play
from game_demo.arena import CELL, Arena
from game_demo.game import heading_toward, wrap_angle
from game_demo.session import Session

Point = tuple[float, float]

LOOK_AHEAD = 1.2
"""How far along its way (m) the bot aims."""
PASSED = 0.7
"""Way points this near (m) count as passed (the walker cannot circle a point inside its turn)."""
AIM_TOLERANCE = math.radians(5.0)
"""Aim errors under this are left alone (no turn key)."""
WALK_CONE = math.radians(25.0)
"""The bot walks while its walker faces within this of the way, walks slowly (Down) within
:data:`SLOW_CONE` (short steps turn tightly), and beyond that turns on the spot."""
SLOW_CONE = math.radians(60.0)
BRISK_CONE = math.radians(15.0)
"""Shift is held while the aim is within this of the way and the way runs straight on."""
WALL_CLEARANCE = (0.5, 1.0)
"""Ground nearer than the first (m) to an edge or unreachable ground costs much more to walk (the walk's
look-ahead stops or turns the walker there), and less up to the second: the way keeps off walls."""
REPLAN_S = 3.0
"""The way is planned again at least this often (wanderers move, the walker drifts), seconds."""
STUCK_S = 4.0
"""Walking this long without getting 0.4 m on, the bot backs off: it turns aside for a second."""


@dataclass
class Bot:
    """Plays :attr:`session`'s game (see the module docstring).

    Attributes:
        session: the session whose keys it presses.
        way: world points of the planned way to the lit beacon, nearest first.
        held: key names held down now.
    """

    session: Session
    way: list[Point] = field(default_factory=list)
    held: set[str] = field(default_factory=set)
    _planned_for: Point | None = None
    _since_plan: float = 0.0
    _anchor: Point = (0.0, 0.0)
    _still_s: float = 0.0
    _dodge_s: float = 0.0
    _cost: np.ndarray | None = None

    def act(self, dt: float) -> None:
        """Look and press or let go of keys for the next ``dt`` seconds."""
        game = self.session.state.game
        if game is None or game.run.over or game.player not in self.session.state.walkers:
            self._keys(set())
            return
        here = play.player_xz(game)
        self._since_plan += dt
        if self._planned_for != game.run.beacon or self._since_plan > REPLAN_S or not self.way:
            self.way = plan_way(game.arena, here, game.run.beacon, self._clearance(game.arena))
            self._planned_for, self._since_plan = game.run.beacon, 0.0
        while len(self.way) > 1 and math.dist(here, self.way[0]) < PASSED:
            self.way.pop(0)
        self._watch_progress(here, dt)
        goal = _point_along(here, self.way, LOOK_AHEAD)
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
            if abs(aim_error) < BRISK_CONE and _straight(here, self.way) and math.dist(here, goal) > 0.8:
                keys.add("LSHIFT")
        elif abs(facing_error) < SLOW_CONE:
            keys.add("DOWN")
        self._keys(keys)

    def _clearance(self, arena: Arena) -> np.ndarray:
        if self._cost is None or self._cost.shape != arena.reachable.shape:
            self._cost = wall_costs(arena.clear)
        return self._cost

    def _watch_progress(self, here: Point, dt: float) -> None:
        if not self.held & {"UP", "DOWN"} or math.dist(here, self._anchor) > 0.4:
            self._anchor, self._still_s = here, 0.0
            return
        self._still_s += dt
        if self._still_s > STUCK_S:
            self._dodge_s, self._still_s, self.way = 1.0, 0.0, []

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


def _point_along(here: Point, way: list[Point], distance: float) -> Point:
    """The point ``distance`` m along ``way`` from ``here`` (its end when shorter)."""
    left, prev = distance, here
    for p in way:
        step = math.dist(prev, p)
        if step >= left:
            t = left / max(step, 1e-9)
            return prev[0] + t * (p[0] - prev[0]), prev[1] + t * (p[1] - prev[1])
        left, prev = left - step, p
    return way[-1] if way else here


def _straight(here: Point, way: list[Point], distance: float = 3.0) -> bool:
    """True when the next ``distance`` m of ``way`` keep within 20 degrees of one heading."""
    ahead = [p for p in way if math.dist(here, p) <= distance]
    if len(ahead) < 2:
        return False
    first = heading_toward(here, ahead[0])
    return all(abs(wrap_angle(heading_toward(here, p) - first)) < math.radians(20.0) for p in ahead[1:])


def wall_costs(clear: np.ndarray) -> np.ndarray:
    """Extra cost ``(nz, nx)`` of walking each grid node by its distance from nodes not ``clear``
    (unreachable or at an edge; a breadth-first distance in cells): 20 within :data:`WALL_CLEARANCE`'s
    first distance, falling from 4 to 0 up to its second."""
    near, far_m = WALL_CLEARANCE
    far = np.full(clear.shape, np.inf)
    queue = deque()
    for r, c in zip(*np.nonzero(~clear), strict=True):
        far[r, c] = 0.0
        queue.append((r, c))
    nz, nx = clear.shape
    limit = far_m / CELL + 1
    while queue:
        r, c = queue.popleft()
        if far[r, c] >= limit:
            continue
        for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= rr < nz and 0 <= cc < nx and far[rr, cc] > far[r, c] + 1:
                far[rr, cc] = far[r, c] + 1
                queue.append((rr, cc))
    metres = far * CELL
    return np.where(metres < near, 20.0, 4.0 * np.clip((far_m - metres) / (far_m - near), 0.0, 1.0))


def plan_way(arena: Arena, start: Point, goal: Point, extra: np.ndarray) -> list[Point]:
    """World points of the cheapest way over reachable ground clear of edges from ``start`` to ``goal`` (A*
    on the arena's grid, 8 neighbours, ``extra`` cost per node near walls); the straight line when none is
    found."""
    reach = arena.clear.copy()  # reachable, and off the edges' feet and tops (the walk stops there)
    s, g = arena.node(*start), arena.node(*goal)
    reach[s] = True
    if not reach[g]:
        return [goal]
    nz, nx = reach.shape
    best = {s: 0.0}
    came: dict[tuple[int, int], tuple[int, int]] = {}
    todo = [(0.0, s)]
    steps = [(dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    while todo:
        _, node = heapq.heappop(todo)
        if node == g:
            break
        r, c = node
        for dr, dc, length in steps:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < nz and 0 <= cc < nx) or not reach[rr, cc] or not arena.passable(node, (rr, cc)):
                continue
            if dr and dc and not all(reach[m] and arena.passable(node, m) and arena.passable(m, (rr, cc))
                                     for m in ((r + dr, c), (r, c + dc))):  # no cutting corners
                continue
            cost = best[node] + length * (1.0 + extra[rr, cc])
            if cost < best.get((rr, cc), math.inf):
                best[(rr, cc)], came[(rr, cc)] = cost, node
                heapq.heappush(todo, (cost + math.hypot(rr - g[0], cc - g[1]), (rr, cc)))
    if g not in came and g != s:
        return [goal]
    way, node = [goal], g
    while node in came:
        node = came[node]
        way.append(arena.point(*node))
    return way[::-1][1:] if len(way) > 1 else way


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
