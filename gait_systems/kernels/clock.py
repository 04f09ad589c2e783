"""The gait clock (GAIT_SPEC §7, §8, §10): leg phases, boundaries, sub-steps.

Each leg keeps its phase time ``t`` in [0, 1) (fraction of a cycle) and one
of four animation phases; the right leg runs half a cycle after the left.
"""

from __future__ import annotations

import math

import numpy as np

Array = np.ndarray

LOADING, MIDSTANCE, HEEL_OFF, SWING = 0, 1, 2, 3
"""Animation phase numbers (spec §8 table order)."""

PHASE_NAMES = ("loading_response", "mid_stance", "heel_off", "swing")

PHASE_STARTS = np.array([0.0, 0.12, 0.22, 0.60])
"""Start of each phase in leg phase time; each ends where the next starts (swing at 1). Toe off at
0.60, not the spec's 0.62 (ours): stance 64.2 - 3.5 v % is 59.7 % at 1.3 m/s (Kirtley et al.), and a
shorter double support lets the trailing leg reach its toes without the pelvis dropping (less crouch).
Heel-off from 0.22, not the spec's 0.31 (ours): the heel rises only as far as the leg needs
(:func:`gait_systems.kernels.heel_off.heel_lift_at`), from when people's first does (22-25 %)."""

PHASE_ENDS = np.array([0.12, 0.22, 0.60, 1.0])

LEG_OFFSETS = np.array([0.0, 0.5])
"""Phase of the left and right leg relative to the walker's cycle time (left, right)."""

MAX_SUBSTEP = 0.04
"""Longest time step one update may take, seconds (the source's clamp)."""


def split_time_step(dt: float) -> list[float]:
    """Sub-steps of at most :data:`MAX_SUBSTEP` seconds summing to ``dt``.

    ``dt == 0`` gives no sub-steps.

    Raises:
        ValueError: ``dt`` negative, NaN or infinite.
    """
    if not math.isfinite(dt) or dt < 0:
        raise ValueError(f"gait time step dt = {dt!r} must be finite and >= 0 seconds")
    if dt == 0:
        return []
    count = max(1, math.ceil(dt / MAX_SUBSTEP - 1e-9))
    return [dt / count] * count


def phase_of(t: Array) -> Array:
    """Animation phase ``(...)`` int8 of leg phase times ``t`` in [0, 1)."""
    return (np.searchsorted(PHASE_STARTS, t, side="right") - 1).astype(np.int8)


def advance_phase(tau: Array, dt_cycles: Array) -> tuple[Array, Array, Array, Array, Array]:
    """Advance each walker's cycle time and report the legs' phase changes.

    The step must be short enough that each leg crosses at most one phase
    boundary (guaranteed by :func:`split_time_step` for cycles >= 0.34 s).

    Args:
        tau: ``(W,)`` cycle time of each walker (cycles, the left leg's phase is ``tau mod 1``).
        dt_cycles: ``(W,)`` elapsed cycles this step (``dt / cycle_duration``), >= 0.

    Returns:
        ``(tau_new, t_old, t_new, phase_new, crossed)``: new cycle times ``(W,)``,
        leg phase times before and after ``(W, 2)``, the new phases ``(W, 2)``,
        and ``(W, 2)`` bool, True where a leg entered a new phase this step.
    """
    tau_new = tau + dt_cycles
    t_old = np.mod(tau[:, None] + LEG_OFFSETS, 1.0)
    t_new = np.mod(tau_new[:, None] + LEG_OFFSETS, 1.0)
    phase_old = phase_of(t_old)
    phase_new = phase_of(t_new)
    return tau_new, t_old, t_new, phase_new, phase_new != phase_old
