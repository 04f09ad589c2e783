"""A small BVH reader for the export tests, written from the format (not from the writer's code).

Reads HIERARCHY (ROOT/JOINT blocks, OFFSET, CHANNELS in any order, End Site)
and MOTION, and gives joint world matrices per frame: ``world = parent_world
@ translate(position channels, or OFFSET) @ rotations in channel order``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

Array = np.ndarray


@dataclass
class BvhClip:
    """Joints in file order with their parent index, offsets, channel names; the motion table."""

    names: list[str]
    parents: list[int]
    offsets: Array
    channels: list[list[str]]
    frame_time: float
    motion: Array

    def world_matrices(self) -> Array:
        """``(F, J, 4, 4)`` joint world matrices of every frame."""
        frames, count = self.motion.shape[0], len(self.names)
        out = np.zeros((frames, count, 4, 4))
        col = 0
        for j in range(count):
            local = np.tile(np.eye(4), (frames, 1, 1))
            local[:, :3, 3] = self.offsets[j]
            rot = np.tile(np.eye(3), (frames, 1, 1))
            for name in self.channels[j]:
                values = self.motion[:, col]
                col += 1
                axis = "XYZ".index(name[0].upper())
                if name.lower().endswith("position"):
                    local[:, axis, 3] = values
                else:
                    rot = rot @ _axis_rotation(axis, np.radians(values))
            local[:, :3, :3] = rot
            out[:, j] = local if self.parents[j] < 0 else out[:, self.parents[j]] @ local
        return out


def _axis_rotation(axis: int, angle: Array) -> Array:
    c, s = np.cos(angle), np.sin(angle)
    m = np.tile(np.eye(3), (angle.size, 1, 1))
    i, k = [(1, 2), (2, 0), (0, 1)][axis]
    m[:, i, i], m[:, i, k], m[:, k, i], m[:, k, k] = c, -s, s, c
    return m


def read_bvh(path: str | Path) -> BvhClip:
    """Parse a BVH file (several ROOT blocks allowed)."""
    tokens = Path(path).read_text(encoding="ascii").split()
    pos = 0

    def take() -> str:
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    assert take() == "HIERARCHY"
    names: list[str] = []
    parents: list[int] = []
    offsets: list[list[float]] = []
    channels: list[list[str]] = []
    stack: list[int] = []
    while tokens[pos] != "MOTION":
        word = take()
        if word in ("ROOT", "JOINT"):
            names.append(take())
            parents.append(stack[-1] if stack else -1)
            offsets.append([0.0, 0.0, 0.0])
            channels.append([])
        elif word == "End":
            assert take() == "Site" and take() == "{" and take() == "OFFSET"
            [take() for _ in range(3)]
            assert take() == "}"
        elif word == "{":
            stack.append(len(names) - 1)
        elif word == "}":
            stack.pop()
        elif word == "OFFSET":
            offsets[-1] = [float(take()) for _ in range(3)]
        elif word == "CHANNELS":
            channels[-1] = [take() for _ in range(int(take()))]
        else:
            raise ValueError(f"{path}: unexpected {word!r} in HIERARCHY")
    assert not stack
    take()
    assert take() == "Frames:"
    frames = int(take())
    assert take() == "Frame" and take() == "Time:"
    frame_time = float(take())
    motion = np.array([float(t) for t in tokens[pos:]])
    width = sum(len(c) for c in channels)
    assert motion.size == frames * width, (motion.size, frames, width)
    return BvhClip(names, parents, np.array(offsets), channels, frame_time, motion.reshape(frames, width))
