"""Model loading: plain data, no GL.

Public entry point: :func:`load_model`. Every failure is a
:class:`ModelLoadError` (a ``ValueError``) naming the file, the element and the
problem.
"""

from __future__ import annotations

import os

from engine.assets.errors import ModelLoadError
from engine.assets.model import Material, MeshPrimitive, Model

__all__ = ["Material", "MeshPrimitive", "Model", "ModelLoadError", "load_model"]


def load_model(path: str | os.PathLike[str]) -> Model:
    """Load a model file by its extension: ``.dae`` / ``.zae`` (COLLADA), ``.gltf`` / ``.glb``.

    Raises:
        ModelLoadError: missing file, unknown extension, or malformed content.
    """
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if not os.path.isfile(path):
        raise ModelLoadError(path, "file", "does not exist or is not a regular file")
    if ext in (".dae", ".zae"):
        from engine.assets.collada import load_collada

        return load_collada(path)
    if ext in (".gltf", ".glb"):
        from engine.assets.gltf import load_gltf

        return load_gltf(path)
    raise ModelLoadError(path, "file name", f"unknown model extension {ext!r} "
                         "(expected .dae, .zae, .gltf or .glb)")
