"""The demo's terrains (GAIT_SPEC §5): flat, stairs up and down, random midpoint displacement, 2-D hills."""

from __future__ import annotations

import numpy as np

from engine.terrain.base import Terrain
from engine.terrain.heightfield_generators import hills_heightfield
from engine.terrain.profile import (
    flat_profile,
    midpoint_displacement_profile,
    profile_from_samples,
    stairs_profile,
)

TERRAIN_KINDS = ("flat", "stairs", "random", "hills")

STEP_HEIGHT = 0.15
"""Stair rise, metres."""
STEP_DEPTH = 0.35
"""Stair tread depth, metres."""
STAIR_COUNT = 8
COURSE_X = (-12.0, 48.0)
"""World x range of the drawn course (walkers walk toward +x and start again at the beginning)."""
COURSE_Z = (-8.0, 8.0)


HILLS_AMPLITUDE = 0.6
"""Random range of the hills' first level, metres."""


def make_terrain(kind: str, seed: int = 0, roughness: float = 0.5) -> Terrain:
    """The terrain ``kind`` (one of :data:`TERRAIN_KINDS`).

    Args:
        kind: ``"flat"``, ``"stairs"`` (up a flight, a landing, down again),
            ``"random"`` (a 1-D profile, the source's) or ``"hills"`` (a 2-D height field).
        seed: random seed of the random terrains (non-negative).
        roughness: H in [0, 1] of the random terrains (large: smooth, small: rough).

    Raises:
        ValueError: unknown kind or roughness outside [0, 1].
    """
    if kind == "flat":
        return flat_profile()
    if kind == "stairs":
        up = stairs_profile(STEP_HEIGHT, STEP_DEPTH, start=2.0, count=STAIR_COUNT)
        top = float(up.heights[-1])
        down_start = 2.0 + STAIR_COUNT * STEP_DEPTH + 2.0
        down = stairs_profile(-STEP_HEIGHT, STEP_DEPTH, start=down_start, count=STAIR_COUNT)
        keep_up = up.x < down_start - 0.5
        keep_down = (down.x >= down_start) & (down.x < down.x[-1])
        xs = np.concatenate([up.x[keep_up], down.x[keep_down], [down.x[-1]]])
        hs = np.concatenate([up.heights[keep_up], top + down.heights[keep_down], [top + down.heights[-1]]])
        return profile_from_samples(xs, hs)
    if kind == "random":
        length = COURSE_X[1] - COURSE_X[0] + 40.0
        return midpoint_displacement_profile(float(roughness), int(seed), length=length,
                                             start=COURSE_X[0] - 20.0)
    if kind == "hills":
        size = (COURSE_X[1] - COURSE_X[0] + 8.0, COURSE_Z[1] - COURSE_Z[0] + 8.0)
        return hills_heightfield(size, 0.5, roughness=float(roughness), seed=abs(int(seed)),
                                 amplitude=HILLS_AMPLITUDE, origin=(COURSE_X[0] - 4.0, COURSE_Z[0] - 4.0))
    raise ValueError(f"terrain must be one of {TERRAIN_KINDS}, got {kind!r}")
