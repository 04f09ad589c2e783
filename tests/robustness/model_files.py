"""Small valid model files written by the tests, the seeds every malformed case is derived from.

One skinned triangle (3 vertices, 2 joints ``hip`` -> ``knee``, a textured
material) in three glTF containers (``.gltf`` with an external ``.bin``,
``.gltf`` with data URIs, ``.glb``) and in COLLADA (``.dae`` and zipped ``.zae``).
"""

from __future__ import annotations

import base64
import copy
import json
import struct
import zipfile
import zlib
from pathlib import Path

import numpy as np

# 1 x 1 RGBA PNG (a real image, so loaders that look at textures find one).
PNG_BYTES = (
    b"\x89PNG\r\n\x1a\n"
    + struct.pack(">I", 13)
    + b"IHDR"
    + struct.pack(">IIBBBBB", 1, 1, 8, 6, 0, 0, 0)
    + struct.pack(">I", zlib.crc32(b"IHDR" + struct.pack(">IIBBBBB", 1, 1, 8, 6, 0, 0, 0)))
)
_IDAT = zlib.compress(b"\x00\xff\x80\x40\xff")
PNG_BYTES += (
    struct.pack(">I", len(_IDAT))
    + b"IDAT"
    + _IDAT
    + struct.pack(">I", zlib.crc32(b"IDAT" + _IDAT))
    + struct.pack(">I", 0)
    + b"IEND"
    + struct.pack(">I", zlib.crc32(b"IEND"))
)

SECRET = "TOP-SECRET-7f3a9c: the content of a file next to, not inside, the model's folder"
"""Written beside the model folder; no loader message may ever contain it."""

POSITIONS = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], dtype=np.float32)
NORMALS = np.array([[0.0, 0.0, 1.0]] * 3, dtype=np.float32)
UVS = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], dtype=np.float32)
JOINTS = np.array([[0, 0, 0, 0], [0, 1, 0, 0], [1, 0, 0, 0]], dtype=np.uint16)
WEIGHTS = np.array([[1, 0, 0, 0], [0.5, 0.5, 0, 0], [1, 0, 0, 0]], dtype=np.float32)
INDICES = np.array([0, 1, 2], dtype=np.uint16)
KNEE_OFFSET = 1.0  # knee joint sits 1 m above the hip
INVERSE_BINDS = np.stack([np.eye(4), np.eye(4)]).astype(np.float32)
INVERSE_BINDS[1, 1, 3] = -KNEE_OFFSET
# glTF stores matrices column-major: the translation lands in elements 12..14.
_IBM_COLUMN_MAJOR = np.ascontiguousarray(INVERSE_BINDS.transpose(0, 2, 1))

# (name, array, componentType, type) of each accessor, in buffer order.
_ACCESSORS = [
    ("POSITION", POSITIONS, 5126, "VEC3"),
    ("NORMAL", NORMALS, 5126, "VEC3"),
    ("TEXCOORD_0", UVS, 5126, "VEC2"),
    ("JOINTS_0", JOINTS, 5123, "VEC4"),
    ("WEIGHTS_0", WEIGHTS, 5126, "VEC4"),
    ("indices", INDICES, 5123, "SCALAR"),
    ("inverseBindMatrices", _IBM_COLUMN_MAJOR, 5126, "MAT4"),
]
KEY_TIMES = np.array([0.0, 0.5, 1.0], dtype=np.float32)
KNEE_KEYS = np.array(
    [[0.0, KNEE_OFFSET, 0.0], [0.1, KNEE_OFFSET, 0.0], [0.0, KNEE_OFFSET, 0.0]], dtype=np.float32
)
_ANIMATION_ACCESSORS = [("times", KEY_TIMES[:, None], 5126, "SCALAR"), ("knee_keys", KNEE_KEYS, 5126, "VEC3")]
ACCESSOR = {name: k for k, (name, *_rest) in enumerate(_ACCESSORS + _ANIMATION_ACCESSORS)}
"""Index of each accessor by its role, for cases that break one (the animation's come last)."""


def gltf_document(animated: bool = False) -> tuple[dict, bytes]:
    """The valid glTF JSON (without ``buffers[0].uri``) and its binary buffer.

    ``animated`` adds one clip ("sway": the knee's translation at 3 linear keys over 1 s).
    """
    blob = bytearray()
    views, accessors = [], []
    for name, array, component, kind in _ACCESSORS + (_ANIMATION_ACCESSORS if animated else []):
        data = array.tobytes()
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob += data + b"\x00" * (-len(data) % 4)
        acc = {
            "bufferView": len(views) - 1,
            "componentType": component,
            "count": int(array.shape[0]),
            "type": kind,
        }
        if name in ("POSITION", "times"):
            acc["min"] = array.min(axis=0).tolist()
            acc["max"] = array.max(axis=0).tolist()
        accessors.append(acc)
    attributes = {
        name: ACCESSOR[name] for name in ("POSITION", "NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0")
    }
    doc = {
        "asset": {"version": "2.0", "generator": "pyglet-gait robustness corpus"},
        "scene": 0,
        "scenes": [{"nodes": [0, 2]}],
        "nodes": [
            {"name": "hip", "children": [1]},
            {"name": "knee", "translation": [0.0, KNEE_OFFSET, 0.0]},
            {"name": "body", "mesh": 0, "skin": 0},
        ],
        "skins": [{"joints": [0, 1], "inverseBindMatrices": ACCESSOR["inverseBindMatrices"], "skeleton": 0}],
        "meshes": [
            {
                "name": "triangle",
                "primitives": [
                    {"attributes": attributes, "indices": ACCESSOR["indices"], "material": 0, "mode": 4}
                ],
            }
        ],
        "materials": [
            {
                "name": "skin",
                "pbrMetallicRoughness": {
                    "baseColorFactor": [1.0, 0.8, 0.6, 1.0],
                    "baseColorTexture": {"index": 0},
                },
            }
        ],
        "textures": [{"source": 0}],
        "images": [{"uri": "skin.png"}],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": accessors,
    }
    if animated:
        doc["animations"] = [
            {
                "name": "sway",
                "samplers": [
                    {"input": ACCESSOR["times"], "output": ACCESSOR["knee_keys"], "interpolation": "LINEAR"}
                ],
                "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}],
            }
        ]
    return doc, bytes(blob)


def write_gltf(folder: Path, doc: dict, blob: bytes, container: str = "gltf", name: str = "model") -> Path:
    """Write a glTF model into ``folder`` and return the path to load.

    Args:
        folder: where the model and its side files go (created).
        doc: the JSON document; ``buffers[0]`` gets its ``uri`` here unless it has one.
        blob: the binary buffer.
        container: ``"gltf"`` (external ``.bin``), ``"embedded"`` (data URIs) or ``"glb"``.
        name: file stem.
    """
    folder.mkdir(parents=True, exist_ok=True)
    doc = copy.deepcopy(doc)
    (folder / "skin.png").write_bytes(PNG_BYTES)
    buffer = doc["buffers"][0] if doc.get("buffers") else None
    if container == "glb":
        payload = json.dumps(doc).encode()
        payload += b" " * (-len(payload) % 4)
        body = blob + b"\x00" * (-len(blob) % 4)
        chunks = (
            struct.pack("<II", len(payload), 0x4E4F534A) + payload + struct.pack("<II", len(body), 0x004E4942)
        )
        data = struct.pack("<III", 0x46546C67, 2, 12 + len(chunks) + len(body)) + chunks + body
        path = folder / f"{name}.glb"
        path.write_bytes(data)
        return path
    if isinstance(buffer, dict) and "uri" not in buffer:
        if container == "embedded":
            buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
        else:
            buffer["uri"] = f"{name}.bin"
            (folder / f"{name}.bin").write_bytes(blob)
    path = folder / f"{name}.gltf"
    path.write_text(json.dumps(doc, indent=1))
    return path


def _matrix_text(m: np.ndarray) -> str:
    """A 4 x 4 matrix as COLLADA text (row-major)."""
    return " ".join(f"{v:g}" for v in np.asarray(m, dtype=float).ravel())


def _floats(a: np.ndarray) -> str:
    return " ".join(f"{v:g}" for v in np.asarray(a, dtype=float).ravel())


def _source(
    ident: str, values: str, stride: int, params: str, kind: str = "float", array: str = "float_array"
) -> str:
    """A COLLADA ``<source>`` with its array and an accessor of ``stride`` over it (one param per name)."""
    count = len(values.split())
    fields = "".join(f'<param name="{name}" type="{kind}"/>' for name in params.split())
    return (
        f'<source id="{ident}"><{array} id="{ident}-array" count="{count}">{values}</{array}>\n'
        f'          <technique_common><accessor source="#{ident}-array" count="{count // stride}" '
        f'stride="{stride}">{fields}</accessor></technique_common></source>'
    )


def collada_text() -> str:
    """A valid COLLADA 1.4.1 document: the skinned triangle, Y up, metres, textured."""
    knee = np.eye(4)
    knee[1, 3] = KNEE_OFFSET
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>pyglet-gait robustness corpus</authoring_tool></contributor>
    <unit name="meter" meter="1"/>
    <up_axis>Y_UP</up_axis>
  </asset>
  <library_images>
    <image id="skin-image" name="skin-image"><init_from>skin.png</init_from></image>
  </library_images>
  <library_effects>
    <effect id="skin-effect">
      <profile_COMMON>
        <newparam sid="skin-surface"><surface type="2D"><init_from>skin-image</init_from></surface></newparam>
        <newparam sid="skin-sampler"><sampler2D><source>skin-surface</source></sampler2D></newparam>
        <technique sid="common">
          <phong>
            <diffuse><texture texture="skin-sampler" texcoord="UVMap"/></diffuse>
          </phong>
        </technique>
      </profile_COMMON>
    </effect>
  </library_effects>
  <library_materials>
    <material id="skin-material" name="skin"><instance_effect url="#skin-effect"/></material>
  </library_materials>
  <library_geometries>
    <geometry id="tri-mesh" name="triangle">
      <mesh>
        {_source("tri-positions", _floats(POSITIONS), 3, "X Y Z")}
        {_source("tri-normals", "0 0 1", 3, "X Y Z")}
        {_source("tri-uvs", _floats(UVS), 2, "S T")}
        <vertices id="tri-vertices"><input semantic="POSITION" source="#tri-positions"/></vertices>
        <triangles material="skin-symbol" count="1">
          <input semantic="VERTEX" source="#tri-vertices" offset="0"/>
          <input semantic="NORMAL" source="#tri-normals" offset="1"/>
          <input semantic="TEXCOORD" source="#tri-uvs" offset="2" set="0"/>
          <p>0 0 0 1 0 1 2 0 2</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_controllers>
    <controller id="tri-skin" name="skin">
      <skin source="#tri-mesh">
        <bind_shape_matrix>{_matrix_text(np.eye(4))}</bind_shape_matrix>
        {_source("tri-skin-joints", "hip knee", 1, "JOINT", "name", "Name_array")}
        {_source("tri-skin-binds", _floats(INVERSE_BINDS), 16, "TRANSFORM", "float4x4")}
        {_source("tri-skin-weights", "1 0.5 0.5", 1, "WEIGHT")}
        <joints>
          <input semantic="JOINT" source="#tri-skin-joints"/>
          <input semantic="INV_BIND_MATRIX" source="#tri-skin-binds"/>
        </joints>
        <vertex_weights count="3">
          <input semantic="JOINT" source="#tri-skin-joints" offset="0"/>
          <input semantic="WEIGHT" source="#tri-skin-weights" offset="1"/>
          <vcount>1 2 1</vcount>
          <v>0 0 0 1 1 2 1 0</v>
        </vertex_weights>
      </skin>
    </controller>
  </library_controllers>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="hip" name="hip" sid="hip" type="JOINT">
        <matrix sid="transform">{_matrix_text(np.eye(4))}</matrix>
        <node id="knee" name="knee" sid="knee" type="JOINT">
          <matrix sid="transform">{_matrix_text(knee)}</matrix>
        </node>
      </node>
      <node id="body" name="body" type="NODE">
        <instance_controller url="#tri-skin">
          <skeleton>#hip</skeleton>
          <bind_material>
            <technique_common>
              <instance_material symbol="skin-symbol" target="#skin-material">
                <bind_vertex_input semantic="UVMap" input_semantic="TEXCOORD" input_set="0"/>
              </instance_material>
            </technique_common>
          </bind_material>
        </instance_controller>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


def write_collada(folder: Path, text: str | bytes, name: str = "model") -> Path:
    """Write a ``.dae`` document (and the texture it names) into ``folder``; return its path."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "skin.png").write_bytes(PNG_BYTES)
    path = folder / f"{name}.dae"
    path.write_bytes(text.encode() if isinstance(text, str) else text)
    return path


def write_zae(
    folder: Path, entries: dict[str, bytes], name: str = "model", compression: int = zipfile.ZIP_DEFLATED
) -> Path:
    """Write a zipped COLLADA archive with the given ``{member name: bytes}``; return its path."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.zae"
    with zipfile.ZipFile(path, "w", compression) as zf:
        for member, data in entries.items():
            zf.writestr(member, data)
    return path


def zae_entries(dae_name: str = "model.dae") -> dict[str, bytes]:
    """Members of a valid ``.zae``: a manifest naming the document, the document and its texture."""
    manifest = f'<?xml version="1.0" encoding="utf-8"?><dae_root>./{dae_name}</dae_root>'
    return {"manifest.xml": manifest.encode(), dae_name: collada_text().encode(), "skin.png": PNG_BYTES}


def write_secret(folder: Path) -> Path:
    """Write :data:`SECRET` beside ``folder`` (in its parent) and return that file."""
    secret = folder.parent / "secret.txt"
    secret.write_text(SECRET)
    return secret
