"""The demo's terrains (GAIT_SPEC §5): flat, stairs, random midpoint displacement, 2-D hills, game course."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.terrain.base import Terrain
from engine.terrain.heightfield import heightfield_from_grid
from engine.terrain.heightfield_generators import (
    TerrainCourse,
    TerrainFeature,
    hills_heightfield,
    ramp_heightfield,
    stairs_heightfield,
)
from engine.terrain.profile import (
    flat_profile,
    midpoint_displacement_profile,
    profile_from_samples,
    stairs_profile,
)

TERRAIN_KINDS = ("flat", "stairs", "random", "hills", "course")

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
            ``"random"`` (a 1-D profile, the source's), ``"hills"`` (a 2-D height field) or
            ``"course"`` (the game's: hills with a stair hill and a ramp, :func:`course_terrain`).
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
    if kind == "course":
        return course_terrain(seed, roughness)
    if kind == "hills":
        size = (COURSE_X[1] - COURSE_X[0] + 8.0, COURSE_Z[1] - COURSE_Z[0] + 8.0)
        return hills_heightfield(size, 0.5, roughness=float(roughness), seed=abs(int(seed)),
                                 amplitude=HILLS_AMPLITUDE, origin=(COURSE_X[0] - 4.0, COURSE_Z[0] - 4.0))
    raise ValueError(f"terrain must be one of {TERRAIN_KINDS}, got {kind!r}")


@dataclass(frozen=True)
class CourseLayout:
    """Where the game course's pieces lie (world metres; the stairs rise toward +x, the ramp toward +z).

    Attributes:
        x_range, z_range: the playing area (drawn, and where walkers and beacons go).
        stairs_start: ``(x, z)`` of the first riser's foot, centre of the flight.
        stairs_width: flight width across, metres.
        ramp_start: ``(x, z)`` where the ramp begins, centre across.
        ramp_width: ramp width across, metres.
        ramp_length: horizontal run of each incline (up, then down after the top), metres.
        ramp_top: length of the level top between the inclines, metres.
        pad_margin: the hills flatten to level ground this far around each piece, metres.
    """

    x_range: tuple[float, float] = (-12.0, 32.0)
    z_range: tuple[float, float] = (-15.0, 15.0)
    stairs_start: tuple[float, float] = (6.0, -6.0)
    stairs_width: float = 3.0
    ramp_start: tuple[float, float] = (19.5, -4.0)
    ramp_width: float = 3.0
    ramp_length: float = 4.0
    ramp_top: float = 2.0
    pad_margin: float = 2.5

    @property
    def stairs_length(self) -> float:
        """Foot of the first riser to the foot of the last, along +x, metres."""
        return 2 * (STAIR_COUNT_COURSE - 1) * STEP_DEPTH + COURSE_STAIRS_TOP

    def stairs_rect(self) -> tuple[float, float, float, float]:
        """``(x_min, z_min, x_max, z_max)`` of the stair hill (first riser to last), metres."""
        x, z = self.stairs_start
        half = 0.5 * self.stairs_width
        return x, z - half, x + self.stairs_length, z + half

    def ramp_rect(self) -> tuple[float, float, float, float]:
        """``(x_min, z_min, x_max, z_max)`` of the ramp (up, top, down), metres."""
        x, z = self.ramp_start
        half = 0.5 * self.ramp_width
        return x - half, z, x + half, z + 2 * self.ramp_length + self.ramp_top

    def stairs_top(self) -> tuple[float, float]:
        """``(x, z)`` of the middle of the stair hill's top landing."""
        x0, z0, x1, z1 = self.stairs_rect()
        return 0.5 * (x0 + x1), 0.5 * (z0 + z1)

    def ramp_top_point(self) -> tuple[float, float]:
        """``(x, z)`` of the middle of the ramp's level top."""
        x0, z0, x1, z1 = self.ramp_rect()
        return 0.5 * (x0 + x1), 0.5 * (z0 + z1)

    def riser_x(self) -> np.ndarray:
        """World x ``(2 S,)`` of every riser of the stair hill (for sharp drawn edges)."""
        x0 = self.stairs_start[0]
        up = x0 + STEP_DEPTH * np.arange(STAIR_COUNT_COURSE)
        return np.concatenate([up, x0 + self.stairs_length - (up - x0)[::-1]])


COURSE = CourseLayout()
"""The game course's layout."""

STAIR_COUNT_COURSE = 5
"""Risers up (and as many down) of the course's stair hill."""
COURSE_STAIRS_TOP = 2.0
"""Length of the stair hill's top landing, metres."""
COURSE_RAMP_ANGLE = math.radians(10.0)
"""Incline of the course's ramp."""
COURSE_HILLS_AMPLITUDE = 0.6
"""Random range of the course hills' first level, metres."""
_COURSE_CELL = 0.5
_STAIRS_CELL = 0.05


def course_terrain(seed: int = 1, roughness: float = 0.5, layout: CourseLayout = COURSE) -> Terrain:
    """The game course: diamond-square hills with a stair hill and a ramp (up, level top, down).

    The hills are faded to level ground (height 0) on pads around the stairs
    and the ramp, so both meet the ground at their ends; walked across their
    sides they are blocks (a stair flight's side).

    Args:
        seed: hills seed (non-negative).
        roughness: hills H in [0, 1].
        layout: where the pieces go.
    """
    (x0, x1), (z0, z1) = layout.x_range, layout.z_range
    margin = 4.0
    origin = (x0 - margin, z0 - margin)
    hills = hills_heightfield((x1 - x0 + 2 * margin, z1 - z0 + 2 * margin), _COURSE_CELL,
                              roughness=float(roughness), seed=abs(int(seed)),
                              amplitude=COURSE_HILLS_AMPLITUDE, origin=origin)
    xs, zs = hills.node_coordinates()
    gx, gz = np.meshgrid(xs, zs)
    fade = np.ones_like(gx)
    for rect in (layout.stairs_rect(), layout.ramp_rect()):
        outside = np.hypot(np.maximum(np.maximum(rect[0] - gx, gx - rect[2]), 0.0),
                           np.maximum(np.maximum(rect[1] - gz, gz - rect[3]), 0.0))
        fade = np.minimum(fade, np.clip(outside / layout.pad_margin - 0.3, 0.0, 1.0))
    fade = fade * fade * (3.0 - 2.0 * fade)  # smoothstep: level pads blend into the hills
    base = heightfield_from_grid(hills.heights * fade, _COURSE_CELL, origin)
    sx, sz = layout.stairs_start
    stairs = stairs_heightfield((layout.stairs_length + 1.0, layout.stairs_width + 1.0), _STAIRS_CELL,
                                start=(sx, sz), heading=0.0, step_height=STEP_HEIGHT, step_depth=STEP_DEPTH,
                                steps=STAIR_COUNT_COURSE, top_length=COURSE_STAIRS_TOP,
                                origin=(sx - 0.5, sz - 0.5 * layout.stairs_width - 0.5))
    rx0, rz0, rx1, rz1 = layout.ramp_rect()
    rise = math.tan(COURSE_RAMP_ANGLE) * layout.ramp_length
    ramp_size = (rx1 - rx0 + 1.0, rz1 - rz0 + 1.0)
    ramp_origin = (rx0 - 0.5, rz0 - 0.5)
    toward_z = -0.5 * math.pi  # heading -90 degrees walks toward +z
    up = ramp_heightfield(ramp_size, 0.25, start=layout.ramp_start, heading=toward_z, angle=COURSE_RAMP_ANGLE,
                          length=layout.ramp_length, origin=ramp_origin)
    down_start = (layout.ramp_start[0], layout.ramp_start[1] + layout.ramp_length + layout.ramp_top)
    down = ramp_heightfield(ramp_size, 0.25, start=down_start, heading=toward_z, angle=-COURSE_RAMP_ANGLE,
                            length=layout.ramp_length, base_height=rise, origin=ramp_origin)
    return TerrainCourse(base, [
        TerrainFeature(stairs, footprint=layout.stairs_rect(), mode="max"),
        TerrainFeature(up, footprint=(rx0, rz0, rx1, rz1), mode="max"),
        TerrainFeature(down, footprint=(rx0, rz0, rx1, rz1), mode="min"),
    ])
