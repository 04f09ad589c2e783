"""The wheel installs into a fresh environment, and the demo and the minimal game run from outside the
checkout (issue 19, item 5).

The wheel is built from this checkout (``pip wheel --no-deps``) and installed without its
dependencies into a new virtual environment that sees the test environment's third-party packages
through a ``.pth`` line (the editable install of this checkout is not among them: a ``.pth`` line adds
a folder, not the ``.pth`` files inside it). Everything then runs in a temporary folder, so nothing
is imported from the checkout.
"""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

pytestmark = [pytest.mark.slow, pytest.mark.gl]


def _run(args: list[str], cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYGLET_HEADLESS="true", PYOPENGL_PLATFORM="egl")
    env.pop("DISPLAY", None)
    env.pop("PYTHONPATH", None)
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """``(python of the fresh environment, the wheel)``."""
    root = tmp_path_factory.mktemp("wheel")
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w",
                  str(root / "dist"), str(REPO)], cwd=root)
    assert built.returncode == 0, built.stderr[-3000:]
    (wheel,) = (root / "dist").glob("pyglet_gait-*.whl")
    made = _run([sys.executable, "-m", "venv", "--without-pip", str(root / "env")], cwd=root)
    assert made.returncode == 0, made.stderr
    python = root / "env" / "bin" / "python"
    site = Path(_run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                     cwd=root).stdout.strip())
    (site / "test_environment.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    install = _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q",
                    str(wheel)], cwd=root)
    assert install.returncode == 0, install.stderr[-3000:]
    return python, wheel


def test_the_wheel_holds_the_packages_their_data_and_type_markers(installed: tuple[Path, Path]) -> None:
    names = set(zipfile.ZipFile(installed[1]).namelist())
    for package in ("engine", "gait_systems", "game_demo", "assets"):
        assert f"{package}/py.typed" in names
    assert "assets/characters/adult.dae" in names and "gait_systems/presets/normal.json" in names
    assert any(n.startswith("engine/render/") and n.endswith((".vert", ".glsl")) for n in names)
    assert not any(n.startswith("tests/") for n in names)


def test_the_installed_package_is_imported_from_the_environment(installed: tuple[Path, Path],
                                                                 tmp_path: Path) -> None:
    found = _run([str(installed[0]), "-c", "import engine, gait_systems, game_demo, assets; "
                  "print(gait_systems.__file__); print(assets.character_path('adult'))"], cwd=tmp_path)
    assert found.returncode == 0, found.stderr[-3000:]
    for line in found.stdout.split():
        assert not Path(line).resolve().is_relative_to(REPO), line


def test_the_demo_runs_from_the_wheel(installed: tuple[Path, Path], tmp_path: Path) -> None:
    shot = tmp_path / "demo.png"
    demo = installed[0].parent / "pyglet-gait-demo"
    ran = _run([str(demo), "--frames", "5", "--walkers", "2", "--screenshot", str(shot)], cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr[-3000:]
    assert shot.stat().st_size > 1000


def test_the_minimal_game_runs_from_the_wheel(installed: tuple[Path, Path], tmp_path: Path) -> None:
    example = tmp_path / "minimal_game.py"
    example.write_text((REPO / "examples" / "minimal_game.py").read_text())
    shot = tmp_path / "minimal.png"
    ran = _run([str(installed[0]), str(example), "--frames", "5", "--screenshot", str(shot)], cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr[-3000:]
    assert shot.stat().st_size > 1000
