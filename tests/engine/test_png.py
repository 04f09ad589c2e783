"""The tiny PNG writer: lossless, deterministic, atomic, clear errors."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

from engine.assets.png import encode_png, write_png

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("shape", [(5, 7), (5, 7, 1), (3, 4, 2), (6, 3, 3), (9, 11, 4)])
def test_pixels_read_back_exactly(tmp_path, shape):
    pixels = RNG.integers(0, 256, size=shape, dtype=np.uint8)
    path = tmp_path / "img.png"
    write_png(path, pixels)
    with Image.open(path) as im:  # Pillow checks the chunk CRCs and the zlib stream
        back = np.asarray(im)
    assert back.shape[:2] == shape[:2]
    np.testing.assert_array_equal(back.reshape(shape), pixels)


def test_row_zero_is_the_top_of_the_image(tmp_path):
    pixels = np.zeros((4, 2, 3), np.uint8)
    pixels[0] = 255
    write_png(tmp_path / "top.png", pixels)
    with Image.open(tmp_path / "top.png") as im:
        assert im.getpixel((0, 0)) == (255, 255, 255)
        assert im.getpixel((0, 3)) == (0, 0, 0)


def test_same_pixels_same_bytes():
    pixels = RNG.integers(0, 256, size=(16, 16, 4), dtype=np.uint8)
    assert encode_png(pixels) == encode_png(pixels.copy())
    assert encode_png(pixels) != encode_png(pixels[::-1])


@pytest.mark.parametrize(("pixels", "message"), [
    (np.zeros((4, 4, 3), np.float32), "uint8"),
    (np.zeros((4, 4, 5), np.uint8), r"\(H, W\)"),
    (np.zeros((2, 4, 4, 3), np.uint8), r"\(H, W\)"),
    (np.zeros((0, 4, 3), np.uint8), "empty"),
])
def test_bad_pixels_are_rejected_by_name(pixels, message):
    with pytest.raises(ValueError, match=f"write_png: .*{message}"):
        encode_png(pixels)


def test_write_replaces_atomically_and_leaves_no_temporary_files(tmp_path):
    path = tmp_path / "tex.png"
    path.write_bytes(b"old")
    with pytest.raises(ValueError):
        write_png(path, np.zeros((2, 2), np.int32))
    assert path.read_bytes() == b"old"  # a failed write leaves the old file alone
    write_png(path, np.full((2, 2, 3), 9, np.uint8))
    assert path.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert os.listdir(tmp_path) == ["tex.png"]
    assert (path.stat().st_mode & 0o777) == 0o644
