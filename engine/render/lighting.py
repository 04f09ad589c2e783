"""The scene's light (no GL): a sun and a sky over a ground, in linear values, and the fog and sky colour.

The shaders light in linear values (``glsl/colour.glsl``) and encode the result to sRGB. These are the
numbers they get, and :func:`irradiance` is the same light on the CPU, for tests that check pixels.
"""

from __future__ import annotations

import numpy as np

from engine.maths.color import srgb_to_linear

Array = np.ndarray

LIGHT_DIRECTION = np.array([0.45, 1.0, 0.35]) / np.linalg.norm([0.45, 1.0, 0.35])
"""Unit vector toward the sun, world space."""

SUN = (0.90, 0.88, 0.82)
"""Linear light a white surface facing the sun reflects from it (slightly warm)."""

SKY = (0.30, 0.33, 0.38)
"""Linear light a white surface facing straight up reflects from the sky (slightly blue)."""

GROUND_LIGHT = (0.12, 0.12, 0.10)
"""Linear light a white surface facing straight down reflects from the ground."""

SPECULAR = 0.08
"""Strength of the soft highlight on skins and bones (times the sun)."""

SKY_COLOR = (0.70, 0.78, 0.86)
"""Display (sRGB) colour of the sky at the horizon: the clear colour, and what fog fades to."""

FOG_RANGE = (0.12, 0.8)
"""Fog starts at this share of the camera's far distance from the eye and is complete at that one: the
ground (carried to the horizon by the terrain mesh's apron) melts into the sky's colour."""

TERRAIN_APRON = 400.0
"""Metres of flat ground the renderer adds around the terrain mesh (beyond the default far clip)."""


def irradiance(normal: Array) -> Array:
    """``(..., 3)`` linear light a white surface with unit ``normal`` ``(..., 3)`` reflects (as
    ``colour.glsl``'s ``irradiance``)."""
    n = np.asarray(normal, dtype=float)
    facing = np.maximum(n @ LIGHT_DIRECTION, 0.0)[..., None]
    up = (0.5 + 0.5 * n[..., 1])[..., None]
    return np.asarray(SUN) * facing + np.asarray(GROUND_LIGHT) * (1.0 - up) + np.asarray(SKY) * up


def light_uniforms() -> dict[str, tuple[float, ...]]:
    """The uniforms of ``colour.glsl``'s light."""
    return {"u_light_dir": tuple(float(v) for v in LIGHT_DIRECTION), "u_sun": SUN, "u_sky": SKY,
            "u_ground_light": GROUND_LIGHT}


def sky_linear() -> tuple[float, float, float]:
    """:data:`SKY_COLOR` decoded to linear values."""
    return tuple(float(v) for v in srgb_to_linear(SKY_COLOR))
