"""Blender reads every model file of the corpus and the shared models as we do (issue 19, item 1).

Marked ``interop``: they need Blender as a Python module (``bpy`` 4.5, Python 3.11) in its own
environment, ``.venv-bpy`` (or ``GAIT_BLENDER_PYTHON``), and skip without it. Run them with
``bash scripts/interop.sh`` (makes ``.venv-bpy`` once, about 350 MB, then runs these tests); the
figures per file: ``python -m tests.interop.compare``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.interop.compare import blender_available, compare, model_files

pytestmark = [pytest.mark.interop,
              pytest.mark.skipif(not blender_available(), reason="no bpy: run scripts/interop.sh")]

EXCEPTIONS: dict[str, dict[str, float]] = {
    # The COLLADA-CTS boy's skeleton is instanced 18.9x larger than its bind-space mesh: we take the
    # size the scene shows (metadata["scene_scale"]), Blender keeps the bind-space size.
    "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae": {"placement_scale": 1 / 18.9133},
    # Its stored pose is not its bind pose: we bind each mesh with one correction (gltf_bind.py),
    # Blender bakes every vertex's blend of bind-to-rest transforms; 1.1 cm at most on a hand. Its
    # rigid parts (legs, torso, head: meshes on bone nodes) stand elsewhere in Blender's reading with
    # guess_original_bind_pose off, by 0.1-0.3 m: not understood yet (our walk and pictures of it
    # look right; issue 19's report).
    "glb_robot_expressive/RobotExpressive.glb": {"posed_bound": 3e-3, "rigid_parts_elsewhere": True},
    # Our shipped characters are Y_UP: Blender 4.5's COLLADA importer turns a Y_UP file's static
    # meshes up (MakeHuman's human.zae agrees with us) but leaves skinned ones and their armature
    # lying on their back, with or without an armature node above the joints.
    "characters/*": {"placement_turn": 90.0},
    # The same for assimp's COLLADA export of the tall character (Y_UP, as its input).
    "assimp52_collada/tall.dae": {"placement_turn": 90.0},
}
"""Files (``folder/name``) where we differ from Blender on purpose, with the bound each needs (and why)."""


@pytest.mark.parametrize("path", model_files(), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_we_read_it_as_blender_does(path: Path) -> None:
    agreement = compare(path)
    bounds = EXCEPTIONS.get(f"{path.parent.name}/{path.name}", EXCEPTIONS.get(f"{path.parent.name}/*", {}))
    assert agreement.problems(**bounds) == [], agreement.line()
