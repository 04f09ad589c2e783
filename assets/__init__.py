"""Default models and textures shipped with pyglet-gait, and the code that generates them.

The characters (``assets/characters/<name>.dae`` + ``<name>_D.png``) are made
by :mod:`assets.generate_characters` (``python -m assets.generate_characters``
rewrites them byte for byte); :mod:`assets.preview_characters` draws them and
:mod:`assets.skinning_quality` prints how cleanly they bend.
"""

from __future__ import annotations

import os

CHARACTER_NAMES: tuple[str, ...] = ("adult", "child", "tall")
"""The shipped characters: an adult of 1.75 m, a child of 1.25 m and a tall slim adult of 1.92 m."""

CHARACTER_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "characters")
"""Folder of the shipped character files."""


def character_path(name: str) -> str:
    """Absolute path of the shipped character ``name``'s COLLADA file.

    Raises:
        KeyError: ``name`` is not one of :data:`CHARACTER_NAMES` (the message lists them).
    """
    if name not in CHARACTER_NAMES:
        raise KeyError(f"no shipped character {name!r}; characters are {list(CHARACTER_NAMES)}")
    return os.path.join(CHARACTER_DIR, f"{name}.dae")
