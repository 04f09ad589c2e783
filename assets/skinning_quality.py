"""How well a skinned model deforms when one joint bends: the figures the character tests bound.

``python -m assets.skinning_quality`` prints them for every shipped character
(knees and elbows at 90 degrees, ankles and a toe as in walking, hips,
shoulders, spine and neck), using the CPU reference skinning
(:func:`engine.skinning.skin_vertices`, linear blend).

Criteria:

* flip: a triangle flips when its bent normal points away (dot <= 0) from its
  rest normal turned by the rotation of its *dominant bone* (the joint with
  the largest summed weight on its three corners); ``worst_turn_deg`` is the
  largest angle between the two over all triangles (< 90 = no flip);
* collapse / tearing: each triangle's bent area over its rest area;
* pull: how much further from its nearest bone (parent-child joint segment)
  a vertex ends than it started, metres.
"""

from __future__ import annotations

import numpy as np

from engine.assets.model import Model
from engine.maths.transforms import rotation_x, rotation_z
from engine.skinning import skin_vertices, skinning_palette

Array = np.ndarray

BENDS: tuple[tuple[str, str, Array], ...] = (
    ("knee 90", "shin.L", rotation_z(-np.pi / 2)),
    ("elbow 90", "forearm.L", rotation_z(np.pi / 2)),
    ("ankle +29", "foot.L", rotation_z(0.5)),
    ("ankle -34", "foot.R", rotation_z(-0.6)),
    ("toe +34", "toe.L", rotation_z(0.6)),
    ("hip flex 69", "thigh.L", rotation_z(1.2)),
    ("hip extend 34", "thigh.R", rotation_z(-0.6)),
    ("hip abduct 34", "thigh.L", rotation_x(0.6)),
    ("shoulder flex 69", "upper_arm.L", rotation_z(1.2)),
    ("shoulder extend 46", "upper_arm.R", rotation_z(-0.8)),
    ("spine 29", "spine", rotation_z(0.5)),
    ("neck 29", "neck", rotation_x(0.5)),
)
"""Named test bends: (label, joint, local rotation applied after its rest transform). Knees bend back
(-Z), elbows, hips and shoulders flex forward (+Z); ``rotation_x`` on the left side abducts."""


def bend(model: Model, joint: str, rotation: Array) -> tuple[Array, Array, Array]:
    """Rest and bent vertices ``(N, 3)`` (metres, model space) and the palette ``(J, 4, 4)`` with
    ``joint``'s rest local transform followed by ``rotation`` ``(4, 4)``."""
    skel, mesh = model.skeleton, model.meshes[0]
    local = skel.rest_local.copy()
    j = skel.index(joint)
    local[j] = local[j] @ rotation
    palette = skinning_palette(skel.forward_kinematics(local), skel.inverse_bind)
    rest = mesh.positions.astype(float)
    return rest, skin_vertices(rest, mesh.joints, mesh.weights, palette), palette


def segment_distance(points: Array, a: Array, b: Array) -> Array:
    """Distance ``(N,)`` of ``(N, 3)`` points to the segment from ``a`` to ``b`` ``(3,)``."""
    ab = b - a
    t = np.clip((points - a) @ ab / max(float(ab @ ab), 1e-18), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * ab), axis=1)


def nearest_bone_distance(points: Array, joint_globals: Array, parents: Array) -> Array:
    """Distance ``(N,)`` of ``(N, 3)`` points to the nearest parent-child segment of ``(J, 4, 4)`` globals."""
    g = joint_globals[:, :3, 3]
    return np.min([segment_distance(points, g[p], g[j]) for j, p in enumerate(parents) if p >= 0], axis=0)


def deformation(model: Model, rest: Array, bent: Array, palette: Array) -> dict[str, float]:
    """``worst_turn_deg``, ``area_min``, ``area_max`` (ratios) and ``pull_m`` of one bend (see module)."""
    mesh, skel = model.meshes[0], model.skeleton
    tri0, tri1 = rest[mesh.indices], bent[mesh.indices]
    n0 = np.cross(tri0[:, 1] - tri0[:, 0], tri0[:, 2] - tri0[:, 0])
    n1 = np.cross(tri1[:, 1] - tri1[:, 0], tri1[:, 2] - tri1[:, 0])
    per_joint = np.zeros((mesh.vertex_count, skel.joint_count))
    np.add.at(per_joint, (np.arange(mesh.vertex_count)[:, None], mesh.joints.astype(int)), mesh.weights)
    dominant = np.argmax(per_joint[mesh.indices].sum(axis=1), axis=1)
    expected = np.einsum("tij,tj->ti", palette[dominant, :3, :3], n0)
    cos = np.einsum("ti,ti->t", expected, n1) / (
        np.linalg.norm(expected, axis=1) * np.maximum(np.linalg.norm(n1, axis=1), 1e-30))
    area = np.linalg.norm(n1, axis=1) / np.linalg.norm(n0, axis=1)
    posed = palette @ np.linalg.inv(skel.inverse_bind)
    pull = (nearest_bone_distance(bent, posed, skel.parents)
            - nearest_bone_distance(rest, skel.rest_global(), skel.parents))
    return {"worst_turn_deg": float(np.degrees(np.arccos(np.clip(cos.min(), -1.0, 1.0)))),
            "area_min": float(area.min()), "area_max": float(area.max()), "pull_m": float(pull.max())}


def main() -> int:
    """Print the figures of every bend for every shipped character."""
    from assets import CHARACTER_NAMES, character_path
    from engine.assets import load_model

    for name in CHARACTER_NAMES:
        model = load_model(character_path(name))
        h = model.bounds()[1][1]
        print(f"{name}: height {h:.3f} m, {model.triangle_count} triangles, {model.vertex_count} vertices")
        for label, joint, rotation in BENDS:
            f = deformation(model, *bend(model, joint, rotation))
            pull = 100.0 * f["pull_m"] / h
            print(f"  {label:20s} worst normal turn {f['worst_turn_deg']:5.1f} deg   triangle area "
                  f"x{f['area_min']:.2f}..x{f['area_max']:.2f}   pulled off its bone {pull:.2f} % H")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
