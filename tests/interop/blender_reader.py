"""Read a model file with Blender (``bpy``) and write what it found to an ``.npz``: run by Blender's Python.

Usage (inside the environment that has ``bpy``, see ``scripts/interop.sh``)::

    python tests/interop/blender_reader.py MODEL OUT.npz

COLLADA goes through Blender's own importer (``wm.collada_import`` with the file's units), glTF
through the bundled glTF importer; a ``.zae`` is unpacked first (Blender reads no archives). Written,
in the engine's world axes (Y up, metres): every bone (name, parent, rest head), and per mesh
object its vertices at rest (every pose bone at identity, animation dropped), which of them an
armature deforms (a weight above zero in a bone's vertex group) and where they are in the test pose
of :mod:`tests.interop.pose`. A file Blender refuses writes ``ok = False`` and Blender's message.
"""

from __future__ import annotations

import json
import sys
import tempfile
import zipfile
from pathlib import Path

import bpy
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pose import joint_turn  # noqa: E402  (plain numpy, beside this file)

BLENDER_TO_ENGINE = np.array([[1.0, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
"""Blender's Z-up axes to the engine's Y-up: (x, y, z) -> (x, z, -y)."""


def _import(path: Path, scratch: Path) -> str | None:
    """Import ``path`` into an empty scene; the reason where Blender refuses it, else None."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    suffix = path.suffix.lower()
    try:
        if suffix == ".zae":
            with zipfile.ZipFile(path) as archive:
                archive.extractall(scratch)
                names = [n for n in archive.namelist() if n.lower().endswith(".dae")]
            manifest = scratch / "manifest.xml"
            root = manifest.read_text().split("<dae_root>")[-1].split("</dae_root>")[0].strip() \
                if manifest.is_file() else names[0]
            path, suffix = scratch / root.lstrip("./"), ".dae"
        if suffix == ".dae":
            result = bpy.ops.wm.collada_import(filepath=str(path), import_units=True)
        else:
            # Our glTF rest pose is the nodes' pose (engine/assets/gltf.py): ask Blender for the same.
            result = bpy.ops.import_scene.gltf(filepath=str(path), guess_original_bind_pose=False)
    except (RuntimeError, OSError, zipfile.BadZipFile, IndexError) as exc:
        return f"{type(exc).__name__}: {exc}"
    if "FINISHED" not in result:
        return f"the importer returned {sorted(result)}"
    return None


def _bones() -> tuple[list[str], list[int], np.ndarray, dict[str, tuple[object, object]]]:
    """Every bone of every armature, parents first: names, parent indices, engine-world rest heads."""
    names, parents, heads, owner = [], [], [], {}
    for arm in (o for o in bpy.data.objects if o.type == "ARMATURE"):
        world = np.array(arm.matrix_world)
        pending = [b for b in arm.data.bones if b.parent is None]
        while pending:
            bone = pending.pop(0)
            index = {n: i for i, n in enumerate(names)}
            names.append(bone.name)
            parents.append(index[bone.parent.name] if bone.parent is not None else -1)
            head = BLENDER_TO_ENGINE @ world @ np.array([*bone.head_local, 1.0])
            heads.append(head[:3])
            owner[bone.name] = (arm, bone)
            pending.extend(bone.children)
    return names, parents, np.array(heads).reshape(-1, 3), owner


def _set_pose(owner: dict[str, tuple[object, object]], posed: bool) -> None:
    """Every pose bone at rest, or turned by the test pose (:func:`pose.joint_turn`)."""
    for name, (arm, bone) in owner.items():
        basis = np.eye(4)
        if posed:
            world = BLENDER_TO_ENGINE @ np.array(arm.matrix_world)
            rest = np.array(bone.matrix_local)  # armature space
            head = (world @ np.array([*bone.head_local, 1.0]))[:3]
            turn_armature = np.linalg.inv(world) @ joint_turn(name, head) @ world
            basis = np.linalg.inv(rest) @ turn_armature @ rest
        arm.pose.bones[name].matrix_basis = basis.T.tolist()  # mathutils takes rows
    bpy.context.view_layer.update()


def _mesh_vertices() -> tuple[list[str], list[np.ndarray]]:
    """Per mesh object, its evaluated vertices in engine-world axes."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    names, out = [], []
    for obj in _model_meshes():
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        co = np.array([v.co for v in mesh.vertices], dtype=float).reshape(-1, 3)
        world = BLENDER_TO_ENGINE @ np.array(evaluated.matrix_world)
        out.append(co @ world[:3, :3].T + world[:3, 3])
        names.append(obj.name)
        evaluated.to_mesh_clear()
    return names, out


def _model_meshes() -> list:
    """The mesh objects of the model: not the bone shapes an importer adds (the glTF importer's
    icosphere) nor objects outside the scene."""
    shapes = {pb.custom_shape for o in bpy.data.objects if o.type == "ARMATURE" for pb in o.pose.bones}
    scene = set(bpy.context.scene.objects)
    return [o for o in bpy.data.objects if o.type == "MESH" and o not in shapes and o in scene]


def _deformed_mask(obj) -> np.ndarray:
    """Vertices of ``obj`` an armature modifier moves: a weight above zero in a group named as a bone."""
    arms = [m.object for m in obj.modifiers if m.type == "ARMATURE" and m.object is not None]
    bone_names = {b.name for a in arms for b in a.data.bones}
    groups = {g.index for g in obj.vertex_groups if g.name in bone_names}
    return np.array([any(g.group in groups and g.weight > 0 for g in v.groups) for v in obj.data.vertices],
                    dtype=bool)


def read(path: Path, out: Path) -> None:
    """Import ``path`` with Blender and write the ``.npz`` described in the module docstring."""
    with tempfile.TemporaryDirectory() as tmp:
        problem = _import(path, Path(tmp))
        if problem is not None:
            np.savez(out, ok=False, problem=problem)
            return
        for obj in bpy.data.objects:
            obj.animation_data_clear()
            if obj.type == "ARMATURE":
                obj.data.pose_position = "POSE"
        unit = bpy.context.scene.unit_settings.scale_length  # the COLLADA importer keeps file units
        names, parents, heads, owner = _bones()
        _set_pose(owner, posed=False)
        meshes, rest = _mesh_vertices()
        deformed = [_deformed_mask(bpy.data.objects[m]) for m in meshes]
        _set_pose(owner, posed=True)
        _, posed = _mesh_vertices()
    heads, rest, posed = heads * unit, [r * unit for r in rest], [p * unit for p in posed]
    counts = [len(r) for r in rest]
    np.savez(out, ok=True, info=json.dumps({"bones": names, "parents": parents, "meshes": meshes,
                                            "counts": counts, "version": bpy.app.version_string}),
             heads=heads, rest=np.concatenate(rest or [np.zeros((0, 3))]),
             posed=np.concatenate(posed or [np.zeros((0, 3))]),
             deformed=np.concatenate(deformed or [np.zeros(0, dtype=bool)]))


if __name__ == "__main__":
    read(Path(sys.argv[1]), Path(sys.argv[2]))
