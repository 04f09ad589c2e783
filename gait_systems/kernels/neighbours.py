"""Nearest neighbours of walkers (issue 18): a fixed number within a neighbour distance, at any density.

Crowd systems bound the work per agent by looking at no more than a fixed number of nearest
neighbours within a query distance (RVO2/ORCA's ``maxNeighbors`` and ``neighborDist``, Recast's
DetourCrowd ``maxNeighbours`` and ``collisionQueryRange``): in a dense crowd the nearest few are the
ones that matter, and the cost no longer grows with the number of walkers within reach. The search is
a uniform grid over the crowd's bounding box, about one walker per cell, the points sorted by cell
once a call (a row of cells is one contiguous run); each query scans square rings of cells around
its own and stops as soon as nobody outside the scanned block can be nearer than the farthest
neighbour kept.
Positions are world ``(x, z)`` metres. Compiled (numba) like the other kernels: measured against
``scipy.spatial.cKDTree`` (build plus ``query`` with ``k`` and ``distance_upper_bound``) it is faster
at every crowd size of the benchmarks (``benchmarks.neighbour_search``), so no dependency is added.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, jit, jit_threaded, row_blocks

Array = np.ndarray

CELLS_PER_POINT = 1.0
"""Grid cells per point over the crowd's bounding box (cell side ``sqrt(area / (N x this))``): a cell
holds about one walker whatever the density, so a query's nearest few lie within a ring or two of
cells (about 25 candidates), dense or sparse."""

MAX_CELLS_PER_REACH = 16
"""The cell side is at least the neighbour distance over this (and at most the distance itself)."""

MAX_CELLS_PER_POINT = 16
"""At most this many cells per point (plus 65,536): walkers spread over a huge area (one far from the
rest) get cells bigger than the neighbour distance instead of a table of mostly empty ones."""


def nearest_neighbours(pos_xz: Array, query: Array, reach: float, k: int) -> tuple[Array, Array]:
    """The ``k`` nearest other points within ``reach`` of each point ``query`` asks for.

    Args:
        pos_xz: ``(N, 2)`` all positions (every one is a possible neighbour), finite.
        query: ``(Q,)`` rows of ``pos_xz`` to find neighbours of.
        reach: neighbour distance, metres (> 0).
        k: most neighbours kept per query (>= 1).

    Returns:
        ``idx`` ``(Q, k)`` neighbour rows, nearest first, padded with -1, and ``dist`` ``(Q, k)`` their
        distances (inf where padded). A point never counts as its own neighbour; coincident points do.
    """
    query = np.asarray(query, dtype=np.int64)
    idx = np.full((query.size, k), -1, dtype=np.int64)
    dist = np.full((query.size, k), np.inf)
    if pos_xz.shape[0] > 1 and query.size:
        _nearest_rows(as_rows(pos_xz), query, float(reach), idx, dist, row_blocks(query.size))
    return idx, dist


@jit_threaded
def _nearest_rows(pos: Array, query: Array, reach: float, idx: Array, dist: Array, blocks: int) -> None:
    """:func:`nearest_neighbours` into ``idx``, ``dist`` (filled with -1 / inf by the caller), the queries
    in ``blocks`` blocks (:func:`engine.maths.compiled.row_blocks`)."""
    n, k = pos.shape[0], idx.shape[1]
    x0, z0, x1, z1 = pos[0, 0], pos[0, 1], pos[0, 0], pos[0, 1]
    for i in range(n):
        x0, x1 = min(x0, pos[i, 0]), max(x1, pos[i, 0])
        z0, z1 = min(z0, pos[i, 1]), max(z1, pos[i, 1])
    spread = math.sqrt(max((x1 - x0) * (z1 - z0), 1e-12) / (CELLS_PER_POINT * n))
    cell = max(min(spread, reach), reach / MAX_CELLS_PER_REACH,
               math.sqrt(max((x1 - x0) * (z1 - z0), 1e-12) / (MAX_CELLS_PER_POINT * n + 65536)))
    nx, nz = int((x1 - x0) / cell) + 1, int((z1 - z0) / cell) + 1
    cx, cz = np.empty(n, np.int64), np.empty(n, np.int64)
    start = np.zeros(nx * nz + 1, np.int64)
    for i in range(n):
        cx[i] = min(int((pos[i, 0] - x0) / cell), nx - 1)
        cz[i] = min(int((pos[i, 1] - z0) / cell), nz - 1)
        start[cz[i] * nx + cx[i] + 1] += 1
    for c in range(nx * nz):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, np.int64)
    sx, sz = np.empty(n), np.empty(n)
    for i in range(n):
        c = cz[i] * nx + cx[i]
        order[fill[c]], sx[fill[c]], sz[fill[c]] = i, pos[i, 0], pos[i, 1]
        fill[c] += 1
    reach2 = reach * reach
    for block in prange(blocks):  # (queries apart: each writes only its own row of idx and dist)
        best2, best = np.empty(k), np.empty(k, np.int64)  # squared distances (no root per candidate)
        lo, hi = block_span(block, blocks, query.size)
        for q in range(lo, hi):
            _nearest_row(q, query[q], pos, k, nx, nz, cell, reach, reach2, cx, cz, start, order, sx, sz,
                         best2, best, idx, dist)


@jit
def _nearest_row(q: int, i: int, pos: Array, k: int, nx: int, nz: int, cell: float, reach: float,
                 reach2: float, cx: Array, cz: Array, start: Array, order: Array, sx: Array, sz: Array,
                 best2: Array, best: Array, idx: Array, dist: Array) -> None:
    """Row ``q`` of ``idx``, ``dist``: the ``k`` nearest of point ``i`` on the grid :func:`_nearest_rows`
    sorted the points into (``best2``, ``best``: scratch of ``k``)."""
    found, ring = 0, 0
    while True:
        for dz in range(-ring, ring + 1):
            z = cz[i] + dz
            if z < 0 or z >= nz:
                continue
            full = dz == -ring or dz == ring
            for side in range(1 if full else 2):
                lo_x = cx[i] - ring if (full or side == 0) else cx[i] + ring
                hi_x = cx[i] + ring if (full or side == 1) else cx[i] - ring
                lo_x, hi_x = max(lo_x, 0), min(hi_x, nx - 1)
                if lo_x > hi_x:
                    continue
                for m in range(start[z * nx + lo_x], start[z * nx + hi_x + 1]):
                    j = order[m]
                    ex, ez = sx[m] - pos[i, 0], sz[m] - pos[i, 1]
                    d2 = ex * ex + ez * ez
                    if d2 >= reach2 or j == i or (found == k and d2 >= best2[k - 1]):
                        continue
                    slot = found if found < k else k - 1
                    while slot > 0 and best2[slot - 1] > d2:
                        best2[slot], best[slot] = best2[slot - 1], best[slot - 1]
                        slot -= 1
                    best2[slot], best[slot] = d2, j
                    if found < k:
                        found += 1
        # every point outside the scanned block lies at least ``ring * cell`` away
        covered = ring * cell
        if covered >= reach or (found == k and best2[k - 1] <= covered * covered) or \
                (ring > nx and ring > nz):
            break
        ring += 1
    for m in range(found):
        idx[q, m], dist[q, m] = best[m], math.sqrt(best2[m])
