"""The malformed-model corpus of issue 9: every case builds its files from the valid seeds.

Each :class:`CorpusCase` writes one model (and its side files) into a folder
``<root>/model`` with a secret file at ``<root>/secret.txt`` beside it, and
says what a safe loader must do: refuse it with a ``ModelLoadError`` (nearly
all cases) or, for the few inputs that are legal but hostile-looking, load it
without touching anything outside the folder; a handful of sloppy but
survivable inputs may go either way (:data:`EITHER`), as long as a loaded
model keeps the :class:`~engine.assets.Model` contract.

Run ``python -m tests.robustness.corpus_report`` for the table of outcomes.
"""

from __future__ import annotations

import os
import struct
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tests.robustness.model_files import (
    ACCESSOR,
    PNG_BYTES,
    collada_text,
    gltf_document,
    write_collada,
    write_gltf,
    write_secret,
    write_zae,
    zae_entries,
)

REFUSE = "refuse"
LOAD_SAFELY = "load safely"
EITHER = "refuse or load safely"


@dataclass(frozen=True)
class CorpusCase:
    """One hostile input.

    Attributes:
        name: unique id (``gltf-...``, ``glb-...``, ``dae-...``, ``zae-...``).
        group: which of issue 9's kinds it belongs to.
        what: one line saying what is wrong with the file.
        build: writes the files into the given root folder and returns the model path.
        expect: :data:`REFUSE`, :data:`LOAD_SAFELY` or :data:`EITHER`.
        mentions: words the error message must contain (case-insensitive), naming the element.
    """

    name: str
    group: str
    what: str
    build: Callable[[Path], Path]
    expect: str = REFUSE
    mentions: tuple[str, ...] = ()


CASES: list[CorpusCase] = []

OPEN_LOADER_BUGS: dict[str, str] = {}
"""Cases the current loaders get wrong (name -> what happens), kept out of the default test run and
reported instead; ``python -m tests.robustness.corpus_report`` still runs them."""


def _add(
    name: str,
    group: str,
    what: str,
    build: Callable[[Path], Path],
    expect: str = REFUSE,
    mentions: tuple[str, ...] = (),
) -> None:
    assert all(c.name != name for c in CASES), name
    CASES.append(CorpusCase(name, group, what, build, expect, mentions))


def model_folder(root: Path) -> Path:
    """The folder a case writes its model into; the secret lies in ``root``."""
    write_secret(root / "model")
    return root / "model"


# -- glTF --------------------------------------------------------------------------------------------------

GltfEdit = Callable[[dict, bytearray, Path], None]


def gltf_case(
    name: str,
    group: str,
    what: str,
    edit: GltfEdit,
    container: str = "gltf",
    expect: str = REFUSE,
    mentions: tuple[str, ...] = (),
    patch: tuple[bytes, bytes] | None = None,
) -> None:
    """A case made by editing the valid glTF document / buffer before writing it.

    ``patch = (old, new)`` then replaces text in the written file, for what ``json.dumps`` cannot write.
    """

    def build(root: Path) -> Path:
        folder = model_folder(root)
        doc, blob = gltf_document()
        blob = bytearray(blob)
        edit(doc, blob, folder)
        path = write_gltf(folder, doc, bytes(blob), container)
        return path if patch is None else patch_file(path, *patch)

    _add(name, group, what, build, expect, mentions)


def gltf_bytes_case(
    name: str,
    group: str,
    what: str,
    mangle: Callable[[bytes], bytes],
    container: str = "gltf",
    mentions: tuple[str, ...] = (),
    expect: str = REFUSE,
) -> None:
    """A case made by mangling the bytes of a valid written ``.gltf`` / ``.glb`` file."""

    def build(root: Path) -> Path:
        doc, blob = gltf_document()
        path = write_gltf(model_folder(root), doc, blob, container)
        path.write_bytes(mangle(path.read_bytes()))
        return path

    _add(name, group, what, build, expect, mentions)


def put(doc: dict, path: tuple, value: object) -> None:
    """Set ``doc[path[0]][path[1]]... = value``."""
    for key in path[:-1]:
        doc = doc[key]
    doc[path[-1]] = value


def acc(role: str) -> str:
    """The JSON path ``accessors[k]`` of the seed's accessor for ``role``."""
    return f"accessors[{ACCESSOR[role]}]"


def setter(path: tuple, value: object) -> GltfEdit:
    """An edit that sets one JSON field."""
    return lambda doc, blob, folder: put(doc, path, value)


def write_view(role: str, values: np.ndarray) -> GltfEdit:
    """An edit that overwrites the buffer bytes behind accessor ``role``."""

    def edit(doc: dict, blob: bytearray, folder: Path) -> None:
        view = doc["bufferViews"][doc["accessors"][ACCESSOR[role]]["bufferView"]]
        data = values.tobytes()
        blob[view["byteOffset"] : view["byteOffset"] + len(data)] = data

    return edit


def raw_json(text: str) -> Callable[[bytes], bytes]:
    """A mangler that replaces the whole file with ``text``."""
    return lambda data: text.encode()


def replace_once(old: bytes, new: bytes) -> Callable[[bytes], bytes]:
    """A mangler replacing the single occurrence of ``old``."""

    def mangle(data: bytes) -> bytes:
        assert data.count(old) == 1, old
        return data.replace(old, new)

    return mangle


def glb_header_field(offset: int, value: int) -> Callable[[bytes], bytes]:
    """A mangler that overwrites one little-endian uint32 of a GLB file."""
    return lambda data: data[:offset] + struct.pack("<I", value) + data[offset + 4 :]


def _two_bin_chunks(data: bytes) -> bytes:
    extra = struct.pack("<II", 4, 0x004E4942) + b"\0\0\0\0"
    body = data[12:] + extra
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def _bin_first(data: bytes) -> bytes:
    json_len = struct.unpack_from("<I", data, 12)[0]
    json_chunk, bin_chunk = data[12 : 20 + json_len], data[20 + json_len :]
    return data[:12] + bin_chunk + json_chunk


def _short_bin(doc: dict, blob: bytearray, folder: Path) -> None:
    put(doc, ("buffers", 0, "uri"), "short.bin")
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "short.bin").write_bytes(bytes(blob[: len(blob) // 2]))


def _uri_to(target: Callable[[Path], str], field: tuple = ("buffers", 0, "uri")) -> GltfEdit:
    return lambda doc, blob, folder: put(doc, field, target(folder))


def _symlink_out(doc: dict, blob: bytearray, folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    os.symlink(folder.parent / "secret.txt", folder / "link.bin")
    put(doc, ("buffers", 0, "uri"), "link.bin")


def patch_file(path: Path, old: bytes, new: bytes) -> Path:
    """Replace the single occurrence of ``old`` in the file at ``path``; return ``path``."""
    data = path.read_bytes()
    assert data.count(old) == 1, old
    path.write_bytes(data.replace(old, new))
    return path


for _container in ("gltf", "glb"):
    _g = _container
    gltf_bytes_case(
        f"{_g}-truncated-10pc", "truncated", "file cut at 10 % of its length", lambda d: d[: len(d) // 10], _g
    )
    gltf_bytes_case(
        f"{_g}-truncated-50pc", "truncated", "file cut in the middle", lambda d: d[: len(d) // 2], _g
    )
    gltf_bytes_case(f"{_g}-truncated-last-byte", "truncated", "last byte missing", lambda d: d[:-1], _g)
    gltf_bytes_case(f"{_g}-empty", "truncated", "zero-byte file", lambda d: b"", _g)

gltf_bytes_case(
    "gltf-garbage", "truncated", "random binary bytes", lambda d: np.random.default_rng(1).bytes(4096)
)
gltf_bytes_case(
    "gltf-not-utf8",
    "truncated",
    "JSON in Latin-1 with a byte invalid in UTF-8",
    replace_once(b"pyglet-gait robustness corpus", b"caf\xe9"),
)
gltf_bytes_case("gltf-top-level-array", "truncated", "JSON top level is an array", raw_json("[1, 2, 3]"))
gltf_bytes_case(
    "gltf-no-asset", "missing", "no asset object", raw_json('{"scenes": []}'), mentions=("asset",)
)
gltf_case(
    "gltf-version-1",
    "counts",
    "asset.version 1.0",
    setter(("asset", "version"), "1.0"),
    mentions=("asset.version",),
)
gltf_bytes_case(
    "glb-bad-magic",
    "truncated",
    "GLB magic is not 'glTF'",
    lambda d: b"glTX" + d[4:],
    "glb",
    mentions=("JSON",),
)
gltf_bytes_case(
    "glb-version-1", "counts", "GLB header version 1", glb_header_field(4, 1), "glb", mentions=("version",)
)
gltf_bytes_case(
    "glb-length-too-large",
    "counts",
    "GLB header length larger than the file",
    glb_header_field(8, 10**6),
    "glb",
    mentions=("length",),
)
gltf_bytes_case(
    "glb-padded",
    "counts",
    "32 stray bytes after the last chunk",
    lambda d: d + b"\0" * 32,
    "glb",
    mentions=("length",),
)
gltf_bytes_case(
    "glb-json-chunk-huge",
    "huge",
    "JSON chunk length 0xFFFFFFF0",
    glb_header_field(12, 0xFFFFFFF0),
    "glb",
    mentions=("chunk",),
)
gltf_bytes_case(
    "glb-bin-first", "counts", "BIN chunk before the JSON chunk", _bin_first, "glb", mentions=("chunk",)
)
gltf_bytes_case("glb-two-bin-chunks", "counts", "two BIN chunks", _two_bin_chunks, "glb", mentions=("chunk",))
gltf_case(
    "gltf-bin-file-short",
    "truncated",
    "external .bin holds half of buffers[0].byteLength",
    _short_bin,
    mentions=("buffers[0]",),
)
gltf_case(
    "glb-bin-chunk-short",
    "counts",
    "buffers[0].byteLength larger than the BIN chunk",
    setter(("buffers", 0, "byteLength"), 4096),
    "glb",
    mentions=("buffers[0]",),
)

# wrong counts and types
gltf_case(
    "gltf-accessor-count-past-view",
    "counts",
    "POSITION count 4 but its view holds 3 vertices",
    setter(("accessors", ACCESSOR["POSITION"], "count"), 4),
    mentions=("accessors[0]",),
)
gltf_case(
    "gltf-view-past-buffer",
    "counts",
    "bufferViews[0] ends past the buffer",
    setter(("bufferViews", 0, "byteOffset"), 10_000),
    mentions=("bufferViews[0]",),
)
gltf_case(
    "gltf-attribute-counts-differ",
    "counts",
    "NORMAL has 2 elements, POSITION 3",
    setter(("accessors", ACCESSOR["NORMAL"], "count"), 2),
    mentions=("NORMAL",),
)
gltf_case(
    "gltf-index-out-of-range",
    "counts",
    "index 7 into 3 vertices",
    write_view("indices", np.array([0, 1, 7], dtype=np.uint16)),
    mentions=(acc("indices"),),
)
gltf_case(
    "gltf-index-count-not-triangles",
    "counts",
    "2 indices for a triangle list",
    setter(("accessors", ACCESSOR["indices"], "count"), 2),
    mentions=("indices",),
)
gltf_case(
    "gltf-joint-index-out-of-range",
    "counts",
    "JOINTS_0 uses joint 5 of a 2-joint skin",
    write_view("JOINTS_0", np.array([[5, 0, 0, 0]] * 3, dtype=np.uint16)),
    mentions=("JOINTS_0",),
)
gltf_case(
    "gltf-inverse-binds-too-few",
    "counts",
    "1 inverse bind matrix for 2 joints",
    setter(("accessors", ACCESSOR["inverseBindMatrices"], "count"), 1),
    mentions=("skins[0]",),
)
gltf_case(
    "gltf-bad-component-type",
    "counts",
    "componentType 5000",
    setter(("accessors", ACCESSOR["POSITION"], "componentType"), 5000),
    mentions=("componentType",),
)
gltf_case(
    "gltf-bad-accessor-type",
    "counts",
    "accessor type VEC7",
    setter(("accessors", ACCESSOR["POSITION"], "type"), "VEC7"),
    mentions=("type",),
)
gltf_case(
    "gltf-position-as-vec2",
    "counts",
    "POSITION declared VEC2",
    setter(("accessors", ACCESSOR["POSITION"], "type"), "VEC2"),
    mentions=(acc("POSITION"),),
)
gltf_case(
    "gltf-stride-too-small",
    "counts",
    "byteStride 4 for a VEC3 float attribute",
    setter(("bufferViews", 0, "byteStride"), 4),
    mentions=("byteStride",),
)
gltf_case(
    "gltf-misaligned-offset",
    "counts",
    "accessor byteOffset 1 for float data",
    setter(("accessors", ACCESSOR["POSITION"], "byteOffset"), 1),
    mentions=("byteOffset",),
)
gltf_case(
    "gltf-negative-count",
    "counts",
    "accessor count -1",
    setter(("accessors", ACCESSOR["POSITION"], "count"), -1),
    mentions=("count",),
)
gltf_case(
    "gltf-count-as-string",
    "counts",
    'accessor count "3" (a string)',
    setter(("accessors", ACCESSOR["POSITION"], "count"), "3"),
    mentions=("count",),
)
gltf_case(
    "gltf-count-as-float",
    "counts",
    "accessor count 3.5",
    setter(("accessors", ACCESSOR["POSITION"], "count"), 3.5),
    mentions=("count",),
)
gltf_case(
    "gltf-accessor-type-array",
    "counts",
    "accessor type [] (an array, found by the fuzzer)",
    setter(("accessors", ACCESSOR["POSITION"], "type"), []),
    mentions=("type",),
)
gltf_case(
    "gltf-accessor-type-object",
    "counts",
    "accessor type {} (an object)",
    setter(("accessors", ACCESSOR["POSITION"], "type"), {}),
    mentions=("type",),
)
gltf_case(
    "gltf-extensions-required-nested",
    "counts",
    "extensionsRequired [[1]] (an array in the array)",
    setter(("extensionsRequired",), [[1]]),
    mentions=("extensionsRequired",),
)
gltf_case("gltf-nodes-not-array", "counts", "nodes is an object", setter(("nodes",), {}), mentions=("nodes",))
gltf_case(
    "gltf-children-not-array",
    "counts",
    "children is a string",
    setter(("nodes", 0, "children"), "knee"),
    mentions=("children",),
)
gltf_case(
    "gltf-weights-all-zero",
    "nan",
    "a vertex whose four weights are 0",
    write_view("WEIGHTS_0", np.zeros((3, 4), dtype=np.float32)),
    expect=EITHER,
)
gltf_case(
    "gltf-negative-weights",
    "nan",
    "weights -1 and 2",
    write_view("WEIGHTS_0", np.array([[-1, 2, 0, 0]] * 3, dtype=np.float32)),
    mentions=("WEIGHTS_0",),
)

# huge declared counts
for _name, _path, _value, _mention in [
    ("gltf-huge-accessor-count", ("accessors", ACCESSOR["POSITION"], "count"), 10**12, "accessors[0]"),
    ("gltf-huge-index-count", ("accessors", ACCESSOR["indices"], "count"), 2**31 - 1, "accessors[5]"),
    ("gltf-huge-buffer-length", ("buffers", 0, "byteLength"), 10**12, "buffers[0]"),
    ("gltf-huge-view-length", ("bufferViews", 0, "byteLength"), 2**62, "bufferViews[0]"),
    ("gltf-huge-stride", ("bufferViews", 0, "byteStride"), 2**40, "byteStride"),
]:
    gltf_case(
        _name, "huge", f"{'.'.join(map(str, _path))} = {_value}", setter(_path, _value), mentions=(_mention,)
    )
    gltf_case(
        _name.replace("gltf-", "glb-"),
        "huge",
        f"{'.'.join(map(str, _path))} = {_value} in a GLB",
        setter(_path, _value),
        "glb",
        mentions=(_mention,),
    )

# NaN and infinity
_NAN_POSITIONS = np.array([[0, 0, 0], [np.nan, 0, 0], [0, 1, 0]], dtype=np.float32)
gltf_case(
    "gltf-nan-position",
    "nan",
    "a NaN vertex position",
    write_view("POSITION", _NAN_POSITIONS),
    mentions=(acc("POSITION"),),
)
gltf_case(
    "glb-inf-position",
    "nan",
    "an infinite vertex position",
    write_view("POSITION", np.array([[0, 0, 0], [np.inf, 0, 0], [0, 1, 0]], dtype=np.float32)),
    "glb",
    mentions=(acc("POSITION"),),
)
gltf_case(
    "gltf-nan-normal",
    "nan",
    "NaN normals",
    write_view("NORMAL", np.full((3, 3), np.nan, np.float32)),
    mentions=(acc("NORMAL"),),
)
gltf_case(
    "gltf-nan-weight",
    "nan",
    "a NaN skin weight",
    write_view("WEIGHTS_0", np.array([[np.nan, 0, 0, 0]] * 3, dtype=np.float32)),
    mentions=(acc("WEIGHTS_0"),),
)
gltf_case(
    "gltf-nan-inverse-bind",
    "nan",
    "NaN in an inverse bind matrix",
    write_view("inverseBindMatrices", np.full((2, 16), np.nan, np.float32)),
    mentions=(acc("inverseBindMatrices"),),
)
gltf_case(
    "gltf-nan-token-translation",
    "nan",
    "node translation written as the token NaN",
    setter(("nodes", 1, "translation"), "@@NAN@@"),
    mentions=("JSON",),
    patch=(b'"@@NAN@@"', b"[0, NaN, 0]"),
)
gltf_case(
    "gltf-overflow-translation",
    "nan",
    "node translation 1e999 (parses as infinity)",
    setter(("nodes", 1, "translation"), "@@BIG@@"),
    mentions=("translation",),
    patch=(b'"@@BIG@@"', b"[0, 1e999, 0]"),
)
gltf_case(
    "gltf-nan-like-rotation",
    "nan",
    "node rotation of zero length",
    setter(("nodes", 1, "rotation"), [0.0, 0.0, 0.0, 0.0]),
    mentions=("rotation",),
)
gltf_case(
    "gltf-huge-matrix",
    "nan",
    "node matrix with 3e38 entries (overflow when composed)",
    setter(("nodes", 0, "matrix"), [3e38] * 16),
    mentions=("matrix",),
)
gltf_case(
    "gltf-json-nested-200k",
    "huge",
    "asset.extras nested 200,000 arrays deep (recursion bomb)",
    setter(("asset", "extras"), "@@DEEP@@"),
    mentions=("JSON",),
    patch=(b'"@@DEEP@@"', b"[" * 200_000 + b"]" * 200_000),
)

# sparse accessors (substitutions over the positions)
_SPARSE = {"indices": {"bufferView": 5, "componentType": 5123}, "values": {"bufferView": 0}}
for _name, _sparse, _mention in [
    ("huge-count", {"count": 10**12, **_SPARSE}, "sparse"),
    ("count-over-accessor", {"count": 4, **_SPARSE}, "sparse"),
    (
        "index-out-of-range",
        # uint16 at byte 2 of the inverse-bind view is the high half of float 1.0: index 16256
        {"count": 1, **_SPARSE, "indices": {"bufferView": 6, "componentType": 5123, "byteOffset": 2}},
        "sparse",
    ),
    ("not-an-object", [1, 2], "sparse"),
    ("missing-values", {"count": 1, "indices": _SPARSE["indices"]}, "values"),
    (
        "bad-index-type",
        {"count": 1, **_SPARSE, "indices": {"bufferView": 5, "componentType": 5126}},
        "componentType",
    ),
]:
    gltf_case(
        f"gltf-sparse-{_name}",
        "counts" if "huge" not in _name else "huge",
        f"POSITION sparse {_name}",
        setter(("accessors", ACCESSOR["POSITION"], "sparse"), _sparse),
        mentions=(_mention,),
    )

# cycles and broken node trees
gltf_case(
    "gltf-node-own-child",
    "cycles",
    "node 0 lists itself as a child",
    setter(("nodes", 0, "children"), [0]),
    mentions=("nodes[0]",),
)
gltf_case(
    "gltf-two-node-cycle",
    "cycles",
    "hip -> knee -> hip",
    setter(("nodes", 1, "children"), [0]),
    mentions=("nodes",),
)
gltf_case(
    "gltf-node-two-parents",
    "cycles",
    "knee is a child of hip and of body",
    setter(("nodes", 2, "children"), [1]),
    mentions=("nodes[1]",),
)
gltf_case(
    "gltf-child-out-of-range",
    "missing",
    "child index 99",
    setter(("nodes", 0, "children"), [99]),
    mentions=("children",),
)
gltf_case(
    "gltf-scene-node-out-of-range",
    "missing",
    "scene lists node 42",
    setter(("scenes", 0, "nodes"), [0, 42]),
    mentions=("scenes[0]",),
)

# missing references
for _name, _path, _value, _mention in [
    ("gltf-missing-mesh", ("nodes", 2, "mesh"), 5, "mesh"),
    ("gltf-missing-skin", ("nodes", 2, "skin"), 3, "skin"),
    ("gltf-missing-material", ("meshes", 0, "primitives", 0, "material"), 4, "material"),
    ("gltf-missing-image", ("textures", 0, "source"), 7, "source"),
    (
        "gltf-missing-texture",
        ("materials", 0, "pbrMetallicRoughness", "baseColorTexture", "index"),
        9,
        "index",
    ),
    ("gltf-missing-buffer-view", ("accessors", ACCESSOR["POSITION"], "bufferView"), 99, "bufferView"),
    ("gltf-missing-buffer", ("bufferViews", 0, "buffer"), 3, "buffer"),
    ("gltf-missing-accessor", ("meshes", 0, "primitives", 0, "attributes", "POSITION"), 42, "POSITION"),
    ("gltf-missing-joint-node", ("skins", 0, "joints"), [0, 17], "joints"),
    ("gltf-missing-scene", ("scene",), 3, "scene"),
    ("gltf-missing-bin-file", ("buffers", 0, "uri"), "nothere.bin", "buffers[0].uri"),
    ("gltf-missing-image-file", ("images", 0, "uri"), "nothere.png", "images[0].uri"),
]:
    gltf_case(
        _name,
        "missing",
        f"{'.'.join(map(str, _path))} = {_value!r}",
        setter(_path, _value),
        mentions=(_mention,),
    )
gltf_case(
    "gltf-no-position",
    "missing",
    "a primitive without POSITION",
    lambda doc, blob, folder: doc["meshes"][0]["primitives"][0]["attributes"].pop("POSITION"),
    mentions=("POSITION",),
)

# URIs that leave the folder
for _field, _tag in ((("buffers", 0, "uri"), "buffer"), (("images", 0, "uri"), "image")):
    for _name, _target in [
        ("dotdot", lambda f: "../secret.txt"),
        ("percent-dotdot", lambda f: "%2e%2e/secret.txt"),
        ("absolute", lambda f: str(f.parent / "secret.txt")),
        ("file-scheme", lambda f: (f.parent / "secret.txt").as_uri()),
        ("http", lambda f: "http://127.0.0.1:9/secret.bin"),
        ("etc-passwd", lambda f: "../../../../../../../../etc/passwd"),
        ("backslash", lambda f: "..\\secret.txt"),
    ]:
        gltf_case(
            f"gltf-{_tag}-uri-{_name}",
            "uris",
            f"{_tag} uri {_name} outside the model's folder",
            _uri_to(_target, _field),
            mentions=(".".join(map(str, _field)).replace(".0.", "[0]."),),
        )
gltf_case(
    "gltf-buffer-uri-symlink-out",
    "uris",
    "buffer uri is a symlink in the folder to ../secret.txt",
    _symlink_out,
    mentions=("buffers[0].uri",),
)
gltf_case(
    "gltf-data-uri-bad-base64",
    "uris",
    "data URI with invalid base64",
    setter(("buffers", 0, "uri"), "data:application/octet-stream;base64,@@@not base64@@@"),
    mentions=("buffers[0].uri",),
)
gltf_case(
    "gltf-data-uri-not-base64",
    "uris",
    "data URI without ;base64",
    setter(("buffers", 0, "uri"), "data:application/octet-stream,AAAA"),
    mentions=("buffers[0].uri",),
)
gltf_case(
    "gltf-uri-not-string",
    "uris",
    "buffer uri is a number",
    setter(("buffers", 0, "uri"), 7),
    mentions=("buffers[0].uri",),
)
gltf_case(
    "gltf-data-uri-short",
    "counts",
    "buffers[0].byteLength 4096 but the data URI decodes to 304 bytes",
    setter(("buffers", 0, "byteLength"), 4096),
    "embedded",
    mentions=("buffers[0]",),
)

# odd but survivable documents, and values that overflow to infinity
gltf_bytes_case(
    "gltf-color-overflow",
    "nan",
    "baseColorFactor [1e999, 0, 0, 1] (parses as infinity)",
    replace_once(b"1.0,\n     0.8,", b"1e999,\n     0.8,"),
    mentions=("baseColorFactor",),
)
gltf_case(
    "gltf-color-out-of-range",
    "nan",
    "baseColorFactor [7, -2, 0, 1]",
    setter(("materials", 0, "pbrMetallicRoughness", "baseColorFactor"), [7.0, -2.0, 0.0, 1.0]),
    expect=EITHER,
)
gltf_bytes_case(
    "gltf-asset-only",
    "missing",
    "a document with nothing but its asset object",
    raw_json('{"asset": {"version": "2.0"}}'),
    expect=EITHER,
)
gltf_case(
    "gltf-no-primitives",
    "missing",
    "a mesh with an empty primitives array",
    setter(("meshes", 0, "primitives"), []),
    expect=EITHER,
)
gltf_case("gltf-negative-scene", "missing", "scene -1", setter(("scene",), -1), mentions=("scene",))
gltf_case(
    "gltf-lines-primitive",
    "counts",
    "the primitive drawn as lines (mode 1)",
    setter(("meshes", 0, "primitives", 0, "mode"), 1),
    expect=EITHER,
)


def _many_nodes(count: int, chain: bool) -> GltfEdit:
    """An edit adding ``count`` empty nodes under the knee: siblings, or a chain, each a child of the last."""

    def edit(doc: dict, blob: bytearray, folder: Path) -> None:
        first = len(doc["nodes"])
        extra = [{"name": f"n{k}"} for k in range(count)]
        if chain:
            for k in range(count - 1):
                extra[k]["children"] = [first + k + 1]
            doc["nodes"][1]["children"] = [first]
        else:
            doc["nodes"][1]["children"] = list(range(first, first + count))
        doc["nodes"] += extra

    return edit


gltf_case(
    "gltf-10000-sibling-nodes",
    "huge",
    "10,000 empty sibling nodes (a 0.3 MB file)",
    _many_nodes(10_000, False),
    expect=EITHER,
)
gltf_case(
    "gltf-10000-node-chain",
    "huge",
    "a chain of 10,000 nested empty nodes",
    _many_nodes(10_000, True),
    expect=EITHER,
)


# -- COLLADA -----------------------------------------------------------------------------------------------


def dae_case(
    name: str,
    group: str,
    what: str,
    edit: Callable[[str, Path], str | bytes],
    expect: str = REFUSE,
    mentions: tuple[str, ...] = (),
) -> None:
    """A case made by editing the valid COLLADA text (``edit(text, model folder)``)."""

    def build(root: Path) -> Path:
        folder = model_folder(root)
        return write_collada(folder, edit(collada_text(), folder))

    _add(name, group, what, build, expect, mentions)


def dae_replace(
    name: str,
    group: str,
    what: str,
    old: str,
    new: str,
    mentions: tuple[str, ...] = (),
    expect: str = REFUSE,
    also: tuple[str, str] | None = None,
) -> None:
    """A case replacing one unique piece of the valid COLLADA text (and ``also = (old, new)`` after it)."""

    def edit(text: str, folder: Path) -> str:
        for a, b in (old, new), *([also] if also else []):
            assert text.count(a) == 1, a
            text = text.replace(a, b)
        return text

    dae_case(name, group, what, edit, expect, mentions)


def with_doctype(
    internal_subset: str, body_edit: Callable[[str], str] = lambda t: t, external: str = ""
) -> Callable[[str, Path], str]:
    """An edit that adds a DOCTYPE (``{secret}`` in it becomes the secret file's path)."""

    def edit(text: str, folder: Path) -> str:
        subset = internal_subset.replace("{secret}", str(folder.parent / "secret.txt"))
        ext = external.replace("{secret}", str(folder.parent / "secret.txt"))
        doctype = f"<!DOCTYPE COLLADA{ext}" + (f" [\n{subset}\n]" if subset else "") + ">\n"
        head, rest = text.split("\n", 1)
        return head + "\n" + doctype + body_edit(rest)

    return edit


_POS = '<float_array id="tri-positions-array" count="9">0 0 0 1 0 0 0 1 0</float_array>'
_WEIGHTS = '<float_array id="tri-skin-weights-array" count="3">1 0.5 0.5</float_array>'
_P = "<p>0 0 0 1 0 1 2 0 2</p>"
_V = "<v>0 0 0 1 1 2 1 0</v>"
_POS_ACCESSOR = '<accessor source="#tri-positions-array" count="3" stride="3">'
_IMAGE = "<init_from>skin.png</init_from>"


def _positions(values: str, count: int = 9) -> str:
    return f'<float_array id="tri-positions-array" count="{count}">{values}</float_array>'


# truncated and not COLLADA
for _fraction in (10, 50, 90):
    dae_case(
        f"dae-truncated-{_fraction}pc",
        "truncated",
        f"document cut at {_fraction} %",
        lambda t, f, _k=_fraction: t.encode()[: len(t.encode()) * _k // 100],
        mentions=("XML",),
    )
dae_case(
    "dae-truncated-last-byte",
    "truncated",
    "final '>' missing",
    lambda t, f: t.rstrip()[:-1],
    mentions=("XML",),
)
dae_case("dae-empty", "truncated", "zero-byte file", lambda t, f: b"", mentions=("XML",))
dae_case(
    "dae-declaration-only",
    "truncated",
    "only the XML declaration",
    lambda t, f: '<?xml version="1.0"?>\n',
    mentions=("XML",),
)
dae_case(
    "dae-garbage",
    "truncated",
    "random binary bytes",
    lambda t, f: np.random.default_rng(2).bytes(4096),
    mentions=("XML",),
)
dae_case(
    "dae-wrong-root",
    "truncated",
    "well-formed XML whose root is <html>",
    lambda t, f: "<html><body>not a model</body></html>",
    mentions=("html",),
)
dae_case(
    "dae-no-namespace",
    "truncated",
    "COLLADA root without the COLLADA namespace",
    lambda t, f: t.replace(' xmlns="http://www.collada.org/2005/11/COLLADASchema"', ""),
    expect=EITHER,
)
dae_case(
    "dae-unclosed-element",
    "truncated",
    "</mesh> missing",
    lambda t, f: t.replace("</mesh>", ""),
    mentions=("XML",),
)

# wrong counts
dae_replace(
    "dae-float-count-too-big",
    "counts",
    "float_array count 12 with 9 values",
    _POS,
    _positions("0 0 0 1 0 0 0 1 0", 12),
    mentions=("float_array",),
)
dae_replace(
    "dae-float-count-too-small",
    "counts",
    "float_array count 6 with 9 values",
    _POS,
    _positions("0 0 0 1 0 0 0 1 0", 6),
    mentions=("float_array",),
)
dae_replace(
    "dae-accessor-past-array",
    "counts",
    "accessor count 4 over a 9-float array",
    _POS_ACCESSOR,
    _POS_ACCESSOR.replace('count="3"', 'count="4"'),
    mentions=("accessor",),
)
dae_replace(
    "dae-accessor-stride-zero",
    "counts",
    "accessor stride 0",
    _POS_ACCESSOR,
    _POS_ACCESSOR.replace('stride="3"', 'stride="0"'),
    mentions=("stride",),
)
dae_replace(
    "dae-triangles-count-too-big",
    "counts",
    "<triangles count=2> with one triangle of indices",
    '<triangles material="skin-symbol" count="1">',
    '<triangles material="skin-symbol" count="2">',
    mentions=("triangles",),
)
dae_replace(
    "dae-p-index-out-of-range",
    "counts",
    "vertex index 9 of 3",
    _P,
    "<p>0 0 0 1 0 1 9 0 2</p>",
    mentions=("p",),
)
dae_replace(
    "dae-p-negative-index", "counts", "vertex index -1", _P, "<p>0 0 0 1 0 1 -1 0 2</p>", mentions=("p",)
)
dae_replace(
    "dae-p-not-a-multiple",
    "counts",
    "<p> length not a multiple of the 3 inputs",
    _P,
    "<p>0 0 0 1 0 1 2 0</p>",
    mentions=("p",),
)
dae_replace("dae-p-not-integers", "counts", "<p> holds 'x'", _P, "<p>0 0 0 1 0 1 x 0 2</p>", mentions=("p",))
dae_replace(
    "dae-float-not-a-number",
    "counts",
    "float_array holds 'zero'",
    _POS,
    _positions("0 0 zero 1 0 0 0 1 0"),
    mentions=("float_array",),
)
dae_replace(
    "dae-vcount-sum-wrong",
    "counts",
    "vcount sums to 5, <v> has 4 pairs",
    "<vcount>1 2 1</vcount>",
    "<vcount>1 2 2</vcount>",
    mentions=("v",),
)
dae_replace(
    "dae-vcount-too-short",
    "counts",
    "vcount for 2 of 3 vertices",
    "<vcount>1 2 1</vcount>",
    "<vcount>1 2</vcount>",
    mentions=("vcount",),
)
dae_replace(
    "dae-vertex-weights-count",
    "counts",
    "vertex_weights count 4 for 3 vertices",
    '<vertex_weights count="3">',
    '<vertex_weights count="4">',
    mentions=("vertex_weights",),
)
dae_replace(
    "dae-weight-index-out-of-range",
    "counts",
    "weight index 7 of 3",
    _V,
    "<v>0 0 0 1 1 2 1 7</v>",
    mentions=("v",),
)
dae_replace(
    "dae-joint-index-out-of-range",
    "counts",
    "joint index 5 of 2",
    _V,
    "<v>0 0 0 1 5 2 1 0</v>",
    mentions=("v",),
)
dae_replace(
    "dae-name-array-count",
    "counts",
    "Name_array count 3 with 2 names",
    '<Name_array id="tri-skin-joints-array" count="2">',
    '<Name_array id="tri-skin-joints-array" count="3">',
    mentions=("Name_array",),
)
dae_replace(
    "dae-inverse-binds-too-few",
    "counts",
    "16 floats (one matrix) for 2 joints",
    '<float_array id="tri-skin-binds-array" count="32">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 ',
    '<float_array id="tri-skin-binds-array" count="16">',
    mentions=("binds",),
)
dae_replace(
    "dae-matrix-15-values",
    "counts",
    "node <matrix> with 15 numbers",
    '<matrix sid="transform">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>\n        <node id="knee"',
    '<matrix sid="transform">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0</matrix>\n        <node id="knee"',
    mentions=("matrix",),
)
dae_replace(
    "dae-negative-weight",
    "nan",
    "weights -1 and 2",
    _WEIGHTS,
    '<float_array id="tri-skin-weights-array" count="3">1 -1 2</float_array>',
    mentions=("weight",),
)
dae_replace(
    "dae-zero-weights",
    "nan",
    "every weight 0",
    _WEIGHTS,
    '<float_array id="tri-skin-weights-array" count="3">0 0 0</float_array>',
    expect=EITHER,
)

# huge declared counts
dae_replace(
    "dae-huge-float-count",
    "huge",
    "float_array count 999999999999",
    _POS,
    _positions("0 0 0 1 0 0 0 1 0", 999_999_999_999),
    mentions=("float_array",),
)
dae_replace(
    "dae-huge-accessor-count",
    "huge",
    "accessor count 10^12",
    _POS_ACCESSOR,
    _POS_ACCESSOR.replace('count="3"', 'count="1000000000000"'),
    mentions=("accessor",),
)
dae_replace(
    "dae-huge-accessor-stride",
    "huge",
    "accessor stride 10^9",
    _POS_ACCESSOR,
    _POS_ACCESSOR.replace('stride="3"', 'stride="1000000000"'),
    mentions=("accessor",),
)
dae_replace(
    "dae-huge-triangles-count",
    "huge",
    "<triangles count=10^9>",
    '<triangles material="skin-symbol" count="1">',
    '<triangles material="skin-symbol" count="1000000000">',
    mentions=("triangles",),
)
dae_replace(
    "dae-huge-vcount",
    "huge",
    "one vertex with 10^9 influences",
    "<vcount>1 2 1</vcount>",
    "<vcount>1 1000000000 1</vcount>",
    mentions=("v",),
)
dae_replace(
    "dae-huge-vertex-weights-count",
    "huge",
    "vertex_weights count 10^12",
    '<vertex_weights count="3">',
    '<vertex_weights count="1000000000000">',
    mentions=("vertex_weights",),
)
dae_replace(
    "dae-huge-name-count",
    "huge",
    "Name_array count 2^62",
    '<Name_array id="tri-skin-joints-array" count="2">',
    f'<Name_array id="tri-skin-joints-array" count="{2**62}">',
    mentions=("Name_array",),
)
dae_replace(
    "dae-negative-count",
    "counts",
    "float_array count -9",
    _POS,
    _positions("0 0 0 1 0 0 0 1 0", -9),
    mentions=("count",),
)
dae_replace(
    "dae-polylist-huge-vcount",
    "huge",
    "a polylist polygon of 10^9 vertices",
    '<triangles material="skin-symbol" count="1">',
    '<polylist material="skin-symbol" count="1"><vcount>1000000000</vcount>',
    mentions=("corners",),
    also=("</triangles>", "</polylist>"),
)

# NaN and infinity
for _name, _values in (
    ("nan", "0 0 0 nan 0 0 0 1 0"),
    ("inf", "0 0 0 1 0 0 0 INF 0"),
    ("overflow", "0 0 0 1e999 0 0 0 1 0"),
):
    dae_replace(
        f"dae-{_name}-position",
        "nan",
        f"positions hold {_values.split()[3]}",
        _POS,
        _positions(_values),
        mentions=("float_array",),
    )
dae_replace(
    "dae-nan-weight",
    "nan",
    "a NaN weight",
    _WEIGHTS,
    '<float_array id="tri-skin-weights-array" count="3">1 NaN 0.5</float_array>',
    mentions=("weights",),
)
dae_replace(
    "dae-nan-bind-shape",
    "nan",
    "NaN in bind_shape_matrix",
    "<bind_shape_matrix>1 0 0 0",
    "<bind_shape_matrix>nan 0 0 0",
    mentions=("bind_shape_matrix",),
)
dae_replace(
    "dae-inf-node-matrix",
    "nan",
    "inf in the knee's matrix",
    "0 1 0 1 0 0 1 0 0 0 0 1</matrix>",
    "0 1 0 inf 0 0 1 0 0 0 0 1</matrix>",
    mentions=("matrix",),
)
dae_replace(
    "dae-nan-inverse-bind",
    "nan",
    "NaN in an inverse bind matrix",
    'count="32">1 0 0 0',
    'count="32">nan 0 0 0',
    mentions=("binds",),
)
dae_replace(
    "dae-unit-nan",
    "nan",
    '<unit meter="nan">',
    '<unit name="meter" meter="1"/>',
    '<unit name="meter" meter="nan"/>',
    mentions=("unit",),
)
dae_replace(
    "dae-unit-zero",
    "nan",
    '<unit meter="0">',
    '<unit name="meter" meter="1"/>',
    '<unit name="meter" meter="0"/>',
    mentions=("unit",),
)
dae_replace(
    "dae-unit-negative",
    "nan",
    '<unit meter="-1">',
    '<unit name="meter" meter="1"/>',
    '<unit name="meter" meter="-1"/>',
    mentions=("unit",),
)
dae_replace(
    "dae-bad-up-axis",
    "counts",
    "<up_axis>W_UP</up_axis>",
    "<up_axis>Y_UP</up_axis>",
    "<up_axis>W_UP</up_axis>",
    mentions=("up_axis",),
)

# odd but survivable documents, other primitives, overflowing numbers, encodings
dae_replace(
    "dae-nan-color",
    "nan",
    "a diffuse <color> of nan 0 0 1",
    '<diffuse><texture texture="skin-sampler" texcoord="UVMap"/></diffuse>',
    "<diffuse><color>nan 0 0 1</color></diffuse>",
    mentions=("color",),
)
dae_replace(
    "dae-color-out-of-range",
    "nan",
    "a diffuse <color> of 7 -2 0 1",
    '<diffuse><texture texture="skin-sampler" texcoord="UVMap"/></diffuse>',
    "<diffuse><color>7 -2 0 1</color></diffuse>",
    expect=EITHER,
)
dae_replace(
    "dae-p-index-overflow",
    "huge",
    "vertex index 99999999999999999999 (beyond int64)",
    _P,
    "<p>0 0 0 1 0 1 99999999999999999999 0 2</p>",
    mentions=("p",),
)
dae_replace(
    "dae-lines-primitive",
    "counts",
    "the triangle given as <lines>",
    '<triangles material="skin-symbol" count="1">',
    '<lines material="skin-symbol" count="1">',
    also=("</triangles>", "</lines>"),
    expect=EITHER,
)
dae_replace(
    "dae-tristrips-primitive",
    "counts",
    "the triangle given as <tristrips>",
    '<triangles material="skin-symbol" count="1">',
    '<tristrips material="skin-symbol" count="1">',
    also=("</triangles>", "</tristrips>"),
    expect=EITHER,
)
dae_replace(
    "dae-polygons-with-hole",
    "counts",
    "a <polygons> polygon with a <ph> hole",
    '<triangles material="skin-symbol" count="1">',
    '<polygons material="skin-symbol" count="1">',
    also=(
        _P + "\n        </triangles>",
        "<ph><p>0 0 0 1 0 1 2 0 2</p><h>0 0 0 1 0 1</h></ph>\n        </polygons>",
    ),
    expect=EITHER,
)
dae_replace(
    "dae-morph-controller",
    "counts",
    "a <morph> controller instead of a <skin>",
    '<skin source="#tri-mesh">',
    '<morph source="#tri-mesh" method="NORMALIZED">',
    also=("</skin>", "</morph>"),
    expect=EITHER,
)
dae_replace(
    "dae-external-instance-node",
    "missing",
    '<instance_node url="other.dae#n"> (another document)',
    '<node id="body" name="body" type="NODE">',
    '<node id="body" name="body" type="NODE"><instance_node url="other.dae#n"/>',
    mentions=("other.dae",),
)
dae_case(
    "dae-utf16-declared-utf8-bytes",
    "truncated",
    "declares encoding UTF-16 but is UTF-8",
    lambda t, f: t.replace('encoding="utf-8"', 'encoding="UTF-16"'),
    mentions=("XML",),
)
dae_case(
    "dae-latin1-name",
    "truncated",
    "a Latin-1 byte in a UTF-8 document",
    lambda t, f: t.encode().replace(b'name="knee"', b'name="kn\xe9e"'),
    mentions=("XML",),
)

# many nodes
dae_replace(
    "dae-20000-sibling-nodes",
    "huge",
    "20,000 empty sibling nodes (a 0.6 MB file)",
    '<node id="body" name="body" type="NODE">',
    "".join(f'<node id="s{k}" name="s{k}"/>' for k in range(20_000))
    + '<node id="body" name="body" type="NODE">',
    expect=EITHER,
)
dae_replace(
    "dae-300-nested-nodes",
    "huge",
    "nodes nested 300 deep (libxml2's default depth limit is 256)",
    '<node id="body" name="body" type="NODE">',
    '<node name="deep">' * 300 + "</node>" * 300 + '<node id="body" name="body" type="NODE">',
    expect=EITHER,
)

# cycles
dae_replace(
    "dae-instance-node-cycle",
    "cycles",
    "the knee instantiates its own ancestor hip",
    '<node id="knee" name="knee" sid="knee" type="JOINT">',
    '<node id="knee" name="knee" sid="knee" type="JOINT"><instance_node url="#hip"/>',
    mentions=("instance_node",),
)
dae_replace(
    "dae-library-nodes-cycle",
    "cycles",
    "library node a instantiates b, b instantiates a",
    "<library_visual_scenes>",
    '<library_nodes><node id="a"><instance_node url="#b"/></node><node id="b"><instance_node url="#a"/>'
    "</node></library_nodes>\n  <library_visual_scenes>",
    mentions=("instance_node",),
    also=(
        '<node id="body" name="body" type="NODE">',
        '<node id="body" name="body" type="NODE"><instance_node url="#a"/>',
    ),
)
dae_replace(
    "dae-controller-skins-itself",
    "cycles",
    "skin source is its own controller",
    '<skin source="#tri-mesh">',
    '<skin source="#tri-skin">',
    mentions=("skin",),
)
dae_replace(
    "dae-duplicate-ids",
    "cycles",
    "two elements with id 'hip'",
    '<node id="knee"',
    '<node id="hip"',
    mentions=("hip",),
)

# missing references
for _name, _old, _new, _mention in [
    (
        "controller",
        '<instance_controller url="#tri-skin">',
        '<instance_controller url="#nope">',
        "instance_controller",
    ),
    ("skin-source", '<skin source="#tri-mesh">', '<skin source="#nope">', "skin"),
    (
        "input-source",
        '<input semantic="NORMAL" source="#tri-normals" offset="1"/>',
        '<input semantic="NORMAL" source="#nope" offset="1"/>',
        "input",
    ),
    ("accessor-source", _POS_ACCESSOR, _POS_ACCESSOR.replace("#tri-positions-array", "#nope"), "accessor"),
    (
        "visual-scene",
        '<instance_visual_scene url="#scene"/>',
        '<instance_visual_scene url="#nope"/>',
        "instance_visual_scene",
    ),
    ("effect", '<instance_effect url="#skin-effect"/>', '<instance_effect url="#nope"/>', "instance_effect"),
    ("joint-name", ">hip knee</Name_array>", ">hip ankle</Name_array>", "ankle"),
    (
        "vertices-position",
        '<vertices id="tri-vertices"><input semantic="POSITION" source="#tri-positions"/>',
        '<vertices id="tri-vertices">',
        "vertices",
    ),
    (
        "other-document",
        '<instance_controller url="#tri-skin">',
        '<instance_controller url="other.dae#tri-skin">',
        "other.dae",
    ),
]:
    dae_replace(
        f"dae-missing-{_name}",
        "missing",
        f"reference {_new.strip()[:60]!r} resolves to nothing",
        _old,
        _new,
        mentions=(_mention,),
    )
dae_replace(
    "dae-missing-material",
    "missing",
    "instance_material target '#nope' names nothing (as in cube_emptyTags.dae): the default material",
    'target="#skin-material"',
    'target="#nope"',
    expect=LOAD_SAFELY,
)
dae_replace(
    "dae-dangling-skeleton",
    "missing",
    "<skeleton>#nope</skeleton> names nothing (as MakeHuman writes #HipsSkeleton): joints found in the scene",
    "<skeleton>#hip</skeleton>",
    "<skeleton>#nope</skeleton>",
    expect=LOAD_SAFELY,
)
dae_replace(
    "dae-no-scene-element",
    "missing",
    "no <scene> (which visual scene to use is not said)",
    '<scene><instance_visual_scene url="#scene"/></scene>',
    "",
    expect=EITHER,
)

# external entities, entity bombs, DTDs, XInclude
_XXE_BODY = "&xxe;"
dae_case(
    "dae-xxe-secret-in-name",
    "entities",
    "SYSTEM entity of ../secret.txt used as a node name",
    with_doctype(
        '<!ENTITY xxe SYSTEM "file://{secret}">',
        lambda t: t.replace('name="hip" sid="hip"', f'name="{_XXE_BODY}" sid="hip"'),
    ),
    mentions=("entit",),
)
dae_case(
    "dae-xxe-secret-in-floats",
    "entities",
    "SYSTEM entity of ../secret.txt inside a float_array",
    with_doctype(
        '<!ENTITY xxe SYSTEM "{secret}">',
        lambda t: t.replace(">0 0 1</float_array>", f">0 0 1 {_XXE_BODY}</float_array>"),
    ),
    mentions=("entit",),
)
dae_case(
    "dae-xxe-etc-passwd",
    "entities",
    "SYSTEM entity of /etc/passwd in authoring_tool",
    with_doctype(
        '<!ENTITY xxe SYSTEM "file:///etc/passwd">',
        lambda t: t.replace("pyglet-gait robustness corpus", _XXE_BODY),
    ),
    mentions=("entit",),
)
dae_case(
    "dae-xxe-http",
    "entities",
    "SYSTEM entity fetched over http",
    with_doctype(
        '<!ENTITY xxe SYSTEM "http://127.0.0.1:9/x">',
        lambda t: t.replace("pyglet-gait robustness corpus", _XXE_BODY),
    ),
    mentions=("entit",),
)
dae_case(
    "dae-parameter-entity",
    "entities",
    "external parameter entity %ext; in the internal subset",
    with_doctype('<!ENTITY % ext SYSTEM "file://{secret}"> %ext;'),
    mentions=("entit",),
)
_LAUGHS = "\n".join(
    ['<!ENTITY lol0 "lol">'] + [f'<!ENTITY lol{k} "{f"&lol{k - 1};" * 10}">' for k in range(1, 10)]
)
dae_case(
    "dae-billion-laughs",
    "entities",
    "10^9-fold entity expansion in authoring_tool",
    with_doctype(_LAUGHS, lambda t: t.replace("pyglet-gait robustness corpus", "&lol9;")),
    mentions=("entit",),
)
dae_case(
    "dae-quadratic-blowup",
    "entities",
    "one 50 kB entity referenced 20,000 times",
    with_doctype(
        f'<!ENTITY big "{"x" * 50_000}">',
        lambda t: t.replace("pyglet-gait robustness corpus", "&big;" * 20_000),
    ),
    mentions=("entit",),
)
dae_case(
    "dae-entities-declared-unused",
    "entities",
    "an internal entity declared but never used",
    with_doctype('<!ENTITY harmless "x">'),
    mentions=("entit",),
)
dae_case(
    "dae-external-dtd-entity",
    "entities",
    "an external DTD (the secret file) and an entity it would define",
    with_doctype(
        "",
        lambda t: t.replace(">0 0 1</float_array>", f">0 0 1 {_XXE_BODY}</float_array>"),
        external=' SYSTEM "file://{secret}"',
    ),
    mentions=("float_array",),
)
dae_case(
    "dae-external-dtd-http",
    "entities",
    "an external DTD over http, nothing used from it",
    with_doctype("", external=' SYSTEM "http://127.0.0.1:9/collada.dtd"'),
    expect=LOAD_SAFELY,
)
dae_case(
    "dae-xinclude-secret",
    "entities",
    "an XInclude of ../secret.txt as text in authoring_tool",
    lambda t, f: t.replace(
        "<authoring_tool>pyglet-gait robustness corpus</authoring_tool>",
        '<authoring_tool><xi:include xmlns:xi="http://www.w3.org/2001/XInclude" '
        'href="../secret.txt" parse="text"/></authoring_tool>',
    ),
    expect=LOAD_SAFELY,
)

# URIs that leave the folder (texture images)
for _name, _target in [
    ("dotdot", lambda f: "../secret.txt"),
    ("percent-dotdot", lambda f: "%2E%2E/secret.txt"),
    ("absolute", lambda f: str(f.parent / "secret.txt")),
    ("file-scheme", lambda f: (f.parent / "secret.txt").as_uri()),
    ("etc-passwd", lambda f: "../../../../../../../../etc/passwd"),
]:
    dae_case(
        f"dae-image-uri-{_name}",
        "uris",
        f"texture init_from {_name} outside the model's folder",
        lambda t, f, _t=_target: t.replace(_IMAGE, f"<init_from>{_t(f)}</init_from>"),
        mentions=("image",),
    )
dae_case(
    "dae-image-uri-http",
    "uris",
    "texture init_from an http URL (must not be fetched)",
    lambda t, f: t.replace(_IMAGE, "<init_from>http://127.0.0.1:9/skin.png</init_from>"),
    expect=EITHER,
)


def _symlink_image(text: str, folder: Path) -> str:
    folder.mkdir(parents=True, exist_ok=True)
    os.symlink(folder.parent / "secret.txt", folder / "link.png")
    return text.replace(_IMAGE, "<init_from>link.png</init_from>")


dae_case(
    "dae-image-uri-symlink-out",
    "uris",
    "texture is a symlink in the folder to ../secret.txt",
    _symlink_image,
    mentions=("image",),
)


# -- zipped COLLADA (.zae) ---------------------------------------------------------------------------------


def zae_case(
    name: str,
    group: str,
    what: str,
    entries: Callable[[], dict[str, bytes]],
    mangle: Callable[[bytes], bytes] | None = None,
    mentions: tuple[str, ...] = (),
    compression: int = zipfile.ZIP_DEFLATED,
) -> None:
    """A case made from archive members (and optionally mangled archive bytes)."""

    def build(root: Path) -> Path:
        path = write_zae(model_folder(root), entries(), compression=compression)
        if mangle is not None:
            path.write_bytes(mangle(path.read_bytes()))
        return path

    _add(name, group, what, build, mentions=mentions)


def _with(**changes: bytes) -> Callable[[], dict[str, bytes]]:
    def entries() -> dict[str, bytes]:
        e = zae_entries()
        for k, v in changes.items():
            e[k.replace("__", ".")] = v
        return e

    return entries


def _manifest(root_name: str) -> bytes:
    return f'<?xml version="1.0"?><dae_root>{root_name}</dae_root>'.encode()


zae_case(
    "zae-truncated",
    "truncated",
    "archive cut in the middle",
    zae_entries,
    lambda d: d[: len(d) // 2],
    mentions=("zip",),
)
zae_case("zae-empty-file", "truncated", "zero-byte .zae", zae_entries, lambda d: b"", mentions=("zip",))
zae_case(
    "zae-no-document",
    "missing",
    "archive with only a PNG",
    lambda: {"skin.png": PNG_BYTES},
    mentions=(".dae",),
)
zae_case(
    "zae-manifest-missing-member",
    "missing",
    "manifest names a member that is not there",
    _with(manifest__xml=_manifest("nothere.dae")),
    mentions=("nothere.dae",),
)
zae_case(
    "zae-manifest-dotdot",
    "uris",
    "manifest dae_root ../secret.txt",
    _with(manifest__xml=_manifest("../x.dae")),
    mentions=("x.dae",),
)
zae_case(
    "zae-manifest-absolute",
    "uris",
    "manifest dae_root /etc/passwd",
    _with(manifest__xml=_manifest("/etc/passwd")),
    mentions=("passwd",),
)
zae_case(
    "zae-manifest-xxe",
    "entities",
    "manifest with an external entity",
    _with(
        manifest__xml=b'<?xml version="1.0"?><!DOCTYPE d [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
        b"<dae_root>&x;</dae_root>"
    ),
    mentions=("entit",),
)
zae_case(
    "zae-member-dotdot",
    "uris",
    "the document stored as ../model.dae (zip slip)",
    lambda: {"manifest.xml": _manifest("../model.dae"), "../model.dae": collada_text().encode()},
    mentions=("model.dae",),
)
zae_case(
    "zae-document-truncated",
    "truncated",
    "the archived document cut in half",
    _with(model__dae=collada_text().encode()[:1500]),
    mentions=("XML",),
)
zae_case(
    "zae-image-dotdot",
    "uris",
    "archived document's texture ../secret.txt",
    _with(model__dae=collada_text().replace(_IMAGE, "<init_from>../secret.txt</init_from>").encode()),
    mentions=("image",),
)


def _zae_with_padding(root: Path, blocks: int, block: bytes) -> Path:
    """A .zae whose document has ``blocks`` copies of ``block`` (whitespace) inside <COLLADA>."""
    folder = model_folder(root)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "model.zae"
    head, tail = collada_text().encode().split(b"<asset>", 1)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        zf.writestr("manifest.xml", _manifest("model.dae"))
        with zf.open("model.dae", "w", force_zip64=True) as member:
            member.write(head)
            for _ in range(blocks):
                member.write(block)
            member.write(b"<asset>" + tail)
    return path


def _sparse_whitespace(mebibytes: int) -> bytes:
    """Spaces with 2 % zeros at random: deflates only about 18-fold, so no ratio check catches it."""
    rng = np.random.default_rng(0)
    return np.where(rng.random(mebibytes << 20) < 0.02, ord("0"), ord(" ")).astype(np.uint8).tobytes()


for _mib in (16, 600):
    _add(
        f"zae-zip-bomb-{_mib}mib",
        "huge",
        f"document inflates ~220-fold to {_mib} MiB of spaces",
        lambda root, _m=_mib: _zae_with_padding(root, _m, b" " * (1 << 20)),
        mentions=("model.dae",),
    )
_add(
    "zae-large-member-low-ratio",
    "huge",
    "10.7 MiB archive, document inflates 18-fold to 192 MiB",
    lambda root: _zae_with_padding(root, 12, _sparse_whitespace(16)),
    mentions=("model.zae",),
)


def _declared_size_lie(data: bytes) -> bytes:
    """Patch the central directory's uncompressed size of every member to 4 GiB - 1 (a lying header)."""
    out = bytearray(data)
    at = out.find(b"PK\x01\x02")
    while at >= 0:
        struct.pack_into("<I", out, at + 24, 0xFFFFFFFF - 1)
        at = out.find(b"PK\x01\x02", at + 4)
    return bytes(out)


zae_case(
    "zae-declared-size-lie",
    "huge",
    "central directory claims 4 GiB members",
    zae_entries,
    _declared_size_lie,
    mentions=("zip",),
)


def _flip_document_byte(data: bytes) -> bytes:
    """Corrupt one byte of the (stored, uncompressed) document so its CRC no longer matches."""
    at = data.index(b"<COLLADA") + 1
    return data[:at] + bytes([data[at] ^ 0x20]) + data[at + 1 :]


def _patch_member_headers(local_offset: int, central_offset: int, value: int) -> Callable[[bytes], bytes]:
    """A mangler setting one uint16 field in every local and central zip header (flags, method, ...)."""

    def mangle(data: bytes) -> bytes:
        out = bytearray(data)
        for signature, offset in ((b"PK\x03\x04", local_offset), (b"PK\x01\x02", central_offset)):
            at = out.find(signature)
            while at >= 0:
                struct.pack_into("<H", out, at + offset, value)
                at = out.find(signature, at + 4)
        return bytes(out)

    return mangle


def _corrupt_deflate(data: bytes) -> bytes:
    """Flip one bit inside the document's deflate stream (found by the fuzzer: byte 25 % into the archive)."""
    at = len(data) // 4
    return data[:at] + bytes([data[at] ^ 1]) + data[at + 1 :]


zae_case(
    "zae-corrupt-deflate-data",
    "truncated",
    "one flipped bit in the document's compressed data",
    zae_entries,
    _corrupt_deflate,
    mentions=("model.dae",),
)
zae_case(
    "zae-encrypted-member",
    "truncated",
    "members flagged as encrypted (needs a password)",
    zae_entries,
    _patch_member_headers(6, 8, 1),
    mentions=("zip",),
)
zae_case(
    "zae-unknown-compression",
    "truncated",
    "members compressed with method 99 (AES, unsupported)",
    zae_entries,
    _patch_member_headers(8, 10, 99),
    mentions=("zip",),
)
zae_case(
    "zae-crc-wrong",
    "truncated",
    "archived document with a corrupted byte (CRC mismatch)",
    zae_entries,
    _flip_document_byte,
    mentions=("zip",),
    compression=zipfile.ZIP_STORED,
)
