"""Marker geometry (no GL): an open unit cylinder, and instances of it placed as world markers.

Games mark places with it (beacon pillars, rings on the ground): one mesh,
each instance scaled to its own radius and height by
:class:`engine.render.markers.MarkerDrawer`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Array = np.ndarray


def unit_cylinder(segments: int = 32) -> tuple[Array, Array, Array]:
    """An open cylinder of radius 1 from ``y = 0`` to ``y = 1`` about +Y, smooth shaded.

    Returns:
        ``positions (2 S, 3)``, ``normals (2 S, 3)`` float32 and ``indices (2 S, 3)`` uint32.

    Raises:
        ValueError: fewer than 3 segments.
    """
    if int(segments) < 3:
        raise ValueError(f"unit_cylinder: segments must be >= 3, got {segments}")
    n = int(segments)
    angle = 2.0 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(angle), np.zeros(n), np.sin(angle)], axis=-1)
    positions = np.concatenate([ring, ring + [0.0, 1.0, 0.0]])
    normals = np.concatenate([ring, ring])
    i = np.arange(n)
    j = (i + 1) % n
    indices = np.concatenate([np.stack([i, n + j, j], -1), np.stack([i, n + i, n + j], -1)])
    return positions.astype(np.float32), normals.astype(np.float32), indices.astype(np.uint32)


@dataclass
class Markers:
    """Cylinder markers to draw, one per row.

    Attributes:
        base_ws: ``(M, 3)`` centre of each cylinder's bottom, world metres.
        radius: ``(M,)`` metres.
        height: ``(M,)`` metres.
        color: ``(M, 4)`` RGBA in [0, 1]; alpha fades toward the top by the drawer's ``fade``.
    """

    base_ws: Array
    radius: Array
    height: Array
    color: Array

    def __post_init__(self) -> None:
        self.base_ws = np.asarray(self.base_ws, dtype=float).reshape(-1, 3)
        m = self.base_ws.shape[0]
        self.radius = np.broadcast_to(np.asarray(self.radius, dtype=float), (m,)).copy()
        self.height = np.broadcast_to(np.asarray(self.height, dtype=float), (m,)).copy()
        try:
            self.color = np.broadcast_to(np.asarray(self.color, dtype=float), (m, 4)).copy()
        except ValueError:
            raise ValueError(f"Markers: color must be (4,) or ({m}, 4) RGBA, got shape "
                             f"{np.shape(self.color)}") from None
        for name in ("base_ws", "radius", "height", "color"):
            if not np.isfinite(getattr(self, name)).all():
                raise ValueError(f"Markers: {name} holds non-finite values")

    def instance_data(self) -> Array:
        """``(M, 9)`` float32 per-instance rows: base (3), radius, height, colour (4)."""
        return np.concatenate([self.base_ws, self.radius[:, None], self.height[:, None], self.color],
                              axis=-1).astype(np.float32)

    @staticmethod
    def concatenate(groups: list[Markers]) -> Markers:
        """All markers of ``groups`` in one set, in order."""
        if not groups:
            return Markers(np.zeros((0, 3)), np.zeros(0), np.zeros(0), np.zeros((0, 4)))
        return Markers(*(np.concatenate([getattr(g, n) for g in groups])
                         for n in ("base_ws", "radius", "height", "color")))
