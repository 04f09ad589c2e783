"""glTF 2.0 loader (``.gltf`` + ``.bin`` / images or data URIs, and ``.glb``) -> :class:`Model`.

File data stays faithful: glTF is already Y up and metres, and characters in
glTF face +Z by convention while ours face +X; the loader does **not** rotate
anything but records ``metadata["forward_axis"] = "+Z"`` for the rig mapping.

Meshes, in the scene's node order, become :class:`MeshPrimitive` objects:

* a node with a ``skin`` and primitives with ``JOINTS_0``/``WEIGHTS_0`` is
  skinned (vertices are in bind space; the node's own transform is ignored, as
  the spec says); ``JOINTS_1``/``WEIGHTS_1`` are merged and the 4 largest
  influences kept, renormalised;
* any other mesh is a rigid part: baked with its node's scene transform and
  skinned with weight 1 to the nearest joint at or above its node (the
  RobotExpressive legs), or to joint 0 when it hangs under no joint. Its
  vertices are stored so that ``FK(rest_local) @ inverse_bind`` puts them where
  the node hierarchy does.

Node hierarchy and skins: :mod:`engine.assets.gltf_nodes`; checked accessors:
:mod:`engine.assets.gltf_accessors`; container and URI security:
:mod:`engine.assets.gltf_container`.
"""

from __future__ import annotations

import os

import numpy as np

from engine.assets.errors import ModelLoadError
from engine.assets.gltf_accessors import GltfDocument
from engine.assets.gltf_bind import RawPrimitive, bind_meshes
from engine.assets.gltf_container import read_gltf_file, resolve_uri
from engine.assets.gltf_nodes import JointTree, NodeTree, build_joint_tree, read_node_tree
from engine.assets.model import Material, Model

Array = np.ndarray

IGNORABLE_EXTENSIONS = frozenset({
    "KHR_materials_emissive_strength", "KHR_materials_unlit", "KHR_materials_ior",
    "KHR_materials_specular", "KHR_materials_transmission", "KHR_materials_volume",
    "KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_texture_transform", "KHR_mesh_quantization",
})
"""Required extensions whose absence only changes appearance (or that our reader already covers)."""

TRIANGLE_MODES = {4: "triangles", 5: "triangle strip", 6: "triangle fan"}
DEFAULT_MATERIAL = Material("default")


def load_gltf(path: str | os.PathLike[str]) -> Model:
    """Load a glTF 2.0 file (``.gltf`` or ``.glb``).

    Args:
        path: the file; external buffers and images must sit in its folder.

    Returns:
        The model in the engine's plain data (see :mod:`engine.assets.model`).

    Raises:
        ModelLoadError: naming the file and the JSON path (``accessors[3].count``)
            for every malformed, unsafe or unsupported input.
    """
    path = os.fspath(path)
    d = GltfDocument(read_gltf_file(path))
    _check_asset(d)
    tree = read_node_tree(d)
    joints = build_joint_tree(d, tree)
    materials = [_read_material(d, m, i) for i, m in enumerate(d.array("materials"))]
    raws: list[RawPrimitive] = []
    skipped: list[str] = []
    for node_index in tree.scene_nodes:
        node = d.array("nodes")[node_index]
        mesh_index = d.index(node, "mesh", f"nodes[{node_index}]", "meshes", required=False)
        if mesh_index is not None:
            raws.extend(_read_node_meshes(d, tree, joints, node_index, mesh_index, skipped))
    try:
        skeleton, meshes, rest_is_bind = bind_meshes(path, joints, tree, raws, skipped)
    except np.linalg.LinAlgError as exc:  # e.g. an inverse bind matrix scaled to zero
        raise ModelLoadError(path, "skins[*].inverseBindMatrices",
                             f"a singular matrix where an inverse is needed: {exc}") from None
    if any(m.material < 0 for m in meshes):
        for m in meshes:
            m.material = len(materials) if m.material < 0 else m.material
        materials.append(DEFAULT_MATERIAL)
    kept = {m.name for m in meshes}
    rigid = {r.node: skeleton.names[r.anchor] for r in raws if r.skin is None and r.name in kept}
    doc = d.file.doc
    metadata: dict[str, object] = {
        "format": "glTF 2.0",
        "container": d.file.container,
        "generator": doc["asset"].get("generator"),
        "up_axis": "+Y",
        "unit": "meter",
        "forward_axis": "+Z",
        "skins": len(d.array("skins")),
        "rest_is_bind_pose": rest_is_bind,
        "rigid_parts": [(tree.names[n], joint) for n, joint in rigid.items()],
        "animations": [a.get("name", f"animation{i}") for i, a in enumerate(d.array("animations"))],
        "skipped_primitives": skipped,
    }
    return Model(path, skeleton, meshes, materials or [DEFAULT_MATERIAL], metadata)


def _check_asset(d: GltfDocument) -> None:
    """``asset.version`` 2.x and no required extension we cannot honour."""
    asset = d.file.doc.get("asset")
    if not isinstance(asset, dict) or not isinstance(asset.get("version"), str):
        raise d.fail("asset.version", "is required (a string such as '2.0')")
    if asset["version"].split(".")[0] != "2":
        raise d.fail("asset.version", f"is {asset['version']!r}; only glTF 2.x is supported")
    required = d.file.doc.get("extensionsRequired", [])
    if not isinstance(required, list):
        raise d.fail("extensionsRequired", "must be an array")
    unsupported = [e for e in required if not isinstance(e, str) or e not in IGNORABLE_EXTENSIONS]
    if unsupported:
        raise d.fail("extensionsRequired", f"needs {unsupported}, which this loader does not support "
                     "(e.g. Draco or meshopt compression: decompress the file first)")


def _read_material(d: GltfDocument, mat: dict, i: int) -> Material:
    """``materials[i]``: baseColorFactor and emissiveFactor (times KHR_materials_emissive_strength) as
    linear colours, the baseColorTexture and emissiveTexture images."""
    where = f"materials[{i}]"
    pbr = mat.get("pbrMetallicRoughness", {})
    if not isinstance(pbr, dict):
        raise d.fail(f"{where}.pbrMetallicRoughness", "must be an object")
    color = d.numbers(pbr, "baseColorFactor", f"{where}.pbrMetallicRoughness", 4, (1.0, 1.0, 1.0, 1.0))
    if np.any(color < 0) or np.any(color > 1):
        raise d.fail(f"{where}.pbrMetallicRoughness.baseColorFactor", "must lie in [0, 1]")
    emissive = d.numbers(mat, "emissiveFactor", where, 3, (0.0, 0.0, 0.0))
    if np.any(emissive < 0) or np.any(emissive > 1):
        raise d.fail(f"{where}.emissiveFactor", "must lie in [0, 1]")
    strength = mat.get("extensions", {}).get("KHR_materials_emissive_strength") \
        if isinstance(mat.get("extensions"), dict) else None
    if strength is not None:
        swhere = f"{where}.extensions.KHR_materials_emissive_strength"
        if not isinstance(strength, dict):
            raise d.fail(swhere, "must be an object")
        factor = strength.get("emissiveStrength", 1.0)
        if isinstance(factor, bool) or not isinstance(factor, int | float) or not np.isfinite(factor) \
                or factor < 0:
            raise d.fail(f"{swhere}.emissiveStrength", "must be a finite number >= 0")
        emissive = emissive * float(factor)
    name = mat.get("name") if isinstance(mat.get("name"), str) else f"material{i}"
    texture_path, texture_bytes = _read_texture(d, pbr.get("baseColorTexture"),
                                                f"{where}.pbrMetallicRoughness.baseColorTexture")
    glow_path, glow_bytes = _read_texture(d, mat.get("emissiveTexture"), f"{where}.emissiveTexture")
    return Material(name, tuple(float(c) for c in color), texture_path, texture_bytes,
                    tuple(float(c) for c in emissive), glow_path, glow_bytes, linear_colors=True)


def _read_texture(d: GltfDocument, info: object, where: str) -> tuple[str | None, bytes | None]:
    """The image of a texture info object ``info`` (None: no texture) as :func:`_read_image` gives it."""
    if info is None:
        return None, None
    if not isinstance(info, dict):
        raise d.fail(where, "must be an object")
    tex_index = d.index(info, "index", where, "textures")
    source = d.index(d.array("textures")[tex_index], "source", f"textures[{tex_index}]", "images",
                     required=False)
    return (None, None) if source is None else _read_image(d, source)


def _read_image(d: GltfDocument, i: int) -> tuple[str | None, bytes | None]:
    """``images[i]`` as ``(file path, None)`` or ``(None, encoded bytes)``."""
    where = f"images[{i}]"
    image = d.array("images")[i]
    if "uri" in image:
        return resolve_uri(d.file, image["uri"], f"{where}.uri")
    view = d.index(image, "bufferView", where, "bufferViews")
    return None, d.view_bytes(view)


def _read_node_meshes(d: GltfDocument, tree: NodeTree, joints: JointTree, node_index: int,
                      mesh_index: int, skipped: list[str]) -> list[RawPrimitive]:
    """All triangle primitives of ``meshes[mesh_index]`` as instanced by ``nodes[node_index]``.

    A primitive is skinned when the node has a ``skin`` and the primitive has
    ``JOINTS_0``/``WEIGHTS_0``; otherwise it is a rigid part following the
    nearest joint at or above the node (joint 0 when there is none).
    """
    node = d.array("nodes")[node_index]
    mesh = d.array("meshes")[mesh_index]
    prims = mesh.get("primitives")
    mwhere = f"meshes[{mesh_index}]"
    if not isinstance(prims, list) or not prims:
        raise d.fail(f"{mwhere}.primitives", "must be a non-empty array")
    skin = d.index(node, "skin", f"nodes[{node_index}]", "skins", required=False)
    label = f"{tree.names[node_index]}/{mesh.get('name') or f'mesh{mesh_index}'}"
    out = []
    for k, prim in enumerate(prims):
        pwhere = f"{mwhere}.primitives[{k}]"
        if not isinstance(prim, dict):
            raise d.fail(pwhere, "must be an object")
        mode = d.integer(prim, "mode", pwhere, default=4)
        if mode not in TRIANGLE_MODES:
            skipped.append(f"{pwhere} (mode {mode}: points/lines are not drawn)")
            continue
        attrs = prim.get("attributes")
        if not isinstance(attrs, dict):
            raise d.fail(f"{pwhere}.attributes", "must be an object")
        material = d.index(prim, "material", pwhere, "materials", required=False)
        positions, normals, uvs, indices = _read_primitive(d, prim, pwhere, mode)
        raw = RawPrimitive(f"{label}/{k}", positions, normals, uvs, indices,
                           -1 if material is None else material, node_index)
        if skin is not None and "JOINTS_0" in attrs and "WEIGHTS_0" in attrs:
            raw.skin = skin
            raw.joints, raw.weights = _read_influences(d, attrs, pwhere, positions.shape[0],
                                                       joints.skin_joints[skin])
        else:
            raw.anchor = _anchor_joint(tree, joints, node_index)
        out.append(raw)
    return out


def _anchor_joint(tree: NodeTree, joints: JointTree, node_index: int) -> int:
    """Skeleton joint a rigid mesh follows: the nearest joint at or above its node, else joint 0."""
    n = node_index
    while n >= 0:
        if n in joints.joint_of_node:
            return joints.joint_of_node[n]
        n = int(tree.parents[n])
    return 0


def _read_primitive(d: GltfDocument, prim: dict, where: str, mode: int) -> tuple[Array, Array, Array, Array]:
    """Positions ``(N, 3)``, normals ``(N, 3)``, uvs ``(N, 2)`` (v up) and triangles ``(T, 3)`` uint32."""
    attrs = prim["attributes"]
    awhere = f"{where}.attributes"
    pos = d.accessor(d.index(attrs, "POSITION", awhere, "accessors"), types=("VEC3",))
    n = pos.shape[0]
    indices_acc = d.index(prim, "indices", where, "accessors", required=False)
    if indices_acc is None:
        flat = np.arange(n, dtype=np.int64)
    else:
        flat = d.accessor(indices_acc, types=("SCALAR",), components=(5121, 5123, 5125))
        flat = flat[:, 0].astype(np.int64)
        if flat.size and flat.max() >= n:
            raise d.fail(f"accessors[{indices_acc}]", f"index {int(flat.max())} is out of range for "
                         f"{n} vertices ({where})")
    tris = _triangles(d, flat, mode, f"{where}.indices")
    normals = None
    if "NORMAL" in attrs:
        normals = _attribute(d, attrs, "NORMAL", awhere, n, ("VEC3",))
    if normals is None or not np.all(np.linalg.norm(normals, axis=1) > 1e-6):
        normals = _vertex_normals(pos, tris) if normals is None else _repair_normals(normals, pos, tris)
    if "TEXCOORD_0" in attrs:
        uvs = _attribute(d, attrs, "TEXCOORD_0", awhere, n, ("VEC2",))
        uvs[:, 1] = 1.0 - uvs[:, 1]
    else:
        uvs = np.zeros((n, 2))
    return pos, normals, uvs, tris.astype(np.uint32)


def _attribute(d: GltfDocument, attrs: dict, key: str, where: str, n: int, types: tuple[str, ...],
               components: tuple[int, ...] | None = None) -> Array:
    """Attribute ``key`` with exactly ``n`` elements."""
    acc = d.index(attrs, key, where, "accessors")
    data = d.accessor(acc, types=types, components=components)
    if data.shape[0] != n:
        raise d.fail(f"accessors[{acc}].count", f"{where}.{key} has {data.shape[0]} elements but "
                     f"POSITION has {n}")
    return data


def _triangles(d: GltfDocument, flat: Array, mode: int, where: str) -> Array:
    """``(T, 3)`` triangles from an index list in ``mode`` (4 list, 5 strip, 6 fan)."""
    if mode == 4:
        if flat.size % 3:
            raise d.fail(where, f"{flat.size} indices is not a multiple of 3 for triangles")
        return flat.reshape(-1, 3)
    if flat.size < 3:
        raise d.fail(where, f"a {TRIANGLE_MODES[mode]} needs at least 3 indices, got {flat.size}")
    k = np.arange(flat.size - 2)
    if mode == 5:
        even = (k % 2) == 0
        return np.stack([flat[k], np.where(even, flat[k + 1], flat[k + 2]),
                         np.where(even, flat[k + 2], flat[k + 1])], axis=1)
    return np.stack([np.full(k.size, flat[0]), flat[k + 1], flat[k + 2]], axis=1)


def _vertex_normals(pos: Array, tris: Array) -> Array:
    """Area-weighted vertex normals ``(N, 3)`` (the spec's advice is flat; smooth reads better lit)."""
    face = np.cross(pos[tris[:, 1]] - pos[tris[:, 0]], pos[tris[:, 2]] - pos[tris[:, 0]])
    out = np.zeros_like(pos)
    for c in range(3):
        np.add.at(out, tris[:, c], face)
    length = np.linalg.norm(out, axis=1, keepdims=True)
    out = np.where(length > 1e-20, out / np.maximum(length, 1e-20), np.array([0.0, 1.0, 0.0]))
    return out


def _repair_normals(normals: Array, pos: Array, tris: Array) -> Array:
    """Replace zero-length normals by computed ones."""
    bad = np.linalg.norm(normals, axis=1) <= 1e-6
    normals = normals.copy()
    normals[bad] = _vertex_normals(pos, tris)[bad]
    return normals


def _read_influences(d: GltfDocument, attrs: dict, where: str, n: int,
                     skin_joints: Array) -> tuple[Array, Array]:
    """Skeleton joint indices ``(N, 4)`` int and weights ``(N, 4)`` summing to 1.

    All ``JOINTS_k``/``WEIGHTS_k`` sets are merged; the 4 largest weights are kept.
    Joint slots must lie within the skin's joint count wherever their weight is non-zero.
    """
    joint_sets, weight_sets = [], []
    k = 0
    while f"JOINTS_{k}" in attrs or f"WEIGHTS_{k}" in attrs:
        j = _attribute(d, attrs, f"JOINTS_{k}", f"{where}.attributes", n, ("VEC4",), (5121, 5123))
        w = _attribute(d, attrs, f"WEIGHTS_{k}", f"{where}.attributes", n, ("VEC4",), (5126, 5121, 5123))
        if np.any(w < 0):
            raise d.fail(f"{where}.attributes.WEIGHTS_{k}", "holds negative weights")
        used = w > 0
        if np.any(j[used] >= skin_joints.size):
            raise d.fail(f"{where}.attributes.JOINTS_{k}", f"joint index {int(j[used].max())} is out of "
                         f"range for a skin of {skin_joints.size} joints")
        joint_sets.append(np.where(used, j, 0).astype(np.int64))
        weight_sets.append(w)
        k += 1
    joints = np.concatenate(joint_sets, axis=1)
    weights = np.concatenate(weight_sets, axis=1)
    if joints.shape[1] > 4:
        top = np.argsort(-weights, axis=1, kind="stable")[:, :4]
        joints = np.take_along_axis(joints, top, axis=1)
        weights = np.take_along_axis(weights, top, axis=1)
    total = weights.sum(axis=1, keepdims=True)
    if np.any(total <= 0):
        bad = int(np.argmax(total[:, 0] <= 0))
        raise d.fail(f"{where}.attributes.WEIGHTS_0", f"vertex {bad} has no non-zero weight")
    return skin_joints[joints], weights / total
