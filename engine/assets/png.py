"""A tiny deterministic PNG writer (zlib only, no image library needed).

Used by the character generator to write its texture atlases: the same pixels
always give the same bytes (fixed compression level, no time or text chunks),
so regenerated assets compare equal byte for byte.
"""

from __future__ import annotations

import os
import struct
import tempfile
import zlib

import numpy as np

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOUR_TYPE = {1: 0, 2: 4, 3: 2, 4: 6}  # channels -> PNG colour type (grey, grey+alpha, RGB, RGBA)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(pixels: np.ndarray) -> bytes:
    """PNG file bytes for an 8-bit image.

    Args:
        pixels: ``(H, W)`` grey, or ``(H, W, C)`` with C = 1 (grey), 2 (grey +
            alpha), 3 (RGB) or 4 (RGBA); uint8; row 0 is the top of the image.

    Raises:
        ValueError: wrong dtype, shape or an empty image.
    """
    pixels = np.asarray(pixels)
    if pixels.dtype != np.uint8:
        raise ValueError(f"write_png: pixels must be uint8, got {pixels.dtype}")
    if pixels.ndim == 2:
        pixels = pixels[:, :, None]
    if pixels.ndim != 3 or pixels.shape[2] not in _COLOUR_TYPE:
        raise ValueError(f"write_png: pixels must be (H, W) or (H, W, 1-4), got {pixels.shape}")
    height, width, channels = pixels.shape
    if height == 0 or width == 0:
        raise ValueError(f"write_png: empty image {pixels.shape}")
    rows = np.ascontiguousarray(pixels).reshape(height, width * channels)
    # Filter type 0 (none) on every row: simple and deterministic.
    raw = np.concatenate([np.zeros((height, 1), np.uint8), rows], axis=1).tobytes()
    header = struct.pack(">IIBBBBB", width, height, 8, _COLOUR_TYPE[channels], 0, 0, 0)
    return (_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(raw, 9))
            + _chunk(b"IEND", b""))


def write_png(path: str | os.PathLike[str], pixels: np.ndarray) -> None:
    """Write ``pixels`` (see :func:`encode_png`) to ``path`` atomically.

    The bytes go to a temporary file in the same folder which then replaces
    ``path``, so a reader never sees a half-written image.
    """
    data = encode_png(pixels)
    write_bytes_atomically(path, data)


def write_bytes_atomically(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to a temporary file next to ``path``, then rename it over ``path``."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.basename(path), dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)  # mkstemp makes 0600 files; assets are meant to be readable
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
