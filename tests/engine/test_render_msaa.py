"""Multisampled anti-aliasing where the GL offers it (the renderer's own framebuffer), and windows with
8-bit colour (pyglet's default off-screen configuration on Mesa is a dithered 16-bit RGB565 one)."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.model import Material
from engine.maths.transforms import rotation_z
from engine.render.camera import OrbitCamera
from engine.render.window import is_software_renderer
from game_demo.options import MSAA_MODES, msaa_samples, parse_options
from tests.conftest import box_chain_model

SIZE = (160, 120)


def test_the_demo_multisamples_on_a_gpu_unless_asked_not_to():
    assert parse_options(["--frames", "1"]).msaa == "auto"
    assert parse_options(["--frames", "1", "--no-msaa"]).msaa == "off"
    assert parse_options(["--frames", "1", "--msaa", "on"]).msaa == "on"
    assert [msaa_samples(mode, software, 4) for mode in MSAA_MODES for software in (False, True)] == \
        [4, 0, 4, 4, 0, 0]  # auto, on, off, each on a GPU then on a software rasteriser


def test_software_rasterisers_are_recognised(gl_window):
    assert is_software_renderer("llvmpipe (LLVM 15.0.6, 256 bits)")
    assert is_software_renderer("Google SwiftShader") and is_software_renderer("Apple Software Renderer")
    assert is_software_renderer("GDI Generic") and is_software_renderer("softpipe")
    assert not is_software_renderer("NVIDIA GeForce RTX 4090/PCIe/SSE2")
    assert not is_software_renderer("AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.7, DRM 3.54)")
    name = gl_window.context.get_info().get_renderer()  # what the demo reads
    assert name and is_software_renderer(name) == ("llvmpipe" in name.lower() or "softpipe" in name.lower())


def _glowing_boxes():
    """The box chain in pure emissive white on black: every pixel is sky, white, or a mix of the two."""
    model = box_chain_model()
    model.materials[:] = [Material("glow", (0.0, 0.0, 0.0, 1.0), emissive_color=(1.0, 1.0, 1.0))]
    return model


def _edge_shades(msaa: int) -> tuple[int, int]:
    """``(samples the renderer got, pixels neither sky nor white)`` of the tilted boxes drawn by a renderer
    asking for ``msaa`` samples."""
    from engine.render.gpu import read_pixels_rgba
    from engine.render.lighting import SKY_COLOR
    from engine.render.scene import DrawBatch, SceneRenderer

    model = _glowing_boxes()
    tilted = rotation_z(0.4) @ model.skeleton.rest_global()
    camera = OrbitCamera(target=np.array([0.0, 0.7, 0.0]), yaw=0.0, pitch=0.0, distance=3.0)
    renderer = SceneRenderer(msaa=msaa)
    renderer.draw([DrawBatch(model, tilted[None])], camera, *SIZE)
    pixels = read_pixels_rgba(*SIZE)[..., :3].astype(int)
    sky = np.round(np.array(SKY_COLOR) * 255)
    white = np.all(pixels >= 254, axis=-1)
    plain = np.all(np.abs(pixels - sky) <= 1, axis=-1) | white
    assert plain.sum() > 0.5 * plain.size and white.sum() > 100, "white boxes on the sky"
    return renderer.msaa_samples, int((~plain).sum())


@pytest.mark.gl
def test_silhouettes_are_smoothed_where_the_gl_multisamples(gl_window):
    samples, shades = _edge_shades(4)
    none, hard = _edge_shades(0)
    assert none == 0 and hard == 0, "without multisampling an edge is sky or white"
    assert samples == 4, "Mesa's llvmpipe offers 4 samples"
    assert shades > 40, f"a multisampled edge blends sky and white ({shades} pixels)"
    assert _edge_shades(64)[0] == samples, "asked for more than the GL offers: the most it offers"


@pytest.mark.gl
def test_the_window_has_8_bit_colour(gl_window):
    from engine.render.window import open_window

    for window in (gl_window, open_window(32, 32, visible=False)):
        config = window.context.config
        assert (config.red_size, config.green_size, config.blue_size) == (8, 8, 8)
