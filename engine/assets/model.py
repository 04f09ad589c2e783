"""Plain model data returned by every loader (no GL).

Everything is already converted to the engine convention (Y up, metres, see
:mod:`engine`): positions have the bind shape matrix and the up-axis / unit
conversion applied, joint indices point into :attr:`Model.skeleton` order, and
each vertex has exactly 4 influences whose weights sum to 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.skeleton import Skeleton

Array = np.ndarray


@dataclass(frozen=True)
class Material:
    """Surface description.

    Attributes:
        name: material name from the file.
        diffuse_color: RGBA in [0, 1]: sRGB-encoded RGB (as a colour picker shows it; COLLADA and
            the shipped characters), or linear RGB where :attr:`linear_colors` (glTF's factors).
            Alpha is linear either way.
        texture_path: absolute path of the diffuse texture image, or None.
        texture_bytes: the encoded image file (PNG, JPEG, ...) of an embedded
            diffuse texture (GLB buffer view or data URI), or None; nothing is
            written to disk for embedded images.
        emissive_color: light the surface gives off, RGB >= 0 in the same encoding as
            ``diffuse_color`` (glTF ``emissiveFactor`` times ``KHR_materials_emissive_strength``,
            COLLADA ``<emission>``); black for none.
        emissive_texture_path, emissive_texture_bytes: the emissive texture image (its RGB scales
            ``emissive_color``), as for the diffuse texture, or None.
        linear_colors: the colours are linear values (glTF); texture images are sRGB either way.
    """

    name: str
    diffuse_color: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    texture_path: str | None = None
    texture_bytes: bytes | None = field(default=None, repr=False)
    emissive_color: tuple[float, float, float] = (0.0, 0.0, 0.0)
    emissive_texture_path: str | None = None
    emissive_texture_bytes: bytes | None = field(default=None, repr=False)
    linear_colors: bool = False


@dataclass(eq=False)
class MeshPrimitive:
    """One drawable triangle list with one material.

    Attributes:
        name: mesh name (geometry id + primitive index).
        positions: ``(N, 3)`` float32, model space, bind pose.
        normals: ``(N, 3)`` float32 unit normals.
        uvs: ``(N, 2)`` float32 texture coordinates (v up, OpenGL style).
        indices: ``(T, 3)`` uint32 triangle vertex indices, counter-clockwise front.
        joints: ``(N, 4)`` uint16 indices into the model's skeleton.
        weights: ``(N, 4)`` float32, non-negative, each row sums to 1.
        material: index into :attr:`Model.materials`.
        skinned: True where the vertices follow a skin's weights; False for a rigid part hung with
            weight 1 from one joint (a COLLADA ``<instance_geometry>``, a glTF mesh without a skin).
    """

    name: str
    positions: Array
    normals: Array
    uvs: Array
    indices: Array
    joints: Array
    weights: Array
    material: int = 0
    skinned: bool = True

    @property
    def vertex_count(self) -> int:
        """Number of vertices N."""
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        """Number of triangles T."""
        return int(self.indices.shape[0])


@dataclass(eq=False)
class Model:
    """A loaded, possibly skinned, model.

    Attributes:
        path: the file it came from.
        skeleton: the joints; a model without a skin gets a single joint
            (``"root"``, identity) so that every mesh is skinned the same way.
        meshes: drawable primitives; their vertex ``joints`` index ``skeleton``.
        materials: referenced by ``MeshPrimitive.material``.
        metadata: loader facts (format, up axis, unit, authoring tool, ...).
    """

    path: str
    skeleton: Skeleton
    meshes: list[MeshPrimitive]
    materials: list[Material]
    metadata: dict[str, object] = field(default_factory=dict)

    def __repr__(self) -> str:
        """A summary, not the arrays: path, joints, meshes, vertices (a walker's components print it)."""
        return (f"Model(path={self.path!r}, joints={self.skeleton.joint_count}, meshes={len(self.meshes)}, "
                f"vertices={self.vertex_count}, materials={len(self.materials)})")

    @property
    def vertex_count(self) -> int:
        """Vertices over all meshes."""
        return sum(m.vertex_count for m in self.meshes)

    @property
    def triangle_count(self) -> int:
        """Triangles over all meshes."""
        return sum(m.triangle_count for m in self.meshes)

    def bounds(self) -> tuple[Array, Array]:
        """Axis-aligned bind-pose bounds ``(min (3,), max (3,))`` over all meshes."""
        if not self.meshes:
            g = self.skeleton.rest_global()[:, :3, 3]
            return g.min(axis=0), g.max(axis=0)
        pts = np.concatenate([m.positions for m in self.meshes])
        return pts.min(axis=0), pts.max(axis=0)
