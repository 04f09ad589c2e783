"""Every humanoid of the corpus of real exporters (tests/data/) loads, maps to the canonical joints
and walks with the any-humanoid measures (issue 19, item 2): no NaN, planted slip under 3 mm,
stance feet less than 5 mm in the ground, no joint turning 10 degrees or more in a 60 Hz frame, on
the flat and on two random H = 0.3 profiles. Spawned as loaded, no joint map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.assets import load_model
from gait_systems import metrics
from gait_systems.canonical import CANONICAL_INDEX, CANONICAL_JOINTS
from gait_systems.rig import build_gait_rig
from tests.gait.test_any_humanoid import (
    JUMP_MAX_DEG,
    PENETRATION_MAX,
    SLIP_MAX,
    TERRAINS,
    Walk,
    _one,
    walk_side_by_side,
)

DATA = Path(__file__).resolve().parents[1] / "data"
CORPUS = {
    "Blender 4.5 COLLADA": "blender45_collada/adult.dae",
    "Blender 4.5 glTF": "blender45_gltf/child.glb",
    "Assimp 5.2 COLLADA": "assimp52_collada/tall.dae",
    "Assimp 5.2 glTF": "assimp52_gltf/child.glb",
    "FBX2glTF 0.9.7": "fbx2gltf097_glb/adult.glb",
    "gltf-pipeline 4.3.1": "gltf_pipeline431_embedded/tall.gltf",
    "glTF-Transform 4.5.1 quantized": "gltf_transform451_quantized/child.glb",
    "three.js r187": "three187_gltf/child.glb",
    "Babylon.js 9.28": "babylon928_glb/child.glb",
}
"""The humanoids of the corpus (tests/data/*/SOURCE.txt says where each comes from)."""
SECONDS = 8.0
TOLERANCES: dict[str, dict[str, float]] = {}
"""Per file, a measure's bound where the file needs a wider one than the any-humanoid bounds (none yet)."""


@pytest.fixture(scope="module")
def corpus_walks() -> dict[str, Walk]:
    models = {name: load_model(DATA / rel) for name, rel in CORPUS.items()}
    return {tname: walk_side_by_side(models, terrain, f"test-corpus-{tname}", SECONDS)
            for tname, terrain in TERRAINS.items()}


@pytest.mark.parametrize("name", list(CORPUS))
def test_maps_to_the_canonical_joints(name: str) -> None:
    model = load_model(DATA / CORPUS[name])
    rig = build_gait_rig(model)
    index = [int(i) for i in rig.joint_index]
    assert min(index) >= 0 and len(set(index)) == len(CANONICAL_JOINTS)  # each on a model joint of its own
    hips, head = (rig.rest_pos_ms[CANONICAL_INDEX[j], 1] for j in ("hips", "head"))
    assert 0.0 < hips < head  # standing up, feet at the ground


def test_every_model_file_of_the_corpus_is_walked() -> None:
    """A file added under tests/data/ is walked here too (the interop comparison globs the folder)."""
    found = {p.relative_to(DATA).as_posix() for p in DATA.rglob("*")
             if p.suffix.lower() in (".dae", ".zae", ".gltf", ".glb")}
    assert found == set(CORPUS.values())


CASES = [(t, n) for t in TERRAINS for n in CORPUS]


@pytest.mark.parametrize(("terrain", "name"), CASES, ids=[f"{t}-{n}" for t, n in CASES])
def test_walks_within_the_any_humanoid_bounds(corpus_walks, terrain: str, name: str) -> None:
    walk = corpus_walks[terrain]
    rec, finite, ground = _one(walk.rec, walk.names.index(name)), walk.poses_finite, walk.terrain
    bounds = {"slip": SLIP_MAX, "penetration": PENETRATION_MAX, "jump_deg": JUMP_MAX_DEG,
              **TOLERANCES.get(name, {})}
    assert finite and metrics.all_finite(rec)
    moved = rec.joints_ws[-1, 0, 0] - rec.joints_ws[0, 0, 0]
    assert moved[0] > 0.5 * SECONDS * rec.stride_len[0] / rec.cycle_s[0]
    slip = metrics.planted_slip(rec)
    assert slip.max() < bounds["slip"], f"{name} on {terrain}: planted slip {slip.max() * 1000:.1f} mm"
    height, swing = metrics.clearance(rec, ground)
    assert height[~swing].min() > -bounds["penetration"], f"{name} on {terrain}: stance foot in the ground"
    worst = float(np.degrees(metrics.joint_angle_steps(rec).max()))
    assert worst < bounds["jump_deg"], f"{name} on {terrain}: a joint turns {worst:.1f} degrees in a frame"


def main() -> None:
    """Print each corpus file's worst figures over the three terrains, as the test measures them
    (``python -m tests.gait.test_corpus_walks``)."""
    models = {name: load_model(DATA / rel) for name, rel in CORPUS.items()}
    walks = {t: walk_side_by_side(models, terrain, f"corpus-figures-{t}", SECONDS)
             for t, terrain in TERRAINS.items()}
    print(f"{'file':32s} {'slip mm':>8s} {'deepest stance mm':>18s} {'joint step deg':>15s}")
    for name in CORPUS:
        slip = deep = step = 0.0
        for walk in walks.values():
            rec = _one(walk.rec, walk.names.index(name))
            height, swing = metrics.clearance(rec, walk.terrain)
            slip = max(slip, float(metrics.planted_slip(rec).max()))
            deep = max(deep, float(-height[~swing].min()))
            step = max(step, float(np.degrees(metrics.joint_angle_steps(rec).max())))
        print(f"{name:32s} {slip * 1000:8.3f} {deep * 1000:18.3f} {step:15.2f}")


if __name__ == "__main__":
    main()
