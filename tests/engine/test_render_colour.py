"""Colour space end to end: sRGB textures and colours decoded, light added in linear values, sRGB out,
emissive colour and texture; checked on the pixels of a known glTF material."""

from __future__ import annotations

import base64
import json

import numpy as np
import pytest

from engine.assets import ModelLoadError, load_model
from engine.assets.model import Material
from engine.assets.png import encode_png
from engine.maths.color import linear_to_srgb, srgb_to_linear
from engine.render.camera import OrbitCamera
from engine.render.lighting import irradiance
from tests.conftest import GL_WINDOW_SIZE

GREY_SRGB = 188
"""An 8-bit sRGB value whose linear value is 0.503 (the factor 0.5 of the plain quad)."""


def _data_uri(raw: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(raw).decode()}"


def _quads_gltf(path, materials: list[dict], images: list[bytes]) -> None:
    """One 1 m quad facing +Z per material, side by side along x (at x = 1.2 i), as a glTF file."""
    count = len(materials)
    corners = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])
    positions = np.concatenate([np.column_stack([corners[:, 0] + 1.2 * i, corners[:, 1] + 1.0, np.zeros(4)])
                                for i in range(count)]).astype(np.float32)
    normals = np.tile([0.0, 0.0, 1.0], (4 * count, 1)).astype(np.float32)
    uvs = np.tile(corners + 0.5, (count, 1)).astype(np.float32)
    indices = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint16)
    blob = positions.tobytes() + normals.tobytes() + uvs.tobytes() + indices.tobytes()
    n = 4 * count
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": 12 * n}, {"buffer": 0, "byteOffset": 12 * n,
             "byteLength": 12 * n}, {"buffer": 0, "byteOffset": 24 * n, "byteLength": 8 * n},
             {"buffer": 0, "byteOffset": 32 * n, "byteLength": 12}]
    accessors = []

    def floats(view: int, offset: int, kind: str) -> dict:
        return {"bufferView": view, "byteOffset": offset, "componentType": 5126, "count": 4, "type": kind}

    for i in range(count):  # each quad reads its own 4 vertices
        corners_i = positions[4 * i:4 * i + 4]
        bounds = {"min": corners_i.min(0).tolist(), "max": corners_i.max(0).tolist()}
        accessors += [{**floats(0, 48 * i, "VEC3"), **bounds}, floats(1, 48 * i, "VEC3"),
                      floats(2, 32 * i, "VEC2")]
    accessors.append({"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"})
    prims = [{"attributes": {"POSITION": 3 * i, "NORMAL": 3 * i + 1, "TEXCOORD_0": 3 * i + 2},
              "indices": 3 * count, "material": i} for i in range(count)]
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": prims}], "materials": materials, "accessors": accessors,
           "bufferViews": views, "buffers": [{"byteLength": len(blob), "uri": _data_uri(blob, "application/"
                                                                                          "octet-stream")}]}
    if images:
        doc["images"] = [{"uri": _data_uri(raw, "image/png")} for raw in images]
        doc["textures"] = [{"source": i} for i in range(len(images))]
    path.write_text(json.dumps(doc))


def _grey_png(value: int) -> bytes:
    return encode_png(np.full((4, 4, 3), value, dtype=np.uint8))


MATERIALS = [
    {"name": "plain", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1.0]}},
    {"name": "textured", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
    {"name": "glowing", "pbrMetallicRoughness": {"baseColorFactor": [0.0, 0.0, 0.0, 1.0]},
     "emissiveFactor": [1.0, 0.5, 0.0]},
    {"name": "glow texture", "pbrMetallicRoughness": {"baseColorFactor": [0.0, 0.0, 0.0, 1.0]},
     "emissiveFactor": [0.5, 1.0, 1.0], "emissiveTexture": {"index": 0},
     "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}},
]


@pytest.fixture(scope="module")
def quads(tmp_path_factory):
    path = tmp_path_factory.mktemp("colour") / "quads.gltf"
    _quads_gltf(path, MATERIALS, [_grey_png(GREY_SRGB)])
    return load_model(path)


def test_gltf_colours_are_read_as_linear_with_emission(quads):
    plain, textured, glowing, glow = quads.materials
    assert plain.linear_colors and plain.diffuse_color == (0.5, 0.5, 0.5, 1.0)
    assert textured.texture_bytes is not None and textured.emissive_color == (0.0, 0.0, 0.0)
    assert glowing.emissive_color == (1.0, 0.5, 0.0)
    assert glow.emissive_color == (1.0, 2.0, 2.0), "KHR_materials_emissive_strength scales the factor"
    assert glow.emissive_texture_bytes is not None


@pytest.mark.parametrize("material, where", [
    ({"emissiveFactor": [2.0, 0.0, 0.0]}, "materials[0].emissiveFactor"),
    ({"emissiveFactor": [1.0, 0.0]}, "materials[0].emissiveFactor"),
    ({"extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": -1}}}, "emissiveStrength"),
    ({"emissiveTexture": {"index": 5}}, "materials[0].emissiveTexture"),
])
def test_bad_emission_is_named(tmp_path, material, where):
    path = tmp_path / "bad.gltf"
    _quads_gltf(path, [material], [])
    with pytest.raises(ModelLoadError, match=where.replace("[", r"\[").replace("]", r"\]")):
        load_model(path)


def test_srgb_colours_decode_and_linear_ones_stay():
    from engine.render.model_gpu import linear_colors

    assert srgb_to_linear(linear_to_srgb(np.linspace(0, 1, 11))) == pytest.approx(np.linspace(0, 1, 11))
    assert float(srgb_to_linear(GREY_SRGB / 255)) == pytest.approx(0.503, abs=1e-3)
    picked = Material("collada", (float(linear_to_srgb(0.5)), 0.0, 1.0, 0.7), emissive_color=(1.0, 0.0, 0.0))
    assert linear_colors(picked) == (pytest.approx((0.5, 0.0, 1.0, 0.7)), (1.0, 0.0, 0.0))
    gltf = Material("gltf", (0.5, 0.0, 1.0, 0.7), emissive_color=(0.2, 0.0, 0.0), linear_colors=True)
    assert linear_colors(gltf) == ((0.5, 0.0, 1.0, 0.7), (0.2, 0.0, 0.0))


@pytest.mark.gl
def test_a_known_gltf_material_renders_the_pixels_the_colour_space_gives(gl_window, quads):
    from engine.render.gpu import read_pixels_rgba
    from engine.render.scene import DrawBatch, SceneRenderer

    renderer = SceneRenderer()
    camera = OrbitCamera(target=np.array([1.8, 1.0, 0.0]), yaw=0.0, pitch=0.0, distance=5.0)
    renderer.draw([DrawBatch(quads, quads.skeleton.rest_global()[None])], camera, *GL_WINDOW_SIZE)
    shot = read_pixels_rgba(*GL_WINDOW_SIZE)[..., :3].astype(float)

    def centre(i):  # the mean colour of the middle of quad i
        x, y = camera.project(np.array([[1.2 * i, 1.0, 0.0]]), *GL_WINDOW_SIZE)[0]
        row, col = int(GL_WINDOW_SIZE[1] - 1 - y), int(x)
        return shot[row - 3:row + 4, col - 3:col + 4].reshape(-1, 3).mean(axis=0)

    light = irradiance(np.array([0.0, 0.0, 1.0]))  # the highlight is off: reflection 73 deg from the eye
    expected_plain = 255 * linear_to_srgb(0.5 * light)
    np.testing.assert_allclose(centre(0), expected_plain, atol=2.0)  # lit in linear, encoded once
    assert np.all(np.abs(centre(0) - 255 * 0.5 * linear_to_srgb(light)) > 20), "not lit in sRGB values"
    np.testing.assert_allclose(centre(1), 255 * linear_to_srgb(srgb_to_linear(GREY_SRGB / 255) * light),
                               atol=2.0)  # the texture is decoded: about the plain quad's 0.5
    np.testing.assert_allclose(centre(2), [255, 255 * linear_to_srgb(0.5), 0], atol=1.5)  # emission only
    glow = np.clip(np.array([1.0, 2.0, 2.0]) * srgb_to_linear(GREY_SRGB / 255), 0, 1)
    np.testing.assert_allclose(centre(3), 255 * linear_to_srgb(glow), atol=2.0)
