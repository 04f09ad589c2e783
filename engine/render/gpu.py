"""Thin wrappers over raw OpenGL objects: buffers, vertex arrays, float and image textures, programs.

pyglet's ``ShaderProgram`` compiles and sets uniforms; the buffers here are raw
GL because the renderer needs integer attributes, per-instance attributes and
one float texture rewritten every frame, which pyglet's ``Batch`` does not do.
All arrays are converted to contiguous float32 / uint32 before upload.
"""

from __future__ import annotations

import ctypes

import numpy as np
from pyglet import gl
from pyglet.graphics.shader import Shader, ShaderProgram

Array = np.ndarray

_GL_TYPES = {
    np.dtype(np.float32): gl.GL_FLOAT,
    np.dtype(np.uint32): gl.GL_UNSIGNED_INT,
    np.dtype(np.int32): gl.GL_INT,
}


def compile_program(vertex_source: str, fragment_source: str) -> ShaderProgram:
    """Compile and link a vertex + fragment program (pyglet raises ``ShaderException`` with the log)."""
    return ShaderProgram(Shader(vertex_source, "vertex"), Shader(fragment_source, "fragment"))


class Buffer:
    """A GL buffer object holding one numpy array (re-uploaded whole by :meth:`upload`)."""

    def __init__(self, data: Array, target: int = gl.GL_ARRAY_BUFFER, usage: int = gl.GL_STATIC_DRAW):
        self.target = target
        self.usage = usage
        handle = gl.GLuint()
        gl.glGenBuffers(1, ctypes.byref(handle))
        self.id = handle.value
        self.upload(data)

    def upload(self, data: Array) -> None:
        """Replace the buffer's contents with ``data`` (any shape, float32/uint32/int32)."""
        data = np.ascontiguousarray(data)
        gl.glBindBuffer(self.target, self.id)
        gl.glBufferData(self.target, data.nbytes, data.ctypes.data_as(ctypes.c_void_p), self.usage)

    def delete(self) -> None:
        """Free the GL buffer."""
        gl.glDeleteBuffers(1, ctypes.byref(gl.GLuint(self.id)))


class VertexArray:
    """A vertex array object; attributes are added from numpy arrays by name and location."""

    def __init__(self) -> None:
        handle = gl.GLuint()
        gl.glGenVertexArrays(1, ctypes.byref(handle))
        self.id = handle.value
        self.buffers: list[Buffer] = []
        self.index_count = 0

    def bind(self) -> None:
        """Make this the current vertex array."""
        gl.glBindVertexArray(self.id)

    @staticmethod
    def unbind() -> None:
        """Unbind any vertex array."""
        gl.glBindVertexArray(0)

    def attribute(self, program: ShaderProgram, name: str, data: Array, divisor: int = 0,
                  usage: int = gl.GL_STATIC_DRAW) -> Buffer | None:
        """Attach ``data`` ``(N, C)`` as attribute ``name`` of ``program``.

        ``(N, 4, 4)`` data (matrices stored column by column) feeds the four
        ``vec4`` attributes ``name0`` .. ``name3`` (pyglet cannot introspect
        ``mat4`` attributes). Integer arrays become integer attributes
        (``glVertexAttribIPointer``); ``divisor=1`` makes it per instance.
        Returns the buffer, or None when the driver optimised the attribute away.
        """
        data = np.ascontiguousarray(data)
        names = [f"{name}{c}" for c in range(4)] if data.ndim == 3 else [name]
        locations = [gl.glGetAttribLocation(program.id, n.encode()) for n in names]
        if all(loc < 0 for loc in locations):
            return None
        width = data.shape[-1]
        buffer = Buffer(data, usage=usage)
        self.buffers.append(buffer)
        self.bind()
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, buffer.id)
        gl_type = _GL_TYPES[data.dtype]
        stride = width * len(names) * data.itemsize
        for c, loc in enumerate(locations):
            if loc < 0:
                continue
            gl.glEnableVertexAttribArray(loc)
            offset = ctypes.c_void_p(c * width * data.itemsize)
            if gl_type == gl.GL_FLOAT:
                gl.glVertexAttribPointer(loc, width, gl_type, gl.GL_FALSE, stride, offset)
            else:
                gl.glVertexAttribIPointer(loc, width, gl_type, stride, offset)
            gl.glVertexAttribDivisor(loc, divisor)
        self.unbind()
        return buffer

    def indices(self, triangles: Array) -> None:
        """Attach an element buffer from ``(T, 3)`` (or flat) vertex indices."""
        flat = np.ascontiguousarray(triangles, dtype=np.uint32).reshape(-1)
        self.bind()
        self.buffers.append(Buffer(flat, target=gl.GL_ELEMENT_ARRAY_BUFFER))
        self.unbind()
        self.index_count = int(flat.size)

    def draw_instanced(self, instances: int, mode: int = gl.GL_TRIANGLES) -> None:
        """One instanced indexed draw call of all indices, ``instances`` times."""
        if instances <= 0 or self.index_count == 0:
            return
        self.bind()
        gl.glDrawElementsInstanced(mode, self.index_count, gl.GL_UNSIGNED_INT, None, instances)
        self.unbind()

    def delete(self) -> None:
        """Free the vertex array and its buffers."""
        for b in self.buffers:
            b.delete()
        gl.glDeleteVertexArrays(1, ctypes.byref(gl.GLuint(self.id)))


class TexelTexture:
    """An RGBA32F 2-D texture used as a flat array of ``vec4`` texels (read with ``texelFetch``).

    Texel ``i`` lives at ``(i % width, i // width)``; the GLSL side reads it with
    the same arithmetic (see ``skinning.glsl``). Rewritten whole by :meth:`upload`.
    """

    def __init__(self, width: int = 1024):
        self.width = width
        handle = gl.GLuint()
        gl.glGenTextures(1, ctypes.byref(handle))
        self.id = handle.value
        gl.glBindTexture(gl.GL_TEXTURE_2D, self.id)
        for param in (gl.GL_TEXTURE_MIN_FILTER, gl.GL_TEXTURE_MAG_FILTER):
            gl.glTexParameteri(gl.GL_TEXTURE_2D, param, gl.GL_NEAREST)
        gl.glBindTexture(gl.GL_TEXTURE_2D, 0)

    def upload(self, texels: Array) -> None:
        """Upload ``texels`` ``(K, 4)`` float32 in one ``glTexImage2D`` call."""
        texels = np.asarray(texels, dtype=np.float32).reshape(-1, 4)
        rows = max(1, -(-texels.shape[0] // self.width))
        padded = np.zeros((rows * self.width, 4), dtype=np.float32)
        padded[: texels.shape[0]] = texels
        gl.glBindTexture(gl.GL_TEXTURE_2D, self.id)
        gl.glPixelStorei(gl.GL_UNPACK_ALIGNMENT, 4)
        gl.glTexImage2D(gl.GL_TEXTURE_2D, 0, gl.GL_RGBA32F, self.width, rows, 0, gl.GL_RGBA, gl.GL_FLOAT,
                        padded.ctypes.data_as(ctypes.c_void_p))
        gl.glBindTexture(gl.GL_TEXTURE_2D, 0)

    def bind(self, unit: int) -> None:
        """Bind to texture unit ``unit``."""
        gl.glActiveTexture(gl.GL_TEXTURE0 + unit)
        gl.glBindTexture(gl.GL_TEXTURE_2D, self.id)

    def delete(self) -> None:
        """Free the texture."""
        gl.glDeleteTextures(1, ctypes.byref(gl.GLuint(self.id)))


class ImageTexture:
    """An 8-bit RGBA image texture, mipmapped and repeating; sRGB-encoded colour (``GL_SRGB8_ALPHA8``: the
    sampler returns linear values, filtered in linear) unless ``srgb`` is False.

    Attributes:
        width, height: pixels.
    """

    def __init__(self, pixels: Array, srgb: bool = True):
        """``pixels`` ``(H, W, 4)`` uint8, row 0 at the bottom (GL's and pyglet's order)."""
        pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
        self.height, self.width = int(pixels.shape[0]), int(pixels.shape[1])
        self.target = gl.GL_TEXTURE_2D
        handle = gl.GLuint()
        gl.glGenTextures(1, ctypes.byref(handle))
        self.id = handle.value
        gl.glBindTexture(self.target, self.id)
        gl.glPixelStorei(gl.GL_UNPACK_ALIGNMENT, 1)
        internal = gl.GL_SRGB8_ALPHA8 if srgb else gl.GL_RGBA8
        gl.glTexImage2D(self.target, 0, internal, self.width, self.height, 0, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE,
                        pixels.ctypes.data_as(ctypes.c_void_p))
        gl.glGenerateMipmap(self.target)
        for param, value in ((gl.GL_TEXTURE_MIN_FILTER, gl.GL_LINEAR_MIPMAP_LINEAR),
                             (gl.GL_TEXTURE_MAG_FILTER, gl.GL_LINEAR), (gl.GL_TEXTURE_WRAP_S, gl.GL_REPEAT),
                             (gl.GL_TEXTURE_WRAP_T, gl.GL_REPEAT)):
            gl.glTexParameteri(self.target, param, value)
        gl.glBindTexture(self.target, 0)

    def bind(self, unit: int) -> None:
        """Bind to texture unit ``unit``."""
        gl.glActiveTexture(gl.GL_TEXTURE0 + unit)
        gl.glBindTexture(self.target, self.id)

    def delete(self) -> None:
        """Free the texture."""
        gl.glDeleteTextures(1, ctypes.byref(gl.GLuint(self.id)))


class MultisampleFramebuffer:
    """A multisampled RGBA8 + 24-bit depth framebuffer to draw a frame into, then resolved (blitted) into
    the framebuffer that was bound before. Resized to the viewport on :meth:`begin`.

    Attributes:
        samples: samples per pixel (at most ``GL_MAX_SAMPLES``); 0 when the GL offers no multisampling
            or the framebuffer cannot be completed, and :meth:`begin` then draws straight through.
    """

    def __init__(self, samples: int):
        most = gl.GLint()
        gl.glGetIntegerv(gl.GL_MAX_SAMPLES, ctypes.byref(most))
        self.samples = min(int(samples), int(most.value)) if samples >= 2 and most.value >= 2 else 0
        self._size = (0, 0)
        self._fbo = self._colour = self._depth = None
        self._previous = 0

    def begin(self, width: int, height: int) -> bool:
        """Bind the multisampled framebuffer for a ``width`` x ``height`` frame; False (nothing bound)
        where there is none."""
        if self.samples == 0:
            return False
        if self._size != (width, height):
            self._allocate(width, height)
            if self.samples == 0:
                return False
        previous = gl.GLint()
        gl.glGetIntegerv(gl.GL_DRAW_FRAMEBUFFER_BINDING, ctypes.byref(previous))
        self._previous = previous.value
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._fbo)
        return True

    def resolve(self) -> None:
        """Average the samples into the framebuffer bound before :meth:`begin`, and bind it again."""
        width, height = self._size
        gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self._fbo)
        gl.glBindFramebuffer(gl.GL_DRAW_FRAMEBUFFER, self._previous)
        gl.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.GL_COLOR_BUFFER_BIT, gl.GL_NEAREST)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._previous)

    def _allocate(self, width: int, height: int) -> None:
        self.delete()
        fbo, colour, depth = gl.GLuint(), gl.GLuint(), gl.GLuint()
        gl.glGenFramebuffers(1, ctypes.byref(fbo))
        gl.glGenRenderbuffers(1, ctypes.byref(colour))
        gl.glGenRenderbuffers(1, ctypes.byref(depth))
        self._fbo, self._colour, self._depth = fbo.value, colour.value, depth.value
        previous = gl.GLint()
        gl.glGetIntegerv(gl.GL_DRAW_FRAMEBUFFER_BINDING, ctypes.byref(previous))
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._fbo)
        for buffer, fmt, attachment in ((self._colour, gl.GL_RGBA8, gl.GL_COLOR_ATTACHMENT0),
                                        (self._depth, gl.GL_DEPTH_COMPONENT24, gl.GL_DEPTH_ATTACHMENT)):
            gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, buffer)
            gl.glRenderbufferStorageMultisample(gl.GL_RENDERBUFFER, self.samples, fmt, width, height)
            gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, attachment, gl.GL_RENDERBUFFER, buffer)
        complete = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER) == gl.GL_FRAMEBUFFER_COMPLETE
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, previous.value)
        self._size = (width, height)
        if not complete:  # the fallback: draw straight into the window from now on
            self.delete()
            self.samples = 0

    def delete(self) -> None:
        """Free the framebuffer and its buffers."""
        if self._fbo is not None:
            gl.glDeleteFramebuffers(1, ctypes.byref(gl.GLuint(self._fbo)))
            for buffer in (self._colour, self._depth):
                gl.glDeleteRenderbuffers(1, ctypes.byref(gl.GLuint(buffer)))
        self._fbo = self._colour = self._depth = None
        self._size = (0, 0)


def read_pixels_rgba(width: int, height: int, float_pixels: bool = False) -> Array:
    """Read the bound framebuffer's colour, ``(height, width, 4)``, row 0 at the top.

    Returns uint8 values, or float32 when ``float_pixels`` (for RGBA32F targets).
    """
    dtype, gl_type = (np.float32, gl.GL_FLOAT) if float_pixels else (np.uint8, gl.GL_UNSIGNED_BYTE)
    out = np.empty((height, width, 4), dtype=dtype)
    gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
    gl.glReadPixels(0, 0, width, height, gl.GL_RGBA, gl_type, out.ctypes.data_as(ctypes.c_void_p))
    return out[::-1].copy()
