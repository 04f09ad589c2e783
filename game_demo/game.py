"""The game's rules, without esper, GL or keys: player steering, beacons against the clock, wanderer paths.

Everything here takes plain positions and times, so tests drive it directly;
:mod:`game_demo.play` connects it to the walkers. Headings follow the engine
convention: 0 walks toward +x, positive turns left (toward -z).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from game_demo.arena import Arena
from game_demo.terrains import CourseLayout

Rect = tuple[float, float, float, float]
Point = tuple[float, float]

KEYS_HELP = ("Hold Up/W to walk (Shift: run, Down/S: slowly), Left/A and Right/D to turn; reach the "
             "orange beacon before the clock runs out (the arrow at the top points to it, the blue one is "
             "next). H help, Tab panel, Space pause, R play again, K cruise control, C camera, "
             "N spawns a walker under the cursor, M faces the mouse cursor (the keys then move the walker "
             "up, down, left and right on the screen).")
"""The game's keys, for the help screen, the panel and ``--help``."""

MIN_WALK_SPEED = 0.3
"""Slowest walk the gait takes (m/s); a desired speed below it means standing."""
WALK_SPEED = 1.4
"""Speed while the walk key is held, m/s."""
SLOW_SPEED = 0.6
"""Speed while the slow key is held (careful steps), m/s."""
MAX_SPEED = 1.6
"""Fastest cruise the up key reaches with cruise control on, m/s."""
RUN_SPEED = 3.2
"""Speed while the run key (Shift) is held, m/s: past the run speed, so the player runs
(:func:`game_demo.play.game_step` gives it the run preset's parameters)."""
SPEED_RATE = 0.8
"""Change of the cruise speed per second while up or down is held (cruise control), m/s^2."""
TURN_RATE = 1.5
"""Turn rate of the aim while left or right is held, rad/s."""
TURN_LEAD = math.radians(25.0)
"""Most the aim runs ahead of the walker's own heading (radians): the walker's most turn in one step
(``gait_systems.kernels.steering.MAX_TURN``), so it turns at its fastest while the key is held and at
most one step's turn after the key is let go."""

REACH_RADIUS = 1.0
"""Player within this horizontal distance of a beacon (m) reaches it."""
START_TIME_S = 60.0
"""Clock at the start, seconds."""
BEACON_TIME_S = 12.0
"""Seconds added to the clock per beacon reached."""
POINTS_PER_BEACON = 100
POINTS_PER_SECOND = 10
"""Time bonus per second a beacon is reached under its par time."""
PAR_SPEED = 0.8
"""A beacon's par time is its distance at this speed (m/s) plus :data:`PAR_SLACK_S`."""
PAR_SLACK_S = 5.0
NOTICE_S = 2.0
"""The points of a beacon just reached stay on the HUD line this long, seconds."""
MAX_STREAK = 5
"""The streak multiplier stops growing here."""
BEACON_SPACING = 8.0
"""A hill beacon lies at least this far from the previous beacon, metres."""
AREA_MARGIN = 3.0
"""Beacons and waypoints keep this far inside the playing area, metres."""
PIECE_CLEARANCE = 1.5
"""Hill beacons and wanderer legs keep this far from the stairs and the ramp (except crossing them), m."""
STUCK_S = 6.0
"""A wanderer that has not moved :data:`STUCK_DISTANCE` in this many seconds gets a new path."""
STUCK_DISTANCE = 0.5
"""Metres."""


@dataclass
class SteerKeys:
    """Which steering keys are held (arrows / WASD, and the run key, ``brisk``: Shift)."""

    forward: bool = False
    back: bool = False
    left: bool = False
    right: bool = False
    brisk: bool = False


@dataclass
class PlayerSteering:
    """The player's desired walk: a speed from the held keys (or a cruise speed they change) and an aim.

    Attributes:
        heading: the aim, radians: the turn keys turn it (at most :data:`TURN_LEAD` ahead of the walker,
            so turning stops soon after the key is let go); the chase camera looks along it.
        cruise: cruise control on: the desired speed up/down change and keep, m/s (0: standing).
        cruise_control: False (the default): walk while the walk key is held, stand when it is not.
    """

    heading: float = 0.0
    cruise: float = 0.0
    cruise_control: bool = False

    def update(self, keys: SteerKeys, dt: float, walker_heading: float) -> None:
        """Apply ``dt`` seconds of held keys; ``walker_heading`` is where the walker faces now (radians)."""
        if self.cruise_control and keys.forward:
            self.cruise = min(MAX_SPEED, max(self.cruise, MIN_WALK_SPEED) + SPEED_RATE * dt)
        if self.cruise_control and keys.back:
            self.cruise -= SPEED_RATE * dt
            if self.cruise < MIN_WALK_SPEED:
                self.cruise = 0.0
        turn = (float(keys.left) - float(keys.right)) * TURN_RATE * dt
        lead = wrap_angle(self.heading + turn - walker_heading)
        self.heading = walker_heading + float(np.clip(lead, -TURN_LEAD, TURN_LEAD))

    def speed(self, keys: SteerKeys) -> float:
        """The speed to walk at now, m/s: a run while its key is held (with the walk key, or cruising),
        else the walk or slow key's speed, or the cruise speed with cruise control."""
        if self.cruise_control:
            return RUN_SPEED if keys.brisk else self.cruise
        if keys.forward:
            return RUN_SPEED if keys.brisk else WALK_SPEED
        return SLOW_SPEED if keys.back else 0.0


@dataclass
class MouseFacing:
    """The second control mode (M): the player's walker faces the ground under the mouse cursor while
    the keys move it across the screen, up/W away from the camera, left/A to its left and so on, at the
    walk speed (brisk with Shift); the gait slows a walk sideways or backward to what it can.

    Attributes:
        on: the mode is on.
        look_at: world ``(x, z)`` of the ground under the cursor (None: none under it; the walker then
            keeps facing as it does).
        view_heading: the camera's horizontal view direction, radians (the window writes both).
    """

    on: bool = False
    look_at: Point | None = None
    view_heading: float = 0.0

    def move(self, keys: SteerKeys) -> tuple[float, float] | None:
        """Heading (radians) and speed (m/s) the held keys ask for, or None when no direction is held."""
        ahead = float(keys.forward) - float(keys.back)
        left = float(keys.left) - float(keys.right)
        if ahead == 0.0 and left == 0.0:
            return None
        return self.view_heading + math.atan2(left, ahead), RUN_SPEED if keys.brisk else WALK_SPEED


LOOK_CHANCE = 0.4
"""Share of the wanderers that, at the end of a path, stand and look around before their next one."""
LOOK_TURNS = (math.radians(70.0), math.radians(-75.0), 0.0)
"""The facings a wanderer looking around turns to, from its heading when it stopped (left, right, ahead)."""
LOOK_S = 4.0
"""Seconds a looking wanderer keeps each facing."""


@dataclass
class LookAround:
    """A wanderer standing to look around: it faces each of ``facings`` (radians) for :data:`LOOK_S`,
    then walks on."""

    facings: list[float]
    left_s: float = LOOK_S

    @classmethod
    def from_heading(cls, heading: float) -> LookAround:
        """Looking round from ``heading`` (radians): :data:`LOOK_TURNS` away from it in turn."""
        return cls([wrap_angle(heading + turn) for turn in LOOK_TURNS])

    def step(self, dt: float) -> float | None:
        """``dt`` seconds on: the facing to keep now, or None when done looking."""
        self.left_s -= dt
        while self.left_s <= 0.0 and self.facings:
            self.facings.pop(0)
            self.left_s += LOOK_S
        return self.facings[0] if self.facings else None


def view_heading(camera_yaw: float) -> float:
    """Heading (radians) the camera looks along over the ground, from its orbit yaw (the eye at
    ``(sin yaw, cos yaw)`` from its target)."""
    return math.atan2(math.cos(camera_yaw), -math.sin(camera_yaw))


def wrap_angle(a: float) -> float:
    """``a`` in radians wrapped to ``[-pi, pi)``."""
    return (float(a) + math.pi) % (2.0 * math.pi) - math.pi


def heading_toward(start: Point, goal: Point) -> float:
    """Heading (radians) of the direction from ``start`` to ``goal`` (world ``(x, z)``)."""
    return math.atan2(-(goal[1] - start[1]), goal[0] - start[0])


@dataclass
class BeaconRun:
    """Beacons to reach against the clock, one lit at a time, with the next one shown.

    Reaching a beacon scores :data:`POINTS_PER_BEACON` plus a time bonus for the
    seconds under its par time, times the streak (beacons in a row reached
    within par, up to :data:`MAX_STREAK`), adds :data:`BEACON_TIME_S` to the
    clock and lights the next beacon. The run is over when the clock reaches 0.

    Attributes:
        spots: where the beacons go, in order (endless).
        beacon: the lit beacon ``(x, z)``.
        upcoming: the one after it ``(x, z)``.
        time_left: clock, seconds.
        score: points so far.
        streak: current streak (1 after a slow beacon).
        reached: beacons reached.
        beacon_age: seconds since the lit beacon was placed.
        par_s: its par time, seconds.
        last_points: points of the latest beacon (for the HUD).
        best_streak: the longest streak of this run.
    """

    spots: Iterator[Point]
    player_start: Point
    beacon: Point = (0.0, 0.0)
    upcoming: Point = (0.0, 0.0)
    time_left: float = START_TIME_S
    score: int = 0
    streak: int = 0
    reached: int = 0
    beacon_age: float = 0.0
    par_s: float = 0.0
    last_points: int = 0
    best_streak: int = 0

    def __post_init__(self) -> None:
        self.beacon, self.upcoming = next(self.spots), next(self.spots)
        self.par_s = par_time(self.player_start, self.beacon)

    @property
    def over(self) -> bool:
        """True once the clock has run out."""
        return self.time_left <= 0.0

    def update(self, player_xz: Point, dt: float) -> bool:
        """Advance the clock by ``dt`` s with the player at ``player_xz``; True when a beacon was reached."""
        if self.over:
            return False
        self.time_left = max(0.0, self.time_left - dt)
        self.beacon_age += dt
        if math.dist(player_xz, self.beacon) > REACH_RADIUS:
            return False
        in_par = self.beacon_age <= self.par_s
        self.streak = min(self.streak + 1, MAX_STREAK) if in_par else 1
        self.best_streak = max(self.best_streak, self.streak)
        bonus = POINTS_PER_SECOND * max(0.0, self.par_s - self.beacon_age)
        self.last_points = int(round((POINTS_PER_BEACON + bonus) * self.streak))
        self.score += self.last_points
        self.reached += 1
        self.time_left += BEACON_TIME_S
        previous, self.beacon, self.upcoming = self.beacon, self.upcoming, next(self.spots)
        self.par_s = par_time(previous, self.beacon)
        self.beacon_age = 0.0
        return True

    @property
    def bonus(self) -> float:
        """Time bonus the lit beacon still gives, points (before the streak)."""
        return POINTS_PER_SECOND * max(0.0, self.par_s - self.beacon_age)

    @property
    def notice(self) -> str:
        """``+points!`` of a beacon reached in the last :data:`NOTICE_S` seconds, else ``""``."""
        return f"+{self.last_points}!" if self.reached and self.beacon_age < NOTICE_S else ""

    def hud_line(self) -> str:
        """One line for the panel: clock, score, streak, beacons, the bonus left."""
        if self.over:
            return f"TIME UP   score {self.score}   beacons {self.reached}   (R: play again)"
        line = (f"time {self.time_left:5.1f} s   score {self.score}   streak x{max(self.streak, 1)}   "
                f"beacons {self.reached}   bonus {self.bonus:4.0f}")
        return f"{line}   {self.notice}" if self.notice else line


def par_time(start: Point, goal: Point) -> float:
    """Par time (s) from ``start`` to ``goal``: the distance at :data:`PAR_SPEED` plus slack."""
    return math.dist(start, goal) / PAR_SPEED + PAR_SLACK_S


def _expanded(rect: Rect, margin: float) -> Rect:
    return rect[0] - margin, rect[1] - margin, rect[2] + margin, rect[3] + margin


def _inside(rect: Rect, x: np.ndarray, z: np.ndarray) -> np.ndarray:
    return (x >= rect[0]) & (x <= rect[2]) & (z >= rect[1]) & (z <= rect[3])


def segment_clear(a: Point, b: Point, rects: list[Rect], margin: float = PIECE_CLEARANCE) -> bool:
    """True when the straight leg ``a`` -> ``b`` keeps ``margin`` metres off every rectangle in ``rects``."""
    n = max(2, int(math.dist(a, b) / 0.2) + 1)
    t = np.linspace(0.0, 1.0, n)
    x, z = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
    return not any(_inside(_expanded(r, margin), x, z).any() for r in rects)


@dataclass
class CourseSpots:
    """Random places of a game on ground the walkers reach: open ground (beacons, wanderer waypoints)
    and, on the course, the tops of its stair hill and ramp."""

    arena: Arena
    rng: np.random.Generator
    layout: CourseLayout | None = None
    """The course's layout (beacons on its pieces' tops), None on the other terrains."""

    def open_ground(self, away_from: Point | None = None, spacing: float = 0.0, tries: int = 300) -> Point:
        """A standable point of the arena clear of its pieces, at least ``spacing`` m from ``away_from``
        (the nearest to that when none is that far)."""
        (x0, x1), (z0, z1) = self.arena.x_range, self.arena.z_range
        best, best_far = self.arena.start, -1.0
        for _ in range(tries):
            point = (float(self.rng.uniform(x0 + AREA_MARGIN, x1 - AREA_MARGIN)),
                     float(self.rng.uniform(z0 + AREA_MARGIN, z1 - AREA_MARGIN)))
            if not (segment_clear(point, point, self.arena.pieces) and self.arena.standable(*point)):
                continue
            far = math.inf if away_from is None else math.dist(point, away_from)
            if far >= spacing:
                return point
            if far > best_far:
                best, best_far = point, far
        return best

    def beacons(self) -> Iterator[Point]:
        """Endless beacon places: on the course stair top, open ground, ramp top, open ground, and again;
        elsewhere open ground each :data:`BEACON_SPACING` or more from the last."""
        previous: Point | None = None
        pieces = ("stairs", "hill", "ramp", "hill") if self.layout is not None else ("hill",)
        while True:
            for piece in pieces:
                if piece == "stairs":
                    previous = self.layout.stairs_top()
                elif piece == "ramp":
                    previous = self.layout.ramp_top_point()
                else:
                    previous = self.open_ground(previous, BEACON_SPACING)
                yield previous

    def wander_path(self, start: Point, legs: int = 3) -> list[Point]:
        """Waypoints ``(x, z)`` for a wanderer at ``start``: open-ground legs clear of the pieces.

        A third of the paths instead cross the stair hill or the ramp along its
        length (so the crowd walks over them too) when the way there is clear.
        """
        if self.arena.pieces and self.rng.random() < 1.0 / 3.0:
            crossing = self._crossing(start)
            if crossing is not None:
                return crossing
        path, here = [], start
        for _ in range(legs):
            for _ in range(30):
                goal = self.open_ground(here, 4.0)
                if segment_clear(here, goal, self.arena.pieces, 0.8):
                    break
            path.append(goal)
            here = goal
        return path

    def _crossing(self, start: Point) -> list[Point] | None:
        """Waypoints over a random piece along its length, or None when the approach is blocked."""
        pieces = self.arena.pieces
        x0, z0, x1, z1 = pieces[int(self.rng.integers(len(pieces)))]
        cx, cz = 0.5 * (x0 + x1), 0.5 * (z0 + z1)
        if x1 - x0 > z1 - z0:  # the stairs run along x
            ends = [(x0 - 2.0, cz), (x1 + 2.0, cz)]
        else:
            ends = [(cx, z0 - 2.0), (cx, z1 + 2.0)]
        ends.sort(key=lambda p: math.dist(p, start))
        if not segment_clear(start, ends[0], pieces, 0.8) or not all(self.arena.standable(*e) for e in ends):
            return None
        return ends


@dataclass
class StuckWatch:
    """Notices walkers that stay within :data:`STUCK_DISTANCE` for :data:`STUCK_S` (marking time at a wall).

    Attributes:
        anchors: entity -> where it was when it last moved far enough, world ``(x, z)``.
        still_s: entity -> seconds since then.
    """

    anchors: dict[int, Point] = field(default_factory=dict)
    still_s: dict[int, float] = field(default_factory=dict)

    def update(self, positions: dict[int, Point], dt: float) -> list[int]:
        """Account ``dt`` s with walkers at ``positions`` (entity -> ``(x, z)``); returns the stuck ones.

        A walker reported stuck starts a new watch; walkers missing from ``positions`` are forgotten.
        """
        stuck = []
        for entity, here in positions.items():
            anchor = self.anchors.get(entity)
            if anchor is None or math.dist(anchor, here) > STUCK_DISTANCE:
                self.anchors[entity], self.still_s[entity] = here, 0.0
                continue
            self.still_s[entity] += dt
            if self.still_s[entity] >= STUCK_S:
                stuck.append(entity)
                self.anchors[entity], self.still_s[entity] = here, 0.0
        for gone in set(self.anchors) - set(positions):
            del self.anchors[gone], self.still_s[gone]
        return stuck
