"""Highlights of drawn instances as rings on the ground (no GL): what to mark, and the shader's ring data.

A highlight never tints the model, so a selected walker keeps its real colours: the renderer paints a
ring onto the terrain around it (:class:`engine.render.scene.SceneRenderer`, ``highlights=``), in the
terrain's own shader, so the ring follows slopes, steps and risers exactly and is hidden only where the
ground itself is.
Several highlights of one instance nest (the second ring outside the first), so a game can mark its
player and the user's selection apart, on the same walker or on two.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

Array = np.ndarray

SELECTION_COLOR = (1.0, 0.62, 0.10)
"""Display (sRGB) colour of the selection ring: orange."""

RING_RADIUS_SHARE = 0.30
"""Ring radius over the model's height (0.53 m for a 1.75 m walker: around both feet mid-stride)."""

RING_WIDTH_SHARE = 0.16
"""Band width over the ring radius."""

NESTED_STEP = 1.25
"""Radius factor from one ring to the next of the same instance."""

MAX_RINGS = 16
"""Rings one frame can show (the terrain shader's uniform arrays); more highlights are left out."""


@dataclass(frozen=True)
class Highlight:
    """One instance to mark with a ring on the ground.

    Attributes:
        batch: index of the batch in the list given to the renderer.
        instance: row of the instance in that batch's ``joint_ws``.
        color: display (sRGB) RGB in [0, 1].
        dashed: a broken ring (12 dashes) instead of a solid one, to tell two kinds apart without
            relying on colour alone.
    """

    batch: int
    instance: int
    color: tuple[float, float, float] = SELECTION_COLOR
    dashed: bool = False

    def __post_init__(self) -> None:
        if len(self.color) != 3 or not all(np.isfinite(c) and 0.0 <= c <= 1.0 for c in self.color):
            raise ValueError(f"Highlight: color must be 3 values in [0, 1], got {self.color!r}")


def nested_radii(highlights: Sequence[Highlight], base_radius: Sequence[float]) -> Array:
    """``(R,)`` ring radii: each highlight's base radius, times :data:`NESTED_STEP` per earlier
    highlight of the same instance."""
    seen: dict[tuple[int, int], int] = {}
    out = np.empty(len(highlights))
    for i, (h, r) in enumerate(zip(highlights, base_radius, strict=True)):
        k = seen.get((h.batch, h.instance), 0)
        seen[(h.batch, h.instance)] = k + 1
        out[i] = float(r) * NESTED_STEP ** k
    return out


def ring_uniforms(highlights: Sequence[Highlight], centres: Array, base_radius: Sequence[float]
                  ) -> tuple[list[tuple[float, ...]], list[tuple[float, ...]], int]:
    """The terrain shader's ring arrays for ``highlights`` centred at ``centres`` ``(R, 2)`` (world x, z).

    Returns:
        ``(rings, colors, count)``: :data:`MAX_RINGS` ``(x, z, radius, dashed)`` and display
        ``(r, g, b)`` tuples (unused rows zero), and how many are used (the first :data:`MAX_RINGS`).
    """
    count = min(len(highlights), MAX_RINGS)
    rings, colors = np.zeros((MAX_RINGS, 4)), np.zeros((MAX_RINGS, 3))
    if count:
        shown = list(highlights)[:count]
        rings[:count, :2] = np.asarray(centres, dtype=float).reshape(-1, 2)[:count]
        rings[:count, 2] = nested_radii(shown, list(base_radius)[:count])
        rings[:count, 3] = [float(h.dashed) for h in shown]
        colors[:count] = [h.color for h in shown]
    return [tuple(r) for r in rings.tolist()], [tuple(c) for c in colors.tolist()], count
