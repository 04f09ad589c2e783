"""Each shared humanoid drawn by the renderer matches its stored reference picture within a tolerance,
so a regression in loading, materials, colour space, lighting or skinning shows
(``tests/engine/render_references.py`` says how the references are made)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.engine.render_references import (
    CHANGED_LEVELS,
    CHANGED_SHARE,
    HUMANOIDS,
    MEAN_LEVELS,
    MODEL_LEVELS,
    VIEWS,
    difference,
    reference_path,
)
from tests.shared_models import needs_shared_models


def _read_png(path) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


@needs_shared_models
@pytest.mark.gl
@pytest.mark.parametrize("name", list(HUMANOIDS))
def test_the_picture_matches_its_reference(gl_window, name, tmp_path):
    from engine.assets.png import write_png
    from tests.engine.render_references import render

    pictures, empty = render(name), render(name, empty=True)
    for view in VIEWS:
        path = reference_path(name, view)
        assert path.is_file(), f"no reference {path}: make it with python -m tests.engine.render_references"
        reference = _read_png(path)
        shown = np.abs(reference.astype(int) - empty[view]).max(axis=-1) > MODEL_LEVELS
        assert shown.mean() > 0.02, f"the model covers {100 * shown.mean():.1f} % of the picture"
        mean, changed = difference(pictures[view], reference, empty[view])
        if mean > MEAN_LEVELS or changed > CHANGED_SHARE:
            write_png(tmp_path / path.name, pictures[view])
        assert mean <= MEAN_LEVELS and changed <= CHANGED_SHARE, (
            f"{name} {view}: {mean:.2f} levels off on average, {100 * changed:.2f} % of the pixels by more "
            f"than {CHANGED_LEVELS}; the new picture is {tmp_path / path.name}")


def test_the_comparison_sees_a_regression():
    """The model a little brighter (as sRGB colours left undecoded make it) fails; an edge moved by a
    pixel passes; the background does not count."""
    empty = np.full((160, 120, 3), 180, dtype=np.uint8)
    reference = empty.copy()
    reference[40:120, 40:80] = np.random.default_rng(2).integers(20, 150, size=(80, 40, 3))
    brighter = reference.copy()
    brighter[40:120, 40:80] += 6
    assert difference(brighter, reference, empty)[0] > MEAN_LEVELS
    moved = reference.copy()
    moved[40:120, 40] = 180  # the left edge one pixel in
    moved[:, 0] = 0  # the background changed: not the model's
    mean, changed = difference(moved, reference, empty)
    assert mean <= MEAN_LEVELS and changed <= CHANGED_SHARE
