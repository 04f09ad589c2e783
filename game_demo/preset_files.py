"""Walking parameters saved from the demo as JSON preset files, written atomically.

A file is ``{"format_version": 1, "speed": v, "overrides": {field: value}}``:
the gait package's own preset layout (``gait_systems/presets/*.json``) plus a
version, so a saved file can also go into a preset folder.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile

from gait_systems import GaitParams

FORMAT_VERSION = 1


class PresetFileError(ValueError):
    """A preset file that cannot be written or read (the message names the file)."""


def save_preset(path: str | os.PathLike[str], params: GaitParams) -> None:
    """Write ``params`` to ``path`` atomically (a temporary file in the same folder, then a rename).

    Raises:
        PresetFileError: the folder does not exist or is not writable.
    """
    path = os.fspath(path)
    values = dataclasses.asdict(params)
    data = {"format_version": FORMAT_VERSION, "speed": values.pop("speed"), "overrides": values}
    folder = os.path.dirname(os.path.abspath(path))
    try:
        handle, tmp = tempfile.mkstemp(prefix=".preset-", suffix=".json", dir=folder)
    except OSError as exc:
        raise PresetFileError(f"preset file {path}: cannot write there ({exc.strerror})") from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, sort_keys=True)
            f.write("\n")
        os.replace(tmp, path)
    except OSError as exc:
        os.unlink(tmp)
        raise PresetFileError(f"preset file {path}: cannot write it ({exc.strerror})") from None


def load_preset(path: str | os.PathLike[str]) -> GaitParams:
    """Read a preset file written by :func:`save_preset` (or a gait package preset).

    Raises:
        PresetFileError: missing file, not JSON, unknown format version, or a bad
            or out-of-range value (the message names the file and the field).
    """
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as exc:
        raise PresetFileError(f"preset file {path}: cannot read it ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise PresetFileError(f"preset file {path}: not JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise PresetFileError(f"preset file {path}: expected a JSON object")
    version = data.get("format_version", FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise PresetFileError(f"preset file {path}: format_version {version!r} is not {FORMAT_VERSION}")
    overrides = data.get("overrides", {})
    if "speed" not in data or not isinstance(overrides, dict):
        raise PresetFileError(f"preset file {path}: needs \"speed\" and an \"overrides\" object")
    try:
        return GaitParams.for_speed(data["speed"], **overrides)
    except (TypeError, ValueError) as exc:
        raise PresetFileError(f"preset file {path}: {exc}") from None
