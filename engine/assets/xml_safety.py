"""Safe XML parsing for model files: no entities, no DTDs, no network.

Model files come from anywhere. The parser never resolves entities, never
loads a DTD and never touches the network; a document whose DOCTYPE declares
entities is refused outright, so neither an external-entity payload (which
would copy a local file into the data) nor an entity-expansion bomb gets
anywhere; a reference to an entity an external DTD would define is refused
too, rather than silently dropped. Every failure is a
:class:`~engine.assets.errors.ModelLoadError`.
"""

from __future__ import annotations

from lxml import etree

from engine.assets.errors import ModelLoadError


def safe_xml_parser() -> etree.XMLParser:
    """A fresh lxml parser that resolves nothing and keeps libxml2's size limits (``huge_tree=False``)."""
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )


def parse_xml_bytes(data: bytes, path: str) -> etree._Element:
    """Parse a whole XML document safely and return its root element.

    Args:
        data: the encoded document (any encoding XML allows).
        path: file name used in error messages.

    Raises:
        ModelLoadError: not well-formed XML (including libxml2's entity
            amplification and size limits), or a DOCTYPE that declares entities.
    """
    try:
        root = etree.fromstring(data, safe_xml_parser())
    except etree.XMLSyntaxError as exc:
        raise ModelLoadError(path, "XML document", f"not well-formed XML: {exc}") from None
    except ValueError as exc:  # e.g. empty input
        raise ModelLoadError(path, "XML document", f"not XML: {exc}") from None
    if root is None:
        raise ModelLoadError(path, "XML document", "no root element")
    dtd = root.getroottree().docinfo.internalDTD
    if dtd is not None:
        names = [e.name for e in dtd.iterentities()]
        if names:
            raise ModelLoadError(
                path, "<!DOCTYPE>",
                f"declares entities {names[:5]}; documents with entity declarations are refused "
                "(external entities and entity expansion are not allowed)")
    for ref in root.iter(etree.Entity):  # references to entities of an external DTD, never resolved
        parent = ref.getparent()
        tag = etree.QName(parent).localname if parent is not None else "document"
        raise ModelLoadError(path, f"<{tag}> (line {ref.sourceline})",
                             f"entity reference {ref.text} is not allowed (entities are never resolved)")
    return root
