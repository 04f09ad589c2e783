"""The one place the demo touches imgui-bundle's pyglet backend (Dear ImGui + ImPlot over PyOpenGL).

The backend draws with PyOpenGL, which must use EGL when pyglet runs headless:
:func:`configure_headless` sets that up and must run before pyglet's window
module and PyOpenGL are imported.
"""

from __future__ import annotations

import os
import time

from imgui_bundle import imgui, implot

__all__ = ["Gui", "configure_headless", "imgui", "implot"]


def configure_headless() -> bool:
    """Choose off-screen EGL for pyglet and PyOpenGL when there is no display; True when headless."""
    import pyglet

    headless = not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY")
    headless = headless or os.environ.get("PYGLET_HEADLESS", "").lower() in ("1", "true")
    if headless:
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
        pyglet.options["headless"] = True
    return headless


class Gui:
    """Dear ImGui and ImPlot contexts bound to a pyglet window.

    Call :meth:`new_frame`, then the ``imgui`` / ``implot`` widget functions,
    then :meth:`render` after the scene is drawn.
    """

    def __init__(self, window: object) -> None:
        from imgui_bundle.python_backends import pyglet_backend

        imgui.create_context()
        implot.create_context()
        imgui.get_io().set_ini_filename("")  # keep no imgui.ini next to the user's files
        self._renderer = pyglet_backend.create_renderer(window)
        self._last_frame: float | None = None

    @property
    def wants_mouse(self) -> bool:
        """True while the cursor is over a panel (the scene should ignore the mouse)."""
        return bool(imgui.get_io().want_capture_mouse)

    @property
    def wants_keyboard(self) -> bool:
        """True while a text field has the keyboard."""
        return bool(imgui.get_io().want_capture_keyboard)

    def new_frame(self) -> None:
        """Start a GUI frame, telling ImGui the real time since the previous one.

        The backend's own ``process_inputs`` calls ``pyglet.clock.tick()``, which
        would run the scheduled simulation from inside drawing; this does not.
        """
        now = time.perf_counter()
        io = imgui.get_io()
        io.delta_time = 1.0 / 60.0 if self._last_frame is None else max(now - self._last_frame, 1e-4)
        self._last_frame = now
        imgui.new_frame()

    def render(self) -> None:
        """Draw the GUI frame over the current framebuffer."""
        imgui.render()
        self._renderer.render(imgui.get_draw_data())

    def shutdown(self) -> None:
        """Release the backend's GL objects and the contexts."""
        self._renderer.shutdown()
        implot.destroy_context()
        imgui.destroy_context()
