"""Windows with the framebuffer the renderer is made for: 8 bits per colour channel and a 24-bit depth
buffer.

pyglet's default configuration takes the first the driver lists: off-screen on Mesa's EGL that is a
16-bit RGB565 framebuffer (colours rounded to 32 or 64 levels and dithered). Anti-aliasing is the
renderer's own (a multisampled framebuffer of :class:`engine.render.scene.SceneRenderer`): Mesa's
off-screen windows report multisampled configurations but their pixels come back unsmoothed.
"""

from __future__ import annotations

import pyglet

SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer",
                      "software renderer", "gdi generic")
"""Lower-case pieces of ``GL_RENDERER`` strings that name a rasteriser running on the CPU (Mesa's
llvmpipe, softpipe and swrast, SwiftShader, Apple's and Windows' software fallbacks)."""


def open_window(width: int, height: int, **kwargs: object) -> pyglet.window.Window:
    """A pyglet window ``width`` x ``height`` with 8-bit RGBA colour and 24-bit depth where a configuration
    offers them (pyglet's default otherwise); other keyword arguments go to ``pyglet.window.Window``.

    Raises what pyglet raises when no OpenGL context can be made at all.
    """
    config = pyglet.gl.Config(red_size=8, green_size=8, blue_size=8, alpha_size=8, depth_size=24,
                              double_buffer=True, major_version=3, minor_version=3)
    try:
        return pyglet.window.Window(width, height, config=config, **kwargs)
    except pyglet.window.NoSuchConfigException:
        return pyglet.window.Window(width, height, **kwargs)


def is_software_renderer(renderer: str) -> bool:
    """Whether a ``GL_RENDERER`` string names a CPU rasteriser (:data:`SOFTWARE_RENDERERS`)."""
    name = renderer.lower()
    return any(piece in name for piece in SOFTWARE_RENDERERS)
