"""esper components of a walker: plain data, no logic.

The hot state lives in the world's :class:`gait_systems.pool.WalkerPool`;
an entity holds its slot there, its parameters and its model.
"""

from __future__ import annotations

from dataclasses import dataclass

from engine.assets.model import Model
from gait_systems.params import GaitParams


@dataclass
class Walker:
    """Marks a walking entity. ``slot``: its row in the world's walker pool (kept up to date)."""

    slot: int


@dataclass
class GaitParamsComponent:
    """The parameters the walker walks with (change them with :func:`gait_systems.set_params`)."""

    params: GaitParams


@dataclass
class WalkerModel:
    """The model the walker animates."""

    model: Model
