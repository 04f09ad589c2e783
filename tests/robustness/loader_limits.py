"""Run a model loader on an untrusted file and measure how it ends: error, time, peak memory.

The bounds are the promise of issue 9: every malformed file ends in a
:class:`~engine.assets.ModelLoadError` naming the file, within
:data:`TIME_LIMIT_S`, with peak traced allocations under :data:`MEMORY_LIMIT_BYTES`,
and its message never carries another file's content.
"""

from __future__ import annotations

import gc
import signal
import subprocess
import sys
import time
import tracemalloc
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from engine.assets import Model, ModelLoadError, load_model

TIME_LIMIT_S = 2.0
"""Longest a loader may take to refuse a file: processor time of this process, measured without
tracing (on a 2-core machine shared by a whole test run, wall time counts the others' work too;
:data:`HANG_GUARD_S` is the wall-clock bound)."""

MEMORY_LIMIT_BYTES = 64 * 2**20
"""Peak memory a loader may allocate for one of these small files (Python objects and numpy
arrays, as :mod:`tracemalloc` sees them; libxml2's own buffers are not traced)."""

HANG_GUARD_S = 10
"""A loader still running after this long is interrupted, so a hang fails the test instead of the run."""


class LoaderHang(Exception):
    """Raised inside a loader that ran past :data:`HANG_GUARD_S`."""


@dataclass(frozen=True)
class LoadOutcome:
    """How one load ended.

    Attributes:
        model: what the loader returned (a :class:`Model` for ``load_model``), or None.
        error: the exception raised, or None.
        seconds: processor time of the untraced run.
        peak_bytes: peak traced allocation during a second, traced run.
    """

    model: Model | Any
    error: BaseException | None
    seconds: float
    peak_bytes: int

    def describe(self) -> str:
        """One line: the result, time and peak memory."""
        if self.error is None:
            result = "loaded"
        elif isinstance(self.error, ModelLoadError):
            result = f"ModelLoadError: {self.error.where}: {self.error.problem}"
        else:
            result = f"{error_type(self.error)}: {self.error}"
        return f"{result} ({self.seconds * 1000:.1f} ms, peak {self.peak_bytes / 2**20:.2f} MiB)"


def error_type(error: BaseException) -> str:
    """The exception's qualified type name (``zlib.error``, ``ValueError``)."""
    kind = type(error)
    return kind.__name__ if kind.__module__ == "builtins" else f"{kind.__module__}.{kind.__name__}"


@contextmanager
def hang_guard(seconds: float = HANG_GUARD_S) -> Iterator[None]:
    """Interrupt the block with :class:`LoaderHang` after ``seconds`` (main thread, POSIX)."""

    def interrupt(signum: int, frame: object) -> None:
        raise LoaderHang(f"still running after {seconds} s")

    previous = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


Loader = Callable[[Path], Any]


def _load(path: Path, load: Loader) -> tuple[Any, BaseException | None]:
    try:
        with hang_guard():
            return load(path), None
    except Exception as exc:  # the point is to see every kind of failure
        return None, exc


def run_loader(path: Path, load: Loader = load_model) -> LoadOutcome:
    """Load ``path`` with ``load`` twice: once timed, once under :mod:`tracemalloc` for the peak.

    The objects alive before are frozen out of the garbage collector meanwhile, so its passes here
    visit only what the loads made: late in the whole suite a full pass over everything else took
    about 0.5 s, and the fuzz tests' time was 15 times their time alone.
    """
    gc.freeze()
    try:
        start = time.process_time()
        model, error = _load(path, load)
        seconds = time.process_time() - start
        del model
        gc.collect()
        tracemalloc.start()
        try:
            model, _ = _load(path, load)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
    finally:
        gc.unfreeze()
    return LoadOutcome(model, error, seconds, peak)


_RSS_PROBE = """
import sys
# The readers load_model imports lazily (numba, lxml) are imported first: their memory is not the load's.
import engine.assets.collada, engine.assets.gltf
from engine.assets import load_model


def high_water_kib():
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM:"))


before = high_water_kib()
try:
    load_model(sys.argv[1])
except Exception:
    pass
print(high_water_kib() - before)
"""


def resident_peak_growth(path: Path) -> int:
    """Growth in bytes of a fresh process's peak resident memory (``VmHWM``) while it loads ``path``.

    Unlike :mod:`tracemalloc` this sees every allocation, libxml2's and zlib's included.
    Linux only; ``VmHWM`` rather than ``ru_maxrss``, which a child inherits from its parent.
    """
    repo = Path(__file__).resolve().parents[2]
    run = subprocess.run(
        [sys.executable, "-c", _RSS_PROBE, str(path)],
        cwd=repo,
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    return int(run.stdout.split()[-1]) * 1024


def limit_problems(outcome: LoadOutcome) -> list[str]:
    """Whether the load, however it ended, kept within the time and memory bounds."""
    problems = []
    if outcome.seconds > TIME_LIMIT_S:
        problems.append(f"took {outcome.seconds:.2f} s (limit {TIME_LIMIT_S} s)")
    if outcome.peak_bytes > MEMORY_LIMIT_BYTES:
        problems.append(
            f"peak memory {outcome.peak_bytes / 2**20:.1f} MiB (limit {MEMORY_LIMIT_BYTES / 2**20} MiB)"
        )
    return problems


def refusal_problems(outcome: LoadOutcome, path: Path, secrets: tuple[str, ...] = ()) -> list[str]:
    """What is wrong with how a malformed file was handled (empty when it was refused cleanly)."""
    problems = []
    if outcome.error is None:
        problems.append("loaded without error")
    elif not isinstance(outcome.error, ModelLoadError):
        problems.append(f"raised {error_type(outcome.error)} instead of ModelLoadError: {outcome.error}")
    else:
        message = str(outcome.error)
        if path.name not in message:
            problems.append(f"message does not name the file: {message}")
        if not outcome.error.where or not outcome.error.problem:
            problems.append(f"message does not say where and what: {message}")
        problems += [f"message reveals secret content: {message}" for s in secrets if s in message]
    return problems + limit_problems(outcome)
