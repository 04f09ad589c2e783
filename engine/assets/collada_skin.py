"""COLLADA ``<skin>`` reading: joints, inverse bind matrices and 4 influences per vertex (file space).

Influences are read for all vertices at once: the (ragged) ``<vcount>`` /
``<v>`` lists are scattered into a dense table, the 4 largest weights per
vertex are kept and renormalised to sum 1. Vertices without any weight (or
whose weights are all zero) are reported with joint -1, as are references to
the bind shape (joint index -1 in the file); the loader binds those rigidly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.collada_document import ColladaDocument, Element

Array = np.ndarray

MAX_INFLUENCES = 4


@dataclass
class RawSkin:
    """One ``<skin>``.

    Attributes:
        controller: the ``<controller>`` element.
        geometry: the ``<geometry>`` it deforms.
        bind_shape: ``(4, 4)`` bind shape matrix.
        joint_names: the skin's joint references (sids for ``Name_array``, ids for ``IDREF_array``).
        joints_are_ids: True for ``IDREF_array``.
        inverse_bind: ``(J, 4, 4)`` inverse bind matrices.
        joints: ``(V, 4)`` int64 skin joint indices per vertex, -1 for none / bind shape.
        weights: ``(V, 4)`` float64, rows sum to 1 (0 where a vertex has no weights).
        max_influences: the largest number of weights > 0 on one vertex in the file.
        unweighted: number of vertices with no usable weight.
        renormalised: number of vertices whose kept weights did not sum to 1.
    """

    controller: Element
    geometry: Element
    bind_shape: Array
    joint_names: list[str]
    joints_are_ids: bool
    inverse_bind: Array
    joints: Array
    weights: Array
    max_influences: int
    unweighted: int
    renormalised: int


def skin_geometry(doc: ColladaDocument, skin: Element) -> Element:
    """The ``<geometry>`` a ``<skin source>`` deforms, through ``<morph>`` controllers (base mesh)."""
    target = doc.resolve(skin.get("source"), skin, "skin source")
    for _ in range(32):
        kind = doc.local(target)
        if kind == "geometry":
            return target
        if kind == "controller":
            inner = doc.child(target, "skin")
            if inner is None:
                inner = doc.child(target, "morph")
            if inner is None:
                raise doc.error(target, "controller holds neither <skin> nor <morph>")
            target = doc.resolve(inner.get("source"), inner, "controller source")
            continue
        raise doc.error(skin, f"source points at <{kind}>, not a <geometry> or <controller>")
    raise doc.error(skin, "controller sources nest too deeply (cycle?)")


def read_skin(doc: ColladaDocument, controller: Element, vertex_count: int) -> RawSkin:
    """Read the ``<skin>`` of a ``<controller>`` whose mesh has ``vertex_count`` positions.

    Raises:
        ModelLoadError: missing parts, counts that do not match, joint / weight
            indices out of range, negative weights.
    """
    skin = doc.child(controller, "skin")
    if skin is None:
        raise doc.error(controller, "only <skin> controllers are supported here")
    geometry = skin_geometry(doc, skin)
    bsm_el = doc.child(skin, "bind_shape_matrix")
    bind_shape = doc.floats(bsm_el, 16).reshape(4, 4) if bsm_el is not None else np.eye(4)
    joints_el = doc.require(skin, "joints")
    names: list[str] | None = None
    ibm = None
    are_ids = False
    for inp in doc.children(joints_el, "input"):
        sem = (inp.get("semantic") or "").upper()
        src = doc.source(inp.get("source"), inp)
        if sem == "JOINT":
            if not isinstance(src.values, list):
                raise doc.error(inp, "JOINT source must be a Name_array or IDREF_array")
            names = src.values
            are_ids = doc.child(src.element, "IDREF_array") is not None
        elif sem == "INV_BIND_MATRIX":
            if isinstance(src.values, list) or src.values.shape[1] != 16:
                raise doc.error(inp, "INV_BIND_MATRIX source must hold float4x4 values")
            ibm = src.values.reshape(-1, 4, 4)
    if names is None or ibm is None:
        raise doc.error(joints_el, "needs JOINT and INV_BIND_MATRIX inputs")
    if len(names) != ibm.shape[0]:  # first: the singular-matrix message below names a joint per matrix
        raise doc.error(joints_el, f"{len(names)} joints but {ibm.shape[0]} inverse bind matrices")
    singular = np.abs(np.linalg.det(ibm[:, :3, :3])) < 1e-12
    if np.any(singular):
        raise doc.error(joints_el, f"inverse bind matrix of joint {names[int(np.argmax(singular))]!r} "
                                   "is singular")
    if np.abs(np.linalg.det(bind_shape[:3, :3])) < 1e-12:
        raise doc.error(bsm_el, "bind shape matrix is singular")
    vertex_weights = doc.require(skin, "vertex_weights")
    joints, weights, stats = _vertex_weights(doc, vertex_weights, len(names), vertex_count)
    return RawSkin(controller, geometry, bind_shape, names, are_ids, ibm, joints, weights, *stats)


def _vertex_weights(doc: ColladaDocument, vw: Element, joint_count: int,
                    vertex_count: int) -> tuple[Array, Array, tuple[int, int, int]]:
    count = doc.int_attribute(vw, "count")
    if count != vertex_count:
        raise doc.error(vw, f"count={count} but the skinned mesh has {vertex_count} vertices")
    joint_off = weight_off = None
    weight_values = None
    offsets = []
    for inp in doc.children(vw, "input"):
        sem = (inp.get("semantic") or "").upper()
        off = doc.int_attribute(inp, "offset")
        offsets.append(off)
        if sem == "JOINT":
            joint_off = off
        elif sem == "WEIGHT":
            weight_off = off
            src = doc.source(inp.get("source"), inp).values
            if isinstance(src, list):
                raise doc.error(inp, "WEIGHT source must be numeric")
            weight_values = src[:, 0]
    if joint_off is None or weight_off is None:
        raise doc.error(vw, "needs JOINT and WEIGHT inputs")
    stride = max(offsets) + 1
    vc_el, v_el = doc.child(vw, "vcount"), doc.child(vw, "v")
    vcount = doc.ints(vc_el) if vc_el is not None else np.zeros(0, dtype=np.int64)
    v = doc.ints(v_el) if v_el is not None else np.zeros(0, dtype=np.int64)
    if vcount.size != count:
        raise doc.error(vc_el if vc_el is not None else vw,
                        f"<vcount> has {vcount.size} entries, count={count}")
    if np.any(vcount < 0):
        raise doc.error(vc_el, "negative influence count")
    total = int(vcount.sum())
    if v.size != total * stride:
        raise doc.error(v_el if v_el is not None else vw,
                        f"<v> has {v.size} indices but <vcount> needs {total} pairs of {stride}")
    pairs = v.reshape(-1, stride)
    joint_index, weight_index = pairs[:, joint_off], pairs[:, weight_off]
    bad_j = (joint_index < -1) | (joint_index >= joint_count)
    if np.any(bad_j):
        raise doc.error(v_el, f"joint index {int(joint_index[bad_j][0])} out of range "
                              f"(skin has {joint_count} joints)")
    bad_w = (weight_index < 0) | (weight_index >= weight_values.size)
    if np.any(bad_w):
        raise doc.error(v_el, f"weight index {int(weight_index[bad_w][0])} out of range "
                              f"(weight source has {weight_values.size} values)")
    w = weight_values[weight_index]
    if np.any(w < -1e-6):
        raise doc.error(v_el, f"negative weight {float(w[w < -1e-6][0])}")
    w = np.maximum(w, 0.0)
    width = max(int(vcount.max()) if count else 0, MAX_INFLUENCES)
    rows = np.repeat(np.arange(count), vcount)
    cols = np.arange(total) - np.repeat(np.cumsum(vcount) - vcount, vcount)
    dense_w = np.zeros((count, width))
    dense_j = np.full((count, width), -1, dtype=np.int64)
    dense_w[rows, cols] = w
    dense_j[rows, cols] = joint_index
    order = np.argsort(-dense_w, axis=1, kind="stable")[:, :MAX_INFLUENCES]
    kept_w = np.take_along_axis(dense_w, order, axis=1)
    kept_j = np.take_along_axis(dense_j, order, axis=1)
    sums = kept_w.sum(axis=1)
    unweighted = sums <= 1e-12
    kept_w = np.where(unweighted[:, None], 0.0, kept_w / np.where(unweighted, 1.0, sums)[:, None])
    kept_j[kept_w <= 0.0] = -1
    stats = (int((dense_w > 0).sum(axis=1).max()) if count else 0,
             int(unweighted.sum()),
             int(np.sum(~unweighted & (np.abs(sums - 1.0) > 1e-4))))
    return kept_j, kept_w, stats
