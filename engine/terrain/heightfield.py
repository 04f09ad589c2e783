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

import numbers

import numpy as np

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
        self._padded = _pad_linear(self.heights) if interpolation == "cubic" else None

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
        x, z, i, j, tu, tv, _, _ = self._cells(x, z)
        if self._padded is None:
            h = _bilinear(self.heights, i, j, tu, tv)[0]
        else:
            h = _bicubic_height(self._padded, i, j, tu, tv)
        bad = np.isnan(x) | np.isnan(z)
        return np.where(bad, np.nan, h) if bad.any() else h

    def normal(self, x: Array, z: Array) -> Array:
        """Unit upward normal ``(S, 3)`` at world ``x``, ``z`` ``(S)``, from the analytic gradient."""
        return normal_from_gradient(*self.height_and_gradient(x, z)[1:])

    def height_and_gradient(self, x: Array, z: Array) -> tuple[Array, Array, Array]:
        """Height ``(S)`` and slopes ``dh/dx``, ``dh/dz`` ``(S)`` at world ``x``, ``z`` ``(S)``.

        NaN coordinates give NaN results; infinite ones clamp to the edge.
        """
        x, z, i, j, tu, tv, inside_x, inside_z = self._cells(x, z)
        if self._padded is None:
            h, du, dv = _bilinear(self.heights, i, j, tu, tv)
        else:
            h, du, dv = _bicubic(self._padded, i, j, tu, tv)
        gx = np.where(inside_x, du, 0.0) / self.cell_size
        gz = np.where(inside_z, dv, 0.0) / self.cell_size
        bad = np.isnan(x) | np.isnan(z)
        if bad.any():
            h, gx, gz = (np.where(bad, np.nan, a) for a in (h, gx, gz))
        return h, gx, gz


    def _cells(self, x: Array, z: Array) -> tuple[Array, ...]:
        """Broadcast ``x``, ``z`` ``(S)``, their cell rows ``i`` / columns ``j``, fractions ``tv`` / ``tu``
        and inside-grid masks along x and z."""
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        nz, nx = self.shape
        j, tu, inside_x = _cell(x, self.origin[0], self.cell_size, nx)
        i, tv, inside_z = _cell(z, self.origin[1], self.cell_size, nz)
        return x, z, i, j, tu, tv, inside_x, inside_z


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


def _cell(coord: Array, start: float, cell_size: float, nodes: int) -> tuple[Array, Array, Array]:
    """Cell index ``(S)`` int, fraction in [0, 1] ``(S)`` and inside-grid mask ``(S)`` for one axis."""
    u = (coord - start) / cell_size
    inside = (u >= 0.0) & (u <= nodes - 1)
    u = np.minimum(np.fmax(u, 0.0), nodes - 1.0)  # NaN -> 0 (fmax drops it), +-inf to the edges
    k = np.minimum(np.floor(u).astype(np.intp), nodes - 2)
    return k, u - k, inside


def _bilinear(grid: Array, i: Array, j: Array, tu: Array, tv: Array) -> tuple[Array, Array, Array]:
    """Bilinear height and derivatives per cell unit (d/du along x, d/dv along z)."""
    h00, h01 = grid[i, j], grid[i, j + 1]
    h10, h11 = grid[i + 1, j], grid[i + 1, j + 1]
    bottom = h00 + tu * (h01 - h00)
    top = h10 + tu * (h11 - h10)
    du = (1.0 - tv) * (h01 - h00) + tv * (h11 - h10)
    return bottom + tv * (top - bottom), du, top - bottom


def _catmull_rom(t: Array) -> tuple[Array, Array]:
    """Catmull-Rom weights ``(S, 4)`` for nodes k-1..k+2 at fraction ``t`` ``(S)``, and their d/dt."""
    t2, t3 = t * t, t * t * t
    w = 0.5 * np.stack([-t3 + 2 * t2 - t, 3 * t3 - 5 * t2 + 2, -3 * t3 + 4 * t2 + t, t3 - t2], axis=-1)
    dw = 0.5 * np.stack([-3 * t2 + 4 * t - 1, 9 * t2 - 10 * t, -9 * t2 + 8 * t + 1, 3 * t2 - 2 * t], axis=-1)
    return w, dw


def _bicubic(padded: Array, i: Array, j: Array, tu: Array, tv: Array) -> tuple[Array, Array, Array]:
    """Bicubic Catmull-Rom height and derivatives per cell unit on the once-padded grid.

    Gathers the 4 x 4 nodes one at a time (16 arrays of shape ``S``) rather than as one
    ``(S, 4, 4)`` patch, so a million-point query needs no 128 MB temporary.
    """
    wu, dwu = _catmull_rom(tu)
    wv, dwv = _catmull_rom(tv)
    h = np.zeros(np.shape(tu))
    du = np.zeros_like(h)
    dv = np.zeros_like(h)
    for r in range(4):
        row = np.zeros_like(h)
        row_du = np.zeros_like(h)
        for c in range(4):
            node = padded[i + r, j + c]
            row += wu[..., c] * node
            row_du += dwu[..., c] * node
        h += wv[..., r] * row
        du += wv[..., r] * row_du
        dv += dwv[..., r] * row
    return h, du, dv


def _bicubic_height(padded: Array, i: Array, j: Array, tu: Array, tv: Array) -> Array:
    """Height alone of :func:`_bicubic` (same sums in the same order), gathering the 16 taps from the
    flattened grid by one index array each."""
    def weights(t: Array) -> tuple[Array, Array, Array, Array]:
        t2, t3 = t * t, t * t * t
        return (0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t),
                0.5 * (t3 - t2))

    wu, wv = weights(tu), weights(tv)
    flat = padded.ravel()
    cols = padded.shape[1]
    base = i * cols + j
    h = np.zeros(np.shape(tu))
    for r in range(4):
        row = np.zeros_like(h)
        for c in range(4):
            row += wu[c] * flat.take(base + (r * cols + c))
        h += wv[r] * row
    return h


def _pad_linear(grid: Array) -> Array:
    """The grid with one ghost node on every side, linearly extrapolated (keeps planes exact)."""
    rows = np.concatenate([2 * grid[:1] - grid[1:2], grid, 2 * grid[-1:] - grid[-2:-1]], axis=0)
    return np.concatenate([2 * rows[:, :1] - rows[:, 1:2], rows, 2 * rows[:, -1:] - rows[:, -2:-1]], axis=1)
