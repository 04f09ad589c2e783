"""glTF 2.0 files as bytes: the GLB container, the JSON document and its buffers.

Everything that touches the file system or decodes untrusted bytes lives here,
so the security rules sit in one place:

* a URI is either a ``data:`` URI (base64) or a relative path that stays in the
  model's folder (after percent-decoding and resolving symlinks); absolute
  paths, ``..`` escapes and every other scheme (``http:``, ``file:``, ...) are
  refused;
* GLB chunk lengths are checked against the file size, buffer byte lengths
  against the bytes really present, before anything is sliced;
* the JSON may not hold ``NaN`` or ``Infinity`` (not JSON, but Python's parser
  would accept them).

We read the JSON with :mod:`json` ourselves rather than with pygltflib: one
dependency less, and we need our own bounds and URI checks anyway.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import re
import struct
import urllib.parse
from dataclasses import dataclass

from engine.assets.errors import ModelLoadError

GLB_MAGIC = 0x46546C67  # b"glTF" little-endian
GLB_JSON_CHUNK = 0x4E4F534A  # b"JSON"
GLB_BIN_CHUNK = 0x004E4942  # b"BIN\0"
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\-]*:")


@dataclass(frozen=True)
class GltfFile:
    """A parsed glTF document with its raw bytes.

    Attributes:
        path: the file it came from.
        folder: the real path of the folder external URIs are resolved in.
        doc: the JSON document (top-level object).
        glb_bin: the GLB ``BIN`` chunk, or None (``.gltf`` or a GLB without one).
        container: ``"glb"`` or ``"gltf"``.
    """

    path: str
    folder: str
    doc: dict
    glb_bin: bytes | None
    container: str


def read_gltf_file(path: str) -> GltfFile:
    """Read a ``.gltf`` (JSON) or ``.glb`` (binary container) file.

    Raises:
        ModelLoadError: unreadable file, bad GLB header or chunks, invalid JSON.
    """
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise ModelLoadError(path, "file", f"cannot be read ({exc.strerror})") from None
    folder = os.path.realpath(os.path.dirname(os.path.abspath(path)))
    if data[:4] == b"glTF":
        json_bytes, glb_bin = _split_glb(path, data)
        container = "glb"
    else:
        json_bytes, glb_bin, container = data, None, "gltf"
    doc = _parse_json(path, json_bytes)
    return GltfFile(path, folder, doc, glb_bin, container)


def _split_glb(path: str, data: bytes) -> tuple[bytes, bytes | None]:
    """JSON and BIN chunk bytes of a GLB file, with every length checked."""
    if len(data) < 20:
        raise ModelLoadError(path, "GLB header", f"file is {len(data)} bytes, shorter than a GLB header")
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC:
        raise ModelLoadError(path, "GLB header.magic", "is not 'glTF'")
    if version != 2:
        raise ModelLoadError(path, "GLB header.version", f"is {version}, only version 2 is supported")
    if length != len(data):
        raise ModelLoadError(path, "GLB header.length",
                             f"says {length} bytes but the file has {len(data)} (truncated or padded)")
    chunks: list[tuple[int, bytes]] = []
    offset = 12
    while offset < length:
        where = f"GLB chunk {len(chunks)}"
        if offset + 8 > length:
            raise ModelLoadError(path, where, f"header at byte {offset} runs past the end of the file")
        chunk_len, chunk_type = struct.unpack_from("<II", data, offset)
        start = offset + 8
        if chunk_len > length - start:
            raise ModelLoadError(path, f"{where}.chunkLength",
                                 f"is {chunk_len} bytes but only {length - start} remain in the file")
        chunks.append((chunk_type, data[start:start + chunk_len]))
        offset = start + chunk_len
    if not chunks or chunks[0][0] != GLB_JSON_CHUNK:
        raise ModelLoadError(path, "GLB chunk 0", "the first chunk must be the JSON chunk")
    bins = [c for t, c in chunks[1:] if t == GLB_BIN_CHUNK]
    if len(bins) > 1:
        raise ModelLoadError(path, "GLB chunks", "more than one BIN chunk")
    return chunks[0][1], (bins[0] if bins else None)


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def _parse_json(path: str, raw: bytes) -> dict:
    """The top-level JSON object; NaN and Infinity refused."""
    try:
        doc = json.loads(raw.decode("utf-8-sig"), parse_constant=_refuse_constant)
    except UnicodeDecodeError as exc:
        raise ModelLoadError(path, "JSON", f"is not UTF-8 ({exc.reason} at byte {exc.start})") from None
    except (ValueError, RecursionError) as exc:
        raise ModelLoadError(path, "JSON", f"cannot be parsed: {exc}") from None
    if not isinstance(doc, dict):
        raise ModelLoadError(path, "JSON", "the top level must be an object")
    return doc


def resolve_uri(gltf: GltfFile, uri: object, where: str) -> tuple[str | None, bytes | None]:
    """Resolve a buffer or image URI.

    Args:
        gltf: the document the URI appears in.
        uri: the JSON value.
        where: its JSON path for error messages, e.g. ``buffers[0].uri``.

    Returns:
        ``(file_path, None)`` for an external file inside the model's folder, or
        ``(None, data)`` for a ``data:`` URI.

    Raises:
        ModelLoadError: not a string, a refused scheme or absolute path, a path
            leaving the folder, a missing file, a malformed data URI.
    """
    if not isinstance(uri, str) or not uri:
        raise ModelLoadError(gltf.path, where, "must be a non-empty string")
    if uri.startswith("data:"):
        return None, _decode_data_uri(gltf.path, uri, where)
    if _SCHEME.match(uri):
        scheme = uri.split(":", 1)[0]
        raise ModelLoadError(gltf.path, where, f"scheme {scheme!r} refused: only relative file paths "
                             "inside the model's folder and data: URIs are allowed")
    rel = urllib.parse.unquote(uri)
    if "\x00" in rel or "\\" in rel:
        raise ModelLoadError(gltf.path, where, f"{uri!r} is not a relative URI (NUL or backslash)")
    if rel.startswith("/") or os.path.isabs(rel):
        raise ModelLoadError(gltf.path, where, f"absolute path {uri!r} refused")
    target = os.path.realpath(os.path.join(gltf.folder, rel))
    if os.path.commonpath([gltf.folder, target]) != gltf.folder:
        raise ModelLoadError(gltf.path, where, f"{uri!r} leaves the model's folder {gltf.folder}")
    if not os.path.isfile(target):
        raise ModelLoadError(gltf.path, where, f"file {target} does not exist")
    return target, None


def _decode_data_uri(path: str, uri: str, where: str) -> bytes:
    """Bytes of a ``data:[<mime>];base64,<data>`` URI."""
    head, sep, payload = uri.partition(",")
    if not sep:
        raise ModelLoadError(path, where, "data URI has no ',' before its data")
    if not head.endswith(";base64"):
        raise ModelLoadError(path, where, "only base64 data URIs are supported")
    try:
        return base64.b64decode(payload, validate=True)
    except (binascii.Error, ValueError) as exc:
        raise ModelLoadError(path, where, f"data URI is not valid base64 ({exc})") from None


def read_external(gltf: GltfFile, file_path: str, needed: int, where: str) -> bytes:
    """The first ``needed`` bytes of an external file, refusing a file that is too short."""
    size = os.path.getsize(file_path)
    if size < needed:
        raise ModelLoadError(gltf.path, where, f"declares {needed} bytes but {file_path} has {size}")
    with open(file_path, "rb") as f:
        return f.read(needed)
