"""Every walker's root position, heading, speed and phase as arrays, in one cheap call.

What a camera, a name tag, a minimap or a sound emitter needs each frame, without
:func:`gait_systems.probe`'s full set of joints (which poses one walker's whole
skeleton) and without knowing which joint of :func:`gait_systems.walker_poses` is
the hips: a few vectorised reads of the walker pool, well under a microsecond per
walker (``python -m benchmarks.walker_transforms`` prints the figure).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.maths.compiled import jit
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.kernels.clock import PHASE_NAMES
from gait_systems.kernels.gaits import TABLES
from gait_systems.world import gait_world

Array = np.ndarray

__all__ = ["PHASE_NAMES", "WalkerTransforms", "walker_transforms"]


@dataclass(frozen=True, eq=False)
class WalkerTransforms:
    """Every walker of esper's current world after the last ``esper.process`` (pool order; world
    space, metres, seconds, radians).

    Attributes:
        entities: ``(W,)`` int64 walker entities, the row order of every other array.
        root_ws: ``(W, 3)`` hips (root joint) world position, as :attr:`WalkerProbe.root_ws`.
        heading: ``(W,)`` the body's walking direction about +Y, radians (0 toward +X, positive
            turns left), as :attr:`WalkerProbe.heading`.
        speed: ``(W,)`` the walking speed the gait is at now, m/s (it moves toward a
            :class:`WalkIntent`'s wish at a bounded rate; 0 when standing).
        cycle: ``(W,)`` gait cycle time in [0, 1): 0 at the left heel strike, 0.5 at the right's.
        phase: ``(W, 2)`` int8 phase of each leg, left then right: an index into
            :data:`PHASE_NAMES` (loading_response, mid_stance, heel_off, swing).
        contact: ``(W, 2)`` bool, True while the foot is on the ground (not in swing).
    """

    entities: Array
    root_ws: Array
    heading: Array
    speed: Array
    cycle: Array
    phase: Array
    contact: Array

    def row(self, entity: int) -> int:
        """Row of ``entity`` in the arrays (ValueError if it is not among them)."""
        rows = np.nonzero(self.entities == entity)[0]
        if rows.size == 0:
            raise ValueError(f"entity {entity} is not a walker of this world")
        return int(rows[0])


def walker_transforms() -> WalkerTransforms:
    """Root position, heading, speed, cycle time and leg phases of every walker, as arrays (copies:
    they do not change when the world steps on). With level of detail on, a far walker's values are
    those of its last simulated frame."""
    p = gait_world().pool
    n = p.count
    a = p.a
    out = WalkerTransforms(a["entity"][:n].copy(), np.empty((n, 3)), np.empty(n), a["steer_speed"][:n].copy(),
                           np.empty(n), a["phase"][:n].copy(), np.empty((n, 2), dtype=bool))
    _fill(a["origin_ws"], a["heading"], a["joint_pos_wf"], CJ["hips"], a["steer_yaw_offset"], a["tau"],
          out.phase, a["gait"], TABLES.contact, out.root_ws, out.heading, out.cycle, out.contact)
    return out


@jit
def _fill(origin: Array, heading: Array, joint_pos_wf: Array, hips: int, yaw_offset: Array, tau: Array,
          phase: Array, gait: Array, contact_table: Array, root: Array, body_heading: Array, cycle: Array,
          contact: Array) -> None:
    """One pass over the live rows (``phase.shape[0]``): joint ``hips`` of the walker-frame pose turned
    by Ry(heading) to world (as :meth:`gait_systems.state.GaitWorld.to_world`), the body heading, the
    cycle time and the contacts (``contact_table``: :data:`gait_systems.kernels.gaits.TABLES` ``.contact``,
    read by each row's ``gait``; one compiled call: its fixed cost is most of a small crowd's)."""
    for w in range(phase.shape[0]):
        c, s = math.cos(heading[w]), math.sin(heading[w])
        x, z = joint_pos_wf[w, hips, 0], joint_pos_wf[w, hips, 2]
        root[w, 0] = origin[w, 0] + c * x + s * z
        root[w, 1] = joint_pos_wf[w, hips, 1]
        root[w, 2] = origin[w, 2] - s * x + c * z
        body_heading[w] = heading[w] + yaw_offset[w]
        cycle[w] = tau[w] - math.floor(tau[w])
        for leg in range(2):
            contact[w, leg] = contact_table[gait[w], phase[w, leg]]
