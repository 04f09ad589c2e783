"""A loaded :class:`engine.assets.Model` on the GPU: one vertex array and material per mesh primitive."""

from __future__ import annotations

import io
import os
import warnings
from dataclasses import dataclass

import numpy as np
import pyglet
from pyglet.graphics.shader import ShaderProgram

from engine.assets.model import Material, MeshPrimitive, Model
from engine.maths.color import srgb_to_linear
from engine.render.gpu import ImageTexture, VertexArray

Array = np.ndarray


@dataclass
class PrimitiveGPU:
    """One drawable primitive: its vertex array, linear colours and optional sRGB textures.

    Attributes:
        vertex_array: the bind-pose attributes.
        color: linear RGB and alpha of the material's diffuse colour.
        emissive: linear RGB the surface gives off.
        texture, emissive_texture: the diffuse and emissive images, or None.
    """

    vertex_array: VertexArray
    color: tuple[float, float, float, float]
    emissive: tuple[float, float, float]
    texture: ImageTexture | None
    emissive_texture: ImageTexture | None


def linear_colors(material: Material) -> tuple[tuple[float, float, float, float], tuple[float, float, float]]:
    """The material's diffuse RGBA and emissive RGB as linear values (sRGB-encoded ones decoded)."""
    decode = (lambda c: np.asarray(c, dtype=float)) if material.linear_colors else srgb_to_linear
    rgb = decode(material.diffuse_color[:3])
    color = (float(rgb[0]), float(rgb[1]), float(rgb[2]), float(material.diffuse_color[3]))
    glow = np.maximum(decode(material.emissive_color), 0.0)
    return color, (float(glow[0]), float(glow[1]), float(glow[2]))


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


def _image_source(material: Material, emissive: bool) -> tuple[str | None, bytes | None]:
    """``(path, bytes)`` of the material's diffuse or emissive texture image."""
    if emissive:
        return material.emissive_texture_path, material.emissive_texture_bytes
    return material.texture_path, material.texture_bytes


def load_texture(material: Material, emissive: bool = False) -> ImageTexture | None:
    """The material's diffuse (or ``emissive``) texture from its file or embedded bytes, or None to use
    its colour alone. The image is sRGB: the sampler decodes it to linear values.

    An unreadable image is reported with a warning naming it, and the colour is used.
    """
    source, data = _image_source(material, emissive)
    try:
        if data is not None:
            image = pyglet.image.load(f"{material.name}.png", file=io.BytesIO(data))
        elif source is not None and os.path.isfile(source):
            with open(source, "rb") as file:  # pyglet leaves a file it opened itself unclosed
                image = pyglet.image.load(source, file=file)
        else:
            return None
        raw = image.get_image_data().get_data("RGBA", image.width * 4)
    except Exception as exc:  # pyglet raises decoder-specific exception types
        warnings.warn(f"material {material.name!r}: cannot read texture {source or '(embedded)'}: {exc}; "
                      "using the material colour", stacklevel=2)
        return None
    pixels = np.frombuffer(raw, dtype=np.uint8).reshape(image.height, image.width, 4)
    return ImageTexture(pixels)


class ModelGPU:
    """GPU resources of one model for the skinned program (built once, drawn instanced)."""

    def __init__(self, program: ShaderProgram, model: Model):
        self.model = model
        self._textures: dict[object, ImageTexture | None] = {}  # one texture per image
        self.primitives: list[PrimitiveGPU] = []
        for mesh in model.meshes:
            known = mesh.material < len(model.materials)
            material = model.materials[mesh.material] if known else Material("")
            color, emissive = linear_colors(material)
            textures = (self._texture(material, False), self._texture(material, True))
            self.primitives.append(PrimitiveGPU(mesh_vertex_array(program, mesh), color, emissive, *textures))

    def _texture(self, material: Material, emissive: bool) -> ImageTexture | None:
        path, data = _image_source(material, emissive)
        key = data if data is not None else path
        if key is None:
            return None
        if key not in self._textures:
            self._textures[key] = load_texture(material, emissive)
        return self._textures[key]

    def delete(self) -> None:
        """Free the vertex arrays and textures."""
        for p in self.primitives:
            p.vertex_array.delete()
        for texture in self._textures.values():
            if texture is not None:
                texture.delete()
        self._textures.clear()
