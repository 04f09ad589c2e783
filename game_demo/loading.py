"""The demo's loading screen: the kernels' first compile drawn as progress instead of a frozen window.

A first start of a new version compiles the walking's numba kernels (about a minute and a half on two
cores) before the first frame. Where the cache is cold, :func:`loading_window` opens the demo's
window at once and draws this screen while :func:`gait_systems.warmup.warm_up` compiles in a
background thread; the demo then goes on in the same window. With a warm cache nothing is shown.
"""

from __future__ import annotations

import threading
import time

import pyglet

from engine.maths import compiled
from game_demo.options import DemoOptions

BACKGROUND = (0.93, 0.94, 0.96, 1.0)
BAR = (70, 110, 200)
TRACK = (205, 210, 222)


class LoadingScreen:
    """Title, a progress bar and one line of figures (kernels done, seconds so far and an estimate)."""

    def __init__(self, window: pyglet.window.Window) -> None:
        self.window = window
        self.batch = pyglet.graphics.Batch()
        self.title = pyglet.text.Label("Compiling the walking kernels", font_size=20, weight="bold",
                                       color=(30, 34, 48, 255), anchor_x="center", batch=self.batch)
        self.note = pyglet.text.Label("first start of this version only; later starts take seconds",
                                      font_size=12, color=(80, 86, 100, 255), anchor_x="center",
                                      batch=self.batch)
        self.figures = pyglet.text.Label("", font_size=13, color=(30, 34, 48, 255), anchor_x="center",
                                         batch=self.batch)
        self.track = pyglet.shapes.Rectangle(0, 0, 1, 1, color=TRACK, batch=self.batch)
        self.bar = pyglet.shapes.Rectangle(0, 0, 1, 1, color=BAR, batch=self.batch)

    def draw(self, done: int, total: int, seconds: float) -> None:
        """Draw one frame of the screen for ``done`` of ``total`` kernels after ``seconds``."""
        w, h = self.window.width, self.window.height
        share = done / total if total else 0.0
        width = min(560, int(0.7 * w))
        left, y = (w - width) // 2, h // 2 - 10
        self.track.position, self.track.width, self.track.height = (left, y), width, 18
        self.bar.position, self.bar.width, self.bar.height = (left, y), max(1, int(share * width)), 18
        self.title.position = (w // 2, y + 70, 0)
        self.note.position = (w // 2, y + 40, 0)
        left_s = f", about {seconds / share - seconds:.0f} s left" if 0.05 < share < 1.0 else ""
        self.figures.text = f"{done} of {total} kernels, {seconds:.0f} s{left_s}"
        self.figures.position = (w // 2, y - 34, 0)
        pyglet.gl.glClearColor(*BACKGROUND)
        self.window.clear()
        self.batch.draw()


def loading_window(options: DemoOptions) -> pyglet.window.Window | None:
    """The demo's window, after a loading screen while the kernels compile, where the cache is cold.

    Returns None where the kernels are cached already (the demo opens its window as usual).

    Raises:
        game_demo.state.DemoError: no OpenGL window could be opened.
        BaseException: whatever the warm-up raised.
    """
    if compiled.cache_is_warm("gait_systems") and compiled.cache_is_warm("engine"):
        return None
    from assets import character_path
    from engine.assets import load_model
    from gait_systems.warmup import warm_up_in_background
    from game_demo.app import open_window  # pyglet's window modules: only once a window is wanted

    window = open_window(options)
    screen = LoadingScreen(window)
    finished = threading.Event()
    outcome: list[BaseException | None] = []

    def done(error: BaseException | None) -> None:
        outcome.append(error)
        finished.set()

    start = time.perf_counter()
    warm_up_in_background(load_model(character_path("adult")), done)
    while not finished.is_set() and not window.has_exit:
        window.dispatch_events()
        screen.draw(*compiled.compiled_kernels(), time.perf_counter() - start)
        window.flip()
        finished.wait(0.1)
    if window.has_exit:  # closed while loading: the compile goes on in its daemon thread until exit
        raise SystemExit(0)
    if outcome[0] is not None:
        raise outcome[0]
    return window
