"""glTF loader on small hand-built files: the features the shared models lack, and every refusal.

Each bad input must raise ModelLoadError naming the file and the JSON path of
the culprit (``accessors[1].count``), never a numpy traceback or a hang.
"""

from __future__ import annotations

import base64
import copy
import json
import math
import os
import struct
import time
from pathlib import Path

import numpy as np
import pytest

from engine.assets import ModelLoadError, load_model
from engine.maths.transforms import rotation_z, translation
from engine.skinning import skin_vertices

POSITIONS = np.array([[-0.5, 0, 0], [0.5, 0, 0], [-0.5, 1, 0], [0.5, 1, 0], [-0.5, 2, 0], [0.5, 2, 0]],
                     dtype=np.float32)
JOINTS = np.array([[0, 0, 0, 0]] * 2 + [[0, 1, 0, 0]] * 2 + [[1, 0, 0, 0]] * 2, dtype=np.uint8)
WEIGHTS = np.array([[1, 0, 0, 0]] * 2 + [[0.5, 0.5, 0, 0]] * 2 + [[1, 0, 0, 0]] * 2, dtype=np.float32)
INDICES = np.array([0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4], dtype=np.uint16)
IBM = np.stack([np.eye(4), translation([0.0, -1.0, 0.0])]).astype(np.float32)


def _layout() -> tuple[bytes, list[dict], list[dict]]:
    """Binary blob, bufferViews and accessors of the two-joint strip."""
    blobs = [POSITIONS.tobytes(), JOINTS.tobytes(), WEIGHTS.tobytes(), INDICES.tobytes(),
             np.ascontiguousarray(np.swapaxes(IBM, 1, 2)).tobytes()]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3",
         "min": [-0.5, 0, 0], "max": [0.5, 2, 0]},
        {"bufferView": 1, "componentType": 5121, "count": 6, "type": "VEC4"},
        {"bufferView": 2, "componentType": 5126, "count": 6, "type": "VEC4"},
        {"bufferView": 3, "componentType": 5123, "count": 12, "type": "SCALAR"},
        {"bufferView": 4, "componentType": 5126, "count": 2, "type": "MAT4"},
    ]
    data, views = b"", []
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob)})
        data += blob + b"\0" * (-len(blob) % 4)
    return data, views, accessors


def make_doc() -> tuple[dict, bytes]:
    """A valid document: skinned strip on 2 joints plus the same mesh as a rigid part under joint 1."""
    data, views, accessors = _layout()
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 2]}],
        "nodes": [
            {"name": "hip", "children": [1]},
            {"name": "knee", "translation": [0, 1, 0], "children": [3]},
            {"name": "strip", "mesh": 0, "skin": 0},
            {"name": "plate", "mesh": 0, "translation": [0, 0.5, 0]},
        ],
        "meshes": [{"name": "m", "primitives": [{"attributes": {"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2},
                                                  "indices": 3, "material": 0}]}],
        "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}],
        "skins": [{"joints": [0, 1], "inverseBindMatrices": 4}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(data), "uri": "strip.bin"}],
    }
    return doc, data


def write_gltf(folder: Path, doc: dict, data: bytes, name: str = "strip.gltf") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "strip.bin").write_bytes(data)
    path = folder / name
    path.write_text(json.dumps(doc))
    return path


def glb_bytes(doc: dict, data: bytes) -> bytes:
    doc = copy.deepcopy(doc)
    doc["buffers"] = [{"byteLength": len(data)}]
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def expect_error(path: Path, where: str) -> ModelLoadError:
    with pytest.raises(ModelLoadError) as info:
        load_model(path)
    message = str(info.value)
    assert str(path) in message and where in message, message
    return info.value


# -- good files -----------------------------------------------------------------------------------------


def test_hand_built_strip_loads_and_bends_like_its_skin(tmp_path):
    model = load_model(write_gltf(tmp_path, *make_doc()))
    skel = model.skeleton
    assert skel.names == ("hip", "knee") and model.vertex_count == 12 and model.triangle_count == 8
    assert model.metadata["rest_is_bind_pose"] and model.metadata["rigid_parts"] == [("plate", "knee")]
    assert model.materials[0].diffuse_color == (1.0, 0.0, 0.0, 1.0)
    local = skel.rest_local.copy()
    local[1] = local[1] @ rotation_z(math.pi / 2)
    palette = skel.forward_kinematics(local) @ skel.inverse_bind
    by_node = {m.name.split("/")[0]: m for m in model.meshes}
    strip, plate = (skin_vertices(m.positions, m.joints, m.weights, palette)
                    for m in (by_node["strip"], by_node["plate"]))
    np.testing.assert_allclose(strip[4], [-1.0, 0.5, 0.0], atol=1e-6)  # top row turned about the knee
    np.testing.assert_allclose(strip[0], POSITIONS[0], atol=1e-6)  # bottom row stays with the hip
    # rigid plate: node at knee + (0, 0.5, 0), so its vertex (0.5, 2, 0) sits at (0.5, 3.5, 0) at rest
    np.testing.assert_allclose(by_node["plate"].positions[5], [0.5, 3.5, 0.0], atol=1e-6)
    np.testing.assert_allclose(plate[5], [-2.5, 1.5, 0.0], atol=1e-6)  # (0.5, 2.5) about the knee


def test_rest_pose_off_the_bind_pose_keeps_the_file_binding(tmp_path):
    """Knee stored 0.2 above its bind place: vertices follow the rest pose, the rigid plate its node."""
    doc, data = make_doc()
    doc["nodes"][1]["translation"] = [0, 1.2, 0]
    model = load_model(write_gltf(tmp_path, doc, data))
    assert not model.metadata["rest_is_bind_pose"]
    palette = model.skeleton.rest_global() @ model.skeleton.inverse_bind
    by_node = {m.name.split("/")[0]: m for m in model.meshes}
    strip, plate = (skin_vertices(m.positions, m.joints, m.weights, palette)
                    for m in (by_node["strip"], by_node["plate"]))
    np.testing.assert_allclose(strip[[0, 2, 4], 1], [0.0, 1.1, 2.2], atol=1e-6)
    np.testing.assert_allclose(plate[5], [0.5, 3.7, 0.0], atol=1e-6)


def test_glb_container_and_data_uri_give_the_same_model(tmp_path):
    doc, data = make_doc()
    reference = load_model(write_gltf(tmp_path / "a", doc, data))
    glb = tmp_path / "strip.glb"
    glb.write_bytes(glb_bytes(doc, data))
    inline = copy.deepcopy(doc)
    inline["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    path = tmp_path / "inline.gltf"
    path.write_text(json.dumps(inline))
    for other in (load_model(glb), load_model(path)):
        assert other.metadata["container"] in ("glb", "gltf")
        for a, b in zip(reference.meshes, other.meshes, strict=True):
            np.testing.assert_array_equal(a.positions, b.positions)
            np.testing.assert_array_equal(a.joints, b.joints)


def test_interleaved_stride_normalised_weights_sparse_and_strip_mode(tmp_path):
    """byteStride, WEIGHTS_0 as normalised ushort, JOINTS_0 as ushort, a sparse POSITION override."""
    doc, data = make_doc()
    interleaved = np.zeros(6, dtype=[("p", "<f4", 3), ("pad", "<f4"), ("j", "<u2", 4), ("w", "<u2", 4)])
    interleaved["p"], interleaved["j"] = POSITIONS, JOINTS
    interleaved["w"] = np.round(WEIGHTS * 65535)
    extra = interleaved.tobytes()
    sparse_idx = np.array([5], dtype=np.uint8).tobytes() + b"\0" * 3
    sparse_val = np.array([[0.5, 2.5, 0.0]], dtype=np.float32).tobytes()
    base = len(data)
    data += extra + sparse_idx + sparse_val
    doc["bufferViews"] += [
        {"buffer": 0, "byteOffset": base, "byteLength": len(extra), "byteStride": 32},
        {"buffer": 0, "byteOffset": base + len(extra), "byteLength": 4},
        {"buffer": 0, "byteOffset": base + len(extra) + 4, "byteLength": 12},
    ]
    n = len(doc["accessors"])
    doc["accessors"] += [
        {"bufferView": 5, "componentType": 5126, "count": 6, "type": "VEC3",
         "sparse": {"count": 1, "indices": {"bufferView": 6, "componentType": 5121},
                    "values": {"bufferView": 7}}},
        {"bufferView": 5, "byteOffset": 16, "componentType": 5123, "count": 6, "type": "VEC4"},
        {"bufferView": 5, "byteOffset": 24, "componentType": 5123, "normalized": True, "count": 6,
         "type": "VEC4"},
    ]
    doc["buffers"][0]["byteLength"] = len(data)
    doc["meshes"][0]["primitives"][0] = {"attributes": {"POSITION": n, "JOINTS_0": n + 1, "WEIGHTS_0": n + 2},
                                         "mode": 5}
    model = load_model(write_gltf(tmp_path, doc, data))
    strip = next(m for m in model.meshes if m.name.startswith("strip/"))
    np.testing.assert_allclose(strip.positions[5], [0.5, 2.5, 0.0], atol=1e-6)
    np.testing.assert_allclose(strip.positions[:5], POSITIONS[:5], atol=1e-6)
    np.testing.assert_allclose(strip.weights[2, :2], [0.5, 0.5], atol=1e-4)
    assert strip.triangle_count == 4  # a 6-vertex strip
    assert [tuple(t) for t in strip.indices[:2]] == [(0, 1, 2), (1, 3, 2)]  # spec 3.7.2.1 order


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("image", ["file", "data-uri", "buffer-view"])
def test_base_color_texture_sources(tmp_path, image):
    doc, data = make_doc()
    png = PNG_SIGNATURE + b"not really an image"
    if image == "file":
        (tmp_path / "skin.png").write_bytes(png)
        doc["images"] = [{"uri": "skin.png"}]
    elif image == "data-uri":
        doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png).decode()}]
    else:
        doc["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(png)})
        data += png
        doc["buffers"][0]["byteLength"] = len(data)
        doc["images"] = [{"bufferView": len(doc["bufferViews"]) - 1, "mimeType": "image/png"}]
    doc["textures"] = [{"source": 0}]
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    material = load_model(write_gltf(tmp_path, doc, data)).materials[0]
    if image == "file":
        assert material.texture_path == str((tmp_path / "skin.png").resolve())
        assert material.texture_bytes is None
    else:
        assert material.texture_path is None and material.texture_bytes == png


def test_buffer_without_uri_outside_a_glb(tmp_path):
    doc, data = make_doc()
    del doc["buffers"][0]["uri"]
    expect_error(write_gltf(tmp_path, doc, data), "buffers[0].uri")


def test_mirrored_rigid_node_keeps_front_faces_counter_clockwise(tmp_path):
    doc, data = make_doc()
    doc["nodes"][3]["scale"] = [-1, 1, 1]
    model = load_model(write_gltf(tmp_path, doc, data))
    plate = next(m for m in model.meshes if m.name.startswith("plate/"))
    a, b, c = (plate.positions[plate.indices[0, k]] for k in range(3))
    np.testing.assert_allclose(np.cross(b - a, c - a) / np.linalg.norm(np.cross(b - a, c - a)), [0, 0, 1])


# -- refusals -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("uri, problem", [
    ("../strip.bin", "leaves the model's folder"),
    ("sub/../../strip.bin", "leaves the model's folder"),
    ("/etc/passwd", "absolute path"),
    ("http://example.com/strip.bin", "scheme 'http' refused"),
    ("file:///etc/passwd", "scheme 'file' refused"),
    ("data:application/octet-stream,raw", "base64"),
    ("missing.bin", "does not exist"),
])
def test_buffer_uri_refused(tmp_path, uri, problem):
    doc, data = make_doc()
    doc["buffers"][0]["uri"] = uri
    path = write_gltf(tmp_path / "model", doc, data)
    (tmp_path / "strip.bin").write_bytes(data)  # the target of the escapes exists
    assert problem in expect_error(path, "buffers[0].uri").problem


def test_symlink_out_of_the_folder_refused(tmp_path):
    doc, data = make_doc()
    (tmp_path / "outside.bin").write_bytes(data)
    doc["buffers"][0]["uri"] = "link.bin"
    path = write_gltf(tmp_path / "model", doc, data)
    os.symlink(tmp_path / "outside.bin", tmp_path / "model" / "link.bin")
    expect_error(path, "buffers[0].uri")


def test_image_uri_escape_refused(tmp_path):
    doc, data = make_doc()
    doc["images"] = [{"uri": "../secret.png"}]
    doc["textures"] = [{"source": 0}]
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    (tmp_path / "secret.png").write_bytes(b"x")
    expect_error(write_gltf(tmp_path / "model", doc, data), "images[0].uri")


def test_truncated_glb(tmp_path):
    raw = glb_bytes(*make_doc())
    path = tmp_path / "cut.glb"
    path.write_bytes(raw[:-40])
    expect_error(path, "GLB header.length")


def test_glb_chunk_length_lies(tmp_path):
    raw = bytearray(glb_bytes(*make_doc()))
    json_len = struct.unpack_from("<I", raw, 12)[0]
    struct.pack_into("<I", raw, 20 + json_len, 1 << 30)  # BIN chunk claims 1 GiB
    path = tmp_path / "lie.glb"
    path.write_bytes(bytes(raw))
    expect_error(path, "GLB chunk 1.chunkLength")


def test_glb_bad_version(tmp_path):
    raw = bytearray(glb_bytes(*make_doc()))
    struct.pack_into("<I", raw, 4, 1)
    path = tmp_path / "v1.glb"
    path.write_bytes(bytes(raw))
    expect_error(path, "GLB header.version")


def _mutated(tmp_path: Path, change) -> Path:
    doc, data = make_doc()
    data = change(doc, data) or data
    return write_gltf(tmp_path, doc, data)


def test_accessor_out_of_bounds(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["accessors"][1].update(count=60))
    expect_error(path, "accessors[1].count")


def test_accessor_offset_past_view(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["accessors"][0].update(byteOffset=64))
    expect_error(path, "accessors[0].count")


def test_buffer_view_past_buffer(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["bufferViews"][4].update(byteLength=4096))
    expect_error(path, "bufferViews[4].byteLength")


def test_external_buffer_shorter_than_declared(tmp_path):
    doc, data = make_doc()
    doc["buffers"][0]["byteLength"] = len(data) + 100
    expect_error(write_gltf(tmp_path, doc, data), "buffers[0].byteLength")


def test_bad_component_type(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["accessors"][0].update(componentType=5130))
    expect_error(path, "accessors[0].componentType")


def test_wrong_accessor_type(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["accessors"][0].update(type="VEC2"))
    expect_error(path, "accessors[0].type")


def test_index_out_of_range(tmp_path):
    def change(doc, data):
        bad = INDICES.copy()
        bad[4] = 6
        off = doc["bufferViews"][3]["byteOffset"]
        return data[:off] + bad.tobytes() + data[off + bad.nbytes:]
    err = expect_error(_mutated(tmp_path, change), "accessors[3]")
    assert "out of range for 6 vertices" in err.problem


def test_joint_index_outside_the_skin(tmp_path):
    def change(doc, data):
        bad = JOINTS.copy()
        bad[0, 0] = 2
        off = doc["bufferViews"][1]["byteOffset"]
        return data[:off] + bad.tobytes() + data[off + bad.nbytes:]
    expect_error(_mutated(tmp_path, change), "meshes[0].primitives[0].attributes.JOINTS_0")


def test_nan_in_binary_data(tmp_path):
    def change(doc, data):
        bad = POSITIONS.copy()
        bad[2, 1] = np.nan
        return bad.tobytes() + data[bad.nbytes:]
    expect_error(_mutated(tmp_path, change), "accessors[0]")


def test_nan_or_infinity_in_json(tmp_path):
    doc, data = make_doc()
    path = write_gltf(tmp_path, doc, data)
    text = path.read_text().replace('"translation": [0, 1, 0]', '"translation": [0, NaN, 0]')
    path.write_text(text)
    expect_error(path, "JSON")
    path.write_text(text.replace("NaN", "1e999"))  # overflows to infinity
    expect_error(path, "nodes[1].translation")


def test_node_cycle(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["nodes"][3].update(children=[0]))
    expect_error(path, "nodes[")


def test_node_with_two_parents(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["nodes"][0].update(children=[1, 3]))
    expect_error(path, "nodes[1].children[0]")


def test_huge_count_fails_fast(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["accessors"][0].update(count=1 << 40))
    start = time.perf_counter()
    expect_error(path, "accessors[0].count")
    assert time.perf_counter() - start < 1.0


def test_huge_count_without_buffer_view_fails_fast(tmp_path):
    def change(doc, data):
        del doc["accessors"][0]["bufferView"]
        doc["accessors"][0]["count"] = 1 << 40
    expect_error(_mutated(tmp_path, change), "accessors[0].count")


def test_reference_out_of_range(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["nodes"][2].update(skin=3))
    expect_error(path, "nodes[2].skin")


def test_unsupported_required_extension(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc.update(extensionsRequired=["KHR_draco_mesh_compression"]))
    expect_error(path, "extensionsRequired")


def test_required_extension_of_the_wrong_json_kind(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc.update(extensionsRequired=[["KHR_x"]]))
    expect_error(path, "extensionsRequired")


def test_not_gltf_2(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc.update(asset={"version": "1.0"}))
    expect_error(path, "asset.version")


def test_garbage_json(tmp_path):
    path = tmp_path / "junk.gltf"
    path.write_bytes(b"{\"asset\": ")
    expect_error(path, "JSON")


def test_accessor_type_of_the_wrong_json_kind(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["accessors"][0].update(type=["VEC3"]))
    expect_error(path, "accessors[0].type")


def test_zero_scale_joint(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["nodes"][1].update(scale=[0, 0, 0]))
    expect_error(path, "nodes[1]")


def test_zero_scale_rigid_part_is_left_out(tmp_path):
    model = load_model(_mutated(tmp_path, lambda doc, data: doc["nodes"][3].update(scale=[0, 0, 0])))
    assert [m.name.split("/")[0] for m in model.meshes] == ["strip"] and model.metadata["rigid_parts"] == []
    assert "scaled to zero" in model.metadata["skipped_primitives"][0]


def test_translation_overflowing_float32(tmp_path):
    path = _mutated(tmp_path, lambda doc, data: doc["nodes"][3].update(translation=[1e300, 0, 0]))
    expect_error(path, "nodes[3]")


def test_normalised_byte_weights_and_a_second_influence_set(tmp_path):
    """WEIGHTS_0 as normalised unsigned bytes; JOINTS_1/WEIGHTS_1 add influences, the 4 largest are kept."""
    doc, data = make_doc()
    w0 = np.round(WEIGHTS * 0.6 * 255).astype(np.uint8)  # 60 % of each weight in set 0 ...
    j1 = np.array([[1, 0, 0, 0]] * 6, dtype=np.uint8)
    w1 = np.zeros((6, 4), dtype=np.float32)
    w1[:, 0] = 0.4  # ... and 40 % on the knee in set 1
    base = len(data)
    data += w0.tobytes() + j1.tobytes() + w1.tobytes()
    doc["bufferViews"] += [{"buffer": 0, "byteOffset": base + off, "byteLength": n}
                           for off, n in ((0, 24), (24, 24), (48, 96))]
    n = len(doc["accessors"])
    doc["accessors"] += [
        {"bufferView": 5, "componentType": 5121, "normalized": True, "count": 6, "type": "VEC4"},
        {"bufferView": 6, "componentType": 5121, "count": 6, "type": "VEC4"},
        {"bufferView": 7, "componentType": 5126, "count": 6, "type": "VEC4"},
    ]
    doc["buffers"][0]["byteLength"] = len(data)
    doc["meshes"][0]["primitives"][0]["attributes"].update(WEIGHTS_0=n, JOINTS_1=n + 1, WEIGHTS_1=n + 2)
    model = load_model(write_gltf(tmp_path, doc, data))
    strip = next(m for m in model.meshes if m.name.startswith("strip/"))
    knee = model.skeleton.index("knee")
    on_knee = np.sum(np.where(strip.joints == knee, strip.weights, 0.0), axis=1)
    # bottom rows: 0.6 hip + 0.4 knee; middle: 0.3 + 0.3 hip/knee + 0.4 knee; top: all knee
    np.testing.assert_allclose(on_knee, [0.4, 0.4, 0.7, 0.7, 1.0, 1.0], atol=3e-3)
    np.testing.assert_allclose(strip.weights.sum(axis=1), 1.0, atol=1e-6)
