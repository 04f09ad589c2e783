"""The gait clock (GAIT_SPEC §7, §8, §10): leg phases, boundaries, sub-steps.

Each leg keeps its phase time ``t`` in [0, 1) (fraction of a cycle) and one of its gait's phases
(:mod:`gait_systems.kernels.gaits`: the walk's four, the right leg half a cycle after the left).
"""

from __future__ import annotations

import math

import numpy as np

from gait_systems.kernels.gaits import TABLES, WALK

Array = np.ndarray

LOADING, MIDSTANCE, HEEL_OFF, SWING = 0, 1, 2, 3
"""The walk's phase numbers (spec §8 table order; :data:`gait_systems.kernels.gaits.WALK`)."""

PHASE_NAMES = WALK.phase_names

PHASE_STARTS = np.array(WALK.phase_starts)
"""Start of each of the walk's phases in leg phase time; each ends where the next starts (swing at 1).
The departures from the spec and why: :data:`gait_systems.kernels.gaits.WALK`."""

PHASE_ENDS = np.array(WALK.phase_ends)

LEG_OFFSETS = np.array(WALK.leg_offsets)
"""Phase of the left and right leg relative to the walker's cycle time (left, right)."""

MAX_SUBSTEP = 0.04
"""Longest time step one update may take, seconds (the source's clamp)."""

SHORTEST_PHASE = np.min(TABLES.phase_ends - TABLES.phase_starts, axis=1)
"""``(G,)`` each gait's shortest phase, cycles (the walk's 0.10, the run's landing 0.06, the sprint's
0.05)."""


def longest_substep(cycle_s: Array, gait: Array) -> float:
    """The longest sub-step (s) at which no leg crosses more than one phase boundary (what
    :func:`advance_phase` needs): :data:`MAX_SUBSTEP`, or less where a row of gait ``gait`` ``(W,)`` at a
    cycle of ``cycle_s`` ``(W,)`` seconds has a quicker phase (the sprint's landing, 5 % of a 0.6 s
    cycle, 0.03 s: a half-second frame's 0.038 s sub-steps stepped over it, the landing was never
    replanned, and the runner's foot lifted with its old foothold, its feet 130-330 mm into the ground)."""
    if not gait.size:
        return MAX_SUBSTEP
    return min(MAX_SUBSTEP, float(np.min(SHORTEST_PHASE[gait] * cycle_s)))


def split_time_step(dt: float, longest: float = MAX_SUBSTEP) -> list[float]:
    """Sub-steps of at most ``longest`` seconds (:func:`longest_substep`) summing to ``dt``.

    ``dt == 0`` gives no sub-steps.

    Raises:
        ValueError: ``dt`` negative, NaN or infinite.
    """
    if not math.isfinite(dt) or dt < 0:
        raise ValueError(f"gait time step dt = {dt!r} must be finite and >= 0 seconds")
    if dt == 0:
        return []
    count = max(1, math.ceil(dt / longest - 1e-9))
    return [dt / count] * count


def phase_of(t: Array, gait: Array | None = None) -> Array:
    """Phase ``(W, 2)`` int8 of leg phase times ``t`` ``(W, 2)`` in [0, 1) in each row's gait ``gait``
    ``(W,)`` (:data:`gait_systems.kernels.gaits.TABLES`; None: the walk, and ``t`` of any shape)."""
    starts = TABLES.phase_starts[0] if gait is None else TABLES.phase_starts[gait][:, None, :]
    return (np.sum(starts <= np.asarray(t)[..., None], axis=-1) - 1).astype(np.int8)


def advance_phase(tau: Array, dt_cycles: Array, gait: Array) -> tuple[Array, Array, Array, Array, Array]:
    """Advance each walker's cycle time and report the legs' phase changes.

    The step must be short enough that each leg crosses at most one phase
    boundary (:func:`longest_substep`).

    Args:
        tau: ``(W,)`` cycle time of each walker (cycles, the left leg's phase is ``tau mod 1``).
        dt_cycles: ``(W,)`` elapsed cycles this step (``dt / cycle_duration``), >= 0.
        gait: ``(W,)`` each row's gait (its table's leg offsets and phases).

    Returns:
        ``(tau_new, t_old, t_new, phase_new, crossed)``: new cycle times ``(W,)``,
        leg phase times before and after ``(W, 2)``, the new phases ``(W, 2)``,
        and ``(W, 2)`` bool, True where a leg entered a new phase this step.
    """
    offsets = TABLES.leg_offsets[gait]
    tau_new = tau + dt_cycles
    t_old = np.mod(tau[:, None] + offsets, 1.0)
    t_new = np.mod(tau_new[:, None] + offsets, 1.0)
    phase_old = phase_of(t_old, gait)
    phase_new = phase_of(t_new, gait)
    return tau_new, t_old, t_new, phase_new, phase_new != phase_old
