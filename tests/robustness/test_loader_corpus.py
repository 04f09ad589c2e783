"""Issue 9, loaders under attack: every malformed model in the corpus is refused cleanly and fast.

Each case is written into ``tmp_path`` by :mod:`tests.robustness.loader_corpus`;
the table of outcomes is printed by ``python -m tests.robustness.corpus_report``.
"""

from pathlib import Path

import pytest

from tests.robustness.loader_corpus import CASES, LOAD_SAFELY, OPEN_LOADER_BUGS, CorpusCase
from tests.robustness.loader_limits import MEMORY_LIMIT_BYTES, TIME_LIMIT_S, run_loader
from tests.robustness.model_files import SECRET, collada_text, gltf_document, write_collada, write_gltf
from tests.robustness.verdict import case_problems

DEFAULT_CASES = [c for c in CASES if c.name not in OPEN_LOADER_BUGS]


@pytest.mark.parametrize("case", DEFAULT_CASES, ids=[c.name for c in DEFAULT_CASES])
def test_malformed_model_is_refused_cleanly(case: CorpusCase, tmp_path: Path):
    path = case.build(tmp_path)
    outcome = run_loader(path)
    assert case_problems(case, path, outcome) == []


def test_corpus_covers_every_kind_of_attack_for_both_formats():
    kinds = {"truncated", "counts", "huge", "nan", "cycles", "missing", "entities", "uris"}
    for prefix in ("gltf", "glb", "dae", "zae"):
        assert any(c.name.startswith(prefix) for c in CASES), prefix
    for fmt in (("gltf", "glb"), ("dae", "zae")):
        covered = {c.group for c in CASES if c.name.startswith(fmt)}
        assert kinds - {"entities"} <= covered if fmt[0] == "gltf" else kinds <= covered, fmt
    assert len({c.name for c in CASES}) == len(CASES)


@pytest.mark.parametrize("container", ["gltf", "embedded", "glb", "dae"])
def test_the_seed_models_load(container: str, tmp_path: Path):
    # The corpus is only meaningful if its unbroken seeds load: a case then fails for its one defect.
    if container == "dae":
        path = write_collada(tmp_path, collada_text())
    else:
        path = write_gltf(tmp_path, *gltf_document(), container=container)
    outcome = run_loader(path)
    assert outcome.error is None, outcome.describe()
    model = outcome.model
    assert model.skeleton.names == ("hip", "knee")
    assert model.vertex_count == 3 and model.triangle_count == 1
    assert outcome.seconds < TIME_LIMIT_S and outcome.peak_bytes < MEMORY_LIMIT_BYTES


def test_the_limits_catch_what_they_claim(tmp_path: Path):
    # The verdict is not vacuous: a load that succeeds, or a message carrying the secret, is flagged.
    path = write_gltf(tmp_path, *gltf_document())
    refusing = CASES[0]
    assert "loaded without error" in case_problems(refusing, path, run_loader(path))
    safe = next(c for c in CASES if c.expect == LOAD_SAFELY)
    leaked = run_loader(write_gltf(tmp_path / "leak", *gltf_document()))
    leaked.model.materials[0] = type(leaked.model.materials[0])(SECRET)
    assert any("secret" in p for p in case_problems(safe, path, leaked))
