"""Write a :class:`Model` (and optionally one keyframed clip) as glTF 2.0: ``.glb`` or ``.gltf`` + ``.bin``.

The file is what :func:`engine.assets.gltf.load_gltf` reads back: one node per
skeleton joint (rest pose as TRS), one skinned mesh node at the scene root
whose primitives are the model's meshes (bind-space vertices, the skeleton's
inverse bind matrices), materials with their base colour and an embedded
base-colour image. The clip samples every joint's local translation, rotation
and scale at the given times (LINEAR, so glTF viewers slerp between frames).
Written to a temporary file and renamed, so a failed write leaves no half file.
"""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

import numpy as np

from engine.assets.gltf_container import GLB_BIN_CHUNK, GLB_JSON_CHUNK, GLB_MAGIC
from engine.assets.model import Material, MeshPrimitive, Model
from engine.assets.png import write_bytes_atomically
from engine.maths.color import srgb_to_linear
from engine.maths.quaternions import quat_from_matrix
from engine.maths.transforms import decompose_trs

Array = np.ndarray

_FLOAT, _USHORT, _UINT = 5126, 5123, 5125
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963


class _Buffer:
    """The binary buffer with its bufferViews and accessors, as it grows."""

    def __init__(self) -> None:
        self.data = bytearray()
        self.views: list[dict] = []
        self.accessors: list[dict] = []

    def view(self, raw: bytes, target: int | None = None) -> int:
        """Append ``raw`` 4-byte aligned as a new bufferView; its index."""
        self.data += b"\0" * (-len(self.data) % 4)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw)}
        if target is not None:
            view["target"] = target
        self.data += raw
        self.views.append(view)
        return len(self.views) - 1

    def accessor(self, values: Array, component: int, kind: str, target: int | None = None,
                 bounds: bool = False) -> int:
        """Append ``values`` ``(count, n)`` (or ``(count, 4, 4)`` for MAT4) as an accessor; its index."""
        dtype = {_FLOAT: "<f4", _USHORT: "<u2", _UINT: "<u4"}[component]
        values = np.asarray(values)
        if kind == "MAT4":
            values = np.swapaxes(values, -1, -2)  # glTF matrices are column-major
        flat = np.ascontiguousarray(values, dtype=dtype).reshape(values.shape[0], -1)
        acc = {"bufferView": self.view(flat.tobytes(), target), "componentType": component,
               "count": int(flat.shape[0]), "type": kind}
        if bounds:
            acc["min"] = [float(v) for v in flat.min(axis=0)]
            acc["max"] = [float(v) for v in flat.max(axis=0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def write_gltf(model: Model, path: str | os.PathLike[str], *, times: Array | None = None,
               local_ls: Array | None = None, animation_name: str = "clip",
               generator: str = "pyglet-gait engine.assets.gltf_writer") -> None:
    """Write ``model`` to ``path`` (``.glb`` or ``.gltf``), with an optional clip.

    Args:
        model: the model (skeleton, meshes, materials).
        path: output file; a ``.gltf`` gets its buffer beside it as ``<stem>.bin``.
        times: ``(F,)`` strictly increasing key times, seconds (with ``local_ls``).
        local_ls: ``(F, J, 4, 4)`` local joint transforms per key, skeleton order
            (roots relative to the scene); None writes the model only.
        animation_name: the clip's name.
        generator: ``asset.generator``.

    Raises:
        ValueError: unknown extension, clip arrays of the wrong shape, non-finite
            values, times not strictly increasing.
        OSError: the file cannot be written.
    """
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in (".glb", ".gltf"):
        raise ValueError(f"write_gltf: {path}: extension must be .glb or .gltf, got {ext!r}")
    skel = model.skeleton
    buf = _Buffer()
    nodes = [_joint_node(name, m) for name, m in zip(skel.names, skel.rest_local, strict=True)]
    for j, p in enumerate(skel.parents):
        if p >= 0:
            nodes[p].setdefault("children", []).append(j)
    roots = [j for j, p in enumerate(skel.parents) if p < 0]
    doc: dict = {"asset": {"version": "2.0", "generator": generator}, "scene": 0, "nodes": nodes,
                 "scenes": [{"nodes": roots}]}
    ibm = buf.accessor(skel.inverse_bind, _FLOAT, "MAT4")
    doc["skins"] = [{"joints": list(range(skel.joint_count)), "inverseBindMatrices": ibm}]
    if model.meshes:
        primitives = [_primitive(buf, m) for m in model.meshes]
        doc["meshes"] = [{"name": Path(model.path).stem or "mesh", "primitives": primitives}]
        nodes.append({"name": f"{Path(model.path).stem or 'model'}_mesh", "mesh": 0, "skin": 0})
        doc["scenes"][0]["nodes"].append(len(nodes) - 1)
        images: list[dict] = []
        embedded: dict[bytes, int] = {}
        doc["materials"] = [_material(buf, mat, images, embedded) for mat in model.materials]
        if images:
            doc["images"] = images
            doc["textures"] = [{"source": i} for i in range(len(images))]
        if any("extensions" in m for m in doc["materials"]):
            doc["extensionsUsed"] = ["KHR_materials_emissive_strength"]
    if local_ls is not None or times is not None:
        doc["animations"] = [_animation(buf, skel.joint_count, times, local_ls, animation_name)]
    if buf.data:
        doc["buffers"] = [{"byteLength": len(buf.data)}]
        doc["bufferViews"], doc["accessors"] = buf.views, buf.accessors
    blob = bytes(buf.data) + b"\0" * (-len(buf.data) % 4)
    if ext == ".glb":
        write_bytes_atomically(path, _glb(doc, blob))
    else:
        if blob:
            doc["buffers"][0]["uri"] = f"{path.stem}.bin"
            write_bytes_atomically(path.with_suffix(".bin"), blob)
        write_bytes_atomically(path, json.dumps(doc, indent=1).encode())


def _joint_node(name: str, local: Array) -> dict:
    t, r, s = decompose_trs(local)
    q = quat_from_matrix(r)
    return {"name": name, "translation": [float(v) for v in t],
            "rotation": [float(v) for v in q / np.linalg.norm(q)], "scale": [float(v) for v in s]}


def _primitive(buf: _Buffer, mesh: MeshPrimitive) -> dict:
    """One triangle primitive: positions, normals, uvs (v down), joints, weights, indices."""
    uvs = np.asarray(mesh.uvs, dtype=float).copy()
    uvs[:, 1] = 1.0 - uvs[:, 1]
    normals = np.asarray(mesh.normals, dtype=float)
    normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    weights = np.asarray(mesh.weights, dtype=np.float32)
    weights = weights / weights.sum(axis=1, keepdims=True)
    attributes = {
        "POSITION": buf.accessor(mesh.positions, _FLOAT, "VEC3", _ARRAY_BUFFER, bounds=True),
        "NORMAL": buf.accessor(normals, _FLOAT, "VEC3", _ARRAY_BUFFER),
        "TEXCOORD_0": buf.accessor(uvs, _FLOAT, "VEC2", _ARRAY_BUFFER),
        "JOINTS_0": buf.accessor(np.where(weights > 0, mesh.joints, 0), _USHORT, "VEC4", _ARRAY_BUFFER),
        "WEIGHTS_0": buf.accessor(weights, _FLOAT, "VEC4", _ARRAY_BUFFER),
    }
    indices = buf.accessor(np.asarray(mesh.indices).reshape(-1, 1), _UINT, "SCALAR", _ELEMENT_ARRAY_BUFFER)
    return {"attributes": attributes, "indices": indices, "material": int(mesh.material), "mode": 4}


def _material(buf: _Buffer, mat: Material, images: list[dict], embedded: dict[bytes, int]) -> dict:
    """A PBR material from the diffuse and emissive colours (linear, as glTF wants them), their texture
    images embedded in the buffer once.

    ``embedded`` maps image bytes already written to their ``images`` index.
    """
    linear = (lambda c: [float(v) for v in c]) if mat.linear_colors else \
        (lambda c: [float(v) for v in srgb_to_linear(c)])
    color = [*linear(mat.diffuse_color[:3]), float(mat.diffuse_color[3])]
    pbr: dict = {"baseColorFactor": color, "metallicFactor": 0.0, "roughnessFactor": 1.0}
    out: dict = {"name": mat.name, "pbrMetallicRoughness": pbr}
    base = _embed(buf, mat.texture_bytes, mat.texture_path, images, embedded)
    if base is not None:
        pbr["baseColorTexture"] = {"index": base}
    if any(c > 0 for c in mat.emissive_color):
        glow = np.asarray(linear(mat.emissive_color))
        out["emissiveFactor"] = [float(v) for v in glow / max(1.0, glow.max())]
        if glow.max() > 1.0:
            out["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": float(glow.max())}}
        glow_image = _embed(buf, mat.emissive_texture_bytes, mat.emissive_texture_path, images, embedded)
        if glow_image is not None:
            out["emissiveTexture"] = {"index": glow_image}
    return out


def _embed(buf: _Buffer, raw: bytes | None, path: str | None, images: list[dict],
           embedded: dict[bytes, int]) -> int | None:
    """The texture index of an image (its bytes, or the file at ``path``), embedded once; None without
    a PNG or JPEG image."""
    if raw is None and path is not None and os.path.isfile(path):
        raw = Path(path).read_bytes()
    mime = _image_mime(raw) if raw else None
    if mime is None:
        return None
    if raw not in embedded:
        embedded[raw] = len(images)
        images.append({"bufferView": buf.view(raw), "mimeType": mime})
    return embedded[raw]


def _image_mime(raw: bytes) -> str | None:
    """``image/png`` or ``image/jpeg`` from the file signature (glTF core allows only these)."""
    if raw.startswith(b"\x89PNG\r\n\x1a\n"):
        return "image/png"
    if raw.startswith(b"\xff\xd8\xff"):
        return "image/jpeg"
    return None


def _animation(buf: _Buffer, joints: int, times: Array | None, local_ls: Array | None, name: str) -> dict:
    """Translation, rotation and scale channels for every joint, LINEAR."""
    if times is None or local_ls is None:
        raise ValueError("write_gltf: a clip needs both times (F,) and local_ls (F, J, 4, 4)")
    times = np.asarray(times, dtype=float)
    local_ls = np.asarray(local_ls, dtype=float)
    if times.ndim != 1 or times.size < 1 or local_ls.shape != (times.size, joints, 4, 4):
        raise ValueError(f"write_gltf: times must be (F,) and local_ls (F, {joints}, 4, 4), "
                         f"got {times.shape} and {local_ls.shape}")
    if not (np.all(np.isfinite(times)) and np.all(np.isfinite(local_ls))):
        raise ValueError("write_gltf: times and local_ls must be finite")
    if np.any(np.diff(times) <= 0) or times[0] < 0:
        raise ValueError("write_gltf: times must be >= 0 and strictly increasing")
    t, r, s = decompose_trs(local_ls)
    q = quat_from_matrix(r)
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    for f in range(1, q.shape[0]):  # keep each joint's quaternions on one hemisphere: slerp the short way
        flip = np.sum(q[f] * q[f - 1], axis=-1) < 0
        q[f, flip] *= -1.0
    key_times = buf.accessor(times.reshape(-1, 1), _FLOAT, "SCALAR", bounds=True)
    samplers, channels = [], []
    for j in range(joints):
        for path, values, kind in (("translation", t[:, j], "VEC3"), ("rotation", q[:, j], "VEC4"),
                                   ("scale", s[:, j], "VEC3")):
            samplers.append({"input": key_times, "output": buf.accessor(values, _FLOAT, kind),
                             "interpolation": "LINEAR"})
            channels.append({"sampler": len(samplers) - 1, "target": {"node": j, "path": path}})
    return {"name": name, "samplers": samplers, "channels": channels}


def _glb(doc: dict, blob: bytes) -> bytes:
    """The GLB container: header, JSON chunk (space padded), BIN chunk (zero padded)."""
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), GLB_JSON_CHUNK) + js
    if blob:
        body += struct.pack("<II", len(blob), GLB_BIN_CHUNK) + blob
    return struct.pack("<III", GLB_MAGIC, 2, 12 + len(body)) + body
