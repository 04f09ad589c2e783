"""COLLADA ``<mesh>`` reading: primitives to triangulated corner lists (file space, file units).

Positions, normals and texture coordinates each have their own index in
COLLADA. A primitive is read into per-corner index keys (position, normal, uv)
and triangles over those corners; the loader later turns unique keys into
vertices. ``<triangles>``, ``<polylist>``, ``<polygons>``, ``<trifans>`` and
``<tristrips>`` are read; n-gons are triangulated (concave ones by ear
clipping, holes of ``<ph>`` bridged into their outline); line primitives are
skipped and reported.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.assets.collada_document import ColladaDocument, Element, describe
from engine.maths.triangulate import PolygonTooLarge, bridge_holes, ear_clip, triangulate_polygons

Array = np.ndarray

POLYGON_PRIMITIVES = ("triangles", "polylist", "polygons", "trifans", "tristrips")
LINE_PRIMITIVES = ("lines", "linestrips")


@dataclass
class RawPrimitive:
    """One primitive element, triangulated, before vertex welding.

    Attributes:
        element: the primitive element (for messages).
        material_symbol: its ``material`` attribute (a symbol bound by ``<bind_material>``) or None.
        keys: ``(C, 3)`` int64 per corner: position, normal and uv index (-1 when absent).
        triangles: ``(T, 3)`` int64 corner indices, wound as in the file.
        normals: ``(Nn, 3)`` normal source values, or None.
        uvs: ``(Nu, 2)`` texture coordinates (first two components), or None.
    """

    element: Element
    material_symbol: str | None
    keys: Array
    triangles: Array
    normals: Array | None
    uvs: Array | None


@dataclass
class RawMesh:
    """One ``<geometry>``'s mesh in file space.

    Attributes:
        geometry: the ``<geometry>`` element.
        positions: ``(V, 3)`` float64 positions (the ``<vertices>`` POSITION source).
        primitives: its triangulated primitives.
        skipped: descriptions of primitives that were not read (lines).
    """

    geometry: Element
    positions: Array
    primitives: list[RawPrimitive]
    skipped: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        """Geometry id (or name)."""
        return self.geometry.get("id") or self.geometry.get("name") or "geometry"


@dataclass
class _Input:
    """One input of a primitive: what it feeds, its column in the index tuples, its source values."""

    semantic: str
    offset: int
    set: int
    data: Array
    element: Element


def read_mesh(doc: ColladaDocument, geometry: Element) -> RawMesh:
    """Read the ``<mesh>`` of a ``<geometry>``.

    Raises:
        ModelLoadError: not a mesh, missing sources, counts or indices that do not fit.
    """
    mesh = doc.child(geometry, "mesh")
    if mesh is None:
        kinds = [doc.local(c) for c in geometry if doc.local(c) not in ("asset", "extra")]
        raise doc.error(geometry, f"only <mesh> geometry is supported, found {kinds}")
    vertices = doc.require(mesh, "vertices")
    vertex_inputs = []
    positions = None
    for inp in doc.children(vertices, "input"):
        sem = (inp.get("semantic") or "").upper()
        data = doc.source(inp.get("source"), inp).values
        if sem == "POSITION":
            positions = _columns(doc, inp, data, 3)
        vertex_inputs.append((sem, data, inp))
    if positions is None:
        raise doc.error(vertices, "no POSITION input")
    primitives: list[RawPrimitive] = []
    skipped: list[str] = []
    for el in mesh:
        kind = doc.local(el)
        if kind in POLYGON_PRIMITIVES:
            prim = _read_primitive(doc, el, vertices, vertex_inputs, positions)
            if prim.triangles.shape[0]:
                primitives.append(prim)
        elif kind in LINE_PRIMITIVES:
            skipped.append(describe(el))
    return RawMesh(geometry, positions, primitives, skipped)


def _columns(doc: ColladaDocument, inp: Element, data: Array, width: int) -> Array:
    if isinstance(data, list) or data.shape[1] < width:
        got = "names" if isinstance(data, list) else f"{data.shape[1]} components"
        raise doc.error(inp, f"source needs at least {width} numeric components, has {got}")
    return np.ascontiguousarray(data[:, :width])


def _inputs(doc: ColladaDocument, prim: Element, vertices: Element,
            vertex_inputs: list[tuple[str, Array, Element]]) -> list[_Input]:
    out: list[_Input] = []
    for inp in doc.children(prim, "input"):
        sem = (inp.get("semantic") or "").upper()
        offset = doc.int_attribute(inp, "offset")
        set_ = doc.int_attribute(inp, "set", 0)
        if sem == "VERTEX":
            target = doc.resolve(inp.get("source"), inp, "VERTEX source")
            if target is not vertices and target.get("id") != vertices.get("id"):
                raise doc.error(inp, "VERTEX input must point at the mesh's <vertices>")
            out.extend(_Input(s, offset, 0, d, e) for s, d, e in vertex_inputs)
        elif sem in ("NORMAL", "TEXCOORD"):
            out.append(_Input(sem, offset, set_, doc.source(inp.get("source"), inp).values, inp))
        else:
            out.append(_Input(sem, offset, set_, np.zeros((0, 0)), inp))  # colours etc.: offset only
    if not any(i.semantic == "POSITION" for i in out):
        raise doc.error(prim, "no VERTEX input")
    return out


def _read_primitive(doc: ColladaDocument, el: Element, vertices: Element,
                    vertex_inputs: list[tuple[str, Array, Element]], positions: Array) -> RawPrimitive:
    inputs = _inputs(doc, el, vertices, vertex_inputs)
    stride = max(i.offset for i in inputs) + 1
    kind = doc.local(el)
    count = doc.int_attribute(el, "count", -1, minimum=-1)
    if kind in ("triangles", "polylist"):
        p_el = doc.child(el, "p")
        p = doc.ints(p_el) if p_el is not None else np.zeros(0, dtype=np.int64)
        if kind == "triangles":
            if count < 0:
                raise doc.error(el, "missing attribute 'count'")
            if p.size != count * 3 * stride:  # before allocating anything from the declared count
                raise doc.error(p_el if p_el is not None else el,
                                f"<p> has {p.size} indices but count={count} triangles of {stride} inputs "
                                f"need {count * 3 * stride}")
            sizes = np.full(count, 3, dtype=np.int64)
        else:
            vc_el = doc.child(el, "vcount")
            sizes = doc.ints(vc_el) if vc_el is not None else np.zeros(0, dtype=np.int64)
            if count >= 0 and sizes.size != count:
                raise doc.error(vc_el if vc_el is not None else el,
                                f"<vcount> has {sizes.size} entries but count={count}")
            if np.any(sizes < 0):
                raise doc.error(vc_el, "negative polygon size in <vcount>")
        needed = int(sizes.sum()) * stride
        if p.size != needed:
            raise doc.error(p_el if p_el is not None else el,
                            f"<p> has {p.size} indices but {sizes.size} polygons with {int(sizes.sum())} "
                            f"corners of {stride} inputs need {needed}")
        groups = [p]
        holed: list[list[int]] = []
    else:
        # Plain polygons first, then each <ph> as its outline followed by its holes.
        plain = [doc.ints(g) for g in el if doc.local(g) == "p"]
        with_holes = [[doc.ints(doc.require(g, "p")), *(doc.ints(h) for h in doc.children(g, "h"))]
                      for g in el if doc.local(g) == "ph"]
        if count >= 0 and len(plain) + len(with_holes) != count:
            raise doc.error(el, f"count={count} but it holds {len(plain) + len(with_holes)} polygons")
        groups = plain + [ring for rings in with_holes for ring in rings]
        for g in groups:
            if g.size % stride:
                raise doc.error(el, f"a <p> or <h> holds {g.size} indices, not a multiple of {stride} inputs")
        sizes = np.array([g.size // stride for g in groups], dtype=np.int64)
        holed = [[int(n) for n in sizes[k:k + len(rings)]] for k, rings in
                 zip(np.cumsum([len(plain)] + [len(r) for r in with_holes])[:-1], with_holes, strict=True)]
        sizes = sizes[:len(plain)]
    flat = np.concatenate(groups) if groups else np.zeros(0, dtype=np.int64)
    corners = flat.reshape(-1, stride)
    keys = np.full((corners.shape[0], 3), -1, dtype=np.int64)
    normals = uvs = None
    uv_set = None
    for inp in inputs:
        column = corners[:, inp.offset]
        if inp.semantic in ("POSITION", "NORMAL", "TEXCOORD"):
            limit = len(inp.data)
            bad = (column < 0) | (column >= limit)
            if np.any(bad):
                first = int(np.nonzero(bad)[0][0])
                raise doc.error(el, f"{inp.semantic} index {int(column[first])} at corner {first} is out of "
                                    f"range: {describe(inp.element)} has {limit} elements")
        if inp.semantic == "POSITION":
            keys[:, 0] = column
        elif inp.semantic == "NORMAL" and normals is None:
            normals = _columns(doc, inp.element, inp.data, 3)
            keys[:, 1] = column
        elif inp.semantic == "TEXCOORD" and (uv_set is None or inp.set < uv_set):
            uvs = _columns(doc, inp.element, inp.data, 2)
            uv_set = inp.set
            keys[:, 2] = column
    if kind in ("triangles", "polylist", "polygons"):
        plain_corners = int(sizes.sum())
        try:
            triangles = triangulate_polygons(positions[keys[:plain_corners, 0]], sizes)
            if holed:
                bridged = _holed_triangles(positions[keys[:, 0]], plain_corners, holed)
                triangles = np.concatenate([triangles, bridged])
        except PolygonTooLarge as exc:
            raise doc.error(el, str(exc)) from None
    else:
        triangles = _strip_or_fan_triangles(sizes, fan=(kind == "trifans"))
    return RawPrimitive(el, el.get("material"), keys, triangles, normals, uvs)


def _holed_triangles(points: Array, start: int, polygons: list[list[int]]) -> Array:
    """Corner triangles of polygons with holes, laid out from corner ``start`` as ring sizes per polygon."""
    out = []
    for rings in polygons:
        bounds = start + np.concatenate([[0], np.cumsum(rings)])
        loops = [points[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
        start = int(bounds[-1])
        if rings[0] < 3:
            continue
        try:
            ring = bridge_holes(loops[0], [h for h in loops[1:] if len(h) >= 3])
        except PolygonTooLarge:
            raise
        except ValueError:  # a hole outside its outline: fill the outline alone
            ring = np.arange(rings[0])
        out.append(bounds[0] + ring[ear_clip(points[bounds[0] + ring])])
    return np.concatenate(out).astype(np.int64) if out else np.zeros((0, 3), dtype=np.int64)


def _strip_or_fan_triangles(sizes: Array, fan: bool) -> Array:
    """Corner triangles of consecutive strips / fans of ``sizes`` corners each."""
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    out = []
    for start, n in zip(starts, sizes, strict=True):
        k = np.arange(int(n) - 2)
        if fan:
            tri = np.stack([np.zeros_like(k), k + 1, k + 2], axis=-1)
        else:
            odd = (k % 2).astype(bool)
            tri = np.stack([np.where(odd, k + 1, k), np.where(odd, k, k + 1), k + 2], axis=-1)
        out.append(start + tri)
    return np.concatenate(out).astype(np.int64) if out else np.zeros((0, 3), dtype=np.int64)
