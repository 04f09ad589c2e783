"""Skinning on the GPU with the results read back to numpy, to check the shader against the CPU reference.

Runs the same ``skinning.glsl`` as the drawing shader, writing each skinned
vertex (position or normal) of each instance to its own pixel of an RGBA32F
framebuffer, then reads the pixels back.
"""

from __future__ import annotations

import ctypes

import numpy as np
from pyglet import gl

from engine.assets.model import MeshPrimitive
from engine.render.gpu import TexelTexture, read_pixels_rgba
from engine.render.model_gpu import mesh_vertex_array
from engine.render.palette import TEXELS_PER_JOINT, palette_texels
from engine.render.shaders import program, set_uniforms

Array = np.ndarray

_TARGET_WIDTH = 512


class SkinningReadback:
    """GPU skinning of one mesh for W poses at once, returned as numpy arrays."""

    def __init__(self) -> None:
        self._program = program("readback")
        self._palette = TexelTexture()

    def skin(self, mesh: MeshPrimitive, joint_ws: Array, inverse_bind: Array, skinning: str = "lbs",
             output: str = "position") -> Array:
        """Skinned ``output`` (``"position"`` or ``"normal"``) per instance and vertex, ``(W, N, 3)``.

        Args:
            mesh: the primitive (bind-pose attributes).
            joint_ws: joint globals ``(W, J, 4, 4)``, world space.
            inverse_bind: ``(J, 4, 4)`` inverse bind matrices.
            skinning: ``"lbs"`` or ``"dqs"``.
            output: which attribute to read back.
        """
        if output not in ("position", "normal"):
            raise ValueError(f"output must be 'position' or 'normal', got {output!r}")
        joint_ws = np.asarray(joint_ws, dtype=float)
        walkers, joints = joint_ws.shape[0], joint_ws.shape[1]
        count = mesh.vertex_count
        rows = -(-walkers * count // _TARGET_WIDTH)
        self._palette.upload(palette_texels(joint_ws, inverse_bind, skinning))
        fbo, colour = gl.GLuint(), gl.GLuint()
        gl.glGenFramebuffers(1, ctypes.byref(fbo))
        gl.glGenRenderbuffers(1, ctypes.byref(colour))
        gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, colour)
        gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, gl.GL_RGBA32F, _TARGET_WIDTH, rows)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, fbo)
        gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, gl.GL_COLOR_ATTACHMENT0, gl.GL_RENDERBUFFER, colour)
        vao = mesh_vertex_array(self._program, mesh, with_indices=False)
        try:
            status = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER)
            if status != gl.GL_FRAMEBUFFER_COMPLETE:
                raise RuntimeError(f"readback framebuffer incomplete (status {status:#x})")
            gl.glViewport(0, 0, _TARGET_WIDTH, rows)
            gl.glDisable(gl.GL_DEPTH_TEST)
            gl.glDisable(gl.GL_BLEND)
            gl.glClearColor(0.0, 0.0, 0.0, 0.0)
            gl.glClear(gl.GL_COLOR_BUFFER_BIT)
            self._palette.bind(0)
            self._program.use()
            set_uniforms(self._program, u_palette=0, u_palette_width=self._palette.width,
                         u_palette_offset=0, u_joint_count=joints,
                         u_texels_per_joint=TEXELS_PER_JOINT[skinning], u_skinning=int(skinning == "dqs"),
                         u_vertex_count=count, u_target_size=(_TARGET_WIDTH, rows),
                         u_output=int(output == "normal"))
            vao.bind()
            gl.glDrawArraysInstanced(gl.GL_POINTS, 0, count, walkers)
            vao.unbind()
            gl.glUseProgram(0)
            pixels = read_pixels_rgba(_TARGET_WIDTH, rows, float_pixels=True)[::-1]
        finally:
            vao.delete()
            gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
            gl.glDeleteFramebuffers(1, ctypes.byref(fbo))
            gl.glDeleteRenderbuffers(1, ctypes.byref(colour))
        return pixels.reshape(-1, 4)[: walkers * count, :3].reshape(walkers, count, 3).astype(float)
