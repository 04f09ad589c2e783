"""Every example in examples/ runs off-screen as a user would start it, and draws what it should."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.shared_models import needs_shared_models

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"

RUNS: dict[str, list[str]] = {
    "minimal_game.py": ["--frames", "30", "--screenshot", "{shot}"],
    "own_game.py": ["--frames", "240", "--screenshot", "{shot}", "--export", "{tmp}/hero.glb"],
    "humanoid_lineup.py": ["--out", "{shot}"],
    "facing.py": ["--frames", "90", "--screenshot", "{shot}"],
}
"""Example file -> its command-line arguments for a short off-screen run that saves a picture."""

NEEDS_SHARED = {"humanoid_lineup.py"}
"""Examples that walk the shared models made by others (``../shared/models``)."""


def test_every_example_is_run_here() -> None:
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(RUNS)


def test_minimal_game_is_short() -> None:
    code = [line for line in (EXAMPLES / "minimal_game.py").read_text().splitlines() if line.strip()]
    assert len(code) < 100


def run_example(name: str, tmp_path: Path) -> tuple[subprocess.CompletedProcess, Path]:
    """Run ``examples/name`` off-screen (no DISPLAY) from another folder; returns it and its picture."""
    shot = tmp_path / f"{Path(name).stem}.png"
    args = [a.format(shot=shot, tmp=tmp_path) for a in RUNS[name]]
    env = dict(os.environ, PYGLET_HEADLESS="true", PYOPENGL_PLATFORM="egl", PYTHONPATH=str(REPO))
    env.pop("DISPLAY", None)
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=400)
    assert result.returncode == 0, result.stderr[-3000:]
    return result, shot


def distinct_colours(path: Path) -> int:
    import pyglet

    image = pyglet.image.load(str(path))
    pixels = np.frombuffer(image.get_image_data().get_data("RGB", image.width * 3), dtype=np.uint8)
    return len(np.unique(pixels.reshape(-1, 3)[::37], axis=0))


@pytest.mark.gl
@pytest.mark.parametrize("name", [pytest.param(name, marks=needs_shared_models) if name in NEEDS_SHARED
                                  else name for name in sorted(RUNS)])
def test_example_runs_off_screen_and_draws(name: str, tmp_path: Path) -> None:
    result, shot = run_example(name, tmp_path)
    assert distinct_colours(shot) > 50, "the picture shows terrain and walkers, not a flat clear colour"
    if name == "own_game.py":
        out = result.stdout
        assert "walkers 20," in out, out
        counts = dict(part.rsplit(" ", 1) for part in out.splitlines()[0].split(", "))
        assert int(counts["spawned"]) > 21 and int(counts["despawned"]) > 0  # the population came and went
        assert int(counts["footstep sounds"]) > 100  # 21 walkers for 4 s: about two strikes a second each
        assert "the game world unmoved: True" in out and (tmp_path / "hero.glb").stat().st_size > 10_000


def test_the_lineup_says_where_the_shared_models_should_be_when_they_are_not(tmp_path: Path) -> None:
    """A checkout without ``../shared/models`` gets one line naming the folder, not a traceback."""
    (tmp_path / "examples").mkdir()
    copy = tmp_path / "examples" / "humanoid_lineup.py"
    copy.write_text((EXAMPLES / "humanoid_lineup.py").read_text(encoding="utf-8"), encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    result = subprocess.run([sys.executable, str(copy)], cwd=tmp_path, env=env, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2, result.stderr[-2000:]
    assert str((tmp_path.parent / "shared" / "models").resolve()) in result.stderr  # beside the "checkout"
    assert "Traceback" not in result.stderr
