"""The steering's say in a planned step's length: its step share, and never a step past a target."""

from __future__ import annotations

import numpy as np

from gait_systems.kernels.steering import MIN_STEP

Array = np.ndarray


def steered_step(step: Array, share: Array, aimed: Array, target_xz: Array, origin_xz: Array,
                 heading: Array, other_x: Array) -> tuple[Array, Array]:
    """Step lengths ``(N,)`` of planned steps and whether each is a closing step (length 0, set beside
    the other foot: the stop hold waits for it).

    Args:
        step: ``(N,)`` the parameters' step lengths; share: ``(N,)`` the steering's step share.
        aimed: ``(N,)`` bool, walkers heading for a target ``target_xz`` ``(N, 2)`` (world x, z): their
            step ends where the target lies along the walking line (from the walker frame's
            ``origin_xz`` ``(N, 2)`` and ``heading`` ``(N,)``, ahead of the other foot's walker-frame
            x ``other_x`` ``(N,)``), and is a closing step when that is under the steering's
            ``MIN_STEP``.
    """
    out = step * share
    if np.any(aimed):  # never step past a target
        rel = target_xz - origin_xz
        left = rel[:, 0] * np.cos(heading) - rel[:, 1] * np.sin(heading) - other_x
        capped = np.minimum(out, np.maximum(left, 0.0))
        out = np.where(aimed, np.where(capped < MIN_STEP, 0.0, capped), out)
    return out, out / np.maximum(step, 1e-9) == 0.0
