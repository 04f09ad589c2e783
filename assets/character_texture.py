"""The texture atlas of a generated character: one square tile per body part.

Colours show which way the body faces and which side is which: the shirt's
front (with a light chest band) differs from its back, the left and right
sleeves and trouser legs have different colours, shoes are dark with a sole
and toe cap, the head has hair at the back and top, eyes and a mouth in front.
"""

from __future__ import annotations

import numpy as np

from assets.body_parts import Part
from assets.character_spec import CharacterSpec

Array = np.ndarray

ATLAS_SIZE = 512
"""Atlas edge in texels."""

TILES_PER_ROW = 4
"""The atlas is a ``4 x 4`` grid of tiles."""

TILE_INSET = 3.0 / (ATLAS_SIZE / TILES_PER_ROW)
"""Margin kept inside each tile (3 texels) so filtering never reads a neighbour tile."""

TILE_ORDER: tuple[str, ...] = (
    "trunk", "leg.L", "leg.R", "arm.L", "arm.R", "foot.L", "foot.R", "neck", "head", "nose")
"""Part name of each tile, row by row from the top left."""


def atlas_uvs(part: Part) -> Array:
    """The part's own ``(N, 2)`` UVs mapped into its atlas tile (OpenGL v up)."""
    col, row = divmod_tile(part.name)
    scale = (1.0 - 2.0 * TILE_INSET) / TILES_PER_ROW
    u = (col + TILE_INSET) / TILES_PER_ROW + part.uvs[:, 0] * scale
    v = 1.0 - (row + 1 - TILE_INSET) / TILES_PER_ROW + part.uvs[:, 1] * scale
    return np.stack([u, v], axis=1)


def divmod_tile(name: str) -> tuple[int, int]:
    """Column and row of a part's tile; ``KeyError`` naming the known parts if it has none."""
    if name not in TILE_ORDER:
        raise KeyError(f"no texture tile for part {name!r}; tiles: {TILE_ORDER}")
    row, col = divmod(TILE_ORDER.index(name), TILES_PER_ROW)
    return col, row


def paint_atlas(spec: CharacterSpec, parts: list[Part]) -> Array:
    """The ``(512, 512, 4)`` uint8 RGBA atlas (row 0 at the top) for ``parts``."""
    image = np.zeros((ATLAS_SIZE, ATLAS_SIZE, 4), np.uint8)
    image[..., 3] = 255
    tile = ATLAS_SIZE // TILES_PER_ROW
    centres = (np.arange(tile) + 0.5) / tile
    local = np.clip((centres - TILE_INSET) / (1.0 - 2.0 * TILE_INSET), 0.0, 1.0)
    u, v_down = np.meshgrid(local, local)
    v = 1.0 - v_down  # image rows go down, v goes up
    theta = np.pi + 2.0 * np.pi * u
    for part in parts:
        col, row = divmod_tile(part.name)
        rgb = _PAINTERS[part.name.split(".")[0]](spec, part, theta, v)
        image[row * tile:(row + 1) * tile, col * tile:(col + 1) * tile, :3] = rgb
    return image


def _fill(spec: CharacterSpec, shape: tuple[int, ...], region: str) -> Array:
    return np.broadcast_to(np.array(spec.colour(region), np.uint8), (*shape, 3)).copy()


def _side(part: Part) -> str:
    return "left" if part.name.endswith(".L") else "right"


def _paint_trunk(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    # The trunk's ring side axis is -Z (the character's left) at theta = +pi/2.
    out = _fill(spec, v.shape, "shirt_back")
    front = np.cos(theta) > 0.0
    out[front] = spec.colour("shirt_front")
    band = front & (np.abs(v - part.landmarks["chest"]) < 0.03)
    out[band] = (np.array(spec.colour("shirt_front")) * 0.4 + 255 * 0.6).astype(np.uint8)
    below = v < part.landmarks["belt_low"]
    left = np.sin(theta) > 0.0
    out[below & left] = spec.colour("trousers_left")
    out[below & ~left] = spec.colour("trousers_right")
    out[(v >= part.landmarks["belt_low"]) & (v < part.landmarks["belt_high"])] = spec.colour("belt")
    return out


def _paint_leg(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    return _fill(spec, v.shape, f"trousers_{_side(part)}")


def _paint_arm(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    out = _fill(spec, v.shape, f"sleeve_{_side(part)}")
    cuff = (v > part.landmarks["wrist"] - 0.06) & (v <= part.landmarks["wrist"] - 0.02)
    out[cuff] = (np.array(spec.colour(f"sleeve_{_side(part)}")) * 0.6).astype(np.uint8)
    out[v > part.landmarks["wrist"] - 0.02] = spec.colour("skin")
    return out


def _paint_foot(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    # The foot's ring front axis is +Y: theta = pi is the sole.
    out = _fill(spec, v.shape, "shoe")
    toe_cap = v > part.landmarks["ball"]
    out[toe_cap] = (np.array(spec.colour("shoe")) * 0.6 + np.array(spec.colour("sole")) * 0.4 + 25
                    ).clip(0, 255).astype(np.uint8)
    out[np.cos(theta) < -0.8] = spec.colour("sole")
    out[v < 0.08] = spec.colour("sole")  # heel counter
    return out


def _paint_skin(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    return _fill(spec, v.shape, "skin")


def _paint_nose(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    return (np.array(spec.colour("skin")) * 0.88).astype(np.uint8) + np.zeros((*v.shape, 3), np.uint8)


def _paint_head(spec: CharacterSpec, part: Part, theta: Array, v: Array) -> Array:
    # The head's ring front axis is +X (theta = 0 faces forward); v runs chin (0) to crown (1).
    out = _fill(spec, v.shape, "skin")
    facing = np.cos(theta)
    hairline = 0.62 + 0.2 * facing - 0.04 * facing**2  # forehead 0.78, temples 0.62, nape 0.38
    out[v > hairline] = spec.colour("hair")
    wrapped = np.angle(np.exp(1j * theta))
    for eye in (-0.36, 0.36):
        out[(np.abs(wrapped - eye) < 0.11) & (np.abs(v - 0.56) < 0.035)] = spec.colour("eye")
    out[(np.abs(wrapped) < 0.22) & (np.abs(v - 0.24) < 0.022)] = spec.colour("mouth")
    return out


_PAINTERS = {
    "trunk": _paint_trunk, "leg": _paint_leg, "arm": _paint_arm, "foot": _paint_foot,
    "neck": _paint_skin, "head": _paint_head, "nose": _paint_nose,
}
