"""A loaded :class:`engine.assets.Model` on the GPU: one vertex array and material per mesh primitive."""

from __future__ import annotations

import io
import os
import warnings
from dataclasses import dataclass

import numpy as np
import pyglet
from pyglet import gl
from pyglet.graphics.shader import ShaderProgram

from engine.assets.model import Material, MeshPrimitive, Model
from engine.render.gpu import VertexArray

Array = np.ndarray


@dataclass
class PrimitiveGPU:
    """One drawable primitive: its vertex array, colour and optional diffuse texture."""

    vertex_array: VertexArray
    color: tuple[float, float, float, float]
    texture: pyglet.image.Texture | None


def mesh_vertex_array(program: ShaderProgram, mesh: MeshPrimitive, with_indices: bool = True) -> VertexArray:
    """Upload a primitive's bind-pose attributes (``position normal uv joints weights``) for ``program``."""
    vao = VertexArray()
    vao.attribute(program, "position", np.asarray(mesh.positions, dtype=np.float32))
    vao.attribute(program, "normal", np.asarray(mesh.normals, dtype=np.float32))
    vao.attribute(program, "uv", np.asarray(mesh.uvs, dtype=np.float32))
    vao.attribute(program, "joints", np.asarray(mesh.joints, dtype=np.uint32))
    vao.attribute(program, "weights", np.asarray(mesh.weights, dtype=np.float32))
    if with_indices:
        vao.indices(mesh.indices)
    return vao


def load_texture(material: Material) -> pyglet.image.Texture | None:
    """The material's diffuse texture (file or embedded bytes), or None to use its colour.

    An unreadable image is reported with a warning naming it, and the colour is used.
    """
    source = material.texture_path
    try:
        if material.texture_bytes is not None:
            image = pyglet.image.load(f"{material.name}.png", file=io.BytesIO(material.texture_bytes))
        elif source is not None and os.path.isfile(source):
            with open(source, "rb") as file:  # pyglet leaves a file it opened itself unclosed
                image = pyglet.image.load(source, file=file)
        else:
            return None
    except Exception as exc:  # pyglet raises decoder-specific exception types
        warnings.warn(f"material {material.name!r}: cannot read texture {source or '(embedded)'}: {exc}; "
                      "using the material colour", stacklevel=2)
        return None
    texture = image.get_texture()
    gl.glBindTexture(texture.target, texture.id)
    gl.glGenerateMipmap(texture.target)
    gl.glTexParameteri(texture.target, gl.GL_TEXTURE_MIN_FILTER, gl.GL_LINEAR_MIPMAP_LINEAR)
    gl.glTexParameteri(texture.target, gl.GL_TEXTURE_MAG_FILTER, gl.GL_LINEAR)
    gl.glTexParameteri(texture.target, gl.GL_TEXTURE_WRAP_S, gl.GL_REPEAT)
    gl.glTexParameteri(texture.target, gl.GL_TEXTURE_WRAP_T, gl.GL_REPEAT)
    gl.glBindTexture(texture.target, 0)
    return texture


class ModelGPU:
    """GPU resources of one model for the skinned program (built once, drawn instanced)."""

    def __init__(self, program: ShaderProgram, model: Model):
        self.model = model
        by_image: dict[object, pyglet.image.Texture | None] = {}
        textures = []
        for m in model.materials:  # materials sharing one image share one texture
            key = m.texture_path if m.texture_bytes is None else m.texture_bytes
            if key not in by_image:
                by_image[key] = load_texture(m)
            textures.append(by_image[key])
        self.primitives: list[PrimitiveGPU] = []
        for mesh in model.meshes:
            known = mesh.material < len(model.materials)
            material = model.materials[mesh.material] if known else Material("")
            texture = textures[mesh.material] if known else None
            self.primitives.append(PrimitiveGPU(mesh_vertex_array(program, mesh), material.diffuse_color,
                                                texture))

    def delete(self) -> None:
        """Free the vertex arrays (textures belong to pyglet and are freed with it)."""
        for p in self.primitives:
            p.vertex_array.delete()
