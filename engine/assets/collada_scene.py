"""COLLADA visual scene: node transforms and the instanced node tree (file space, file units).

``<instance_node>`` is expanded, so joints kept in ``<library_nodes>`` appear
in the tree like any other node; cycles and runaway instancing are refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.assets.collada_document import ColladaDocument, Element, describe
from engine.maths.transforms import identity, rotation_axis_angle, scaling, translation

Array = np.ndarray

MAX_SCENE_NODES = 100_000
"""Refuse scenes whose instancing expands to more nodes than this."""


@dataclass
class SceneNode:
    """One instanced node of the visual scene.

    Attributes:
        element: its ``<node>`` element (shared by all instances of a library node).
        parent: index of the parent node in the scene list, -1 at the top.
        local: ``(4, 4)`` transform relative to the parent, file space.
        world: ``(4, 4)`` scene transform, file space.
        instances: its ``<instance_geometry>`` / ``<instance_controller>`` elements.
    """

    element: Element
    parent: int
    local: Array
    world: Array
    instances: list[Element] = field(default_factory=list)

    @property
    def is_joint(self) -> bool:
        """Declared ``type="JOINT"``."""
        return self.element.get("type", "NODE").upper() == "JOINT"

    @property
    def label(self) -> str:
        """The node's most specific name: sid, then id, then name."""
        return self.element.get("sid") or self.element.get("id") or self.element.get("name") or "node"


def lookat_matrix(eye: Array, interest: Array, up: Array) -> Array:
    """The ``<lookat>`` transform: places a node at ``eye`` with its -Z axis toward ``interest``.

    Args:
        eye, interest, up: ``(3,)`` points / direction in the parent's space.
    """
    forward = np.asarray(interest, float) - np.asarray(eye, float)
    side = np.cross(forward, up)
    if np.linalg.norm(forward) < 1e-12 or np.linalg.norm(side) < 1e-12:
        raise ValueError("eye equals interest or up is parallel to the view direction")
    forward /= np.linalg.norm(forward)
    side /= np.linalg.norm(side)
    true_up = np.cross(side, forward)
    m = identity()
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = side, true_up, -forward, eye
    return m


def skew_matrix(angle_deg: float, rotation_axis: Array, translation_axis: Array) -> Array:
    """The ``<skew>`` transform (RenderMan skew, as OpenCOLLADA writes it): ``I + tan(angle) b a^T``.

    Points move along the translation axis ``b`` by ``tan(angle)`` times their
    component along the rotation axis ``a`` (both normalised), so ``a`` turns
    by ``angle`` toward ``b`` when the two are perpendicular.
    """
    a = np.asarray(rotation_axis, float)
    b = np.asarray(translation_axis, float)
    if np.linalg.norm(a) < 1e-12 or np.linalg.norm(b) < 1e-12:
        raise ValueError("skew axis has zero length")
    if not -90.0 < angle_deg < 90.0:
        raise ValueError(f"skew angle {angle_deg} must lie strictly between -90 and 90 degrees")
    m = identity()
    m[:3, :3] += np.tan(np.radians(angle_deg)) * np.outer(b / np.linalg.norm(b), a / np.linalg.norm(a))
    return m


def node_transform(doc: ColladaDocument, node: Element) -> Array:
    """The ``(4, 4)`` local transform of a ``<node>``: its transform children multiplied in order.

    ``<matrix>``, ``<translate>``, ``<rotate>``, ``<scale>``, ``<lookat>`` and ``<skew>``; a
    ``<rotate>`` about a zero-length axis turns nothing.
    """
    m = identity()
    for el in node:
        kind = doc.local(el)
        if kind == "matrix":
            step = doc.floats(el, 16).reshape(4, 4)
        elif kind == "translate":
            step = translation(doc.floats(el, 3))
        elif kind == "rotate":
            v = doc.floats(el, 4)
            if np.linalg.norm(v[:3]) < 1e-12:  # about no axis (3ds Max's FBX exporter writes
                continue  # "0 0 0 0" pivots): no turn, as Blender and assimp read it
            step = rotation_axis_angle(v[:3], np.radians(v[3]))
        elif kind == "scale":
            step = scaling(doc.floats(el, 3))
        elif kind == "lookat":
            v = doc.floats(el, 9)
            try:
                step = lookat_matrix(v[:3], v[3:6], v[6:])
            except ValueError as exc:
                raise doc.error(el, str(exc)) from None
        elif kind == "skew":
            v = doc.floats(el, 7)
            try:
                step = skew_matrix(v[0], v[1:4], v[4:])
            except ValueError as exc:
                raise doc.error(el, str(exc)) from None
        else:
            continue
        m = m @ step
    return m


def visual_scene(doc: ColladaDocument) -> Element | None:
    """The instanced ``<visual_scene>`` (``<scene>``), else the first one, else None."""
    inst = doc.find_path(doc.root, "scene/instance_visual_scene")
    if inst is not None:
        return doc.resolve(inst.get("url"), inst, "visual scene url")
    return doc.find_path(doc.root, "library_visual_scenes/visual_scene")


def scene_nodes(doc: ColladaDocument) -> list[SceneNode]:
    """The instanced node tree, parent before child.

    Raises:
        ModelLoadError: ``<instance_node>`` cycles, references to missing nodes,
            more than :data:`MAX_SCENE_NODES` nodes, malformed transforms.
    """
    scene = visual_scene(doc)
    nodes: list[SceneNode] = []
    if scene is None:
        return nodes
    tops = doc.children(scene, "node")
    _check_expansion(doc, scene, tops)
    _expand(doc, tops, nodes)
    skeletons = _uninstanced_skeletons(doc, nodes)
    if skeletons:
        _check_expansion(doc, scene, tops + skeletons)
        _expand(doc, skeletons, nodes)
    return nodes


def _uninstanced_skeletons(doc: ColladaDocument, nodes: list[SceneNode]) -> list[Element]:
    """Library ``<node>`` elements a ``<skeleton>`` names but the scene never instances (the COLLADA-CTS
    ``instance_node_of_controller`` test, Maya's exports of it): the skeleton is instanced at the top of
    the scene, where Blender puts it, so the skin finds its joints."""
    present = {n.element for n in nodes}
    found: list[Element] = []
    for n in nodes:
        for inst in n.instances:
            for sk in doc.children(inst, "skeleton"):
                url = (sk.text or "").strip()
                target = doc.element_by_id(url[1:]) if url.startswith("#") else None
                if target is not None and doc.local(target) == "node" and target not in present:
                    present.add(target)
                    found.append(target)
    return found


def _expand(doc: ColladaDocument, tops: list[Element], nodes: list[SceneNode]) -> None:
    """Append the instanced trees under ``tops`` (top-level) to ``nodes``, parent before child."""
    stack: list[tuple[Element, int]] = [(el, -1) for el in reversed(tops)]
    while stack:
        el, parent = stack.pop()
        local = node_transform(doc, el)
        with np.errstate(over="ignore", invalid="ignore"):  # the loader checks what it derives from it
            world = local if parent < 0 else nodes[parent].world @ local
        kept = [c for c in el if doc.local(c) in ("instance_geometry", "instance_controller")]
        nodes.append(SceneNode(el, parent, local, world, kept))
        index = len(nodes) - 1
        stack.extend((k, index) for k in reversed(_child_nodes(doc, el)))


def _child_nodes(doc: ColladaDocument, el: Element) -> list[Element]:
    """Child ``<node>`` elements of a node, ``<instance_node>`` targets included, in document order."""
    kids: list[Element] = []
    for c in el:
        kind = doc.local(c)
        if kind == "node":
            kids.append(c)
        elif kind == "instance_node":
            target = doc.resolve(c.get("url"), c, "instance_node url")
            if doc.local(target) != "node":
                raise doc.error(c, f"url points at {describe(target)}, not a <node>")
            kids.append(target)
    return kids


def _check_expansion(doc: ColladaDocument, scene: Element, tops: list[Element]) -> None:
    """Refuse instancing cycles and trees that expand beyond :data:`MAX_SCENE_NODES`, before building.

    Counts the expanded tree per distinct node element (memoised, iterative), so a
    doubling chain of 40 instances is refused in microseconds.
    """
    # Keyed by the element proxies themselves: the dict keeps them alive, so lxml hands out the
    # same proxy for the same node and identity hashing is exact (and O(1), unlike getpath).
    size: dict[Element, int] = {}
    active: set[Element] = set()
    for top in tops:
        stack: list[tuple[Element, bool]] = [(top, False)]
        while stack:
            el, done = stack.pop()
            if done:
                active.discard(el)
                size[el] = min(1 + sum(size[k] for k in _child_nodes(doc, el)), MAX_SCENE_NODES + 1)
                continue
            if el in size:
                continue
            if el in active:
                raise doc.error(el, "<instance_node> cycle: the node instances itself")
            active.add(el)
            stack.append((el, True))
            stack.extend((k, False) for k in _child_nodes(doc, el))
    if sum(size[t] for t in tops) > MAX_SCENE_NODES:
        raise doc.error(scene, f"node instancing expands to more than {MAX_SCENE_NODES} nodes")


def nearest_ancestor(nodes: list[SceneNode], index: int, members: dict[int, int]) -> int | None:
    """The value in ``members`` (node index -> anything) of the nearest ancestor-or-self of ``index``."""
    i = index
    while i >= 0:
        if i in members:
            return members[i]
        i = nodes[i].parent
    return None
