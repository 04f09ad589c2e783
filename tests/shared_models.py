"""Where the shared test models are, and the mark for the tests that need them.

They are real rigged models made by others (``../shared/models`` beside the checkout, each folder with
its SOURCE.txt and licence), kept outside the repository. A clone without them skips those tests, each
saying why, instead of failing by the hundred; ``PYGLET_GAIT_SHARED_MODELS`` points elsewhere.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

SHARED_MODELS = Path(os.environ.get("PYGLET_GAIT_SHARED_MODELS",
                                    Path(__file__).resolve().parents[2] / "shared" / "models"))
"""The shared models' folder."""

needs_shared_models = pytest.mark.skipif(
    not SHARED_MODELS.is_dir(),
    reason=f"needs the shared test models in {SHARED_MODELS}, which this checkout does not have "
           "(set PYGLET_GAIT_SHARED_MODELS to their folder)")
"""Mark for a test, or a module's ``pytestmark``, that loads a shared model."""
