"""Where a COLLADA document and its images come from: a ``.dae`` file or a ``.zae`` zip archive.

A ``.zae`` names its document in ``manifest.xml`` (``<dae_root>``); without a
manifest the first ``.dae`` member is used. Member names that would leave the
archive (absolute, drive letters, ``..``) are refused, and members are read
with a size and compression-ratio cap, so a hostile archive can neither reach
outside itself nor exhaust memory. Images inside an archive travel as bytes;
nothing is extracted. Image files of a ``.dae`` must lie in the model's folder.
"""

from __future__ import annotations

import os
import posixpath
import re
import zipfile
from dataclasses import dataclass
from urllib.parse import unquote

from engine.assets.errors import ModelLoadError
from engine.assets.xml_safety import parse_xml_bytes

MAX_MEMBER_BYTES = 64 * 1024 * 1024
"""Largest archive member (document or image) that is read (the shared human.zae document is 1.7 MB)."""

MAX_COMPRESSION_RATIO = 100
"""Members over 1 MiB that inflate more than this are refused (XML and images compress far less)."""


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

        References are never followed outside the model: a file reference that
        leaves the model's folder (``..``, absolute, ``file:`` URI, a symlink out)
        falls back to the same file name inside the folder; URLs with another
        scheme are never fetched.

        Args:
            uri: the reference as written in the document (URL-encoded, relative or ``file:`` URI).
            where: the referencing element, for error messages.

        Returns:
            ``(None, None)`` when the image does not exist (or is a URL).

        Raises:
            ModelLoadError: a reference to an existing file outside the model's
                folder, or one that leaves a ``.zae`` archive.
        """
        ref = unquote(uri.strip()).replace("\\", "/")
        if ref.lower().startswith("file:"):
            ref = ref[5:].lstrip("/")
            ref = ref if len(ref) > 1 and ref[1] == ":" else "/" + ref  # file:///C:/x or file:///x
        elif re.match(r"[A-Za-z][A-Za-z0-9+.-]+:", ref):
            return None, None  # http:, https:, ...: never fetched
        if not ref:
            return None, None
        if self.member is not None:
            return None, self._archive_image(ref, uri, where)
        base = os.path.realpath(os.path.dirname(os.path.abspath(self.path)))
        candidate = os.path.normpath(os.path.join(base, ref))
        for option in (candidate, os.path.join(base, _basename(ref))):
            if os.path.isfile(option) and _within(os.path.realpath(option), base):
                return option, None
        if os.path.exists(candidate) and not _within(os.path.realpath(candidate), base):
            raise ModelLoadError(self.path, where,
                                 f"image {uri!r} points at a file outside the model's folder; refused")
        return None, None

    def _archive_image(self, ref: str, uri: str, where: str) -> bytes | None:
        name = posixpath.normpath(posixpath.join(posixpath.dirname(self.member or ""), ref))
        if not _safe_member(name):
            raise ModelLoadError(self.path, where, f"image {uri!r} leaves the archive; refused")
        with _open_zip(self.path) as zf:
            if name not in zf.namelist():
                return None
            return _read_member(self.path, zf, name)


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
    except Exception as exc:  # BadZipFile, OSError; NotImplementedError for a mangled version field (fuzzing)
        raise ModelLoadError(path, "zip archive", f"not a readable .zae (zip) archive: "
                                                  f"{type(exc).__name__}: {exc}") from None


def _read_member(path: str, zf: zipfile.ZipFile, name: str) -> bytes:
    info = zf.getinfo(name)
    where = f"zip member {name!r}"
    if info.file_size > MAX_MEMBER_BYTES:
        raise ModelLoadError(path, where,
                             f"{info.file_size} bytes uncompressed exceeds the {MAX_MEMBER_BYTES} byte limit")
    if info.file_size > 1024 * 1024 and info.file_size > MAX_COMPRESSION_RATIO * max(info.compress_size, 1):
        raise ModelLoadError(path, where, f"inflates {info.file_size / max(info.compress_size, 1):.0f}-fold "
                                          f"(more than {MAX_COMPRESSION_RATIO}x): refused as a zip bomb")
    try:
        return zf.read(name)
    except Exception as exc:  # zlib.error, encrypted (RuntimeError), unknown method (NotImplementedError)
        raise ModelLoadError(path, where, f"cannot be read: {type(exc).__name__}: {exc}") from None


def _safe_member(name: str) -> bool:
    """Whether a normalised member name stays inside the archive."""
    return bool(name) and not (name.startswith("/") or name == ".." or name.startswith("../")
                               or (len(name) > 1 and name[1] == ":"))


def _within(path: str, folder: str) -> bool:
    """Whether a real path lies inside a real folder."""
    return os.path.commonpath([path, folder]) == folder


def _basename(ref: str) -> str:
    return ref.replace("\\", "/").rsplit("/", 1)[-1]
