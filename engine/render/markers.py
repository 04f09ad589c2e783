"""Instanced, translucent cylinder markers (beacon pillars, rings on the ground), one draw call per set.

Drawn after the scene into the same framebuffer, so they are hidden behind
terrain and models in front of them (depth test) without hiding each other
(no depth writes).
"""

from __future__ import annotations

import ctypes

import numpy as np
from pyglet import gl

from engine.render.camera import OrbitCamera
from engine.render.gpu import Buffer, VertexArray
from engine.render.lighting import LIGHT_DIRECTION
from engine.render.marker_shapes import Markers, unit_cylinder
from engine.render.shaders import gl_matrix, program, set_uniforms


class MarkerDrawer:
    """Owns the marker program and its buffers (make it with a current GL context).

    Attributes:
        draw_calls: draw calls issued by the last :meth:`draw` (0 or 1).
    """

    def __init__(self, segments: int = 32) -> None:
        self._program = program("marker")
        positions, normals, indices = unit_cylinder(segments)
        self._vao = VertexArray()
        self._vao.attribute(self._program, "position", positions)
        self._vao.attribute(self._program, "normal", normals)
        self._vao.indices(indices)
        self._instances = Buffer(np.zeros((1, 9), np.float32), usage=gl.GL_STREAM_DRAW)
        self._vao.buffers.append(self._instances)  # freed with the vertex array
        self._bind_instance_layout()
        self.draw_calls = 0

    def _bind_instance_layout(self) -> None:
        """Point ``base_ws``, ``radius_height`` and ``color`` at their columns of the 9-float rows."""
        self._vao.bind()
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self._instances.id)
        stride = 9 * 4
        for name, width, offset in (("base_ws", 3, 0), ("radius_height", 2, 3), ("color", 4, 5)):
            loc = gl.glGetAttribLocation(self._program.id, name.encode())
            if loc < 0:
                continue
            gl.glEnableVertexAttribArray(loc)
            start = ctypes.c_void_p(offset * 4)
            gl.glVertexAttribPointer(loc, width, gl.GL_FLOAT, gl.GL_FALSE, stride, start)
            gl.glVertexAttribDivisor(loc, 1)
        self._vao.unbind()

    def draw(self, markers: Markers, camera: OrbitCamera, width: int, height: int,
             fade: float = 0.15) -> None:
        """Draw ``markers`` over the current framebuffer (its depth buffer hides them behind the scene).

        Args:
            markers: what to draw.
            camera: the view the scene was drawn with.
            width: viewport width, pixels.
            height: viewport height, pixels.
            fade: alpha kept at each cylinder's top (1: no fade).
        """
        self.draw_calls = 0
        count = markers.base_ws.shape[0]
        if count == 0:
            return
        self._instances.upload(markers.instance_data())
        gl.glViewport(0, 0, width, height)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDisable(gl.GL_CULL_FACE)
        gl.glEnable(gl.GL_BLEND)
        gl.glBlendFunc(gl.GL_SRC_ALPHA, gl.GL_ONE_MINUS_SRC_ALPHA)
        gl.glDepthMask(gl.GL_FALSE)
        self._program.use()
        set_uniforms(self._program, u_view_proj=gl_matrix(camera.view_projection(width, height)),
                     u_light_dir=tuple(float(v) for v in LIGHT_DIRECTION), u_fade=float(fade))
        self._vao.draw_instanced(count)
        self.draw_calls = 1
        gl.glDepthMask(gl.GL_TRUE)
        gl.glDisable(gl.GL_BLEND)
        gl.glUseProgram(0)

    def delete(self) -> None:
        """Free the GL objects."""
        self._vao.delete()
        self._program.delete()
