"""Choose the model's inverse bind matrices and put every glTF mesh in their bind space.

glTF skinned vertices live in each skin's bind space, and the node pose stored
in the file (our rest pose) may be the bind pose only up to a placement: the
CesiumMan skin binds a Z-up mesh that a ``Z_UP`` node turns upright. With
``C_j = rest_global_j @ ibm_j``:

* **rest is the bind pose** (every vertex's weighted joints share one ``C_j``):
  vertices become ``sum w C_j v`` (the mesh as it stands in the rest pose, in
  model space) and the inverse bind matrices become ``inverse(rest_global)``.
  Every pose then skins exactly as the file's matrices would, and
  :meth:`Model.bounds` is the standing character. Several skins over the same
  joints merge for free.
* **otherwise** (RobotExpressive's hands, a rig saved in another pose) the file's
  inverse bind matrices are kept for the joints that weight vertices (from the
  first skin that lists them; a later skin's vertices get the common correction
  matrix, refused when there is none) and ``inverse(rest_global)`` elsewhere.

Rigid parts (unskinned meshes) are stored so that ``rest_global_a @ ibm_a`` of
their anchor joint ``a`` puts them where their node's scene transform does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.errors import ModelLoadError
from engine.assets.gltf_nodes import JointTree, NodeTree
from engine.assets.model import MeshPrimitive
from engine.skeleton import Skeleton
from engine.skinning import skin_vertices

Array = np.ndarray

REBIND_TOLERANCE = 1e-4
"""Relative disagreement of ``C_j`` (linear part; translation relative to the rig's size) allowed."""


@dataclass(eq=False)
class RawPrimitive:
    """One triangle primitive as read from the file, before binding.

    Attributes:
        name: ``node/mesh/primitive`` label.
        positions: ``(N, 3)`` file positions (skin bind space, or node space when rigid).
        normals: ``(N, 3)`` unit normals in the same space.
        uvs: ``(N, 2)`` texture coordinates, v up.
        indices: ``(T, 3)`` uint32 triangles.
        material: material index, -1 for the default material.
        node: the node instancing the mesh.
        skin: skin index, or None for a rigid part.
        joints: ``(N, 4)`` skeleton joint indices (skinned only).
        weights: ``(N, 4)`` weights summing to 1 (skinned only).
        anchor: skeleton joint a rigid part follows.
    """

    name: str
    positions: Array
    normals: Array
    uvs: Array
    indices: Array
    material: int
    node: int
    skin: int | None = None
    joints: Array | None = None
    weights: Array | None = None
    anchor: int = 0


def bind_meshes(path: str, joints: JointTree, tree: NodeTree, raws: list[RawPrimitive],
                skipped: list[str]) -> tuple[Skeleton, list[MeshPrimitive], bool]:
    """Final skeleton and drawable primitives (see the module docstring).

    Rigid parts whose node is scaled to nothing (hidden) are left out and named in ``skipped``.

    Returns:
        ``(skeleton, meshes, rest_is_bind)``.

    Raises:
        ModelLoadError: two skins bind shared joints differently and no common
            correction maps one onto the other; transforms that overflow float32.
    """
    rest = joints.skeleton
    rest_global = rest.rest_global()
    palettes = [rest_global @ ibm for ibm in joints.skin_ibm]
    skinned = [r for r in raws if r.skin is not None]
    size = max(float(np.ptp(rest_global[:, :3, 3], axis=0).max()), 1e-6)
    rest_is_bind = all(_influences_agree(palettes[r.skin], r.joints, r.weights, size) for r in skinned)
    if rest_is_bind:
        ibm = np.linalg.inv(rest_global)
    else:
        ibm = _file_inverse_binds(path, joints, skinned, np.linalg.inv(rest_global))
    meshes = []
    for r in raws:
        if r.skin is None:
            if not abs(np.linalg.det(tree.global_[r.node][:3, :3])) > 1e-30:
                skipped.append(f"{r.name} (its node is scaled to zero)")
                continue
            m = np.linalg.inv(rest_global[r.anchor] @ ibm[r.anchor]) @ tree.global_[r.node]
            pos, nrm, flip = _transform(m, r.positions, r.normals)
            jnt = np.zeros((pos.shape[0], 4), dtype=np.int64)
            jnt[:, 0] = r.anchor
            wgt = np.zeros((pos.shape[0], 4))
            wgt[:, 0] = 1.0
        elif rest_is_bind:
            pos, nrm = skin_vertices(r.positions, r.joints, r.weights, palettes[r.skin], r.normals)
            first = r.joints[0, np.argmax(r.weights[0])]
            jnt, wgt, flip = r.joints, r.weights, bool(np.linalg.det(palettes[r.skin][first, :3, :3]) < 0)
        else:
            corr = _skin_correction(path, r, joints.skin_ibm[r.skin], ibm)
            pos, nrm, flip = _transform(corr, r.positions, r.normals)
            jnt, wgt = r.joints, r.weights
        indices = r.indices[:, ::-1].copy() if flip else r.indices
        if not (np.all(np.abs(pos) < np.finfo(np.float32).max) and np.all(np.isfinite(nrm))):
            raise ModelLoadError(path, f"nodes[{r.node}]", f"transforms take {r.name} out of the float range")
        meshes.append(MeshPrimitive(r.name, pos.astype(np.float32), nrm.astype(np.float32),
                                    r.uvs.astype(np.float32), indices, jnt.astype(np.uint16),
                                    wgt.astype(np.float32), r.material, r.skin is not None))
    try:
        skel, order = Skeleton.build(rest.names, rest.parents, rest.rest_local, ibm)
    except ValueError as exc:
        raise ModelLoadError(path, "skins[*].inverseBindMatrices", str(exc)) from None
    if not np.array_equal(order, np.arange(rest.joint_count)):
        raise AssertionError("a parent-first skeleton must keep its order when rebuilt")
    return skel, meshes, rest_is_bind


def _influences_agree(palette: Array, joints: Array, weights: Array, size: float) -> bool:
    """Whether each vertex's weighted joints share one ``C_j`` from ``palette`` ``(J, 4, 4)``."""
    c = palette[joints]  # (N, 4, 4, 4)
    ref = c[np.arange(joints.shape[0]), np.argmax(weights, axis=1)][:, None]
    used = weights > 0
    lin_scale = max(1.0, float(np.abs(ref[..., :3, :3]).max()))
    lin = np.abs(c[..., :3, :3] - ref[..., :3, :3]).max(axis=(-1, -2))
    trans = np.abs(c[..., :3, 3] - ref[..., :3, 3]).max(axis=-1)
    return bool(np.all((lin[used] <= REBIND_TOLERANCE * lin_scale)
                       & (trans[used] <= REBIND_TOLERANCE * size)))


def _file_inverse_binds(path: str, joints: JointTree, skinned: list[RawPrimitive], rest_ibm: Array) -> Array:
    """The file's inverse bind per weighted joint (first skin listing it), the rest pose's elsewhere."""
    ibm = rest_ibm.copy()
    chosen = np.zeros(ibm.shape[0], dtype=bool)
    for r in sorted(skinned, key=lambda r: r.skin):
        used = np.unique(r.joints[r.weights > 0])
        fresh = used[~chosen[used]]
        ibm[fresh] = joints.skin_ibm[r.skin][fresh]
        chosen[fresh] = True
    return ibm


def _skin_correction(path: str, r: RawPrimitive, skin_ibm: Array, ibm: Array) -> Array:
    """Matrix ``C`` with ``skin_ibm_j = ibm_j @ C`` for the joints weighting ``r`` (identity if equal)."""
    used = np.unique(r.joints[r.weights > 0])
    corr = np.linalg.inv(ibm[used]) @ skin_ibm[used]
    scale = max(1.0, float(np.abs(corr).max()))
    if np.abs(corr - corr[0]).max() > REBIND_TOLERANCE * scale:
        raise ModelLoadError(path, f"skins[{r.skin}].inverseBindMatrices",
                             f"binds joints shared with an earlier skin in another pose, not by one common "
                             f"transform ({r.name}): merging such skins is not supported")
    return corr[0]


def _transform(m: Array, positions: Array, normals: Array) -> tuple[Array, Array, bool]:
    """Transform ``(N, 3)`` points and normals by ``(4, 4)`` ``m``; also whether it mirrors (flip winding)."""
    lin = m[:3, :3]
    p = positions @ lin.T + m[:3, 3]
    n = normals @ np.linalg.inv(lin)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return p, n, bool(np.linalg.det(lin) < 0)
