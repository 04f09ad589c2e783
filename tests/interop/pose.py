"""The test pose both readers apply, made only of numpy (it is imported inside Blender's Python too).

Each joint named ``name`` turns by :data:`ANGLE` radians about an axis drawn from the CRC-32 of its
name, about its rest head, in the world axes of the engine (Y up); a joint's skinning matrix is its
parent's times that turn, ``M_j = M_parent @ T(h_j) R_j T(-h_j)``. That product depends on the heads,
the hierarchy and the names only, not on how either reader orients a joint's local frame, so
Blender's bones and our joints can be posed alike.
"""

from __future__ import annotations

import zlib

import numpy as np

ANGLE = 0.35
"""Radians each joint turns in the test pose."""


def joint_turn(name: str, head: np.ndarray) -> np.ndarray:
    """``(4, 4)`` turn of joint ``name`` about its rest ``head`` (3,), engine world axes."""
    rng = np.random.default_rng(zlib.crc32(name.encode("utf-8")))
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + np.sin(ANGLE) * k + (1.0 - np.cos(ANGLE)) * (k @ k)
    m[:3, 3] = head - m[:3, :3] @ head
    return m


def skinning_matrices(names: list[str], parents: list[int], heads: np.ndarray,
                      posed: set[str]) -> np.ndarray:
    """``(J, 4, 4)`` world skinning matrices of the test pose; joints not in ``posed`` do not turn.

    Args:
        parents: parent index per joint, -1 at a root, parents before children.
        heads: ``(J, 3)`` rest heads, engine world axes.
    """
    out = np.zeros((len(names), 4, 4))
    for j, (name, p) in enumerate(zip(names, parents, strict=True)):
        turn = joint_turn(name, heads[j]) if name in posed else np.eye(4)
        out[j] = turn if p < 0 else out[p] @ turn
    return out
