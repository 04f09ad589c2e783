"""Which scene node each joint of a COLLADA ``<skin>`` names, as the specification and real importers find it.

The specification (1.4.1, ``<instance_controller>``): the ``<skeleton>`` elements give the nodes
where the search for the skin's joints starts; a ``Name_array`` of joints holds sids, resolved
under those roots; an ``IDREF_array`` holds ids. Exporters stray from it in many small ways, and
importers (Blender's OpenCOLLADA importer, assimp, three.js) accept them; so does this:

* no ``<skeleton>``, or one naming no element, an element that is not a node or another document:
  that root is left out (the reason goes into the model's ``metadata["skeleton_notes"]``) and the
  joints are searched in the whole scene; a library node the scene never instances is instanced at
  the top of the scene as the skeleton (:func:`engine.assets.collada_scene.scene_nodes`);
* several ``<skeleton>`` elements: searched in their order, then the whole scene, so a root that
  holds only some of the joints finds those and the scene the rest;
* in each scope a joint name matches a node's ``sid`` first, then its ``id``, then its ``name``
  (an ``IDREF_array``: ``id``, then ``name``, then ``sid``), the first node in document order;
* one controller instanced twice with different ``<skeleton>`` roots binds each instance to the
  joints under its own root (two characters sharing one skin).
"""

from __future__ import annotations

import numpy as np

from engine.assets.collada_document import ColladaDocument, Element, describe
from engine.assets.collada_scene import SceneNode

_BY_SID = ("sid", "id", "name")
_BY_ID = ("id", "name", "sid")


class JointFinder:
    """Finds skin joints among the nodes of one visual scene (shared by every instance of the scene)."""

    def __init__(self, doc: ColladaDocument, nodes: list[SceneNode]) -> None:
        self.doc = doc
        self.nodes = nodes
        self.notes: list[str] = []
        end = np.arange(len(nodes)) + 1  # nodes are in pre-order: a subtree is range(root, end[root])
        for i in range(len(nodes) - 1, -1, -1):
            p = nodes[i].parent
            if p >= 0:
                end[p] = max(end[p], end[i])
        self._end = end
        self._tables: dict[tuple[int, tuple[str, ...]], dict[tuple[str, str], int]] = {}

    def skeleton_roots(self, instance: Element) -> list[int]:
        """Scene indices of the nodes the ``<skeleton>`` elements of ``instance`` name, in their order;
        a reference that names no instanced node is left out with a note."""
        doc, roots = self.doc, []
        for sk in doc.children(instance, "skeleton"):
            url = (sk.text or "").strip()
            ident = url[1:] if url.startswith("#") else url
            target = doc.element_by_id(ident) if ident and "#" not in ident else None
            if target is None or doc.local(target) != "node":
                what = ("is empty" if not url else f"{url!r} refers to another document" if "#" in ident
                        else f"{url!r} names no element" if target is None
                        else f"{url!r} names {describe(target)}, not a <node>")
                self.notes.append(f"{describe(sk)} {what}: the joints are searched in the whole scene")
                continue
            found = [i for i, n in enumerate(self.nodes) if n.element is target]
            if not found:
                self.notes.append(f"{describe(sk)} {url!r} names a node the scene does not instance: "
                                  "the joints are searched in the whole scene")
            roots.extend(found)
        return roots

    def find(self, instance: Element, names: list[str], names_are_ids: bool,
             controller: Element) -> list[int]:
        """Scene index of the node each of ``names`` refers to, for the skin ``instance`` binds.

        Raises:
            ModelLoadError: a joint no node of the scene answers to (naming the controller and joint).
        """
        attrs = _BY_ID if names_are_ids else _BY_SID
        scopes = [*self.skeleton_roots(instance), -1]  # -1: the whole scene
        found: list[int] = []
        for name in names:
            hit = next((table[key] for table in (self._table(s, attrs) for s in scopes)
                        for key in ((a, name) for a in attrs) if key in table), None)
            if hit is None:
                raise self.doc.error(controller, f"joint {name!r} is not a node of the visual scene "
                                                 f"(searched by {', then '.join(attrs)})")
            found.append(hit)
        return found

    def _table(self, root: int, attrs: tuple[str, ...]) -> dict[tuple[str, str], int]:
        """(attribute, value) -> first node in the subtree of ``root`` (-1: the whole scene)."""
        key = (root, attrs)
        if key not in self._tables:
            scope = range(len(self.nodes)) if root < 0 else range(root, int(self._end[root]))
            table: dict[tuple[str, str], int] = {}
            for i in scope:
                element = self.nodes[i].element
                for attr in attrs:
                    value = element.get(attr)
                    if value:
                        table.setdefault((attr, value), i)
            self._tables[key] = table
        return self._tables[key]
