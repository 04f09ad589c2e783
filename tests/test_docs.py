"""The documentation holds: README snippets run as written, the API reference builds without a warning
and documents every public name."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"

HARNESS = """
import json, sys, time
import pyglet
started = time.monotonic()
def close_when_walked(dt):  # the user closes the window once the walkers walked a second (or 4 minutes)
    import gait_systems
    try:
        walked = gait_systems.gait_world().pool.time
    except RuntimeError:  # no gait world yet
        walked = 0.0
    if walked > {seconds} or time.monotonic() - started > 240:
        pyglet.app.exit()
pyglet.clock.schedule_interval(close_when_walked, 0.1)
path = sys.argv[1]
namespace = {{"__name__": "__main__"}}
exec(compile(open(path, encoding="utf-8").read(), path, "exec"), namespace)
import gait_systems
world = gait_systems.gait_world()
print(json.dumps({{"walkers": world.pool.count, "time": world.pool.time}}))
"""
"""Runs one snippet unchanged; a game loop it starts is ended once its walkers walked a second of
simulated time, as a user would close the window."""


def python_blocks(path: Path) -> list[str]:
    """The fenced ``python`` code blocks of a Markdown file, in order."""
    return re.findall(r"^```python\n(.*?)^```", path.read_text(encoding="utf-8"), flags=re.S | re.M)


def test_readme_has_snippets() -> None:
    assert python_blocks(README)


@pytest.mark.gl
@pytest.mark.parametrize("index", range(len(python_blocks(README))))
def test_readme_snippet_runs_as_written(index: int, tmp_path: Path) -> None:
    snippet = tmp_path / f"readme_snippet_{index}.py"
    snippet.write_text(python_blocks(README)[index], encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    env.pop("DISPLAY", None)  # the snippet itself must choose off-screen drawing
    env.pop("PYGLET_HEADLESS", None)
    result = subprocess.run([sys.executable, "-c", HARNESS.format(seconds=1.0), str(snippet)], cwd=tmp_path,
                            env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    state = json.loads(result.stdout.strip().splitlines()[-1])
    assert state["walkers"] >= 1 and state["time"] > 1.0, state  # its walkers walked


def test_api_reference_builds_without_warnings_and_documents_every_public_name(tmp_path: Path) -> None:
    out = tmp_path / "api"
    result = subprocess.run([sys.executable, str(REPO / "docs" / "api_reference.py"), "--out", str(out)],
                            cwd=REPO, env={k: v for k, v in os.environ.items() if k != "DISPLAY"},
                            capture_output=True, text=True, timeout=400)
    assert result.returncode == 0 and not result.stderr.strip(), result.stderr[-3000:]
    import inspect

    import pdoc.doc

    import engine.assets
    import engine.terrain
    import gait_systems

    for package in (gait_systems, engine.terrain, engine.assets):
        page = (out / f"{package.__name__.replace('.', '/')}.html").read_text(encoding="utf-8")
        module = pdoc.doc.Module(package)
        for name in package.__all__:
            doc = module.get(name)
            if doc is None and inspect.ismodule(getattr(package, name)):  # a submodule: a page of its own
                doc = pdoc.doc.Module(getattr(package, name))
                page_of = out / f"{doc.fullname.replace('.', '/')}.html"
                assert page_of.exists(), f"{doc.fullname} has no page in the reference"
            else:
                assert f'id="{name}"' in page, f"{package.__name__}.{name} missing from the reference"
            assert doc is not None and doc.docstring.strip(), f"{package.__name__}.{name} has no docstring"


GUIDE = REPO / "docs" / "YOUR_OWN_GAME.md"
GUIDE_CONTEXT = {"np", "walker", "camera", "play_step_sound"}
"""Names the guide's snippets take from the reader's game: numpy, a walker entity, a camera, a sound."""


def test_the_guides_snippets_use_only_names_defined_before_them(tmp_path: Path) -> None:
    """Each python block of docs/YOUR_OWN_GAME.md, read after the blocks before it, names nothing
    undefined but the reader's own :data:`GUIDE_CONTEXT` (a rename in the API left `last` dangling)."""
    blocks = python_blocks(GUIDE)
    assert len(blocks) >= 4
    source = tmp_path / "guide.py"
    source.write_text("\n".join(blocks), encoding="utf-8")
    found = subprocess.run([sys.executable, "-m", "ruff", "check", "--isolated", "--select", "F821",
                            "--output-format", "json", str(source)], capture_output=True, text=True)
    undefined = {re.search(r"`(.+?)`", item["message"]).group(1) for item in json.loads(found.stdout)}
    assert undefined <= GUIDE_CONTEXT, (
        f"undefined in the guide's snippets: {sorted(undefined - GUIDE_CONTEXT)}")


def test_every_gait_systems_name_the_guide_and_readme_give_exists() -> None:
    import gait_systems

    for doc in (GUIDE, README):
        for dotted in sorted(set(re.findall(r"\bgait_systems\.([A-Za-z_][A-Za-z0-9_.]*[A-Za-z0-9_])",
                                            doc.read_text(encoding="utf-8")))):
            obj = gait_systems
            for i, part in enumerate(dotted.split(".")):
                if not hasattr(obj, part):  # a submodule not imported by the package, or a missing name
                    module = "gait_systems." + ".".join(dotted.split(".")[:i + 1])
                    try:
                        obj = __import__(module, fromlist=["_"])
                    except ImportError:
                        pytest.fail(f"{doc.name} names gait_systems.{dotted}, which does not exist")
                else:
                    obj = getattr(obj, part)
