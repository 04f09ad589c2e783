"""What the demo draws of the ground: the terrain mesh's sampling (stair edges kept sharp) and the
point under a world position."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from engine.terrain.profile import HeightProfile
from game_demo.terrains import COURSE, COURSE_X, COURSE_Z

if TYPE_CHECKING:  # annotations only
    from game_demo.state import DemoState

Array = np.ndarray


def terrain_mesh_args(state: DemoState) -> dict:
    """Keyword arguments for ``SceneRenderer.set_terrain`` drawing the course (stair edges kept sharp)."""
    terrain = state.terrain
    if state.terrain_kind == "course":
        (_, sz0, _, sz1), (rx0, _, rx1, _) = COURSE.stairs_rect(), COURSE.ramp_rect()
        x_edges = np.concatenate([COURSE.riser_x(), [rx0, rx1]])  # the risers, the ramp's sides
        z_edges = np.array([sz0, sz1])  # the stair hill's sides
        return {"x_range": COURSE.x_range, "z_range": COURSE.z_range, "spacing": (0.2, 0.1),
                "x_extra": np.concatenate([x_edges - 1e-3, x_edges + 1e-3]),
                "z_extra": np.concatenate([z_edges - 1e-3, z_edges + 1e-3])}
    dense = isinstance(terrain, HeightProfile)
    return {"x_range": COURSE_X, "z_range": COURSE_Z,
            "spacing": (0.1, 1.0) if dense else (0.2, 0.2),
            "x_extra": terrain.x if dense else None}


def ground_under(state: DemoState, point_ws: Array) -> Array:
    """The terrain point below ``point_ws`` ``(3,)``."""
    p = np.asarray(point_ws, dtype=float)
    return np.array([p[0], float(state.terrain.height(np.array(p[0]), np.array(p[2]))), p[2]])
