"""The GL-free parts of engine.render (and the demo's option parsing) import without pyglet.

``game_demo.options`` runs before the demo chooses headless EGL, so nothing it
imports may open pyglet's shadow window.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
GL_FREE = ["engine.render", "engine.render.camera", "engine.render.picking", "engine.render.palette",
           "engine.render.terrain_mesh", "engine.render.bone_shapes", "engine.render.shadow_points",
           "engine.render.modes", "engine.render.highlight", "game_demo.options", "game_demo.cameras",
           "game_demo.terrains"]


def test_gl_free_modules_do_not_import_pyglet():
    code = ("import importlib, sys\n"
            f"for name in {GL_FREE!r}:\n"
            "    importlib.import_module(name)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('pyglet', 'OpenGL')))\n")
    result = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
