"""The game's on-screen layer over the scene: clock, score, the arrow to the beacon, help, pause, result.

:func:`hud_view` says what to show (plain data from the game, no GL); :class:`Hud` draws it with
pyglet text and shapes, laid out for the window's size (:func:`fit_font` shrinks a line's font until
it fits its share of the width, so nothing is cut off from 800 x 500 up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pyglet

from game_demo.game import MAX_STREAK

SLOW_CLOCK = 0.95
"""Below this share of real time the HUD says the game clock runs slow."""

HELP_LINES = (
    "Reach the orange beacon before the clock runs out.",
    "The arrow at the top shows the way to it; the blue beacon is next.",
    "",
    "Hold Up or W to walk (with Shift: run; Down or S: slowly)",
    "Left / A and Right / D turn",
    "M faces the mouse (the keys then move you)",
    "Space pause    R play again    K cruise control",
    "Tab panel    C camera    H this help",
    "",
)
"""The help screen shown at the start (and on H), less its last line (:func:`help_lines`)."""
HELP_START = "The clock starts with your first step: press Up or W"
HELP_PAUSED = "The game waits while you read: H or Up/W plays on"

TEXT = (20, 20, 30, 255)
LIGHT = (250, 250, 245, 255)
ARROW = (30, 170, 220, 255)
"""The arrow's colour: the player's ring's (:data:`game_demo.play.PLAYER_COLOR`), a little darker."""
HINT = (70, 70, 80, 255)


@dataclass
class HudView:
    """What the HUD shows this frame.

    Attributes:
        clock: the time line (``"45.3 s"``), or ``""`` when no game runs.
        score: the score line.
        bonus: the bonus and notice line.
        arrow: angle (radians, 0 up the screen, clockwise) along the way to the lit beacon, or None.
        distance: metres to it along the way.
        slow: share of real time the game clock runs at, when it is slowed (None: real time).
        help: show the help screen.
        started: the clock runs (the help then says the game waits, not that the first step starts it).
        paused: show the pause overlay.
        result: the result screen's lines (empty: none).
        hint: keys reminder for the bottom left.
    """

    clock: str = ""
    score: str = ""
    bonus: str = ""
    arrow: float | None = None
    distance: float = 0.0
    slow: float | None = None
    help: bool = False
    started: bool = False
    paused: bool = False
    result: list[str] = field(default_factory=list)
    hint: str = "H help   Tab panel   Space pause"


def screen_angle(camera_yaw: float, player_xz: tuple[float, float], goal_xz: tuple[float, float]) -> float:
    """Angle (radians, 0 straight up the screen, positive clockwise) from the player toward ``goal_xz``
    as seen by a camera of ``camera_yaw`` (:class:`engine.render.camera.OrbitCamera`'s: eye on +Z at 0)."""
    forward = np.array([-math.sin(camera_yaw), -math.cos(camera_yaw)])
    right = np.array([-forward[1], forward[0]])
    to_goal = np.asarray(goal_xz, dtype=float) - np.asarray(player_xz, dtype=float)
    return math.atan2(float(to_goal @ right), float(to_goal @ forward))


def result_lines(score: int, beacons: int, best_streak: int, best_before: int) -> list[str]:
    """The result screen: the run's score, beacons and best streak, and the session's best."""
    best = max(score, best_before)
    record = "  (a new best!)" if score > best_before and score > 0 else ""
    return ["Time up!", f"score {score}{record}", f"beacons {beacons}",
            f"best streak x{best_streak}" + (" (the most)" if best_streak >= MAX_STREAK else ""),
            f"best so far {best}", "", "R: play again"]


def help_lines(started: bool) -> list[str]:
    """The help screen's lines: before the first step it says the step starts the clock; opened during a
    game (which then waits, :meth:`game_demo.session.Session.press`) it says how to play on."""
    return [*HELP_LINES, HELP_PAUSED if started else HELP_START]


def fit_font(label: pyglet.text.Label, width: float, size: float, smallest: float = 8.0) -> float:
    """Set ``label``'s font to ``size`` or the largest smaller one (in steps of 1) its text fits
    ``width`` pixels with; returns the size set."""
    label.font_size = size
    while label.content_width > width and size > smallest:
        size -= 1.0
        label.font_size = size
    return size


class Hud:
    """Draws a :class:`HudView` into the window (pyglet labels and shapes, one batch per layer)."""

    def __init__(self) -> None:
        self.batch = pyglet.graphics.Batch()
        self.back = pyglet.graphics.Group(order=0)
        self.front = pyglet.graphics.Group(order=1)

        def label(color: tuple[int, int, int, int] = TEXT, **kw: object) -> pyglet.text.Label:
            return pyglet.text.Label("", weight="bold", color=color, batch=self.batch, group=self.front, **kw)

        self.clock = label(anchor_x="left", anchor_y="top")
        self.slow = label(anchor_x="left", anchor_y="top", color=(170, 40, 30, 255))
        self.score = label(anchor_x="center", anchor_y="top")
        self.bonus = label(anchor_x="center", anchor_y="top")
        self.hint = label(anchor_x="left", anchor_y="bottom", color=HINT)
        self.distance = label(anchor_x="center", anchor_y="top", color=ARROW)
        self.shade = pyglet.shapes.Rectangle(0, 0, 1, 1, color=(15, 20, 30, 150), batch=self.batch,
                                             group=self.back)
        self.box = pyglet.shapes.Rectangle(0, 0, 1, 1, color=(250, 248, 240, 235), batch=self.batch,
                                           group=self.back)
        self.overlay = pyglet.text.Label("", weight="bold", color=TEXT, multiline=True, width=100,
                                         anchor_x="center", anchor_y="center", align="center",
                                         batch=self.batch, group=self.front)
        self.arrow = pyglet.shapes.Triangle(0, 0, 0, 0, 0, 0, color=ARROW, batch=self.batch, group=self.front)
        self.stem = pyglet.shapes.Line(0, 0, 0, 0, thickness=4, color=ARROW, batch=self.batch,
                                       group=self.front)
        self.boxes: dict[str, tuple[float, float, float, float]] = {}
        """Screen boxes ``(x, y, width, height)`` of what was laid out last (for tests of the layout)."""
        self._laid: dict[str, tuple] = {}
        """What each text was last laid out for: pyglet lays a text out again on every change of its
        text or font (milliseconds each), so only a change does it."""

    def draw(self, view: HudView, width: int, height: int, left: int = 0) -> None:
        """Lay ``view`` out over the part of a ``width`` x ``height`` window right of ``left`` and draw it."""
        free = max(width - left, 1)
        size = float(np.clip(height / 28.0, 11.0, 22.0))
        top, pad = height - 8, 10
        quarter = free / 4.0 - pad  # the clock has the left quarter, the score the middle half
        self.boxes = {}
        self._line(self.clock, view.clock, left + pad, top, 1.2 * size, quarter, "clock")
        self._line(self.score, view.score, left + free / 2, top, size, 2.0 * quarter, "score")
        self._line(self.hint, view.hint, left + pad, pad, 0.7 * size, free - 2 * pad, "hint")
        row = top - 1.7 * size
        self._line(self.slow, self._slow_text(view.slow), left + pad, row, 0.75 * size, quarter, "slow")
        self._line(self.bonus, view.bonus, left + free / 2, row, 0.85 * size, 2.0 * quarter, "bonus")
        self._arrow(view, left + free / 2, row - 2.6 * size, 1.3 * size)
        self._overlay(view, left, free, row - size, 0.9 * size)
        pyglet.gl.glDisable(pyglet.gl.GL_DEPTH_TEST)  # the scene leaves it on: the box would hide its text
        self.batch.draw()

    @staticmethod
    def _slow_text(slow: float | None) -> str:
        if slow is None or slow >= SLOW_CLOCK:
            return ""
        return f"clock at {100 * slow:.0f} % of real time"

    def _line(self, label: pyglet.text.Label, text: str, x: float, y: float, size: float, width: float,
              name: str) -> None:
        if self._laid.get(name) != (text, size, width):
            label.text = text
            fit_font(label, width, size)
            self._laid[name] = (text, size, width)
        label.position = (x, y, 0.0)
        if text:
            w, h = label.content_width, label.content_height
            x0 = {"left": x, "center": x - w / 2, "right": x - w}[label.anchor_x]
            self.boxes[name] = (x0, y - h if label.anchor_y == "top" else y, w, h)

    def _arrow(self, view: HudView, cx: float, cy: float, r: float) -> None:
        """A green arrow at ``(cx, cy)`` pointing along ``view.arrow``, the distance under it."""
        shown = view.arrow is not None and not view.result and not view.help
        self.arrow.visible = self.stem.visible = shown
        distance = f"{view.distance:.0f} m" if shown else ""
        if self.distance.text != distance:
            self.distance.text = distance
        if not shown:
            return
        a = view.arrow
        tip = np.array([math.sin(a), math.cos(a)])
        side = np.array([tip[1], -tip[0]])
        c = np.array([cx, cy])
        p0, p1, p2 = c + r * tip, c + 0.25 * r * tip + 0.55 * r * side, c + 0.25 * r * tip - 0.55 * r * side
        self.arrow.x, self.arrow.y = p0
        self.arrow.x2, self.arrow.y2 = p1
        self.arrow.x3, self.arrow.y3 = p2
        tail = c - 0.8 * r * tip
        self.stem.x, self.stem.y = tail
        self.stem.x2, self.stem.y2 = c + 0.3 * r * tip
        if self.distance.font_size != max(0.7 * r, 9.0):
            self.distance.font_size = max(0.7 * r, 9.0)
        self.distance.position = (cx, cy - 1.1 * r, 0.0)
        self.boxes["arrow"] = (cx - r, cy - r, 2 * r, 2 * r)

    def _overlay(self, view: HudView, left: int, free: int, height: float, size: float) -> None:
        """The pause shade over the free part of the window, the help or result box centred in it below
        ``height`` (the HUD's lines above)."""
        lines = view.result or (help_lines(view.started) if view.help else [])
        self.shade.visible = view.paused
        if view.paused:
            self.shade.x, self.shade.y, self.shade.width, self.shade.height = left, 0, free, height
            lines = lines or ["PAUSED", "", "Space: play on"]
        self.box.visible = bool(lines) and not (view.paused and not view.result and not view.help)
        width = min(free - 40, 40 * size)
        layout = ("\n".join(lines), self.box.visible, width, height, size)
        if self._laid.get("overlay") != layout:
            self._laid["overlay"] = layout
            self.overlay.color = TEXT if self.box.visible else LIGHT
            self.overlay.text = layout[0]
            self.overlay.width = max(int(width), 50)
            font = size
            self.overlay.font_size = font
            o = self.overlay
            while (o.content_height > 0.8 * height or o.content_width > width) and font > 8:
                font -= 1.0
                self.overlay.font_size = font
        if not lines:
            return
        self.overlay.position = (left + free / 2, height / 2, 0.0)
        w, h = width + 30, self.overlay.content_height + 30
        self.box.x, self.box.y = left + (free - w) / 2, (height - h) / 2
        self.box.width, self.box.height = w, h
        self.boxes["overlay"] = (self.box.x, self.box.y, w, h)
