"""Make the Blender-exported corpus files from the project's own characters (run by Blender's Python).

Usage (in the environment with ``bpy``, see ``scripts/interop.sh``)::

    .venv-bpy/bin/python tests/data/make_blender_exports.py

Imports ``assets/characters/adult.dae`` and ``child.dae`` with Blender's COLLADA importer, stands
them up (Blender 4.5's importer leaves a ``Y_UP`` document's axes as they are, so a Y-up character
lies on its back; a user turns it up by 90 degrees about X, as done here, on the objects at the top)
and writes them back out with Blender's own exporters: the adult through the COLLADA exporter
(``blender45_collada/adult.dae``), the child through the glTF exporter as a binary ``.glb``
(``blender45_gltf/child.glb``). The files are the exporters' output, unchanged; their SOURCE.txt says
how they were made.

``make_blender_exports.py --fbx CHARACTER OUT.fbx`` writes one character through Blender's FBX
exporter instead, the first step of ``make_tool_exports.sh`` (FBX2glTF reads FBX only).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import bpy
import mathutils

HERE = Path(__file__).resolve().parent
CHARACTERS = HERE.parents[1] / "assets" / "characters"


def _fresh(character: str) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.wm.collada_import(filepath=str(CHARACTERS / f"{character}.dae"), import_units=True)
    if "FINISHED" not in result:
        sys.exit(f"Blender could not import {character}.dae")
    stand_up = mathutils.Matrix.Rotation(math.pi / 2, 4, "X")
    for obj in bpy.data.objects:
        if obj.parent is None:
            obj.matrix_world = stand_up @ obj.matrix_world


def fbx(character: str, out: Path) -> None:
    """``character`` through Blender's FBX exporter to ``out`` (no leaf bones, no animation)."""
    _fresh(character)
    result = bpy.ops.export_scene.fbx(filepath=str(out), add_leaf_bones=False, bake_anim=False,
                                      path_mode="COPY", embed_textures=False)
    if "FINISHED" not in result:
        sys.exit(f"Blender could not export {character} as FBX")


def main() -> None:
    if sys.argv[1:2] == ["--fbx"]:
        fbx(sys.argv[2], Path(sys.argv[3]))
        return
    _fresh("adult")
    out = HERE / "blender45_collada"
    out.mkdir(exist_ok=True)
    bpy.ops.wm.collada_export(filepath=str(out / "adult.dae"), include_armatures=True,
                              include_children=True, deform_bones_only=False)
    _fresh("child")
    out = HERE / "blender45_gltf"
    out.mkdir(exist_ok=True)
    bpy.ops.export_scene.gltf(filepath=str(out / "child.glb"), export_format="GLB", export_animations=False,
                              export_skins=True)
    print(f"Blender {bpy.app.version_string}: wrote {HERE / 'blender45_collada' / 'adult.dae'} and "
          f"{HERE / 'blender45_gltf' / 'child.glb'}")


if __name__ == "__main__":
    main()
