"""Where a COLLADA document and its images come from: a ``.dae`` file or a ``.zae`` zip archive.

A ``.zae`` names its document in ``manifest.xml`` (``<dae_root>``); without a
manifest the first ``.dae`` member is used. Member names that would leave the
archive (absolute, drive letters, ``..``) are refused, and members are read
with a size cap, so a hostile archive can neither reach outside itself nor
exhaust memory. Images inside an archive travel as bytes; nothing is extracted.
"""

from __future__ import annotations

import os
import posixpath
import zipfile
from dataclasses import dataclass
from urllib.parse import unquote

from engine.assets.errors import ModelLoadError
from engine.assets.xml_safety import parse_xml_bytes

MAX_MEMBER_BYTES = 512 * 1024 * 1024
"""Largest archive member (document or image) that is read."""


@dataclass(frozen=True)
class ColladaFile:
    """The document bytes and how to find the images it references.

    Attributes:
        path: the file on disk (``.dae`` or ``.zae``).
        data: the COLLADA document.
        member: the document's name inside a ``.zae``, else None.
    """

    path: str
    data: bytes
    member: str | None = None

    def find_image(self, uri: str, where: str) -> tuple[str | None, bytes | None]:
        """Locate an image reference: ``(absolute path, None)`` for files, ``(None, bytes)`` in archives.

        Args:
            uri: the reference as written in the document (URL-encoded, relative or ``file:`` URI).
            where: the referencing element, for error messages.

        Returns:
            ``(None, None)`` when the image does not exist.

        Raises:
            ModelLoadError: an archive reference that leaves the archive.
        """
        ref = unquote(uri.strip())
        if ref.lower().startswith("file://"):
            ref = ref[7:]
            if len(ref) > 2 and ref[0] == "/" and ref[2] == ":":  # file:///C:/...
                ref = ref[1:]
        if not ref:
            return None, None
        if self.member is None:
            base = os.path.dirname(os.path.abspath(self.path))
            for candidate in (os.path.join(base, ref), os.path.join(base, _basename(ref))):
                if os.path.isfile(candidate):
                    return os.path.normpath(candidate), None
            return None, None
        name = posixpath.normpath(posixpath.join(posixpath.dirname(self.member), ref.replace("\\", "/")))
        if not _safe_member(name):
            raise ModelLoadError(self.path, where, f"image {uri!r} leaves the archive; refused")
        with _open_zip(self.path) as zf:
            if name not in zf.namelist():
                return None, None
            return None, _read_member(self.path, zf, name)


def open_collada(path: str) -> ColladaFile:
    """Read the COLLADA document of a ``.dae`` or ``.zae`` file.

    Raises:
        ModelLoadError: missing file, bad archive, no document in it, unsafe member names.
    """
    if not os.path.isfile(path):
        raise ModelLoadError(path, "file", "does not exist or is not a regular file")
    if not path.lower().endswith(".zae"):
        with open(path, "rb") as fh:
            return ColladaFile(path, fh.read())
    with _open_zip(path) as zf:
        names = zf.namelist()
        if "manifest.xml" in names:
            manifest = parse_xml_bytes(_read_member(path, zf, "manifest.xml"), f"{path}!manifest.xml")
            roots = [e for e in manifest.iter() if isinstance(e.tag, str) and e.tag.endswith("dae_root")]
            if not roots or not (roots[0].text or "").strip():
                raise ModelLoadError(path, "manifest.xml <dae_root>", "missing or empty")
            member = posixpath.normpath(unquote(roots[0].text.strip()).replace("\\", "/"))
            where = "manifest.xml <dae_root>"
        else:
            daes = [n for n in names if n.lower().endswith(".dae")]
            if not daes:
                raise ModelLoadError(path, "zip archive", "holds no manifest.xml and no .dae document")
            member = posixpath.normpath(daes[0].replace("\\", "/"))
            where = "zip member name"
        if not _safe_member(member):
            raise ModelLoadError(path, where, f"document {member!r} leaves the archive; refused")
        if member not in names:
            raise ModelLoadError(path, where, f"document {member!r} is not in the archive")
        return ColladaFile(path, _read_member(path, zf, member), member)


def _open_zip(path: str) -> zipfile.ZipFile:
    try:
        return zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as exc:
        raise ModelLoadError(path, "zip archive", f"not a readable .zae (zip) archive: {exc}") from None


def _read_member(path: str, zf: zipfile.ZipFile, name: str) -> bytes:
    info = zf.getinfo(name)
    if info.file_size > MAX_MEMBER_BYTES:
        raise ModelLoadError(path, f"zip member {name!r}",
                             f"{info.file_size} bytes uncompressed exceeds the {MAX_MEMBER_BYTES} byte limit")
    try:
        return zf.read(name)
    except (zipfile.BadZipFile, OSError, ValueError) as exc:
        raise ModelLoadError(path, f"zip member {name!r}", f"cannot be read: {exc}") from None


def _safe_member(name: str) -> bool:
    """Whether a normalised member name stays inside the archive."""
    return bool(name) and not (name.startswith("/") or name == ".." or name.startswith("../")
                               or (len(name) > 1 and name[1] == ":"))


def _basename(ref: str) -> str:
    return ref.replace("\\", "/").rsplit("/", 1)[-1]
