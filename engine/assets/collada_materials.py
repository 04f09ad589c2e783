"""COLLADA materials: diffuse colour and texture from ``<effect>`` / ``<image>``.

The diffuse texture is followed through ``<texture texture=sampler>`` ->
``sampler2D <source>`` -> ``surface <init_from>`` -> ``<image>`` (COLLADA
1.4; 1.5's ``<instance_image>`` and ``<init_from><ref>`` too, and a texture
naming an image id directly). When that gives no existing image, the
source's ``<material>_D.png`` convention next to the model is tried.
"""

from __future__ import annotations

import numpy as np

from engine.assets.collada_archive import ColladaFile
from engine.assets.collada_document import ColladaDocument, Element, describe
from engine.assets.model import Material

SHADING_MODELS = ("phong", "lambert", "blinn", "constant")


class MaterialTable:
    """Materials of one document, each read once, indexed in first-use order."""

    def __init__(self, doc: ColladaDocument, source: ColladaFile) -> None:
        self._doc = doc
        self._source = source
        self.materials: list[Material] = []
        self._index: dict[str, int] = {}
        self.notes: list[str] = []
        """Material bindings read otherwise than written (``metadata["material_notes"]``)."""

    def index_for(self, symbol: str | None, instance: Element) -> int:
        """Material index for a primitive's ``material`` symbol under a geometry/controller instance."""
        doc = self._doc
        bound: dict[str, str] = {}
        for im in instance.iterfind(".//" + doc.tag("instance_material")):
            bound.setdefault(im.get("symbol") or "", im.get("target") or "")
        target = bound.get(symbol) if symbol is not None else None
        if symbol is None and len(bound) == 1:
            target = next(iter(bound.values()))
        if target is not None:
            if target.startswith("#") and doc.element_by_id(target[1:]) is None:
                # ColladaMaya's "empty tags" file binds a material it never writes; Blender draws
                # those faces without one: so do we, with the default material
                self.notes.append(f"{describe(instance)}: instance_material target {target!r} names no "
                                  "element: the default material")
                return self._default()
            element = doc.resolve(target, instance, "instance_material target")
        else:
            element = doc.element_by_id(symbol) if symbol else None
            if element is None or doc.local(element) != "material":
                return self._default()
        key = element.get("id") or describe(element)
        if key not in self._index:
            self._index[key] = len(self.materials)
            self.materials.append(self._read(element))
        return self._index[key]

    def _default(self) -> int:
        if "" not in self._index:
            self._index[""] = len(self.materials)
            self.materials.append(Material("default"))
        return self._index[""]

    def _read(self, material: Element) -> Material:
        doc = self._doc
        name = material.get("name") or material.get("id") or "material"
        color: tuple[float, float, float, float] | None = None
        path = data = None
        inst = doc.child(material, "instance_effect")
        if inst is None:
            raise doc.error(material, "missing <instance_effect>")
        effect = doc.resolve(inst.get("url"), inst, "instance_effect url")
        technique = doc.find_path(effect, "profile_COMMON/technique")
        shading = None
        if technique is not None:
            shading = next((c for c in technique if doc.local(c) in SHADING_MODELS), None)
        emissive = (0.0, 0.0, 0.0)
        if shading is not None:
            slot = doc.child(shading, "diffuse")
            if slot is None:
                slot = doc.child(shading, "emission")
            else:
                emissive = self._emission(shading)
            if slot is not None:
                col = doc.child(slot, "color")
                if col is not None:
                    values = doc.floats(col)
                    if values.size not in (3, 4):
                        raise doc.error(col, f"colour needs 3 or 4 values, has {values.size}")
                    rgba = np.clip(np.append(values, 1.0)[:4], 0.0, 1.0)
                    color = (float(rgba[0]), float(rgba[1]), float(rgba[2]), float(rgba[3]))
                tex = doc.child(slot, "texture")
                if tex is not None:
                    image = self._image_for_texture(effect, tex)
                    if image is not None:
                        path, data = self._image_file(image)
        if path is None and data is None:
            for stem in dict.fromkeys(n for n in (material.get("name"), material.get("id")) if n):
                stem = stem.replace("\\", "/").rsplit("/", 1)[-1]  # a name, never a path
                path, data = self._source.find_image(f"{stem}_D.png", describe(material))
                if path is not None or data is not None:
                    break
        if color is None:  # a textured slot has no colour: the texture is the colour, unscaled
            color = (0.8, 0.8, 0.8, 1.0) if path is None and data is None else (1.0, 1.0, 1.0, 1.0)
        return Material(name, color, path if data is None else None, data, emissive)

    def _emission(self, shading: Element) -> tuple[float, float, float]:
        """The ``<emission><color>`` of a shading element (black without one)."""
        doc = self._doc
        col = doc.find_path(shading, "emission/color")
        if col is None:
            return (0.0, 0.0, 0.0)
        values = doc.floats(col)
        if values.size not in (3, 4):
            raise doc.error(col, f"colour needs 3 or 4 values, has {values.size}")
        rgb = np.clip(values[:3], 0.0, 1.0)
        return (float(rgb[0]), float(rgb[1]), float(rgb[2]))

    def _image_for_texture(self, effect: Element, tex: Element) -> Element | None:
        doc = self._doc
        ref = tex.get("texture") or ""
        params = {p.get("sid"): p for p in effect.iter(doc.tag("newparam"))}
        sampler = params.get(ref)
        if sampler is None:
            direct = doc.element_by_id(ref)
            return direct if direct is not None and doc.local(direct) == "image" else None
        sampler2d = doc.child(sampler, "sampler2D")
        if sampler2d is None:
            return None
        inst = doc.child(sampler2d, "instance_image")
        if inst is not None:
            return doc.resolve(inst.get("url"), inst, "instance_image url")
        src = doc.child(sampler2d, "source")
        surface = params.get((src.text or "").strip()) if src is not None else None
        init = doc.find_path(surface, "surface/init_from") if surface is not None else None
        if init is None or not (init.text or "").strip():
            return None
        image = doc.element_by_id(init.text.strip())
        if image is None or doc.local(image) != "image":
            raise doc.error(init, f"surface init_from {init.text.strip()!r}: no <image> with that id")
        return image

    def _image_file(self, image: Element) -> tuple[str | None, bytes | None]:
        doc = self._doc
        init = doc.child(image, "init_from")
        if init is None:
            return None, None
        ref = doc.child(init, "ref")
        uri = (ref.text if ref is not None else init.text) or ""
        return self._source.find_image(uri, describe(image))
