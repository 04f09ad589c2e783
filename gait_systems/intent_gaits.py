"""Walkers asked by their steering for a running speed run, and walk again when it drops (issue 22).

A :class:`~gait_systems.WalkIntent`'s or :class:`~gait_systems.PathFollower`'s ``speed`` at or above the
walker's ``run_speed`` (its parameters' field, for the reference leg, scaled to the walker's legs as its speed
is) gives the walker running parameters (:func:`gait_systems.params.running_params`: the run preset nearest
that speed, re-derived at it, the walk's ``run_speed`` and ``run_hysteresis`` kept); it takes the run within a
stride, as after :func:`gait_systems.set_params` (``kernels/gait_switch.py``). A wish ``run_hysteresis`` or
more under ``run_speed``, or no wish any more, gives it back the walking parameters it had, once its pace has
come down there too (running, it slows to a walking speed and then walks: a walk at running speed would stride
too long). While it runs, a wish more than :data:`RESPEED` m/s from the running parameters' speed re-derives
them (``set_params`` blends them in); a wish for the walker's own speed (``speed=None``) is then the running
parameters' speed: it runs on as it does. Parameters a game sets meanwhile replace both: running ones are left
to run as they are; walking ones are what a wish past the run speed runs from (and comes back to) next.

Applied at the start of each frame from the steering stage's latest wishes (the ``steer_wish`` column),
as a game's ``set_params`` between frames would be: the stages keep their columns.
"""

from __future__ import annotations

import esper
import numpy as np

from gait_systems.components import GaitParamsComponent, Walker
from gait_systems.kernels.gaits import TABLES, WALK_PLANNER
from gait_systems.params import GaitParams, running_params
from gait_systems.state import GaitWorld

RESPEED = 0.3
"""Change of a runner's wished speed (m/s, reference leg) that re-derives its running parameters; smaller
changes the steering's tempo makes up (cadence and step together)."""


class IntentGaits:
    """The walkers running because their steering wish asked for it, with the walking parameters each
    goes back to: entity -> (its walking parameters, the running ones given it)."""

    def __init__(self) -> None:
        self.runs: dict[int, tuple[GaitParams, GaitParams]] = {}

    def update(self, gait: GaitWorld) -> None:
        """Give running parameters to the walkers whose wish asks for a run, and walking ones back to
        those whose wish no longer does (one vector test a frame; Python only for the few changing)."""
        p = gait.pool
        if not p.count:
            self.runs.clear()
            return
        col = gait.param_col
        prm = p.view("params")
        to_reference = p.view("time_scale") / p.view("len_scale")
        wish = p.view("steer_wish") * to_reference
        pace = p.view("steer_speed") * to_reference  # the speed asked of the gait now (it eases to the wish)
        steered = p.view("steer_steered")
        walking = TABLES.planner[p.view("gait_wanted")] == WALK_PLANNER
        start = steered & walking & (wish >= prm[:, col["run_speed"]])
        entity_of = p.view("entity")
        for row in np.nonzero(start)[0]:
            entity = int(entity_of[row])
            if entity not in self.runs:
                walk = esper.component_for_entity(entity, GaitParamsComponent).params
                self._run(gait, entity, walk, float(wish[row]))
        for entity, (walk, run) in list(self.runs.items()):
            held = esper.try_component(entity, GaitParamsComponent)
            walker = esper.try_component(entity, Walker)
            if held is None or held.params is not run or walker is None:
                # despawned (or its Walker component removed), or the game set parameters of its own
                del self.runs[entity]
                continue
            row = walker.slot
            slow = walk.run_speed - walk.run_hysteresis
            if not steered[row] or (wish[row] <= slow and pace[row] <= slow):  # it runs until it is slow
                del self.runs[entity]
                gait.set_params(entity, walk)
            elif abs(max(wish[row], walk.run_speed) - run.speed) > RESPEED:
                self._run(gait, entity, walk, float(wish[row]))

    def _run(self, gait: GaitWorld, entity: int, walk: GaitParams, speed: float) -> None:
        """Running parameters at ``speed`` (reference leg; at least the run speed: slower ones would be a
        walk's) for ``entity``, whose walking ones are ``walk``."""
        run = running_params(max(speed, walk.run_speed), run_speed=walk.run_speed,
                             run_hysteresis=walk.run_hysteresis)
        self.runs[entity] = (walk, run)
        gait.set_params(entity, run)
