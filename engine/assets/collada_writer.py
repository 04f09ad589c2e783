"""Write a skinned :class:`~engine.assets.model.Model` as a COLLADA 1.4.1 file.

The file follows the layout Blender's exporter produces (and its importer,
assimp and pycollada read): ``asset`` (``Y_UP``, ``meter="1"``), images,
effects, materials, one geometry per mesh primitive with ``<triangles>``
(positions, normals and UVs at offsets 0, 1 and 2), one ``<controller><skin>``
per geometry (identity bind shape matrix, joint ``Name_array``, inverse bind
matrices, weights, ``vertex_weights``), and a visual scene holding the joint
tree (``type="JOINT"`` nodes whose ``id``, ``name`` and ``sid`` are all the
joint name, which the ``Name_array`` repeats) plus one node per mesh with
``<instance_controller>``, ``<skeleton>`` and ``<bind_material>``. COLLADA
1.4.1 wants every ``id``, ``sid`` and ``name`` to be an NCName, so a name
with spaces or other odd characters is written with ``_`` in their place
(joint ids get a suffix where that makes two alike); canonical names pass
unchanged.

Output is deterministic: numbers are printed with ``%.7g`` (float32 keeps
about 7 significant digits, so a read-back agrees to a relative 5e-7), the
``created``/``modified`` dates are fixed, and the file is written atomically.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from urllib.parse import quote
from xml.sax.saxutils import escape

import numpy as np

from engine.assets.model import Material, MeshPrimitive, Model
from engine.assets.png import write_bytes_atomically
from engine.maths.color import linear_to_srgb

FLOAT_FORMAT = "%.7g"
"""How every number is printed (relative precision 5e-7, enough for float32 data)."""

_FIXED_DATE = "2000-01-01T00:00:00Z"
_NS = "http://www.collada.org/2005/11/COLLADASchema"
_JPEG_MAGIC = b"\xff\xd8\xff"


def write_collada(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` to ``path`` (``.dae``), replacing it atomically.

    Texture paths of the materials are written relative to the file's folder.
    A texture outside that folder is copied next to the file as
    ``<material>_D.<ext>`` (loaders, ours included, refuse image paths that
    leave the model's folder), and so are embedded ``texture_bytes`` (e.g. from
    a GLB; COLLADA 1.4.1 has no embedded images). Same model in, same bytes out.

    Raises:
        ValueError: a mesh whose arrays disagree in length, triangle or joint
            indices out of range, or a material index that does not exist.
        OSError: a texture file to copy cannot be read.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    for mesh in model.meshes:
        _check_mesh(model, mesh)
    ids = _MaterialIds(model.materials)
    images = [_image_file(mat, base, folder) for mat, base in zip(model.materials, ids.base, strict=True)]
    write_bytes_atomically(path, _document(model, ids, images).encode("utf-8"))


def _image_file(mat: Material, base: str, folder: str) -> str | None:
    """The texture's path relative to ``folder``, writing it there first when it is not inside it."""
    if mat.texture_path is not None:
        source = os.path.abspath(mat.texture_path)
        rel = os.path.relpath(source, folder)
        if not rel.startswith(os.pardir + os.sep) and rel != os.pardir:
            return rel.replace(os.sep, "/")
        with open(source, "rb") as f:  # loaders refuse paths that leave the model's folder: copy it in
            data = f.read()
        ext = os.path.splitext(source)[1] or ".png"
    elif mat.texture_bytes is not None:
        data = mat.texture_bytes
        ext = ".jpg" if data[:3] == _JPEG_MAGIC else ".png"
    else:
        return None
    name = f"{base}_D{ext.lower()}"
    write_bytes_atomically(os.path.join(folder, name), data)
    return name


def _document(model: Model, ids: _MaterialIds, images: list[str | None]) -> str:
    """The COLLADA XML text; ``images`` holds each material's relative texture path or None."""
    parts = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<COLLADA xmlns="{_NS}" version="1.4.1">',
        "  <asset>",
        "    <contributor><authoring_tool>pyglet-gait engine.assets.collada_writer</authoring_tool>"
        "</contributor>",
        f"    <created>{_FIXED_DATE}</created>",
        f"    <modified>{_FIXED_DATE}</modified>",
        '    <unit name="meter" meter="1"/>',
        "    <up_axis>Y_UP</up_axis>",
        "  </asset>",
    ]
    sids = _joint_sids(model, ids)
    parts += _library("images", _images(model.materials, ids, images))
    parts += _library("effects", _effects(model.materials, ids, images))
    parts += _library("materials", _materials(model.materials, ids))
    parts += _library("geometries", [line for k, mesh in enumerate(model.meshes)
                                     for line in _geometry(mesh, _mesh_id(k, mesh), ids)])
    parts += _library("controllers", [line for k, mesh in enumerate(model.meshes)
                                      for line in _controller(model, mesh, _mesh_id(k, mesh), sids)])
    parts += _visual_scene(model, ids, sids)
    parts += ['  <scene><instance_visual_scene url="#Scene"/></scene>', "</COLLADA>", ""]
    return "\n".join(parts)


def _check_mesh(model: Model, mesh: MeshPrimitive) -> None:
    n = mesh.vertex_count
    for name in ("normals", "uvs", "joints", "weights"):
        arr = getattr(mesh, name)
        if arr.shape[0] != n:
            raise ValueError(f"write_collada: mesh {mesh.name!r}: {name} has {arr.shape[0]} rows, "
                             f"positions has {n}")
    if mesh.indices.size and (mesh.indices.min() < 0 or mesh.indices.max() >= n):
        raise ValueError(f"write_collada: mesh {mesh.name!r}: triangle index outside 0..{n - 1}")
    used = mesh.joints[mesh.weights > 0]
    if used.size and used.max() >= model.skeleton.joint_count:
        raise ValueError(f"write_collada: mesh {mesh.name!r}: joint index {int(used.max())} outside "
                         f"the skeleton of {model.skeleton.joint_count} joints")
    if not 0 <= mesh.material < max(len(model.materials), 1):
        raise ValueError(f"write_collada: mesh {mesh.name!r}: material {mesh.material} does not exist")


def _numbers(values: Iterable[float] | np.ndarray) -> str:
    """Space-separated ``%.7g`` numbers; ``-0`` is printed as ``0``."""
    flat = np.asarray(values, dtype=float).reshape(-1) + 0.0
    return " ".join(FLOAT_FORMAT % v for v in flat.tolist())


def _ints(values: np.ndarray) -> str:
    return " ".join(str(v) for v in np.asarray(values, dtype=np.int64).reshape(-1).tolist())


def _xml_id(text: str) -> str:
    """A valid XML ID / NCName derived from ``text`` (COLLADA 1.4.1 ``id``, ``sid`` and ``name``
    attributes are all NCNames: no spaces, colons or leading digits)."""
    out = "".join(c if c.isalnum() or c in "-_." else "_" for c in text)
    return out if out and (out[0].isalpha() or out[0] == "_") else "_" + out


def _mesh_id(k: int, mesh: MeshPrimitive) -> str:
    return _xml_id(f"{mesh.name or 'mesh'}-{k}")


class _MaterialIds:
    """Unique element ids per material index (names may repeat or hold odd characters)."""

    def __init__(self, materials: list[Material]) -> None:
        self.base: list[str] = []
        seen: set[str] = set()
        for k, mat in enumerate(materials):
            base = _xml_id(mat.name or f"material{k}")
            while base in seen:
                base += f"_{k}"
            seen.add(base)
            self.base.append(base)

    def material(self, k: int) -> str:
        return f"{self.base[k]}-material"

    def effect(self, k: int) -> str:
        return f"{self.base[k]}-effect"

    def image(self, k: int) -> str:
        return f"{self.base[k]}-image"


def _library(kind: str, content: list[str]) -> list[str]:
    """``<library_<kind>>`` around ``content``, or nothing: the schema forbids empty libraries."""
    return [f"  <library_{kind}>", *content, f"  </library_{kind}>"] if content else []


def _images(materials: list[Material], ids: _MaterialIds, images: list[str | None]) -> list[str]:
    lines = []
    for k, (mat, rel) in enumerate(zip(materials, images, strict=True)):
        if rel is None:
            continue
        lines.append(f'    <image id="{ids.image(k)}" name="{_xml_id(mat.name)}">'
                     f"<init_from>{escape(quote(rel))}</init_from></image>")
    return lines


def _effects(materials: list[Material], ids: _MaterialIds, images: list[str | None]) -> list[str]:
    lines = []
    for k, mat in enumerate(materials):
        lines.append(f'    <effect id="{ids.effect(k)}"><profile_COMMON>')
        encoded = (lambda c: [float(v) for v in linear_to_srgb(c)]) if mat.linear_colors else list
        if images[k] is None:
            color = [*encoded(mat.diffuse_color[:3]), float(mat.diffuse_color[3])]
            diffuse = f'<color sid="diffuse">{_numbers(color)}</color>'
        else:
            surface, sampler = f"{ids.base[k]}-surface", f"{ids.base[k]}-sampler"
            lines += [
                f'      <newparam sid="{surface}"><surface type="2D">'
                f"<init_from>{ids.image(k)}</init_from></surface></newparam>",
                f'      <newparam sid="{sampler}"><sampler2D><source>{surface}</source>'
                "</sampler2D></newparam>",
            ]
            diffuse = f'<texture texture="{sampler}" texcoord="UVMap"/>'
        lines += [
            '      <technique sid="common"><phong>',
            f'        <emission><color sid="emission">{_numbers([*encoded(mat.emissive_color), 1.0])}</color>'
            "</emission>",
            f"        <diffuse>{diffuse}</diffuse>",
            '        <specular><color sid="specular">0.1 0.1 0.1 1</color></specular>',
            '        <shininess><float sid="shininess">20</float></shininess>',
            "      </phong></technique>",
            "    </profile_COMMON></effect>",
        ]
    return lines


def _materials(materials: list[Material], ids: _MaterialIds) -> list[str]:
    return [f'    <material id="{ids.material(k)}" name="{_xml_id(mat.name)}">'
            f'<instance_effect url="#{ids.effect(k)}"/></material>' for k, mat in enumerate(materials)]


def _float_source(source_id: str, values: np.ndarray, params: tuple[str, ...]) -> list[str]:
    count = values.shape[0]
    stride = len(params)
    param_xml = "".join(f'<param name="{p}" type="float"/>' for p in params)
    return [
        f'        <source id="{source_id}">',
        f'          <float_array id="{source_id}-array" count="{count * stride}">'
        f"{_numbers(values)}</float_array>",
        f'          <technique_common><accessor source="#{source_id}-array" count="{count}" '
        f'stride="{stride}">{param_xml}</accessor></technique_common>',
        "        </source>",
    ]


def _geometry(mesh: MeshPrimitive, mesh_id: str, ids: _MaterialIds) -> list[str]:
    geo = f"{mesh_id}-mesh"
    lines = [f'    <geometry id="{geo}" name="{_xml_id(mesh.name)}">', "      <mesh>"]
    lines += _float_source(f"{geo}-positions", mesh.positions, ("X", "Y", "Z"))
    lines += _float_source(f"{geo}-normals", mesh.normals, ("X", "Y", "Z"))
    lines += _float_source(f"{geo}-map-0", mesh.uvs, ("S", "T"))
    tri = np.asarray(mesh.indices, dtype=np.int64).reshape(-1, 1)
    p = np.repeat(tri, 3, axis=1)  # one index per input: position, normal, UV share the vertex index
    material = f' material="{ids.material(mesh.material)}"' if ids.base else ""
    lines += [
        f'        <vertices id="{geo}-vertices"><input semantic="POSITION" source="#{geo}-positions"/>'
        "</vertices>",
        f"        <triangles{material} count=\"{mesh.triangle_count}\">",
        f'          <input semantic="VERTEX" source="#{geo}-vertices" offset="0"/>',
        f'          <input semantic="NORMAL" source="#{geo}-normals" offset="1"/>',
        f'          <input semantic="TEXCOORD" source="#{geo}-map-0" offset="2" set="0"/>',
        f"          <p>{_ints(p)}</p>",
        "        </triangles>",
        "      </mesh>",
        "    </geometry>",
    ]
    return lines


def _controller(model: Model, mesh: MeshPrimitive, mesh_id: str, sids: list[str]) -> list[str]:
    skin = f"{mesh_id}-skin"
    names = sids
    joints = np.asarray(mesh.joints, dtype=np.int64)
    weights = np.asarray(mesh.weights, dtype=float)
    used = weights > 0
    vcount = used.sum(axis=1)
    weight_values = weights[used]  # row-major: vertex by vertex, influences in slot order
    pairs = np.stack([joints[used], np.arange(weight_values.shape[0])], axis=1)
    return [
        f'    <controller id="{skin}" name="{_xml_id(mesh.name)}">',
        f'      <skin source="#{mesh_id}-mesh">',
        f"        <bind_shape_matrix>{_numbers(np.eye(4))}</bind_shape_matrix>",
        f'        <source id="{skin}-joints">',
        f'          <Name_array id="{skin}-joints-array" count="{len(names)}">'
        f"{escape(' '.join(names))}</Name_array>",
        f'          <technique_common><accessor source="#{skin}-joints-array" count="{len(names)}" '
        'stride="1"><param name="JOINT" type="name"/></accessor></technique_common>',
        "        </source>",
        f'        <source id="{skin}-bind_poses">',
        f'          <float_array id="{skin}-bind_poses-array" count="{16 * len(names)}">'
        f"{_numbers(model.skeleton.inverse_bind)}</float_array>",
        f'          <technique_common><accessor source="#{skin}-bind_poses-array" count="{len(names)}" '
        'stride="16"><param name="TRANSFORM" type="float4x4"/></accessor></technique_common>',
        "        </source>",
        f'        <source id="{skin}-weights">',
        f'          <float_array id="{skin}-weights-array" count="{weight_values.shape[0]}">'
        f"{_numbers(weight_values)}</float_array>",
        f'          <technique_common><accessor source="#{skin}-weights-array" '
        f'count="{weight_values.shape[0]}" stride="1"><param name="WEIGHT" type="float"/></accessor>'
        "</technique_common>",
        "        </source>",
        f'        <joints><input semantic="JOINT" source="#{skin}-joints"/>'
        f'<input semantic="INV_BIND_MATRIX" source="#{skin}-bind_poses"/></joints>',
        f'        <vertex_weights count="{mesh.vertex_count}">',
        f'          <input semantic="JOINT" source="#{skin}-joints" offset="0"/>',
        f'          <input semantic="WEIGHT" source="#{skin}-weights" offset="1"/>',
        f"          <vcount>{_ints(vcount)}</vcount>",
        f"          <v>{_ints(pairs)}</v>",
        "        </vertex_weights>",
        "      </skin>",
        "    </controller>",
    ]


def _joint_sids(model: Model, ids: _MaterialIds) -> list[str]:
    """Per joint, one valid XML ID used as node ``id``, node ``sid`` and ``Name_array`` entry.

    It is the joint name where that is a valid, unused ID (all canonical names
    are); otherwise odd characters become ``_`` and a suffix keeps it unique.
    """
    taken = {"Scene"} | {f"{b}-{kind}" for b in ids.base
                         for kind in ("material", "effect", "image", "surface", "sampler")}
    for k, mesh in enumerate(model.meshes):
        taken |= {f"{_mesh_id(k, mesh)}-{kind}" for kind in ("mesh", "skin", "node")}
    out = []
    for name in model.skeleton.names:
        sid = candidate = _xml_id(name)
        n = 1
        while sid in taken:
            n += 1
            sid = f"{candidate}_{n}"
        taken.add(sid)
        out.append(sid)
    return out


def _joint_nodes(model: Model, joint: int, depth: int, sids: list[str]) -> list[str]:
    pad = "  " * depth
    name, sid = model.skeleton.names[joint], sids[joint]
    lines = [f'{pad}<node id="{sid}" name="{_xml_id(name)}" sid="{sid}" type="JOINT">',
             f'{pad}  <matrix sid="transform">{_numbers(model.skeleton.rest_local[joint])}</matrix>']
    for child in model.skeleton.children(joint):
        lines += _joint_nodes(model, child, depth + 1, sids)
    return [*lines, f"{pad}</node>"]


def _visual_scene(model: Model, ids: _MaterialIds, sids: list[str]) -> list[str]:
    skel = model.skeleton
    roots = [j for j in range(skel.joint_count) if skel.parents[j] < 0]
    lines = ["  <library_visual_scenes>", '    <visual_scene id="Scene" name="Scene">']
    for root in roots:
        lines += _joint_nodes(model, root, 3, sids)
    for k, mesh in enumerate(model.meshes):
        mesh_id = _mesh_id(k, mesh)
        lines += [
            f'      <node id="{mesh_id}-node" name="{_xml_id(mesh.name)}" type="NODE">',
            f'        <matrix sid="transform">{_numbers(np.eye(4))}</matrix>',
            f'        <instance_controller url="#{mesh_id}-skin">',
        ]
        lines += [f"          <skeleton>#{sids[r]}</skeleton>" for r in roots]
        if ids.base:
            lines += [
                "          <bind_material><technique_common>",
                f'            <instance_material symbol="{ids.material(mesh.material)}" '
                f'target="#{ids.material(mesh.material)}">'
                '<bind_vertex_input semantic="UVMap" input_semantic="TEXCOORD" input_set="0"/>'
                "</instance_material>",
                "          </technique_common></bind_material>",
            ]
        lines += ["        </instance_controller>", "      </node>"]
    return [*lines, "    </visual_scene>", "  </library_visual_scenes>"]
