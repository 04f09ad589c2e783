"""The renderer's GLSL programs, assembled from the ``.glsl`` / ``.vert`` / ``.frag`` files beside it.

Every skinned vertex shader is ``skinning.glsl`` followed by its own ``main``,
so the drawing shader and the readback shader the tests compare against the
CPU reference run the same skinning code; every lit fragment shader starts with
``colour.glsl`` (sRGB transfer functions and the scene's light).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pyglet.graphics.shader import ShaderProgram

from engine.render.gpu import compile_program

GLSL_VERSION = "#version 330 core\n"
_DIR = Path(__file__).resolve().parent / "glsl"

_PROGRAMS = {
    "skinned": (("skinning.glsl", "skinned.vert"), ("colour.glsl", "lit.frag")),
    "readback": (("skinning.glsl", "readback.vert"), ("readback.frag",)),
    "bone": (("bone.vert",), ("colour.glsl", "lit.frag")),
    "terrain": (("terrain.vert",), ("colour.glsl", "terrain.frag")),
    "shadow": (("shadow.vert",), ("shadow.frag",)),
    "marker": (("marker.vert",), ("marker.frag",)),
}
"""Program name -> (vertex shader files, fragment shader files), concatenated in order."""


def shader_source(*names: str) -> str:
    """The GLSL version line followed by the named files, concatenated."""
    return GLSL_VERSION + "\n".join((_DIR / n).read_text() for n in names)


def program(name: str) -> ShaderProgram:
    """The compiled program ``name`` (a key of ``_PROGRAMS``: ``skinned``, ``bone``, ``marker`` ...).

    Compiled in the current GL context; callers keep the program they draw with.
    """
    vertex, fragment = _PROGRAMS[name]
    return compile_program(shader_source(*vertex), shader_source(*fragment))


def set_uniforms(prog: ShaderProgram, **values: object) -> None:
    """Set uniforms by name, skipping the ones the GLSL compiler removed as unused."""
    present = prog.uniforms
    for name, value in values.items():
        if name in present:
            prog[name] = value


def gl_matrix(m: np.ndarray) -> tuple[float, ...]:
    """A numpy ``(4, 4)`` matrix as the 16 floats of a ``mat4`` uniform (GL's column-major order)."""
    return tuple(float(v) for v in np.asarray(m, dtype=float).T.ravel())
