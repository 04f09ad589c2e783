"""examples/minimal_game.py runs off-screen and draws its walkers."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "minimal_game.py"


def test_minimal_game_is_short():
    code = [line for line in EXAMPLE.read_text().splitlines() if line.strip()]
    assert len(code) < 100


@pytest.mark.gl
def test_minimal_game_runs_off_screen(tmp_path):
    shot = tmp_path / "minimal.png"
    env = dict(os.environ, PYGLET_HEADLESS="true", PYOPENGL_PLATFORM="egl", PYTHONPATH=str(REPO))
    env.pop("DISPLAY", None)
    result = subprocess.run([sys.executable, str(EXAMPLE), "--frames", "30", "--screenshot", str(shot)],
                            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=90)
    assert result.returncode == 0, result.stderr[-2000:]
    import numpy as np
    import pyglet

    image = pyglet.image.load(str(shot))
    pixels = np.frombuffer(image.get_image_data().get_data("RGB", image.width * 3), dtype=np.uint8)
    colours = np.unique(pixels.reshape(-1, 3)[::37], axis=0)
    assert len(colours) > 50, "the frame shows terrain and walkers, not a flat clear colour"
