"""Choosing the pelvis's forward position in double support (GAIT_SPEC §10, after Chung & Hahn).

For each planned step, candidates for the forward position of the coming
double-support key are scored by simulating mid-stance -> double support with
the current stance leg and double support -> the next mid-stance with the
new one (25 + 25 samples, IK per sample), summing the weighted integrals of
the stance joints' absolute angular accelerations. Candidates that lose
reach are dropped; 5 across the feasible range, then 5 around the best.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gait_systems.kernels.legs import sagittal_leg_angles, solve_leg_ik
from gait_systems.kernels.pelvis import KEY_SPACING, KEY_START, pelvis_position

Array = np.ndarray

HALF_SAMPLES = 25
"""Samples per half of the simulated step."""

DROP_TOLERANCE = 0.004
"""Metres of extra vertical drop a candidate may need over the best one and still compete."""

FEASIBLE = (0.25, 0.75)
"""Share of the way from one mid-stance key to the next the first candidates span."""


def score_candidates(keys: Array, k_ds: Array, candidates: Array, stance: dict[str, Array],
                     hip_offset_wf: Array, weights: Array, drops: Array | None = None) -> tuple[Array, Array]:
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

    Returns:
        ``(cost (N, C), reachable (N, C) bool)``.
    """
    n, c = candidates.shape
    s = 2 * HALF_SAMPLES
    tau0 = KEY_START + KEY_SPACING * (k_ds - 1.0)
    tau = tau0[:, None] + np.concatenate([
        np.linspace(0.0, KEY_SPACING, HALF_SAMPLES, endpoint=False),
        np.linspace(KEY_SPACING, 2 * KEY_SPACING, HALF_SAMPLES)])[None, :]
    ring = np.broadcast_to(keys[:, None], (n, c, 8, 3)).copy()
    slot = np.mod(k_ds, 8)
    ring[np.arange(n), :, slot, 0] = candidates
    if drops is not None:
        ring[np.arange(n), :, slot, 1] -= drops
    pelvis = pelvis_position(tau[:, None, :], ring[:, :, None])  # (N, C, S, 3)
    hip = pelvis + hip_offset_wf[:, None]
    ankle_target = np.broadcast_to(stance["ankle_wf"][:, None], (n, c, s, 3))
    yaw = np.broadcast_to(stance["foot_yaw"][:, None], (n, c, s))
    l1 = np.broadcast_to(stance["thigh_len"][:, None], (n, c, s))
    l2 = np.broadcast_to(stance["shin_len"][:, None], (n, c, s))
    knee, ankle, _ = solve_leg_ik(hip, ankle_target, yaw, l1, l2)
    angles = sagittal_leg_angles(hip, knee, ankle, np.broadcast_to(stance["foot_pitch"][:, None], (n, c, s)))
    dt = KEY_SPACING / HALF_SAMPLES
    cost = np.zeros((n, c))
    for half in (slice(0, HALF_SAMPLES), slice(HALF_SAMPLES, s)):
        acc = np.abs(np.diff(angles[:, :, half], n=2, axis=2)) / dt
        cost += np.einsum("ncsj,nj->nc", acc, weights)
    miss = np.linalg.norm(ankle_target - hip, axis=-1) - (l1 + l2)
    return cost, np.all(miss <= 1e-3, axis=-1)


def choose_double_support(keys: Array, k_ds: Array, stance: dict[str, Array], hip_offset_wf: Array,
                          weights: Array, drop: Callable[[Array, Array], Array] | None = None) -> Array:
    """Forward position ``(N,)`` of double-support key ``k_ds``: 5 candidates, then 5 around the best.

    Among candidates that keep the stance foot in reach the cheapest wins;
    where none does, the least-cost one of all (the legs then straighten
    toward their targets). With ``drop`` (``drop(keys (M, 8, 3), rows (M,))``
    -> how far the minimum must come down for the landing and trailing legs to
    reach, :func:`gait_systems.kernels.planning.double_support_drop`), only
    candidates within :data:`DROP_TOLERANCE` of the least drop compete: the
    pelvis path stays as close to its vertical amplitude as reach allows; the
    stance reach test then runs with each candidate's drop applied.
    """
    x_prev = _ring(keys, k_ds - 1)[:, 0]
    x_next = _ring(keys, k_ds + 1)[:, 0]
    span = x_next - x_prev
    first = x_prev[:, None] + span[:, None] * np.linspace(*FEASIBLE, 5)[None, :]
    drop1 = _drops(keys, k_ds, first, drop)
    cost1, ok1 = score_candidates(keys, k_ds, first, stance, hip_offset_wf, weights, drop1)
    best = _pick(first, cost1, ok1, drop1)
    step = span * (FEASIBLE[1] - FEASIBLE[0]) / 4
    second = best[:, None] + step[:, None] * np.linspace(-0.5, 0.5, 5)[None, :]
    both = np.concatenate([first, second], axis=1)
    drop2 = _drops(keys, k_ds, second, drop)
    cost2, ok2 = score_candidates(keys, k_ds, second, stance, hip_offset_wf, weights, drop2)
    return _pick(both, np.concatenate([cost1, cost2], 1), np.concatenate([ok1, ok2], 1),
                 np.concatenate([drop1, drop2], 1))


def _drops(keys: Array, k_ds: Array, candidates: Array, drop) -> Array:
    """``(N, C)`` lowering of the double-support key each candidate needs (zeros without ``drop``)."""
    if drop is None:
        return np.zeros(candidates.shape)
    n, c = candidates.shape
    trial = np.repeat(keys, c, axis=0)
    trial[np.arange(n * c), np.repeat(np.mod(k_ds, 8), c), 0] = candidates.ravel()
    return drop(trial, np.repeat(np.arange(n), c)).reshape(n, c)


def _ring(keys: Array, k: Array) -> Array:
    return keys[np.arange(keys.shape[0]), np.mod(k, 8)]


def _pick(candidates: Array, cost: Array, ok: Array, drops: Array) -> Array:
    """Cheapest among reachable candidates needing (nearly) the least drop; fall back in steps."""
    low = drops <= drops.min(axis=1, keepdims=True) + DROP_TOLERANCE
    best = ok & low
    usable = np.where(np.any(best, axis=1, keepdims=True), best, low)
    masked = np.where(usable, cost, np.inf)
    return candidates[np.arange(candidates.shape[0]), np.argmin(masked, axis=1)]
