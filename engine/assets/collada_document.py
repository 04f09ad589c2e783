"""COLLADA document access: namespaced lookup, ``#id`` references, checked arrays and sources.

Every array is checked against its declared ``count`` and for NaN / infinity,
every accessor against the length of its array, before anything is allocated
from a declared size; each failure names the element (tag, id, line).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from lxml import etree

from engine.assets.errors import ModelLoadError

Array = np.ndarray
Element = etree._Element

COLLADA_NAMESPACES = (
    "http://www.collada.org/2005/11/COLLADASchema",
    "http://www.collada.org/2008/03/COLLADASchema",
)

MAX_MAGNITUDE = 1e18
"""Largest accepted absolute value of a number (a light year is 9.5e15 m; squares stay finite)."""

DECIMAL_COMMA = re.compile(r"[+-]?[0-9]+,[0-9]+")
"""A number written with a decimal comma (``-7,589569``), as exporters run in such a locale write
them (Autodesk's FBX COLLADA exporter: assimp's ``earthCylindrical.DAE``, ``teapots.DAE``)."""


def decimal_point(token: str) -> str:
    """``token`` with a decimal comma made a point (``0,01`` -> ``0.01``); any other token as it is."""
    return token.replace(",", ".", 1) if DECIMAL_COMMA.fullmatch(token) else token


_PARAM_WIDTH = {"float4x4": 16, "float3x3": 9, "float2x2": 4, "float4": 4, "float3": 3, "float2": 2}


def describe(el: Element) -> str:
    """``<tag id="..." sid="...">`` (line N) for error messages."""
    tag = etree.QName(el).localname if isinstance(el.tag, str) else "?"
    attrs = "".join(f' {k}="{el.get(k)}"' for k in ("id", "sid", "name", "semantic") if el.get(k))
    line = f" (line {el.sourceline})" if el.sourceline else ""
    return f"<{tag}{attrs}>{line}"


@dataclass(frozen=True)
class SourceData:
    """The values of one ``<source>`` through its accessor.

    Attributes:
        values: ``(count, width)`` float64 for numeric arrays, or a list of
            ``count`` strings for ``Name_array`` / ``IDREF_array``.
        element: the ``<source>`` element (for messages).
    """

    values: Array | list[str]
    element: Element

    @property
    def count(self) -> int:
        """Number of accessor elements."""
        return len(self.values)


class ColladaDocument:
    """A parsed COLLADA document: element lookup by tag and by ``#id``."""

    def __init__(self, path: str, root: Element) -> None:
        self.path = path
        qname = etree.QName(root)
        if qname.localname != "COLLADA":
            raise ModelLoadError(path, describe(root),
                                 "root element is not <COLLADA>: not a COLLADA document")
        if qname.namespace not in (None, *COLLADA_NAMESPACES):
            raise ModelLoadError(path, describe(root), f"unknown namespace {qname.namespace!r}")
        self.root = root
        self.namespace = qname.namespace
        self.version = root.get("version", "")
        self._ids: dict[str, Element] = {}
        self._clashes: dict[str, Element] = {}
        first_text: dict[str, bytes] = {}
        for el in root.iterfind(".//*[@id]"):
            ident = el.get("id")
            first = self._ids.setdefault(ident, el)
            if first is not el and ident not in self._clashes:
                if ident not in first_text:
                    first_text[ident] = etree.tostring(first, with_tail=False)
                if etree.tostring(el, with_tail=False) != first_text[ident]:
                    self._clashes[ident] = el

    # -- lookup --------------------------------------------------------------------
    def tag(self, name: str) -> str:
        """Qualified tag name."""
        return f"{{{self.namespace}}}{name}" if self.namespace else name

    def local(self, el: Element) -> str:
        """Local (unqualified) tag name of ``el``."""
        return etree.QName(el).localname if isinstance(el.tag, str) else ""

    def child(self, el: Element, name: str) -> Element | None:
        """First child called ``name`` or None."""
        return el.find(self.tag(name))

    def children(self, el: Element, name: str) -> list[Element]:
        """All children called ``name``."""
        return el.findall(self.tag(name))

    def find_path(self, el: Element, path: str) -> Element | None:
        """First descendant along ``a/b/c`` (local names) or None."""
        return el.find("/".join(self.tag(p) for p in path.split("/")))

    def require(self, el: Element, name: str) -> Element:
        """The child ``name``; error naming ``el`` if absent."""
        found = self.child(el, name)
        if found is None:
            raise self.error(el, f"missing child <{name}>")
        return found

    def element_by_id(self, ident: str) -> Element | None:
        """The element with ``id`` or None.

        Exporters repeat ids (Blender 2.48's Illusoft exporter writes one ``<image>`` per use,
        ColladaMaya an empty ``<light>`` before the full one): copies of one element stand for it,
        and ids never looked up do no harm, so only a lookup of an id that names different elements
        is refused.

        Raises:
            ModelLoadError: ``ident`` names two different elements.
        """
        clash = self._clashes.get(ident)
        if clash is not None:
            raise self.error(clash, f"duplicate id {ident!r} (first used by {describe(self._ids[ident])}): "
                                    "references to it are ambiguous")
        return self._ids.get(ident)

    def resolve(self, url: str | None, referrer: Element, what: str = "url") -> Element:
        """The element a ``#id`` reference (or bare id) points at.

        Raises:
            ModelLoadError: missing reference, external document, or no such id.
        """
        if not url:
            raise self.error(referrer, f"missing {what} reference")
        url = url.strip()
        if url.startswith("#"):
            ident = url[1:]
        elif "#" in url:
            raise self.error(referrer, f"{what} {url!r} refers to another document (not supported)")
        else:
            ident = url
        found = self.element_by_id(ident)
        if found is None:
            raise self.error(referrer, f"{what} {url!r}: no element with id {ident!r} in the document")
        return found

    def error(self, el: Element, problem: str) -> ModelLoadError:
        """A ModelLoadError naming this file and ``el``."""
        return ModelLoadError(self.path, describe(el), problem)

    # -- typed content ---------------------------------------------------------------
    def floats(self, el: Element, expected: int | None = None) -> Array:
        """Whitespace-separated finite floats of ``el``'s text (``count`` attribute checked if present)."""
        tokens = (el.text or "").split()
        declared = el.get("count")
        if declared is not None:
            self._check_count(el, declared, len(tokens))
        if expected is not None and len(tokens) != expected:
            raise self.error(el, f"expected {expected} numbers, found {len(tokens)}")
        try:
            values = np.array(tokens, dtype=np.float64)
        except ValueError:
            tokens = [decimal_point(t) for t in tokens]
            bad = next((t for t in tokens if not _is_float(t)), None)
            if bad is not None:
                raise self.error(el, f"{bad!r} is not a number") from None
            values = np.array(tokens, dtype=np.float64)
        if not np.all(np.isfinite(values)):
            where = int(np.nonzero(~np.isfinite(values))[0][0])
            raise self.error(el, f"value {where} is {tokens[where]!r}: NaN or infinity is not allowed")
        if values.size and np.abs(values).max() > MAX_MAGNITUDE:
            where = int(np.argmax(np.abs(values)))
            raise self.error(el, f"value {where} is {tokens[where]!r}: magnitudes above {MAX_MAGNITUDE:g} "
                                 "are refused (they overflow once multiplied)")
        return values

    def ints(self, el: Element) -> Array:
        """Whitespace-separated integers of ``el``'s text as int64."""
        tokens = (el.text or "").split()
        declared = el.get("count")
        if declared is not None:
            self._check_count(el, declared, len(tokens))
        try:
            return np.array(tokens, dtype=np.int64)
        except (ValueError, OverflowError):
            bad = next(t for t in tokens if not _is_int(t))
            raise self.error(el, f"{bad!r} is not an integer (or out of range)") from None

    def names(self, el: Element) -> list[str]:
        """Whitespace-separated names of a ``Name_array`` / ``IDREF_array``."""
        tokens = (el.text or "").split()
        declared = el.get("count")
        if declared is not None:
            self._check_count(el, declared, len(tokens))
        return tokens

    def int_attribute(self, el: Element, name: str, default: int | None = None, minimum: int = 0) -> int:
        """Integer attribute ``name`` of ``el`` (>= ``minimum``)."""
        raw = el.get(name)
        if raw is None:
            if default is None:
                raise self.error(el, f"missing attribute {name!r}")
            return default
        try:
            value = int(raw)
        except ValueError:
            raise self.error(el, f"attribute {name}={raw!r} is not an integer") from None
        if value < minimum:
            raise self.error(el, f"attribute {name}={value} must be >= {minimum}")
        return value

    def _check_count(self, el: Element, declared: str, actual: int) -> None:
        try:
            n = int(declared)
        except ValueError:
            raise self.error(el, f"count={declared!r} is not an integer") from None
        if n != actual:
            raise self.error(el, f"count={n} but the array holds {actual} values")

    # -- sources -----------------------------------------------------------------------
    def source(self, url: str | None, referrer: Element) -> SourceData:
        """Read the ``<source>`` a reference points at, through its accessor."""
        el = self.resolve(url, referrer, "source")
        if self.local(el) != "source":
            raise self.error(referrer, f"source {url!r} points at {describe(el)}, not a <source>")
        return self.read_source(el)

    def read_source(self, el: Element) -> SourceData:
        """Values of a ``<source>`` element: ``(count, width)`` floats or a list of names."""
        accessor = self.find_path(el, "technique_common/accessor")
        if accessor is None:
            raise self.error(el, "missing <technique_common><accessor>")
        array_el = self.resolve(accessor.get("source"), accessor, "accessor source")
        kind = self.local(array_el)
        count = self.int_attribute(accessor, "count")
        stride = self.int_attribute(accessor, "stride", 1, minimum=1)
        offset = self.int_attribute(accessor, "offset", 0)
        params = self.children(accessor, "param")
        widths = [_PARAM_WIDTH.get((p.get("type") or "").lower(), 1) for p in params] or [stride]
        named = [i for i, p in enumerate(params) if p.get("name")] or list(range(len(widths)))
        starts = np.concatenate([[0], np.cumsum(widths)[:-1]]).astype(np.int64)
        columns = np.concatenate([starts[i] + np.arange(widths[i]) for i in named]).astype(np.int64)
        if sum(widths) > stride:
            raise self.error(accessor, f"params span {sum(widths)} values but stride is {stride}")
        if kind in ("Name_array", "IDREF_array"):
            values: Array | list[str] = self.names(array_el)
        elif kind in ("float_array", "int_array"):
            values = self.floats(array_el)
        else:
            raise self.error(array_el, f"unsupported array type <{kind}> for a source")
        needed = offset + (count - 1) * stride + sum(widths) if count else 0
        if needed > len(values):
            raise self.error(accessor, f"count={count} stride={stride} offset={offset} needs {needed} values "
                                       f"but {describe(array_el)} holds {len(values)}")
        index = offset + np.arange(count, dtype=np.int64)[:, None] * stride + columns
        if isinstance(values, list):
            return SourceData([values[int(i)] for i in index[:, 0]], el)
        return SourceData(values[index], el)


def _is_float(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _is_int(token: str) -> bool:
    try:
        int(token)
    except ValueError:
        return False
    return -(2 ** 63) <= int(token) < 2 ** 63
