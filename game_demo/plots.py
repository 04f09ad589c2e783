"""The panel's live plots: the selected walker's heel heights, pelvis height and foot angles over the
last seconds, as they adapt to the ground."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

import gait_systems
from engine.terrain.base import foot_terrain_angle

if TYPE_CHECKING:  # annotations only: the state holds the plots
    from game_demo.state import DemoState

PLOT_SAMPLES = 360
"""Samples kept in each live plot (6 s at 60 Hz)."""


@dataclass
class PlotHistory:
    """The selected walker's curves as they adapt, newest last.

    Attributes:
        time: simulated seconds ``(S,)``.
        heel_height: heel above the ground ``(S, 2)`` (left, right), metres.
        pelvis_height: hips above the ground ``(S,)``, metres.
        foot_angle: foot vs ground ``(S, 2)``, degrees (positive: toes up).
    """

    time: list[float] = field(default_factory=list)
    heel_height: list[tuple[float, float]] = field(default_factory=list)
    pelvis_height: list[float] = field(default_factory=list)
    foot_angle: list[tuple[float, float]] = field(default_factory=list)

    def append(self, t: float, heel: Sequence[float], pelvis: float, angle: Sequence[float]) -> None:
        """Add one sample, dropping the oldest beyond :data:`PLOT_SAMPLES`."""
        self.time.append(t)
        self.heel_height.append((float(heel[0]), float(heel[1])))
        self.pelvis_height.append(float(pelvis))
        self.foot_angle.append((float(angle[0]), float(angle[1])))
        if len(self.time) > PLOT_SAMPLES:
            for series in (self.time, self.heel_height, self.pelvis_height, self.foot_angle):
                del series[0]

    def clear(self) -> None:
        """Forget every sample (new selection or terrain)."""
        for series in (self.time, self.heel_height, self.pelvis_height, self.foot_angle):
            series.clear()


def record_plots(state: DemoState) -> None:
    """Append the selected walker's heel heights, pelvis height and foot angles to the plots."""
    if state.selected is None:
        return
    probe = gait_systems.probe(state.selected)
    heel, toe = np.asarray(probe.heel_ws, dtype=float), np.asarray(probe.toe_ws, dtype=float)
    ground = state.terrain.height(heel[:, 0], heel[:, 2])
    hips = np.asarray(probe.root_ws, dtype=float)
    pelvis = hips[1] - float(state.terrain.height(np.array(hips[0]), np.array(hips[2])))
    angle = np.degrees(foot_terrain_angle(state.terrain, heel, toe))
    state.plots.append(state.sim_time, heel[:, 1] - ground, pelvis, angle)
