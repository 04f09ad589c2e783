"""Which joints of a model cast a ground blob shadow, and how big (no GL)."""

from __future__ import annotations

import numpy as np

from engine.assets.model import Model

Array = np.ndarray

_LOW_FRACTION = 0.1


def shadow_casters(model: Model) -> tuple[Array, Array]:
    """Shadow-casting joints: the root and the joints near the ground in the rest pose (feet, toes).

    Works on any rig: a joint is "low" when its rest height is within 10 % of
    the model's height above the lowest bind-pose point.

    Returns:
        ``(joints (K,) int, radius (K,) metres)``: a wide faint blob under the
        root, small ones under the low joints so that foot contact reads.
    """
    lo, hi = model.bounds()
    size = float(max(hi[1] - lo[1], 1e-3))
    rest_y = model.skeleton.rest_global()[:, 1, 3]
    roots = np.nonzero(model.skeleton.parents < 0)[0][:1]
    low = np.nonzero(rest_y <= lo[1] + _LOW_FRACTION * size)[0]
    low = low[~np.isin(low, roots)]
    joints = np.concatenate([roots, low]).astype(int)
    radius = np.concatenate([np.full(roots.size, 0.17 * size), np.full(low.size, 0.06 * size)])
    return joints, radius
