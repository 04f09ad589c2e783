"""sRGB transfer functions (IEC 61966-2-1), on numpy arrays of values in [0, 1].

Images and colours picked on a screen are sRGB-encoded; light adds up in linear values. The renderer
decodes colours to linear, lights them, and encodes the result for the screen
(``engine/render/glsl/colour.glsl`` holds the same two functions).
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray


def srgb_to_linear(c: Array | float) -> Array:
    """Linear values of sRGB-encoded ``c`` (clipped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=float), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: Array | float) -> Array:
    """sRGB encoding of linear ``c`` (clipped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=float), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1.0 / 2.4) - 0.055)
