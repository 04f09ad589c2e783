"""Height-field generators (flat, stairs, ramps, diamond-square hills) and a course combinator.

Every generator samples its surface on a regular grid of ``size = (size_x,
size_z)`` metres with nodes every ``cell_size`` metres, starting at world
``origin = (x0, z0)``, and returns a :class:`~engine.terrain.heightfield.HeightField`.
Directions are headings (radians about +Y, engine convention: 0 walks toward
+X, a positive heading turns left toward -Z).

:class:`TerrainCourse` pastes features (any :class:`~engine.terrain.base.Terrain`)
onto a base terrain inside rectangles, so a game course can mix smooth hills
(cubic) with sharp stairs (bilinear) without either spoiling the other. A
course with hills, a stair hill to walk over at an angle and a ramp::

    hills = hills_heightfield((60.0, 60.0), 0.5, roughness=0.7, seed=3, amplitude=0.3)
    stairs = stairs_heightfield((10.0, 10.0), 0.02, start=(23.0, 27.0), heading=0.5, step_height=0.15,
                                step_depth=0.3, steps=6, top_length=1.5, width=2.0, origin=(20.0, 20.0))
    ramp = ramp_heightfield((12.0, 4.0), 0.25, start=(40.0, 10.0), heading=0.0,
                            angle=math.radians(12), length=8.0, origin=(38.0, 8.0))
    course = TerrainCourse(hills, [TerrainFeature(stairs, mode="max"),
                                   TerrainFeature(ramp, mode="replace")])
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from engine.terrain.base import Terrain
from engine.terrain.checked import check_normals, checked_heights
from engine.terrain.heightfield import (
    HeightField,
    check_finite,
    check_positive,
    heightfield_from_grid,
    normal_from_gradient,
)

Array = np.ndarray

MAX_RAMP_ANGLE = math.radians(20.0)
"""Steepest ramp a generator makes (radians); steeper ones are refused."""

MAX_GRID_NODES = 1 << 24
"""Most nodes a generated grid may have (16 M nodes = 128 MiB of float64)."""

PASTE_MODES = ("add", "max", "min", "replace")


def flat_heightfield(size: tuple[float, float], cell_size: float, origin: tuple[float, float] = (0.0, 0.0),
                     height: float = 0.0) -> HeightField:
    """Level ground at ``height`` metres over the grid (bilinear: nothing to smooth)."""
    x, _ = _grid_nodes(size, cell_size, origin)
    level = check_finite("height", height)
    return heightfield_from_grid(np.full(x.shape, level), cell_size, origin, interpolation="linear")


def stairs_heightfield(size: tuple[float, float], cell_size: float, *, start: tuple[float, float],
                       heading: float, step_height: float, step_depth: float, steps: int,
                       flights: int = 1, landing_length: float = 1.0, width: float | None = None,
                       top_length: float | None = None, base_height: float = 0.0,
                       origin: tuple[float, float] = (0.0, 0.0)) -> HeightField:
    """Stair flights rising along ``heading``, with flat landings between them; sharp (bilinear) edges.

    The first riser stands on the line through ``start`` across ``heading``;
    each flight has ``steps`` risers ``step_depth`` apart, flights are joined by
    landings ``landing_length`` long, and the top continues flat, or, with
    ``top_length``, the same flights lead down again after a top landing that
    long (a stair hill to walk over). Before the first riser, and farther than
    ``width / 2`` sideways from ``start`` (if given), the ground is at
    ``base_height``. Walking the other way walks down.

    Args:
        size: grid extent ``(size_x, size_z)``, metres.
        cell_size: node spacing, metres; at most a third of ``step_depth`` so treads stay flat.
        start: world ``(x, z)`` of the first riser's foot, metres.
        heading: direction the stairs rise toward, radians.
        step_height: rise per step, metres, > 0.
        step_depth: tread depth, metres, > 0.
        steps: risers per flight, >= 1.
        flights: number of flights, >= 1.
        landing_length: landing depth between flights, metres, >= ``step_depth``.
        width: flight width across ``heading``, metres, or None for unbounded.
        top_length: length of the top landing before the mirrored descent, metres
            (>= ``step_depth``), or None for no descent.
        base_height: ground height below the stairs, metres.
        origin: world ``(x0, z0)`` of the grid's first node, metres.
    """
    rise = check_positive("step_height", step_height)
    depth = check_positive("step_depth", step_depth)
    cell = check_positive("cell_size", cell_size)
    if depth < 3 * cell:
        raise ValueError(f"step_depth: need at least 3 x cell_size = {3 * cell} m so treads stay flat, "
                         f"got {depth}")
    n_steps = _check_count("steps", steps)
    n_flights = _check_count("flights", flights)
    landing = check_positive("landing_length", landing_length)
    if landing < depth:
        raise ValueError(f"landing_length: need at least step_depth = {depth} m, got {landing}")
    half_width = None if width is None else check_positive("width", width) / 2
    x, z = _grid_nodes(size, cell, origin)
    along, across = _along_across(x, z, start, heading)
    flight_run = (n_steps - 1) * depth + landing
    risers = (np.arange(n_flights)[:, None] * flight_run + np.arange(n_steps)[None, :] * depth).ravel()
    if top_length is not None:
        top = check_positive("top_length", top_length)
        if top < depth:
            raise ValueError(f"top_length: need at least step_depth = {depth} m, got {top}")
        middle = risers[-1] + top / 2
        along = np.where(along > middle, 2 * middle - along, along)  # mirror the ascent
    heights = np.searchsorted(risers, along, side="right") * rise
    if half_width is not None:
        heights = np.where(np.abs(across) <= half_width, heights, 0.0)
    base = check_finite("base_height", base_height)
    return heightfield_from_grid(base + heights, cell, origin, interpolation="linear")


def ramp_heightfield(size: tuple[float, float], cell_size: float, *, start: tuple[float, float],
                     heading: float, angle: float, length: float, base_height: float = 0.0,
                     origin: tuple[float, float] = (0.0, 0.0)) -> HeightField:
    """A plane inclined by ``angle`` along ``heading`` for ``length`` metres, flat before and after.

    Args:
        size: grid extent ``(size_x, size_z)``, metres.
        cell_size: node spacing, metres.
        start: world ``(x, z)`` where the incline begins, metres.
        heading: direction of the incline, radians.
        angle: incline in radians, ``|angle| <= 20 degrees`` (negative goes down).
        length: horizontal run of the incline, metres, > 0.
        base_height: height before the incline, metres.
        origin: world ``(x0, z0)`` of the grid's first node, metres.

    Raises:
        ValueError: a ramp steeper than 20 degrees, or another bad argument.
    """
    a = check_finite("angle", angle)
    if abs(a) > MAX_RAMP_ANGLE + 1e-12:
        raise ValueError(f"angle: ramps are limited to 20 degrees ({MAX_RAMP_ANGLE:.4f} rad), "
                         f"got {math.degrees(a):.2f} degrees")
    run = check_positive("length", length)
    x, z = _grid_nodes(size, cell_size, origin)
    along, _ = _along_across(x, z, start, heading)
    heights = check_finite("base_height", base_height) + math.tan(a) * np.clip(along, 0.0, run)
    return heightfield_from_grid(heights, cell_size, origin, interpolation="cubic")


def hills_heightfield(size: tuple[float, float], cell_size: float, *, roughness: float, seed: int,
                      amplitude: float = 1.0, origin: tuple[float, float] = (0.0, 0.0)) -> HeightField:
    """Random hills by 2-D midpoint displacement (diamond-square), smooth (cubic) between nodes.

    Args:
        size: grid extent ``(size_x, size_z)``, metres.
        cell_size: node spacing, metres.
        roughness: H in [0, 1]; the random range shrinks by ``2^-H`` per level
            (large H: smooth, small H: rough).
        seed: non-negative integer; the same seed gives the same hills.
        amplitude: random range of the corner heights (first level), metres, >= 0.
        origin: world ``(x0, z0)`` of the grid's first node, metres.
    """
    rough = check_finite("roughness", roughness)
    if not 0.0 <= rough <= 1.0:
        raise ValueError(f"roughness: need H in [0, 1], got {roughness!r}")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed: need a non-negative integer, got {seed!r}")
    amp = check_finite("amplitude", amplitude)
    if amp < 0:
        raise ValueError(f"amplitude: need a value >= 0, got {amplitude!r}")
    x, _ = _grid_nodes(size, cell_size, origin)
    nz, nx = x.shape
    levels = max(1, math.ceil(math.log2(max(nx, nz) - 1)))
    grid = diamond_square(levels, rough, np.random.default_rng(int(seed)), amp)
    return heightfield_from_grid(grid[:nz, :nx], cell_size, origin, interpolation="cubic")


def diamond_square(levels: int, roughness: float, rng: np.random.Generator, amplitude: float) -> Array:
    """A ``(2^levels + 1)`` square grid of midpoint-displacement heights (metres).

    Corners are uniform in ``[-amplitude, amplitude]``; each level sets the
    square centres (diamond step) and then the edge midpoints (square step) to
    the mean of their existing neighbours plus a uniform offset whose range is
    the previous level's times ``2^-roughness``. Deterministic for a given ``rng`` state.
    """
    n = (1 << levels) + 1
    grid = np.zeros((n, n))
    grid[:: n - 1, :: n - 1] = rng.uniform(-amplitude, amplitude, (2, 2))
    spread = amplitude
    step = n - 1
    while step > 1:
        half = step // 2
        spread *= 2.0 ** -roughness
        centres = 0.25 * (grid[:-1:step, :-1:step] + grid[:-1:step, step::step]
                          + grid[step::step, :-1:step] + grid[step::step, step::step])
        grid[half::step, half::step] = centres + rng.uniform(-spread, spread, centres.shape)
        for rows, cols in ((np.arange(0, n, step), np.arange(half, n, step)),
                           (np.arange(half, n, step), np.arange(0, n, step))):
            r, c = np.meshgrid(rows, cols, indexing="ij")
            grid[r, c] = _neighbour_mean(grid, r, c, half) + rng.uniform(-spread, spread, r.shape)
        step = half
    return grid


@dataclass(frozen=True)
class TerrainFeature:
    """A terrain pasted onto a course inside a world rectangle.

    Attributes:
        terrain: the feature's surface (any :class:`~engine.terrain.base.Terrain`).
        footprint: ``(x_min, z_min, x_max, z_max)`` world rectangle, metres; None
            uses the feature's own grid extent (height fields only).
        mode: how feature height f combines with the course height c inside the
            footprint: ``"add"`` (c + f), ``"max"``, ``"min"`` or ``"replace"`` (f).
        offset: metres added to the feature's heights first.
    """

    terrain: Terrain
    footprint: tuple[float, float, float, float] | None = None
    mode: str = "max"
    offset: float = 0.0


class TerrainCourse:
    """A base terrain with features pasted on in order; itself a :class:`~engine.terrain.base.Terrain`.

    Each feature keeps its own interpolation, so sharp stairs and smooth hills
    mix. The surface is continuous inside each footprint; at a footprint's edge
    it jumps if the feature does not meet the ground there (a stair block's side).

    Args:
        base: the ground everywhere outside the features.
        features: pasted in order, later ones over earlier ones.

    Raises:
        ValueError: a feature with a bad terrain, footprint, mode or offset.
    """

    def __init__(self, base: Terrain, features: Sequence[TerrainFeature] = ()) -> None:
        if not isinstance(base, Terrain):
            raise ValueError(f"base: need a Terrain (height and normal methods), got {type(base).__name__}")
        self.base = base
        self.features = [_checked_feature(k, f) for k, f in enumerate(features)]

    def height(self, x: Array, z: Array) -> Array:
        """Ground height ``(S)`` in metres at world ``x``, ``z`` ``(S)``."""
        return self.height_and_gradient(x, z)[0]

    def normal(self, x: Array, z: Array) -> Array:
        """Unit upward normal ``(S, 3)`` at world ``x``, ``z`` ``(S)``."""
        return normal_from_gradient(*self.height_and_gradient(x, z)[1:])

    def height_and_gradient(self, x: Array, z: Array) -> tuple[Array, Array, Array]:
        """Height ``(S)`` and slopes ``dh/dx``, ``dh/dz`` ``(S)`` at world ``x``, ``z`` ``(S)``."""
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        h, gx, gz = terrain_height_and_gradient(self.base, x, z)
        for feature in self.features:
            x_min, z_min, x_max, z_max = feature.footprint  # type: ignore[misc]
            inside = (x >= x_min) & (x <= x_max) & (z >= z_min) & (z <= z_max)
            if not inside.any():
                continue
            fh, fgx, fgz = terrain_height_and_gradient(feature.terrain, x, z)
            fh = fh + feature.offset
            if feature.mode == "add":
                fh, fgx, fgz = h + fh, gx + fgx, gz + fgz
            elif feature.mode in ("max", "min"):
                keep_course = (h >= fh) if feature.mode == "max" else (h <= fh)
                fh, fgx, fgz = (np.where(keep_course, c, f) for c, f in ((h, fh), (gx, fgx), (gz, fgz)))
            h, gx, gz = (np.where(inside, f, c) for c, f in ((h, fh), (gx, fgx), (gz, fgz)))
        return h, gx, gz


def terrain_height_and_gradient(terrain: Terrain, x: Array, z: Array) -> tuple[Array, Array, Array]:
    """Height and slopes ``dh/dx``, ``dh/dz`` ``(S)`` of any terrain at world ``x``, ``z`` ``(S)``.

    Uses the terrain's own ``height_and_gradient`` when it has one, otherwise
    derives the slopes from its normal (``dh/dx = -n_x / n_y``; a vertical wall,
    ``n_y = 0``, gets a finite slope of 10^9 rather than infinity).
    """
    own = getattr(terrain, "height_and_gradient", None)
    if own is not None:
        return own(x, z)
    n = check_normals(terrain, x, z)  # a TerrainError names the base terrain's method if it is wrong
    up = np.maximum(n[..., 1], 1e-9)
    return checked_heights(terrain, x, z), -n[..., 0] / up, -n[..., 2] / up


def _checked_feature(index: int, feature: TerrainFeature) -> TerrainFeature:
    """The feature with its footprint filled in, or a ``ValueError`` naming ``features[index]``."""
    name = f"features[{index}]"
    if not isinstance(feature, TerrainFeature):
        raise ValueError(f"{name}: need a TerrainFeature, got {type(feature).__name__}")
    if not isinstance(feature.terrain, Terrain):
        raise ValueError(f"{name}.terrain: need a Terrain, got {type(feature.terrain).__name__}")
    if feature.mode not in PASTE_MODES:
        raise ValueError(f"{name}.mode: expected one of {PASTE_MODES}, got {feature.mode!r}")
    offset = check_finite(f"{name}.offset", feature.offset)
    footprint = feature.footprint
    if footprint is None:
        if not isinstance(feature.terrain, HeightField):
            raise ValueError(f"{name}.footprint: needed unless the terrain is a HeightField")
        footprint = feature.terrain.extent
    if np.shape(footprint) != (4,):
        raise ValueError(f"{name}.footprint: need (x_min, z_min, x_max, z_max), got {footprint!r}")
    x_min, z_min, x_max, z_max = (check_finite(f"{name}.footprint[{k}]", v) for k, v in enumerate(footprint))
    if x_min >= x_max or z_min >= z_max:
        raise ValueError(f"{name}.footprint: need x_min < x_max and z_min < z_max, got {footprint!r}")
    return TerrainFeature(feature.terrain, (x_min, z_min, x_max, z_max), feature.mode, offset)


def _check_count(name: str, value: object) -> int:
    """``value`` as an int >= 1, or a ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise ValueError(f"{name}: need an integer >= 1, got {value!r}")
    return int(value)


def _grid_nodes(size: tuple[float, float], cell_size: float,
                origin: tuple[float, float]) -> tuple[Array, Array]:
    """World ``x`` and ``z`` ``(nz, nx)`` of the nodes of a grid covering ``size`` metres from ``origin``."""
    if np.shape(size) != (2,):
        raise ValueError(f"size: need (size_x, size_z) in metres, got {size!r}")
    size_x, size_z = check_positive("size[0]", size[0]), check_positive("size[1]", size[1])
    cell = check_positive("cell_size", cell_size)
    if np.shape(origin) != (2,):
        raise ValueError(f"origin: need two numbers (x0, z0), got {origin!r}")
    x0, z0 = check_finite("origin[0]", origin[0]), check_finite("origin[1]", origin[1])
    nx = math.ceil(size_x / cell - 1e-9) + 1
    nz = math.ceil(size_z / cell - 1e-9) + 1
    if nx * nz > MAX_GRID_NODES:
        raise ValueError(f"cell_size: {cell} m over size {size!r} makes {nx} x {nz} nodes, "
                         f"more than {MAX_GRID_NODES}")
    return np.meshgrid(x0 + cell * np.arange(nx), z0 + cell * np.arange(nz))


def _along_across(x: Array, z: Array, start: tuple[float, float], heading: float) -> tuple[Array, Array]:
    """Distances ``(S)`` from ``start`` along ``heading`` and to its left, metres."""
    if np.shape(start) != (2,):
        raise ValueError(f"start: need world (x, z) in metres, got {start!r}")
    sx, sz = check_finite("start[0]", start[0]), check_finite("start[1]", start[1])
    h = check_finite("heading", heading)
    dx, dz = math.cos(h), -math.sin(h)
    return (x - sx) * dx + (z - sz) * dz, (x - sx) * dz - (z - sz) * dx


def _neighbour_mean(grid: Array, rows: Array, cols: Array, half: int) -> Array:
    """Mean of the up-to-4 grid neighbours at distance ``half`` of nodes ``(rows, cols)``."""
    n = grid.shape[0]
    total = np.zeros(rows.shape)
    count = np.zeros(rows.shape)
    for dr, dc in ((-half, 0), (half, 0), (0, -half), (0, half)):
        r, c = rows + dr, cols + dc
        ok = (r >= 0) & (r < n) & (c >= 0) & (c < n)
        total += np.where(ok, grid[np.clip(r, 0, n - 1), np.clip(c, 0, n - 1)], 0.0)
        count += ok
    return total / count
