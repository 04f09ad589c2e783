"""The base of the gait stages (:data:`gait_systems.processors.GAIT_PIPELINE`): what a stage is given and
what it runs."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gait_systems.state import GaitWorld


class GaitStage:
    """Base of the gait stages: ``step()`` runs the stage on all live walkers for ``pool.sub_dt``.

    ``stage`` names the stage: it writes the pool columns :data:`gait_systems.pool.SCHEMA` declares it
    the owner of (of a column split by rows, its rows: the pose's), no others, and reads besides
    only those :data:`gait_systems.pool.STAGE_READS` declares for it (the complete lists; the docstrings
    below say what matters). ``once_per_frame``: the stage runs once after a frame's sub-steps (the
    poses), not in each.
    """

    stage: str = ""
    once_per_frame: bool = False

    def __init__(self, gait: GaitWorld) -> None:
        self.gait = gait
        self.pool = gait.pool

    def step(self) -> None:  # pragma: no cover - every stage overrides it
        """Run the stage on all live walkers for ``pool.sub_dt`` seconds."""
        raise NotImplementedError
