"""Shared checks of the gait robustness tests and the soak script: NaN, penetration, planted-foot drift."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import gait_systems as gs
from engine.terrain.base import Terrain


@dataclass
class GaitWatch:
    """Worst figures seen over the frames :meth:`check` was called on (world metres).

    Attributes:
        penetration: deepest heel or toe point below the terrain.
        planted_drift: largest move of a heel between two frames while its leg stayed in
            mid-stance (the foot is flat and must not slide).
        non_finite: description of the first non-finite pose seen, or None.
        frames: frames checked.
    """

    penetration: float = 0.0
    planted_drift: float = 0.0
    non_finite: str | None = None
    frames: int = 0
    _planted: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)

    def check(self, terrain: Terrain, entities: list[int]) -> None:
        """Probe ``entities`` after a frame and update the worst figures."""
        self.frames += 1
        for batch in gs.walker_poses():
            if self.non_finite is None and not np.all(np.isfinite(batch.joint_ws)):
                self.non_finite = f"frame {self.frames}: non-finite joint matrices of {batch.model.path}"
        planted = {}
        for e in entities:
            pr = gs.probe(e)
            pts = np.concatenate([pr.heel_ws, pr.toe_ws])
            if not np.all(np.isfinite(pts)):
                self.non_finite = self.non_finite or f"frame {self.frames}: walker {e} foot points {pts}"
                continue
            depth = terrain.height(pts[:, 0], pts[:, 2]) - pts[:, 1]
            self.penetration = max(self.penetration, float(np.max(depth)))
            for leg in range(2):
                if pr.phase[leg][0] == "mid_stance":
                    planted[(e, leg)] = pr.heel_ws[leg].copy()
                    before = self._planted.get((e, leg))
                    if before is not None:
                        self.planted_drift = max(self.planted_drift,
                                                 float(np.linalg.norm(pr.heel_ws[leg] - before)))
        self._planted = planted
