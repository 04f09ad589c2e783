"""One frame of the walk: every gait stage, sub-step by sub-step, in :data:`GAIT_PIPELINE` order.

:class:`GaitSystem` is the one esper processor :func:`gait_systems.install_gait_systems` adds, at
:data:`GAIT_PRIORITY`. Each frame it drops despawned walkers, gives running parameters to those whose
steering wish asks for a run (and walking ones back, :mod:`gait_systems.intent_gaits`), splits ``dt`` into
sub-steps of at most 0.04 s, less where a leg would step over a quick phase
(:func:`gait_systems.kernels.clock.split_time_step`, :func:`~gait_systems.kernels.clock.longest_substep`),
lets level of detail narrow the pool to the walkers simulated this frame, runs the stages from the clock to
the upper body for every sub-step, restores the pool, and poses once. A game's processors with a higher
esper priority run before the whole walk of a frame (input, AI, anything that writes an intent, spawns or
despawns), those with a lower one after it (cameras, sounds, anything that reads poses or footstep queues):
none sees a frame half walked, however many sub-steps it took.
"""

from __future__ import annotations

import time

import esper
import numpy as np

from gait_systems.gait_stage import GaitStage
from gait_systems.intent_gaits import IntentGaits
from gait_systems.kernels import clock
from gait_systems.processors import CYCLE_RATE, GAIT_PIPELINE
from gait_systems.state import GaitWorld

GAIT_PRIORITY = 40
"""esper priority of :class:`GaitSystem`: a game's processors above it run before the walk, below it
after (the bands of the eight processors the walk had before, above 70 and below 10, still hold)."""


class StageTimes:
    """Wall time per gait stage, summed over a frame's sub-steps.

    Attributes:
        last_ms: stage class name -> milliseconds in the latest frame, in :data:`GAIT_PIPELINE` order.
        mean_ms: stage class name -> exponential moving average of ``last_ms`` (ms).
    """

    def __init__(self, stages: list[GaitStage], smoothing: float = 0.1) -> None:
        self.last_ms: dict[str, float] = {type(s).__name__: 0.0 for s in stages}
        self.mean_ms: dict[str, float] = {}
        self._smoothing = smoothing

    def run(self, stage: GaitStage) -> None:
        """Run ``stage.step()`` and add its time to the frame's."""
        start = time.perf_counter()
        stage.step()
        self.last_ms[type(stage).__name__] += (time.perf_counter() - start) * 1000.0

    def begin_frame(self) -> None:
        """Start a frame's sums at zero."""
        for name in self.last_ms:
            self.last_ms[name] = 0.0

    def end_frame(self) -> None:
        """Fold the frame's sums into the moving averages."""
        for name, ms in self.last_ms.items():
            prev = self.mean_ms.get(name, ms)
            self.mean_ms[name] = prev + self._smoothing * (ms - prev)


class GaitSystem(esper.Processor):
    """The walk of one esper world as one processor (see the module docstring).

    Attributes:
        gait: the world's :class:`gait_systems.state.GaitWorld` (its ``stages`` in pipeline order).
        times: :class:`StageTimes` of the stages.
        intent_gaits: the walkers running because their steering wish asked for a run
            (:mod:`gait_systems.intent_gaits`).
    """

    def __init__(self, gait: GaitWorld) -> None:
        super().__init__()
        if [type(s) for s in gait.stages] != list(GAIT_PIPELINE):
            raise ValueError(f"GaitSystem: the stages must be GAIT_PIPELINE's, in its order; got "
                             f"{[type(s).__name__ for s in gait.stages]}")
        self.gait = gait
        self.times = StageTimes(gait.stages)
        self._sub_steps = [s for s in gait.stages if not s.once_per_frame]
        self._per_frame = [s for s in gait.stages if s.once_per_frame]
        self.intent_gaits = IntentGaits()

    def _longest_substep(self, dt: float) -> float:
        """:func:`clock.longest_substep` of every row in its gait and in its wished one, at the shortest
        cycle it may come down to in ``dt`` (the clock moves it at most :data:`CYCLE_RATE` a second; at
        least half the cycle it has, so a long frame's sub-steps stay bounded)."""
        p = self.gait.pool
        cycle = p.view("cycle_s")
        least = np.maximum(cycle - CYCLE_RATE * dt, 0.5 * cycle)
        return clock.longest_substep(np.concatenate([least, least]),
                                     np.concatenate([p.view("gait"), p.view("gait_wanted")]).astype(np.int64))

    def process(self, dt: float) -> None:
        """Walk every walker ``dt`` seconds on (ValueError for a negative or non-finite ``dt``)."""
        subs = clock.split_time_step(float(dt))
        gait, p = self.gait, self.gait.pool
        gait.drop_deleted_walkers()
        self.intent_gaits.update(gait)  # steering wishes past the run speed run (as a game's set_params)
        if subs and p.count:  # short enough for the quickest phase of any row's gait or wished one
            subs = clock.split_time_step(float(dt), self._longest_substep(float(dt)))
        p.events = []
        p.sub_dt = 0.0
        self.times.begin_frame()
        if not subs or not p.count:
            p.time += float(dt) if subs else 0.0
            self.times.end_frame()
            return
        extra = gait.lod.begin_frame(gait, float(dt), len(subs)) if gait.lod is not None else 0.0
        if p.count:
            for sub in subs:
                p.sub_dt, p.step_dt = sub, np.full(p.count, sub) + extra
                for stage in self._sub_steps:
                    self.times.run(stage)
        else:  # level of detail: no walker is simulated this frame, but the far ones are drawn
            p.time += float(dt)
        if gait.lod is not None:
            gait.lod.end_frame(gait)
        for stage in self._per_frame:
            self.times.run(stage)
        self.times.end_frame()
