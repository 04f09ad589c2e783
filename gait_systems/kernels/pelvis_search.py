"""Choosing the pelvis's forward position in double support (GAIT_SPEC §10, after Chung & Hahn).

For each planned step, candidates for the forward position of the coming
double-support key are scored by simulating mid-stance -> double support with
the current stance leg and double support -> the next mid-stance with the
new one (25 + 25 samples, IK per sample), summing the weighted integrals of
the stance joints' absolute angular accelerations. Candidates that lose
reach are dropped; 5 across the feasible range, then 5 around the best.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import prange

from engine.maths.compiled import as_rows, block_span, clip_value, jit_threaded, row_blocks
from gait_systems.kernels import gait_shape
from gait_systems.kernels.ik import _EPS, perpendicular_into
from gait_systems.kernels.pelvis import RING, key_spacing, key_start, pelvis_position

Array = np.ndarray

HALF_SAMPLES = 25
"""Samples per half of the simulated step."""

DROP_TOLERANCE = 0.004
"""Metres of extra vertical drop a candidate may need over the best one and still compete."""

FEASIBLE = (0.25, 0.75)
"""Share of the way from one mid-stance key to the next the first candidates span."""


def score_candidates(keys: Array, k_ds: Array, candidates: Array, stance: dict[str, Array],
                     hip_offset_wf: Array, weights: Array, drops: Array | None = None,
                     prep: dict[str, Array] | None = None, gait: Array | None = None) -> tuple[Array, Array]:
    """Cost and reach of each double-support forward position.

    Args:
        keys: ``(N, 8, 3)`` key rings holding the mid-stance keys ``k_ds - 1``, ``k_ds + 1``
            and the double-support key's height.
        k_ds: ``(N,)`` number of the double-support key chosen.
        candidates: ``(N, C)`` forward positions tried, walker frame metres.
        stance: stance-leg inputs of both halves, each ``(N, 2*HALF_SAMPLES, ...)``:
            ``ankle_wf`` (3), ``foot_pitch``, ``foot_yaw``, ``thigh_len``, ``shin_len``.
        hip_offset_wf: ``(N, 2*HALF_SAMPLES, 3)`` stance hip minus pelvis at each sample.
        weights: ``(N, 3)`` hip, knee, ankle weights.
        drops: ``(N, C)`` lowering of the double-support key each candidate needs (or None).
        prep: what :func:`_prepare` computes from the other arguments (computed when None);
            :func:`choose_double_support` shares it between its two rounds.
        gait: ``(N,)`` each row's gait, whose key times the halves span (None: the walk's).

    Returns:
        ``(cost (N, C), reachable (N, C) bool)``.

    The pelvis is linear in the double-support key's forward position and
    height, so it is evaluated once per sample (key zeroed) plus per-unit
    responses, not once per candidate; the IK keeps only what the sagittal
    angles and the reach test use.
    """
    if prep is None:
        prep = _prepare(keys, k_ds, stance, hip_offset_wf, gait)
    y_key = np.broadcast_to(prep["y_key"][:, None], candidates.shape)
    if drops is not None:
        y_key = y_key - drops
    cost = np.empty(candidates.shape)
    reachable = np.empty(candidates.shape, dtype=np.bool_)
    _score_rows(as_rows(candidates), as_rows(y_key), *(as_rows(prep[k]) for k in _SCORED),
                as_rows(weights), as_rows(prep["dt"]), HALF_SAMPLES, cost, reachable,
                row_blocks(candidates.shape[0]))
    return cost, reachable


_SCORED = ("hip0", "dx", "dy", "ankle", "pole", "pitch", "l1", "l1sq", "l1x2", "l2sq", "reach_min",
           "reach_max")
"""The :func:`_prepare` arrays :func:`_score_rows` reads, in its argument order."""


@jit_threaded
def _score_rows(candidates: Array, y_key: Array, hip0: Array, dx: Array, dy: Array, ankle: Array,
                pole: Array, pitch: Array, l1: Array, l1sq: Array, l1x2: Array, l2sq: Array,
                reach_min: Array, reach_max: Array, weights: Array, dt: Array, half: int, cost: Array,
                reachable: Array, blocks: int) -> None:
    """:func:`score_candidates` for every walker and candidate: stance IK at each sample (sagittal
    hip, knee and ankle angles), weighted absolute second differences summed over each half."""
    for block in prange(blocks):  # (rows apart: each writes only its own outputs)
        samples = hip0.shape[1]
        angles = np.empty((samples, 3))
        axis, bend, hip = np.empty(3), np.empty(3), np.empty(3)
        lo, hi = block_span(block, blocks, candidates.shape[0])
        for n in range(lo, hi):
            for c in range(candidates.shape[1]):
                ok = True
                for s in range(samples):
                    for i in range(3):
                        hip[i] = hip0[n, s, i] + candidates[n, c] * dx[n, s, i] + y_key[n, c] * dy[n, s, i]
                    tx, ty, tz = ankle[n, s, 0] - hip[0], ankle[n, s, 1] - hip[1], ankle[n, s, 2] - hip[2]
                    dist = math.sqrt(tx * tx + ty * ty + tz * tz)
                    if dist <= _EPS:
                        axis[0], axis[1], axis[2] = 0.0, -1.0, 0.0
                    else:
                        axis[0], axis[1], axis[2] = tx / dist, ty / dist, tz / dist
                    p = pole[n, s]
                    dot = p[0] * axis[0] + p[2] * axis[2]  # the pole is horizontal
                    px, py, pz = p[0] - dot * axis[0], p[1] - dot * axis[1], p[2] - dot * axis[2]
                    perp_len = math.sqrt(px * px + py * py + pz * pz)
                    if perp_len <= 1e-6:
                        perpendicular_into(axis, bend)
                    else:
                        bend[0], bend[1], bend[2] = px / perp_len, py / perp_len, pz / perp_len
                    d = clip_value(dist, reach_min[n, s], reach_max[n, s])
                    cos_a = clip_value((l1sq[n, s] + d * d - l2sq[n, s]) / (l1x2[n, s] * d), -1.0, 1.0)
                    sin_a = math.sqrt(1.0 - cos_a * cos_a)
                    hx, hy = hip[0], hip[1]
                    knee_x = hx + l1[n, s] * (cos_a * axis[0] + sin_a * bend[0])
                    knee_y = hy + l1[n, s] * (cos_a * axis[1] + sin_a * bend[1])
                    thigh = math.atan2(knee_x - hx, -(knee_y - hy))
                    shin = math.atan2((hx + d * axis[0]) - knee_x, -((hy + d * axis[1]) - knee_y))
                    angles[s, 0], angles[s, 1], angles[s, 2] = thigh, thigh - shin, pitch[n, s] - shin
                    ok = ok and dist - reach_max[n, s] <= 1e-3
                total = 0.0
                for start in (0, half):
                    part = 0.0
                    for s in range(start, start + half - 2):
                        for j in range(3):
                            second = (angles[s + 2, j] - angles[s + 1, j]) - (angles[s + 1, j] - angles[s, j])
                            part += abs(second) / dt[n] * weights[n, j]
                    total += part
                cost[n, c] = total
                reachable[n, c] = ok


def _prepare(keys: Array, k_ds: Array, stance: dict[str, Array], hip_offset_wf: Array,
             gait: Array | None = None) -> dict[str, Array]:
    """What :func:`score_candidates` needs that does not depend on the candidates: the pelvis from the
    mid-stance key before ``k_ds`` to the one after, at ``HALF_SAMPLES`` times a half (``gait``'s keys,
    None: the walk's), on the level walk's shape row (the drop's key shares assume its height ease)."""
    n = keys.shape[0]
    spacing = np.broadcast_to(key_spacing(gait), (n,))
    tau0 = key_start(gait) + spacing * (k_ds - 1.0)
    tau = tau0[:, None] + np.concatenate([
        np.linspace(0.0, spacing, HALF_SAMPLES, endpoint=False, axis=-1),
        np.linspace(spacing, 2 * spacing, HALF_SAMPLES, axis=-1)], axis=-1)
    rows, slot = np.arange(n), np.mod(k_ds, RING)
    ring = np.repeat(keys[:, None], 3, axis=1)  # key zeroed, unit forward, unit height
    ring[rows, :, slot, :2] = 0.0
    ring[rows, 1, slot, 0] = 1.0
    ring[rows, 2, slot, 1] = 1.0
    p = pelvis_position(tau[:, None, :], ring[:, :, None], shape=gait_shape.TABLE,
                        gait=None if gait is None else gait[:, None, None])  # (N, 3, S, 3)
    yaw = stance["foot_yaw"]
    l1, l2 = stance["thigh_len"], stance["shin_len"]
    return {
        "hip0": p[:, 0] + hip_offset_wf, "dx": p[:, 1] - p[:, 0], "dy": p[:, 2] - p[:, 0],
        "y_key": keys[rows, slot, 1], "ankle": stance["ankle_wf"],
        "pole": np.stack([np.cos(yaw), np.zeros_like(yaw), -np.sin(yaw)], axis=-1),
        "pitch": stance["foot_pitch"],
        "l1": l1, "l1sq": l1 * l1, "l1x2": 2.0 * l1, "l2sq": l2 * l2,
        "reach_max": l1 + l2, "reach_min": np.abs(l1 - l2) + 1e-6, "dt": spacing / HALF_SAMPLES,
    }


def choose_double_support(keys: Array, k_ds: Array, stance: dict[str, Array], hip_offset_wf: Array,
                          weights: Array, drop: Callable[[Array, Array], Array] | None = None,
                          gait: Array | None = None) -> Array:
    """Forward position ``(N,)`` of double-support key ``k_ds``: 5 candidates, then 5 around the best.

    Among candidates that keep the stance foot in reach the cheapest wins;
    where none does, the least-cost one of all (the legs then straighten
    toward their targets). With ``drop`` (``drop(keys (M, 8, 3), rows (M,))``
    -> how far the minimum must come down for the landing and trailing legs to
    reach, :func:`gait_systems.kernels.reach.double_support_drop`), only
    candidates within :data:`DROP_TOLERANCE` of the least drop compete: the
    pelvis path stays as close to its vertical amplitude as reach allows; the
    stance reach test then runs with each candidate's drop applied. ``gait`` ``(N,)``: each row's gait,
    whose keys the halves span (None: the walk's).
    """
    x_prev = _ring(keys, k_ds - 1)[:, 0]
    x_next = _ring(keys, k_ds + 1)[:, 0]
    span = x_next - x_prev
    prep = _prepare(keys, k_ds, stance, hip_offset_wf, gait)
    first = x_prev[:, None] + span[:, None] * np.linspace(*FEASIBLE, 5)[None, :]
    drop1 = _drops(keys, k_ds, first, drop)
    cost1, ok1 = score_candidates(keys, k_ds, first, stance, hip_offset_wf, weights, drop1, prep)
    best = _pick(first, cost1, ok1, drop1)
    step = span * (FEASIBLE[1] - FEASIBLE[0]) / 4
    second = best[:, None] + step[:, None] * np.linspace(-0.5, 0.5, 5)[None, :]
    both = np.concatenate([first, second], axis=1)
    drop2 = _drops(keys, k_ds, second, drop)
    cost2, ok2 = score_candidates(keys, k_ds, second, stance, hip_offset_wf, weights, drop2, prep)
    return _pick(both, np.concatenate([cost1, cost2], 1), np.concatenate([ok1, ok2], 1),
                 np.concatenate([drop1, drop2], 1))


def _drops(keys: Array, k_ds: Array, candidates: Array, drop) -> Array:
    """``(N, C)`` lowering of the double-support key each candidate needs (zeros without ``drop``)."""
    if drop is None:
        return np.zeros(candidates.shape)
    n, c = candidates.shape
    trial = np.repeat(keys, c, axis=0)
    trial[np.arange(n * c), np.repeat(np.mod(k_ds, RING), c), 0] = candidates.ravel()
    return drop(trial, np.repeat(np.arange(n), c)).reshape(n, c)


def _ring(keys: Array, k: Array) -> Array:
    return keys[np.arange(keys.shape[0]), np.mod(k, RING)]


def _pick(candidates: Array, cost: Array, ok: Array, drops: Array) -> Array:
    """Cheapest among reachable candidates needing (nearly) the least drop; fall back in steps."""
    low = drops <= drops.min(axis=1, keepdims=True) + DROP_TOLERANCE
    best = ok & low
    usable = np.where(np.any(best, axis=1, keepdims=True), best, low)
    masked = np.where(usable, cost, np.inf)
    return candidates[np.arange(candidates.shape[0]), np.argmin(masked, axis=1)]
