"""Issue 9, property-based fuzzing of both loaders (hypothesis), for a bounded number of examples.

Each example mutates a valid seed model (bytes, JSON fields or XML elements),
writes it to a fresh folder and loads it. Whatever the mutation, the load must
end in a ``ModelLoadError`` naming the file, or in a model that keeps the data
contract and carries nothing from outside its folder; within the time and
memory bounds of :mod:`tests.robustness.loader_limits`.

Examples per test: ``FUZZ_EXAMPLES`` (default 40); the run is derandomised, so
it is reproducible; ``FUZZ_EXAMPLES=2000 pytest tests/robustness/test_loader_fuzz.py``
searches longer.
"""

from __future__ import annotations

import copy
import os
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

from tests.robustness import model_files as seeds
from tests.robustness.loader_corpus import EITHER, CorpusCase
from tests.robustness.loader_limits import TIME_LIMIT_S, run_loader
from tests.robustness.verdict import case_problems

FUZZ = settings(
    max_examples=int(os.environ.get("FUZZ_EXAMPLES", "40")),
    deadline=4 * TIME_LIMIT_S * 1000,  # two loads (timed + traced) per example, each within the limit
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
FUZZED = CorpusCase("fuzzed", "fuzz", "a mutated seed", lambda root: root, expect=EITHER)


def check(write) -> None:
    """Write a mutated model with ``write(folder) -> path`` and assert the load ends safely."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "model"
        seeds.write_secret(folder)
        path = write(folder)
        problems = case_problems(FUZZED, path, run_loader(path))
    assert problems == [], problems


# -- byte-level mutations ------------------------------------------------------------------------------------

MUTATION = st.tuples(
    st.sampled_from(["flip", "delete", "insert", "set", "truncate"]),
    st.floats(0.0, 1.0, allow_nan=False),
    st.integers(0, 255),
)


def mutate_bytes(data: bytes, mutations: list[tuple[str, float, int]]) -> bytes:
    """Apply byte mutations; positions are fractions of the current length."""
    out = bytearray(data)
    for kind, where, value in mutations:
        at = min(int(where * len(out)), max(len(out) - 1, 0))
        if kind == "truncate":
            del out[at:]
        elif not out:
            out.append(value)
        elif kind == "flip":
            out[at] ^= 1 << (value % 8)
        elif kind == "delete":
            del out[at : at + 1 + value % 16]
        elif kind == "insert":
            out[at:at] = bytes([value]) * (1 + value % 8)
        else:
            out[at] = value
    return bytes(out)


def _glb_bytes(folder: Path) -> bytes:
    return seeds.write_gltf(folder, *seeds.gltf_document(), container="glb").read_bytes()


@FUZZ
@given(st.lists(MUTATION, min_size=1, max_size=6))
def test_byte_mutated_glb(mutations):
    def write(folder: Path) -> Path:
        path = folder / "model.glb"
        path.write_bytes(mutate_bytes(_glb_bytes(folder), mutations))
        return path

    check(write)


@FUZZ
@given(st.lists(MUTATION, min_size=1, max_size=6))
def test_byte_mutated_gltf_with_external_buffer(mutations):
    def write(folder: Path) -> Path:
        path = seeds.write_gltf(folder, *seeds.gltf_document())
        bin_path = folder / "model.bin"
        bin_path.write_bytes(mutate_bytes(bin_path.read_bytes(), mutations[1:]))
        path.write_bytes(mutate_bytes(path.read_bytes(), mutations[:1]))
        return path

    check(write)


@FUZZ
@given(st.lists(MUTATION, min_size=1, max_size=6))
def test_byte_mutated_collada(mutations):
    check(lambda folder: seeds.write_collada(folder, mutate_bytes(seeds.collada_text().encode(), mutations)))


@FUZZ
@given(st.lists(MUTATION, min_size=1, max_size=4), st.sampled_from(["archive", "document"]))
def test_byte_mutated_zae(mutations, target):
    def write(folder: Path) -> Path:
        if target == "document":
            entries = seeds.zae_entries()
            entries["model.dae"] = mutate_bytes(entries["model.dae"], mutations)
            return seeds.write_zae(folder, entries)
        path = seeds.write_zae(folder, seeds.zae_entries())
        path.write_bytes(mutate_bytes(path.read_bytes(), mutations))
        return path

    check(write)


# -- structure-aware mutations ------------------------------------------------------------------------------

HOSTILE_STRINGS = [
    "",
    "../secret.txt",
    "/etc/passwd",
    "file:///etc/passwd",
    "http://127.0.0.1:9/x",
    "#",
    "#nope",
    "data:application/octet-stream;base64,AAAA",
    "VEC4",
    "MAT4",
    "SCALAR",
    "nan",
    "\x00",
    "é" * 3,
]
JSON_LEAF = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-2, 8),
    st.sampled_from([-(2**31), 2**31 - 1, 2**32, 2**53, 10**18, 5120, 5121, 5123, 5125, 5126]),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from([1e308, -1e308, 5e-324]),
    st.sampled_from(HOSTILE_STRINGS),
    st.text(max_size=8),
)
JSON_VALUE = st.recursive(
    JSON_LEAF,
    lambda inner: st.one_of(
        st.lists(inner, min_size=1, max_size=5),
        st.dictionaries(st.text(max_size=6), inner, min_size=1, max_size=4),
    ),
    max_leaves=12,
)


def json_paths(doc: object, prefix: tuple = ()) -> list[tuple]:
    """Every path to a value inside a JSON document (containers included)."""
    paths = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            paths += json_paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            paths += json_paths(v, (*prefix, i))
    return paths


GLTF_PATHS = json_paths(seeds.gltf_document()[0] | {"buffers": [{"byteLength": 1, "uri": "model.bin"}]})


@FUZZ
@given(
    st.lists(st.tuples(st.sampled_from(GLTF_PATHS), JSON_VALUE, st.booleans()), min_size=1, max_size=3),
    st.sampled_from(["gltf", "glb", "embedded"]),
)
def test_field_mutated_gltf(edits, container):
    doc, blob = seeds.gltf_document()
    doc = copy.deepcopy(doc)
    for path, value, delete in edits:
        parent = doc
        try:
            for key in path[:-1]:
                parent = parent[key]
            if delete and isinstance(parent, dict):
                parent.pop(path[-1], None)
            else:
                parent[path[-1]] = value
        except (KeyError, IndexError, TypeError):
            continue  # an earlier edit removed or replaced this path
    check(lambda folder: seeds.write_gltf(folder, doc, blob, container))


SEED_TREE = etree.fromstring(seeds.collada_text().encode())
ELEMENTS = [el for el in SEED_TREE.iter() if isinstance(el.tag, str)]
XML_TOKENS = st.one_of(
    st.integers(-3, 40).map(str),
    st.sampled_from(
        [
            "1000000000000",
            "-1",
            "nan",
            "inf",
            "1e999",
            "0x10",
            "",
            "#hip",
            "#knee",
            "#nope",
            "#tri-mesh",
            "#tri-skin",
            "../secret.txt",
            "/etc/passwd",
            "file:///etc/passwd",
            "hip",
            "JOINT",
            "WEIGHT",
            "POSITION",
            "float4x4",
        ]
    ),
)


@FUZZ
@given(
    st.lists(
        st.tuples(
            st.integers(0, len(ELEMENTS) - 1),
            st.sampled_from(["attr", "text", "delete", "copy"]),
            st.lists(XML_TOKENS, min_size=1, max_size=20),
        ),
        min_size=1,
        max_size=4,
    )
)
def test_element_mutated_collada(edits):
    root = copy.deepcopy(SEED_TREE)
    elements = [el for el in root.iter() if isinstance(el.tag, str)]
    for index, kind, tokens in edits:
        el = elements[index]
        parent = el.getparent()
        if kind == "attr" and el.attrib:
            name = sorted(el.attrib)[len(tokens) % len(el.attrib)]
            el.set(name, tokens[0])
        elif kind == "text":
            el.text = " ".join(tokens)
        elif kind == "delete" and parent is not None:
            parent.remove(el)
        elif kind == "copy" and parent is not None:
            parent.append(copy.deepcopy(el))
    check(
        lambda folder: seeds.write_collada(
            folder, etree.tostring(root, xml_declaration=True, encoding="utf-8")
        )
    )


def test_fuzz_check_is_not_vacuous():
    # A mutation that keeps the file valid loads; the check then inspects the model, and would flag a leak.
    check(lambda folder: seeds.write_collada(folder, seeds.collada_text()))
    leaky = seeds.collada_text().replace(
        "<authoring_tool>pyglet-gait robustness corpus", f"<authoring_tool>{seeds.SECRET}"
    )
    try:
        check(lambda folder: seeds.write_collada(folder, leaky))
    except AssertionError as exc:
        assert "secret" in str(exc)
    else:
        raise AssertionError("a model carrying the secret passed the check")
