"""glTF node hierarchy and skins -> one runtime :class:`~engine.skeleton.Skeleton`.

Decisions (documented for every consumer):

* The skeleton is the **union of the joints of all skins**, in order of first
  appearance, so a model whose meshes use several skins over the same bones
  (RobotExpressive: 4 skins, 43 joints each) gets one rig; each skin keeps its
  own inverse bind matrices until :mod:`engine.assets.gltf_bind` reconciles them.
* A joint's parent is its nearest *joint* ancestor; non-joint nodes in between
  (and above the roots: armature node, ``Z_UP`` fix-up node) are folded into
  the rest local, like the COLLADA loader folds the armature. Model space is
  the glTF scene space.
* Rest pose = the nodes' TRS / matrix as stored; a skin without
  ``inverseBindMatrices`` has identity ones, as the spec says.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.gltf_accessors import GltfDocument
from engine.maths.quaternions import quat_to_matrix
from engine.maths.transforms import compose_trs, identity
from engine.skeleton import Skeleton

Array = np.ndarray


@dataclass(frozen=True)
class NodeTree:
    """The checked node forest of one document.

    Attributes:
        parents: parent node per node ``(K,)``, -1 for roots.
        local: node local transforms ``(K, 4, 4)``.
        global_: node transforms in scene space ``(K, 4, 4)``.
        names: a unique label per node (its name, or ``node<i>``).
        scene_nodes: nodes of the chosen scene, parents before children.
    """

    parents: Array
    local: Array
    global_: Array
    names: list[str]
    scene_nodes: list[int]


def read_node_tree(d: GltfDocument) -> NodeTree:
    """Read ``nodes`` and the chosen scene (``scene`` or scene 0; all roots when there are no scenes).

    Raises:
        ModelLoadError: bad transforms, a node with two parents, a cycle, bad scene references.
    """
    nodes = d.array("nodes")
    count = len(nodes)
    parents = np.full(count, -1, dtype=int)
    for i, node in enumerate(nodes):
        kids = node.get("children", [])
        if not isinstance(kids, list):
            raise d.fail(f"nodes[{i}].children", "must be an array")
        for k, kid in enumerate(kids):
            c = d.ref(kid, f"nodes[{i}].children[{k}]", "nodes")
            if c == i:
                raise d.fail(f"nodes[{i}].children[{k}]", "a node cannot be its own child (cycle)")
            if parents[c] >= 0:
                raise d.fail(f"nodes[{i}].children[{k}]",
                             f"nodes[{c}] already has parent nodes[{parents[c]}] "
                             "(a node may have one parent; cycles are refused)")
            parents[c] = i
    order = _parent_first_order(d, parents)
    local = np.stack([_node_local(d, node, i) for i, node in enumerate(nodes)]) if count else identity((0,))
    global_ = local.copy()
    for i in order:
        if parents[i] >= 0:
            global_[i] = global_[parents[i]] @ local[i]
    names = _unique_names(nodes)
    roots = _scene_roots(d, parents)
    in_scene = np.zeros(count, dtype=bool)
    in_scene[roots] = True
    for i in order:
        if parents[i] >= 0 and in_scene[parents[i]]:
            in_scene[i] = True
    return NodeTree(parents, local, global_, names, [i for i in order if in_scene[i]])


def _parent_first_order(d: GltfDocument, parents: Array) -> list[int]:
    """Nodes sorted parents-first; a cycle (nodes that never reach a root) is an error."""
    children: list[list[int]] = [[] for _ in parents]
    for i, p in enumerate(parents):
        if p >= 0:
            children[p].append(i)
    order: list[int] = []
    stack = [i for i, p in enumerate(parents) if p < 0][::-1]
    while stack:
        i = stack.pop()
        order.append(i)
        stack.extend(children[i][::-1])
    if len(order) != len(parents):
        stuck = sorted(set(range(len(parents))) - set(order))
        raise d.fail(f"nodes[{stuck[0]}].children", f"cycle in the node hierarchy through nodes {stuck[:8]}")
    return order


_TRS = ("translation", "rotation", "scale")


def _node_local(d: GltfDocument, node: dict, i: int) -> Array:
    """Local transform of ``nodes[i]`` from ``matrix`` (column-major) or TRS."""
    where = f"nodes[{i}]"
    if "matrix" in node:
        m = d.numbers(node, "matrix", where, 16, ()).reshape(4, 4).T
        if abs(np.linalg.det(m[:3, :3])) < 1e-30:
            raise d.fail(f"{where}.matrix", "is singular")
        return m
    if not any(key in node for key in _TRS):
        return np.eye(4)  # no TRS to compose (0.35 ms a node: 10,000 empty nodes took 3.5 s)
    t = d.numbers(node, "translation", where, 3, (0.0, 0.0, 0.0))
    q = d.numbers(node, "rotation", where, 4, (0.0, 0.0, 0.0, 1.0))
    s = d.numbers(node, "scale", where, 3, (1.0, 1.0, 1.0))
    norm = np.linalg.norm(q)
    if norm < 1e-6:
        raise d.fail(f"{where}.rotation", "is a zero quaternion")
    r = identity()
    r[:3, :3] = quat_to_matrix(q / norm)
    return compose_trs(t, r, s)


def _unique_names(nodes: list[dict]) -> list[str]:
    """Node labels: the name, ``node<i>`` when missing, ``<name>_<i>`` on a clash."""
    raw = [n["name"] if isinstance(n.get("name"), str) and n["name"] else f"node{i}"
           for i, n in enumerate(nodes)]
    seen: dict[str, int] = {}
    for name in raw:
        seen[name] = seen.get(name, 0) + 1
    return [f"{name}_{i}" if seen[name] > 1 else name for i, name in enumerate(raw)]


def _scene_roots(d: GltfDocument, parents: Array) -> list[int]:
    """Root nodes of ``scenes[scene or 0]``; every parentless node when there are no scenes."""
    scenes = d.array("scenes")
    if not scenes:
        return [i for i, p in enumerate(parents) if p < 0]
    chosen = d.index(d.file.doc, "scene", "", "scenes", required=False) or 0
    roots = scenes[chosen].get("nodes", [])
    where = f"scenes[{chosen}].nodes"
    if not isinstance(roots, list):
        raise d.fail(where, "must be an array")
    out = []
    for k, root in enumerate(roots):
        r = d.ref(root, f"{where}[{k}]", "nodes")
        if parents[r] >= 0:
            raise d.fail(f"{where}[{k}]", f"nodes[{r}] is not a root (its parent is nodes[{parents[r]}])")
        out.append(r)
    return out


@dataclass(frozen=True)
class JointTree:
    """The joints of all skins as a rest-pose skeleton, with what the meshes need.

    Attributes:
        skeleton: rest skeleton (``"root"`` identity joint when there is no skin);
            its inverse bind matrices are the rest pose's, the skins' own are in
            ``skin_ibm`` (:mod:`engine.assets.gltf_bind` chooses the final ones).
        joint_of_node: skeleton joint index per node index, for joint nodes only.
        skin_joints: per skin, skeleton joint index per skin joint slot ``(n_s,)`` int.
        skin_ibm: per skin, inverse bind matrices ``(J, 4, 4)`` in skeleton order
            (the rest pose's for joints the skin does not list).
    """

    skeleton: Skeleton
    joint_of_node: dict[int, int]
    skin_joints: list[Array]
    skin_ibm: list[Array]


def build_joint_tree(d: GltfDocument, tree: NodeTree) -> JointTree:
    """One skeleton over the union of all skins' joints (see the module docstring).

    Raises:
        ModelLoadError: bad joint lists, missing, short or singular inverse bind matrices.
    """
    skins = d.array("skins")
    if not skins:
        skel, _ = Skeleton.build(["root"], [-1], identity((1,)))
        return JointTree(skel, {}, [], [])
    union: list[int] = []
    per_skin = [_read_skin(d, skin, s) for s, skin in enumerate(skins)]
    for joints, _ in per_skin:
        union.extend(n for n in joints if n not in union)
    is_joint = set(union)
    parents_in, local = [], []
    for node in union:
        if not abs(np.linalg.det(tree.global_[node][:3, :3])) > 1e-30:
            raise d.fail(f"nodes[{node}]", f"joint {tree.names[node]!r} has a singular (zero-scale) or "
                         "non-finite rest transform, so no inverse bind can be derived from it")
        m = tree.local[node]
        p = int(tree.parents[node])
        while p >= 0 and p not in is_joint:
            m = tree.local[p] @ m
            p = int(tree.parents[p])
        parents_in.append(union.index(p) if p >= 0 else -1)
        local.append(m)
    try:
        skel, order = Skeleton.build([tree.names[n] for n in union], parents_in, np.stack(local))
    except ValueError as exc:
        raise d.fail("skins", str(exc)) from None
    remap = np.argsort(order)
    joint_of_node = {node: int(remap[k]) for k, node in enumerate(union)}
    skin_joints, skin_ibm = [], []
    for joints, ibm in per_skin:
        slots = np.array([joint_of_node[n] for n in joints], dtype=np.int64)
        full = np.array(skel.inverse_bind)
        full[slots] = ibm
        skin_joints.append(slots)
        skin_ibm.append(full)
    return JointTree(skel, joint_of_node, skin_joints, skin_ibm)


def _read_skin(d: GltfDocument, skin: dict, s: int) -> tuple[list[int], Array]:
    """Joint node indices and ``(n, 4, 4)`` inverse bind matrices of ``skins[s]``."""
    where = f"skins[{s}]"
    joints = skin.get("joints")
    if not isinstance(joints, list) or not joints:
        raise d.fail(f"{where}.joints", "must be a non-empty array of node indices")
    nodes = [d.ref(j, f"{where}.joints[{k}]", "nodes") for k, j in enumerate(joints)]
    if len(set(nodes)) != len(nodes):
        raise d.fail(f"{where}.joints", "lists a node twice")
    acc = d.index(skin, "inverseBindMatrices", where, "accessors", required=False)
    if acc is None:
        return nodes, identity((len(nodes),))
    ibm = d.accessor(acc, types=("MAT4",), components=(5126,))
    if ibm.shape[0] < len(nodes):
        raise d.fail(f"{where}.inverseBindMatrices", f"accessors[{acc}] has {ibm.shape[0]} matrices "
                     f"for {len(nodes)} joints")
    ibm = ibm[:len(nodes)]
    if np.any(np.abs(np.linalg.det(ibm[:, :3, :3])) < 1e-30):
        raise d.fail(f"{where}.inverseBindMatrices", "holds a singular matrix")
    return nodes, ibm
