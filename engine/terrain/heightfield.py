"""A 2-D height field y = h(x, z) on a regular grid, with smooth or sharp interpolation.

The grid ``heights[i, j]`` holds the height (metres) of the node at world
``x = x0 + j * cell_size``, ``z = z0 + i * cell_size``: rows run along z,
columns along x. Between nodes the surface is either

* ``"cubic"``: bicubic Catmull-Rom, C1 everywhere inside the grid (smooth hills);
  the grid is extended by linear extrapolation, so planes (ramps) stay exact; or
* ``"linear"``: bilinear, C0, for grids meant to be sharp (stair edges).

Outside the grid the query point is clamped to the grid's edge, so the terrain
continues with the edge heights (and zero slope across the edge). Normals come
from the interpolant's analytic derivatives.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
from numba import prange

from engine.maths.compiled import block_span, flat_rows, jit, jit_inline, jit_threaded, row_blocks

Array = np.ndarray

INTERPOLATIONS = ("cubic", "linear")


class HeightField:
    """A gridded terrain implementing :class:`engine.terrain.base.Terrain`.

    Build one with :func:`heightfield_from_grid` (which checks its arguments);
    the constructor trusts them.

    Args:
        heights: ``(nz, nx)`` node heights in metres, ``nz, nx >= 2``, finite.
        cell_size: node spacing in metres along x and z, > 0.
        origin: world ``(x0, z0)`` of node ``[0, 0]``, metres.
        interpolation: ``"cubic"`` (C1 Catmull-Rom) or ``"linear"`` (bilinear).
    """

    def __init__(self, heights: Array, cell_size: float, origin: tuple[float, float],
                 interpolation: str) -> None:
        self.heights = np.array(heights, dtype=float)
        self.heights.flags.writeable = False
        self.cell_size = float(cell_size)
        self.origin = (float(origin[0]), float(origin[1]))
        self.interpolation = interpolation
        # What the compiled sampler reads: the once-padded grid (cubic) or the nodes (linear), as one
        # writable C-ordered float64 array type whatever order the heights came in (one compiled version).
        self._samples = np.ascontiguousarray(_pad_linear(self.heights) if interpolation == "cubic"
                                             else self.heights.copy())

    @property
    def shape(self) -> tuple[int, int]:
        """Grid shape ``(nz, nx)``."""
        return self.heights.shape  # type: ignore[return-value]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """World rectangle covered by the nodes: ``(x_min, z_min, x_max, z_max)``, metres."""
        nz, nx = self.shape
        x0, z0 = self.origin
        return x0, z0, x0 + (nx - 1) * self.cell_size, z0 + (nz - 1) * self.cell_size

    def node_coordinates(self) -> tuple[Array, Array]:
        """World ``x`` ``(nx,)`` of the columns and ``z`` ``(nz,)`` of the rows, metres."""
        nz, nx = self.shape
        return (self.origin[0] + self.cell_size * np.arange(nx),
                self.origin[1] + self.cell_size * np.arange(nz))

    def height(self, x: Array, z: Array) -> Array:
        """Ground height ``(S)`` in metres at world ``x``, ``z`` ``(S)`` (broadcastable).

        The same values as :meth:`height_and_gradient`'s first result, without the slope work
        (the gait asks for heights far more often than for normals).
        """
        return self._sample(x, z, False)[0]

    def normal(self, x: Array, z: Array) -> Array:
        """Unit upward normal ``(S, 3)`` at world ``x``, ``z`` ``(S)``, from the analytic gradient."""
        return normal_from_gradient(*self.height_and_gradient(x, z)[1:])

    def height_and_gradient(self, x: Array, z: Array) -> tuple[Array, Array, Array]:
        """Height ``(S)`` and slopes ``dh/dx``, ``dh/dz`` ``(S)`` at world ``x``, ``z`` ``(S)``.

        NaN coordinates give NaN results; infinite ones clamp to the edge.
        """
        return self._sample(x, z, True)

    def _sample(self, x: Array, z: Array, gradient: bool) -> tuple[Array, Array, Array]:
        """Heights ``(S)`` at world ``x``, ``z`` (broadcast), and with ``gradient`` their slopes (else
        two empty arrays), by one compiled loop over the points."""
        shape, (x, z) = flat_rows(x, z)
        h = np.empty(x.size)
        gx, gz = (np.empty(x.size) if gradient else np.empty(0) for _ in range(2))
        _sample_grid(self._samples, self.interpolation == "cubic", self.origin[0], self.origin[1],
                     self.cell_size, x, z, h, gx, gz, row_blocks(x.size, 512))
        return h.reshape(shape), gx.reshape(shape if gradient else -1), gz.reshape(shape if gradient else -1)


def heightfield_from_grid(heights: Array, cell_size: float, origin: tuple[float, float] = (0.0, 0.0),
                          interpolation: str = "cubic") -> HeightField:
    """Build a height field from a 2-D array of node heights (the public entry for outside code).

    Args:
        heights: ``(nz, nx)`` heights in metres; rows along z, columns along x;
            at least 2 x 2, all finite.
        cell_size: node spacing in metres (same along x and z), > 0.
        origin: world ``(x0, z0)`` in metres of node ``heights[0, 0]``.
        interpolation: ``"cubic"`` (smooth, C1) or ``"linear"`` (bilinear, sharp edges).

    Raises:
        ValueError: naming the argument that is wrong and how.
    """
    try:
        grid = np.asarray(heights, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"heights: not an array of numbers ({exc})") from None
    if grid.ndim != 2:
        raise ValueError(f"heights: need a 2-D array (rows along z, columns along x), got shape {grid.shape}")
    if grid.shape[0] < 2 or grid.shape[1] < 2:
        raise ValueError(f"heights: need at least 2 x 2 nodes, got shape {grid.shape}")
    bad = ~np.isfinite(grid)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise ValueError(f"heights: {int(bad.sum())} non-finite value(s), first at row {row}, "
                         f"column {col}: {grid[row, col]}")
    cell = check_positive("cell_size", cell_size)
    if np.shape(origin) != (2,):
        raise ValueError(f"origin: need two numbers (x0, z0), got {origin!r}")
    x0 = check_finite("origin[0]", origin[0])
    z0 = check_finite("origin[1]", origin[1])
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation: expected one of {INTERPOLATIONS}, got {interpolation!r}")
    return HeightField(grid, cell, (x0, z0), interpolation)


def normal_from_gradient(gx: Array, gz: Array) -> Array:
    """Unit upward normals ``(S, 3)`` of y = h(x, z) from its slopes ``dh/dx``, ``dh/dz`` ``(S)``."""
    n = np.stack([-gx, np.ones_like(gx), -gz], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def check_finite(name: str, value: object) -> float:
    """``value`` as a float, or a ``ValueError`` naming ``name`` if it is not a finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value):
        raise ValueError(f"{name}: need a finite number, got {value!r}")
    return float(value)


def check_positive(name: str, value: object) -> float:
    """``value`` as a float, or a ``ValueError`` naming ``name`` unless it is finite and > 0."""
    v = check_finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name}: need a value > 0, got {value!r}")
    return v


@jit_threaded
def _sample_grid(grid: Array, cubic: bool, x0: float, z0: float, cell_size: float, x: Array, z: Array,
                 h: Array, gx: Array, gz: Array, blocks: int) -> None:
    """Heights into ``h`` ``(S)`` at points ``x``, ``z`` ``(S)``, and slopes into ``gx``, ``gz`` unless they
    are empty (:func:`_sample_point` each)."""
    gradient = gx.size > 0
    for block in prange(blocks):  # (points apart: each writes only its own outputs)
        lo, hi = block_span(block, blocks, x.size)
        for k in range(lo, hi):
            h[k], slope_x, slope_z = _sample_point(grid, cubic, x0, z0, cell_size, x[k], z[k], gradient)
            if gradient:
                gx[k], gz[k] = slope_x, slope_z


@jit
def _sample_point(grid: Array, cubic: bool, x0: float, z0: float, cell_size: float, x: float, z: float,
                  gradient: bool) -> tuple[float, float, float]:
    """Height and slopes (when ``gradient``, else 0) at ``x``, ``z``: bicubic Catmull-Rom on the
    once-padded ``grid`` (``cubic``) or bilinear on the plain one. Outside the grid the point clamps to
    the edge, where the slope across the edge is 0; NaN coordinates give NaN. (Weights are scalars, not
    scratch arrays: the loop ran at 65 ns a point with them, 36 without, the same sums in the same
    order; a compiled call of its own, as numba's parallel loops could not analyse it inlined.)"""
    if math.isnan(x) or math.isnan(z):
        return np.nan, np.nan, np.nan
    pad = 1 if cubic else 0
    nz, nx = grid.shape[0] - 2 * pad, grid.shape[1] - 2 * pad
    j, tu, inside_x = _cell(x, x0, cell_size, nx)
    i, tv, inside_z = _cell(z, z0, cell_size, nz)
    if cubic:
        wu, dwu = _catmull_rom(tu)
        wv, dwv = _catmull_rom(tv)
        hk, du, dv = 0.0, 0.0, 0.0
        for r in range(4):
            row = _row_sum(grid, i + r, j, wu)
            hk += wv[r] * row
            if gradient:
                du += wv[r] * _row_sum(grid, i + r, j, dwu)
                dv += dwv[r] * row
    else:
        h00, h01 = grid[i, j], grid[i, j + 1]
        h10, h11 = grid[i + 1, j], grid[i + 1, j + 1]
        bottom = h00 + tu * (h01 - h00)
        top = h10 + tu * (h11 - h10)
        du = (1.0 - tv) * (h01 - h00) + tv * (h11 - h10)
        hk, dv = bottom + tv * (top - bottom), top - bottom
    if not gradient:
        return hk, 0.0, 0.0
    return hk, (du if inside_x else 0.0) / cell_size, (dv if inside_z else 0.0) / cell_size


@jit_inline
def _row_sum(grid: Array, i: int, j: int, w: tuple[float, float, float, float]) -> float:
    """``sum_c w[c] * grid[i, j + c]``, summed from 0.0 in order c = 0..3."""
    total = 0.0
    total += w[0] * grid[i, j]
    total += w[1] * grid[i, j + 1]
    total += w[2] * grid[i, j + 2]
    total += w[3] * grid[i, j + 3]
    return total


@jit_inline
def _cell(coord: float, start: float, cell_size: float, nodes: int) -> tuple[int, float, bool]:
    """Cell index, fraction in [0, 1] and inside-grid flag of one coordinate along one axis
    (+-inf clamps to the edges)."""
    u = (coord - start) / cell_size
    inside = u >= 0.0 and u <= nodes - 1
    u = min(max(u, 0.0), nodes - 1.0)
    k = min(int(math.floor(u)), nodes - 2)
    return k, u - k, inside


@jit_inline
def _catmull_rom(t: float) -> tuple[tuple[float, float, float, float], tuple[float, float, float, float]]:
    """Catmull-Rom weights for nodes k-1..k+2 at fraction ``t``, and their d/dt."""
    t2, t3 = t * t, t * t * t
    w = (0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t), 0.5 * (t3 - t2))
    dw = (0.5 * (-3 * t2 + 4 * t - 1), 0.5 * (9 * t2 - 10 * t), 0.5 * (-9 * t2 + 8 * t + 1),
          0.5 * (3 * t2 - 2 * t))
    return w, dw


def _pad_linear(grid: Array) -> Array:
    """The grid with one ghost node on every side, linearly extrapolated (keeps planes exact)."""
    rows = np.concatenate([2 * grid[:1] - grid[1:2], grid, 2 * grid[-1:] - grid[-2:-1]], axis=0)
    return np.concatenate([2 * rows[:, :1] - rows[:, 1:2], rows, 2 * rows[:, -1:] - rows[:, -2:-1]], axis=1)
