"""Issue 9 for the other glTF entry point: ``read_gltf_clips`` (animations) under malformed input.

The seed is the corpus triangle with one clip (the knee's translation, 3 linear
keys). Broken clips must end in a ``ModelLoadError`` naming the file and the
JSON path, within the corpus limits; whatever loads must hold finite, strictly
increasing key times and finite values for existing nodes.
"""

from __future__ import annotations

import copy
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from engine.assets import ModelLoadError
from engine.assets.gltf_animation import read_gltf_clips
from tests.robustness import model_files as seeds
from tests.robustness.loader_limits import limit_problems, run_loader
from tests.robustness.test_loader_fuzz import FUZZ, JSON_VALUE, MUTATION, json_paths, mutate_bytes

TIMES, KEYS = seeds.ACCESSOR["times"], seeds.ACCESSOR["knee_keys"]
SAMPLER = ("animations", 0, "samplers", 0)
CHANNEL = ("animations", 0, "channels", 0)


def clip_problems(clips: object) -> list[str]:
    """Ways loaded clips break what samplers rely on."""
    problems = []
    for name, clip in clips.items():
        for ch in clip.channels:
            times, values = np.asarray(ch.times), np.asarray(ch.values)
            if not (np.isfinite(times).all() and np.isfinite(values).all()):
                problems.append(f"{name}: non-finite keys")
            if np.any(np.diff(times) <= 0):
                problems.append(f"{name}: key times not strictly increasing")
            if not 0 <= ch.node < len(clip.tree.names):
                problems.append(f"{name}: channel node {ch.node} of {len(clip.tree.names)}")
    return problems


def check_clips(path: Path, must_refuse: bool, mentions: tuple[str, ...] = ()) -> None:
    outcome = run_loader(path, read_gltf_clips)
    problems = limit_problems(outcome)
    if outcome.error is None:
        problems += ["loaded without error"] if must_refuse else clip_problems(outcome.model)
    elif not isinstance(outcome.error, ModelLoadError) or path.name not in str(outcome.error):
        problems.append(f"not a ModelLoadError naming the file: {outcome.describe()}")
    else:
        problems += [f"message lacks {w!r}: {outcome.error}" for w in mentions if w not in str(outcome.error)]
    assert problems == []


def write(
    folder: Path,
    edits: list[tuple[tuple, object]],
    keys: np.ndarray | None = None,
    times: np.ndarray | None = None,
    container: str = "gltf",
) -> Path:
    """The animated seed with JSON ``edits`` (path, value) and replaced key data."""
    doc, blob = seeds.gltf_document(animated=True)
    blob = bytearray(blob)
    for role, data in (("times", times), ("knee_keys", keys)):
        if data is not None:
            raw = data.astype(np.float32).tobytes()
            start = doc["bufferViews"][doc["accessors"][seeds.ACCESSOR[role]]["bufferView"]]["byteOffset"]
            blob[start : start + len(raw)] = raw
    for path, value in edits:
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        parent[path[-1]] = value
    return seeds.write_gltf(folder, doc, bytes(blob), container)


def test_the_animated_seed_loads(tmp_path: Path):
    clips = read_gltf_clips(write(tmp_path, []))
    assert list(clips) == ["sway"] and clips["sway"].duration == pytest.approx(1.0)
    check_clips(write(tmp_path / "again", []), must_refuse=False)


CASES = {
    "samplers-not-array": ([(("animations", 0, "samplers"), {})], {}, "animations[0]"),
    "target-missing": ([((*CHANNEL, "target"), None)], {}, "target"),
    "target-node-out-of-range": ([((*CHANNEL, "target", "node"), 99)], {}, "target.node"),
    "target-node-negative": ([((*CHANNEL, "target", "node"), -1)], {}, "target.node"),
    "sampler-out-of-range": ([((*CHANNEL, "sampler"), 5)], {}, "sampler"),
    "sampler-not-integer": ([((*CHANNEL, "sampler"), "0")], {}, "sampler"),
    "input-out-of-range": ([((*SAMPLER, "input"), 99)], {}, "input"),
    "bad-interpolation": ([((*SAMPLER, "interpolation"), "BOGUS")], {}, "interpolation"),
    "interpolation-not-string": ([((*SAMPLER, "interpolation"), [1])], {}, "interpolation"),
    "cubic-spline-too-few-values": ([((*SAMPLER, "interpolation"), "CUBICSPLINE")], {}, "output"),
    "output-count-short": ([(("accessors", KEYS, "count"), 2)], {}, "output"),
    "output-as-vec4": ([(("accessors", KEYS, "type"), "VEC4")], {}, "accessors"),
    "times-as-vec2": ([(("accessors", TIMES, "type"), "VEC2")], {}, "accessors"),
    "times-decreasing": ([], {"times": np.array([0.0, 1.0, 0.5])}, "strictly increasing"),
    "times-repeated": ([], {"times": np.array([0.0, 0.5, 0.5])}, "strictly increasing"),
    "nan-time": ([], {"times": np.array([0.0, np.nan, 1.0])}, "NaN"),
    "inf-key": ([], {"keys": np.array([[0, 1, 0], [np.inf, 1, 0], [0, 1, 0]])}, "NaN"),
    "huge-times-count": ([(("accessors", TIMES, "count"), 10**12)], {}, "count"),
}


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("container", ["gltf", "glb"])
def test_malformed_clip_is_refused(name: str, container: str, tmp_path: Path):
    edits, data, mention = CASES[name]
    path = write(tmp_path, edits, keys=data.get("keys"), times=data.get("times"), container=container)
    check_clips(path, must_refuse=True, mentions=(mention,))


ANIMATION_DATA = seeds.gltf_document(animated=True)[0]["bufferViews"][TIMES]["byteOffset"]
ANIMATION_PATHS = [
    p
    for p in json_paths(seeds.gltf_document(animated=True)[0])
    if p[0] == "animations" or p[:2] in (("accessors", TIMES), ("accessors", KEYS))
]


@FUZZ
@given(
    st.lists(st.tuples(st.sampled_from(ANIMATION_PATHS), JSON_VALUE), min_size=1, max_size=3),
    st.lists(MUTATION, max_size=4),
)
def test_fuzzed_clips_load_safely_or_are_refused(edits, mutations):
    doc, blob = seeds.gltf_document(animated=True)
    doc = copy.deepcopy(doc)
    for path, value in edits:
        parent = doc
        try:
            for key in path[:-1]:
                parent = parent[key]
            parent[path[-1]] = value
        except (KeyError, IndexError, TypeError):
            continue  # an earlier edit replaced this path
    region = mutate_bytes(blob[ANIMATION_DATA:], mutations)  # the key times and values
    blob = blob[:ANIMATION_DATA] + (region + bytes(len(blob)))[: len(blob) - ANIMATION_DATA]
    with tempfile.TemporaryDirectory() as tmp:
        check_clips(seeds.write_gltf(Path(tmp), doc, blob), must_refuse=False)
