"""What the walk gives a game each frame: the pose batches a renderer draws and a walker's probe."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.model import Model

Array = np.ndarray


@dataclass(eq=False)
class PoseBatch:
    """World matrices of every joint of the walkers that use one model (the rendering contract).

    Attributes:
        model: the model.
        entities: ``(W,)`` walker entities, row order of ``joint_ws``.
        joint_ws: ``(W, J, 4, 4)`` float32 world-space global matrices of all
            ``model.skeleton`` joints, skeleton order (multiply by
            ``model.skeleton.inverse_bind`` for skinning).
    """

    model: Model
    entities: Array
    joint_ws: Array


@dataclass(frozen=True)
class WalkerProbe:
    """A walker's state after the last ``esper.process`` (world space, metres, radians).

    Attributes:
        entity: the walker.
        joints_ws: canonical joint name -> ``(3,)`` world position.
        heel_ws, toe_ws: ``(2, 3)`` heel and toe points, left then right.
        phase: ``(name, t)`` per leg, left then right (t = leg phase time in [0, 1)).
        contact: ``(2,)`` bool, True while the foot is in stance.
        root_ws: ``(3,)`` hips (root joint) world position.
        heading: the body's walking direction about +Y (it follows a turn of the walker's frame
            smoothly, see :mod:`gait_systems.kernels.steering`).
        knee_flexion: ``(2,)`` knee flexion, radians.
        gait: the gait the walker is in: ``"walk"``, ``"run"`` or ``"sprint"``.
        gait_table: the table its row walks by (:data:`gait_systems.kernels.gaits.GAITS`): the gait's own
            or one retiming it (``"walk_fast"``: a walk from ``params.FAST_WALK_SPEED``; ``"dash"``: a
            sprint from ``params.DASH_SPEED``).
    """

    entity: int
    joints_ws: dict[str, Array]
    heel_ws: Array
    toe_ws: Array
    phase: tuple[tuple[str, float], tuple[str, float]]
    contact: Array
    root_ws: Array
    heading: float
    knee_flexion: Array
    gait: str = "walk"
    gait_table: str = "walk"

    @property
    def flight(self) -> bool:
        """Whether neither foot is on the ground (a run's flight phase)."""
        return not bool(self.contact.any())

    def joint_ws(self, name: str) -> Array:
        """World position ``(3,)`` of canonical joint ``name`` (KeyError naming the joints if unknown)."""
        try:
            return self.joints_ws[name]
        except KeyError:
            raise KeyError(f"no canonical joint {name!r}; joints are {list(self.joints_ws)}") from None
