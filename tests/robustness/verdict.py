"""The verdict on one corpus case: the list of ways its outcome breaks the rules (empty = passed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from engine.assets import Model, ModelLoadError
from tests.robustness.loader_corpus import EITHER, LOAD_SAFELY, CorpusCase
from tests.robustness.loader_limits import LoadOutcome, limit_problems, refusal_problems
from tests.robustness.model_files import SECRET


def case_problems(case: CorpusCase, path: Path, outcome: LoadOutcome) -> list[str]:
    """Problems with ``outcome`` for ``case``: wrong ending, too slow, too much memory, a leak."""
    if case.expect == LOAD_SAFELY or (case.expect == EITHER and outcome.error is None):
        problems = [] if outcome.error is None else [f"refused a legal file: {outcome.describe()}"]
        if outcome.model is not None:
            problems += model_leaks(outcome.model, path.parent) + contract_breaches(outcome.model)
        return problems + limit_problems(outcome)
    problems = refusal_problems(outcome, path, secrets=(SECRET,))
    if isinstance(outcome.error, ModelLoadError):
        message = str(outcome.error).lower()
        problems += [
            f"message does not mention {word!r}: {outcome.error}"
            for word in case.mentions
            if word.lower() not in message
        ]
    return problems


def contract_breaches(model: Model) -> list[str]:
    """Ways a loaded model breaks the plain-data contract of :mod:`engine.assets.model`."""
    problems = []
    joints = len(model.skeleton.names)
    if not np.isfinite(model.skeleton.rest_global()).all():
        problems.append("skeleton rest pose is not finite")
    for m in model.meshes:
        n = m.vertex_count
        shapes = {"positions": (n, 3), "normals": (n, 3), "uvs": (n, 2), "joints": (n, 4), "weights": (n, 4)}
        wrong = [
            f"{m.name}.{k} has shape {getattr(m, k).shape}, not {v}"
            for k, v in shapes.items()
            if getattr(m, k).shape != v
        ]
        problems += wrong
        if wrong:
            continue
        if not all(np.isfinite(a).all() for a in (m.positions, m.normals, m.uvs, m.weights)):
            problems.append(f"{m.name}: non-finite vertex data")
        if m.indices.size and (m.indices.ndim != 2 or m.indices.shape[1] != 3 or m.indices.max() >= n):
            problems.append(f"{m.name}: indices {m.indices.shape} out of range for {n} vertices")
        if n and (
            m.joints.max() >= joints
            or (m.weights < 0).any()
            or not np.allclose(m.weights.sum(axis=1), 1.0, atol=1e-4)
        ):
            problems.append(f"{m.name}: joints out of range or weights not summing to 1")
        if not 0 <= m.material < len(model.materials):
            problems.append(f"{m.name}: material index {m.material} of {len(model.materials)}")
    for mat in model.materials:
        color = np.asarray(mat.diffuse_color, dtype=float)
        if color.shape != (4,) or not np.isfinite(color).all() or (color < 0).any() or (color > 1).any():
            problems.append(f"material {mat.name!r}: diffuse_color {mat.diffuse_color} is not RGBA in [0, 1]")
    return problems


def model_leaks(model: Model, folder: Path) -> list[str]:
    """Ways a loaded model carries content or paths from outside ``folder``."""
    problems = []
    texts = [model.path, *model.skeleton.names, *(m.name for m in model.meshes), repr(model.metadata)]
    for mat in model.materials:
        texts += [mat.name, str(mat.texture_path)]
        if mat.texture_bytes is not None and SECRET.encode() in mat.texture_bytes:
            problems.append(f"material {mat.name!r} carries the secret file as its texture bytes")
        if mat.texture_path is not None and not Path(mat.texture_path).resolve().is_relative_to(
            folder.resolve()
        ):
            problems.append(f"texture {mat.texture_path} lies outside the model's folder {folder}")
    if any(SECRET in t for t in texts):
        problems.append("the loaded model carries the secret file's content")
    return problems
