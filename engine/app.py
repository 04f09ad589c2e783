"""The pyglet + esper app loop: fixed-step simulation, drawing that only reads state.

:class:`FixedStepClock` turns real elapsed time into whole simulation steps
(``esper.process(step_s)`` each, at most ``max_steps`` per frame so a slow
frame cannot snowball) and supports pause, single step and slow motion.
:func:`run` drives a window: interactively through ``pyglet.app.run``, or
for a fixed number of frames (headless screenshots, tests), advancing
exactly one step of simulated time per frame so that runs are reproducible.
:class:`ProcessorTimer` measures the wall time each processor takes.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import esper
import pyglet

StepFunction = Callable[[float], None]


@dataclass
class FixedStepClock:
    """Runs the simulation in fixed steps of simulated time.

    Attributes:
        process: called once per step with ``step_s`` (default ``esper.process``).
        step_s: simulated seconds per step.
        max_steps: most steps run by one :meth:`advance`; time beyond that is dropped.
        time_scale: simulated seconds per real second (slow motion below 1).
        paused: when True, :meth:`advance` runs nothing (:meth:`single_step` still does).
        sim_time: simulated seconds run so far.
        steps: steps run so far.
    """

    process: StepFunction = esper.process
    step_s: float = 1.0 / 60.0
    max_steps: int = 5
    time_scale: float = 1.0
    paused: bool = False
    sim_time: float = 0.0
    steps: int = 0
    _pending: float = field(default=0.0, repr=False)

    def __post_init__(self) -> None:
        if not self.step_s > 0:
            raise ValueError(f"FixedStepClock: step_s must be > 0, got {self.step_s}")
        if int(self.max_steps) < 1:
            raise ValueError(f"FixedStepClock: max_steps must be >= 1, got {self.max_steps}")

    def advance(self, elapsed_s: float) -> int:
        """Account for ``elapsed_s`` real seconds; run the whole steps now due. Returns how many ran."""
        if self.paused:
            return 0
        self._pending += max(float(elapsed_s), 0.0) * self.time_scale
        due = int(self._pending / self.step_s + 1e-9)
        count = min(due, int(self.max_steps))
        self._pending = 0.0 if due > count else self._pending - count * self.step_s
        for _ in range(count):
            self._step()
        return count

    def single_step(self) -> None:
        """Run exactly one step, paused or not."""
        self._step()

    def _step(self) -> None:
        self.process(self.step_s)
        self.sim_time += self.step_s
        self.steps += 1


class ProcessorTimer:
    """Wall time per processor, by wrapping each processor's ``process`` method.

    Attributes:
        last_ms: processor class name -> milliseconds of its latest call.
        mean_ms: processor class name -> exponential moving average (ms).
    """

    def __init__(self, processors: Iterable[esper.Processor], smoothing: float = 0.1):
        self.last_ms: dict[str, float] = {}
        self.mean_ms: dict[str, float] = {}
        self._smoothing = smoothing
        for p in processors:
            self._wrap(p)

    def _wrap(self, processor: esper.Processor) -> None:
        name = type(processor).__name__
        inner = processor.process

        def timed(*args: object, **kwargs: object) -> None:
            start = time.perf_counter()
            inner(*args, **kwargs)
            ms = (time.perf_counter() - start) * 1000.0
            self.last_ms[name] = ms
            prev = self.mean_ms.get(name, ms)
            self.mean_ms[name] = prev + self._smoothing * (ms - prev)

        processor.process = timed  # type: ignore[method-assign]


def run(window: pyglet.window.Window, clock: FixedStepClock, draw: Callable[[], None],
        frames: int | None = None, after_frame: Callable[[int], None] | None = None,
        tick_hz: float = 120.0) -> None:
    """Drive ``window``: simulate with ``clock``, draw with ``draw`` (which must only read state).

    Args:
        window: the pyglet window (visible or headless).
        clock: the fixed-step clock running the simulation.
        draw: renders one frame into the window's framebuffer.
        frames: None to run interactively until the window closes; a number to
            run exactly that many frames, each advancing one ``clock.step_s``
            of simulated time (``clock.time_scale`` and ``paused`` apply).
        after_frame: called with the frame index after each drawn frame, before
            the buffers are swapped (e.g. to save a screenshot).
        tick_hz: how often the interactive loop polls the clock.
    """
    if frames is None:
        window.push_handlers(on_draw=draw)
        pyglet.clock.schedule_interval(clock.advance, 1.0 / tick_hz)
        try:
            pyglet.app.run(1.0 / tick_hz)
        finally:
            pyglet.clock.unschedule(clock.advance)
        return
    for frame in range(int(frames)):
        window.switch_to()
        window.dispatch_events()
        clock.advance(clock.step_s)
        draw()
        if after_frame is not None:
            after_frame(frame)
        window.flip()
