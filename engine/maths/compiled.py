"""How the batched kernels are compiled (numba), and the array forms the compiled loops take.

At a thousand rows numpy spends its time on temporaries and per-call overhead;
a compiled loop over the rows does the same arithmetic in one pass. Kernels
keep their numpy-array signatures and flatten their inputs with these helpers.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib.util
import math
import os
import sys
import types
from collections.abc import Callable
from pathlib import Path

import numba
import numpy as np
from numba.core import event

Array = np.ndarray


_ENGINE = Path(__file__).resolve().parents[1]


def _module_name(root: Path, path: Path) -> tuple[str, ...]:
    """The dotted name of ``path`` in the package folder ``root``, as parts (``__init__`` dropped)."""
    parts = (root.name, *path.relative_to(root).with_suffix("").parts)
    return parts[:-1] if parts[-1] == "__init__" else parts


def _imports(root: Path, path: Path) -> set[tuple[str, ...]]:
    """The modules of ``root``'s package that ``path`` imports, absolute or relative, anywhere in the
    file; for ``from X import name`` both ``X`` and ``X.name`` (which may be a submodule)."""
    here = _module_name(root, path)
    package = here if path.name == "__init__.py" else here[:-1]
    found: set[tuple[str, ...]] = set()
    for node in ast.walk(ast.parse(path.read_bytes(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(tuple(alias.name.split(".")) for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = tuple(node.module.split(".")) if node.module else ()
            if node.level:
                base = package[:len(package) - node.level + 1] + base
            found.add(base)
            found.update((*base, alias.name) for alias in node.names)
    return {name for name in found if name[:1] == (root.name,)}


def kernel_sources(root: Path) -> list[Path]:
    """The files of the package folder ``root`` whose edits can change compiled machine code: those that
    define kernels (mention ``jit``) and every package module they import, transitively (a package's
    ``__init__`` only where it is imported from); sorted. A report, a lab script or glue no kernel
    module imports is left out, so editing it does not recompile."""
    files = {_module_name(root, p): p for p in root.rglob("*.py")}
    todo = [name for name, path in files.items()
            if "jit" in path.read_text(encoding="utf-8", errors="replace")]
    seen: set[tuple[str, ...]] = set()
    while todo:
        name = todo.pop()
        if name in seen or name not in files:
            continue
        seen.add(name)
        todo.extend(_imports(root, files[name]))
    return sorted(files[name] for name in seen)


@functools.cache
def cache_dir(package: str) -> Path:
    """Where the kernels of top-level ``package`` are cached: one folder per version of the engine's
    sources and of the package's :func:`kernel_sources` (a SHA-1 of those files). numba invalidates a
    cached kernel when its own file changes, not when a helper it calls or inlines from another file
    does (its documented cache limitation), so such an edit starts a fresh cache instead of running
    stale machine code. Under ``NUMBA_CACHE_DIR`` if set, else the user cache folder; old folders can be
    deleted at any time."""
    try:
        origin = importlib.util.find_spec(package).origin
    except (AttributeError, ValueError):  # no spec: a script's __main__, an interactive session
        origin = None
    sources = [(_ENGINE, path) for path in sorted(_ENGINE.rglob("*.py"))]
    if origin and Path(origin).parent != _ENGINE:
        root = Path(origin).parent
        sources += [(root, path) for path in kernel_sources(root)]
    digest = hashlib.sha1()
    for root, path in sources:
        digest.update(path.relative_to(root.parent).as_posix().encode() + path.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR") or Path(os.environ.get("XDG_CACHE_HOME") or
                                                      Path.home() / ".cache") / "pyglet-gait"
    return Path(base) / f"{package}-{digest.hexdigest()[:16]}"


KERNELS: list = []
"""Every dispatcher :func:`jit` made (not the inlined helpers, which compile inside their callers),
in definition order: what :func:`compiled_kernels` counts."""


def cache_is_warm(package: str) -> bool:
    """Whether this version of ``package``'s sources has its kernels in its cache folder
    (:func:`cache_dir`): at least one index file per kernel of the package defined so far, and one at
    all; False on a first run, after any edit of the sources, or without a cache."""
    folder = cache_dir(package)
    if not folder.is_dir():
        return False
    defined = sum(1 for k in KERNELS if k.py_func.__module__.split(".")[0] == package)
    return sum(1 for _ in folder.rglob("*.nbi")) >= max(defined, 1)


def compiled_kernels() -> tuple[int, int]:
    """``(compiled or loaded from the cache, defined)`` over :data:`KERNELS` so far: progress for a
    warm-up (:mod:`gait_systems.warmup`, ``python -m game_demo.warmup``) or a loading screen."""
    return sum(1 for k in KERNELS if k.signatures), len(KERNELS)


class _ColdCacheNotice(event.Listener):
    """Says on stderr, once a process, that kernels are being compiled: numba's ``numba:compile`` event
    starts only on a cache miss, so a start with a cold cache (a first run, any edit of the sources)
    is no longer silent for a minute or two. ``PYGLET_GAIT_QUIET=1`` keeps it quiet."""

    said = False

    def on_start(self, ev: event.Event) -> None:
        func = getattr(ev.data.get("dispatcher"), "py_func", None)
        package = getattr(func, "__module__", "").split(".")[0]
        if self.said or package not in ("engine", "gait_systems") or os.environ.get("PYGLET_GAIT_QUIET"):
            return
        type(self).said = True
        print("pyglet-gait: compiling the numba kernels of this version of the sources as they are first "
              f"used (1-2 min on 2 cores, once; cached in {cache_dir(package).parent}). "
              "`python -m game_demo.warmup` (run by scripts/setup.sh) does it ahead.", file=sys.stderr,
              flush=True)

    def on_end(self, ev: event.Event) -> None:
        pass


event.register("numba:compile", _ColdCacheNotice())


def _compile(func: Callable, **options) -> Callable:
    """``numba.njit`` with the shared options, cached in :func:`cache_dir` of the function's package
    (numba's ``CACHE_DIR`` is set only while the kernel is made, so other numba code in the process
    keeps its own cache); where no cache location is writable numba refuses ``cache=True``, and the
    kernel is compiled in memory on first use, every run."""
    package = func.__module__.split(".")[0]
    before = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(cache_dir(package))
    try:
        kernel = numba.njit(cache=True, nogil=True, **options)(func)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        kernel = numba.njit(nogil=True, **options)(func)
    finally:
        numba.config.CACHE_DIR = before
    if options.get("inline") != "always" and not options.get("parallel"):
        KERNELS.append(kernel)
    return kernel


def jit(func: Callable) -> Callable:
    """How every kernel is compiled: no fast-math (results equal the numpy expressions they replace to
    rounding), cached on disk (:func:`cache_dir`)."""
    return _compile(func)


def jit_inline(func: Callable) -> Callable:
    """:func:`jit` for the small per-row helpers the compiled loops call (``*_into``, ``*_at``):
    inlined into each caller (numba IR), which halved the swing-foot kernel's time against a call
    per sample; still callable on its own."""
    return _compile(func, inline="always")


_THREADS = [1]
"""How many threads the :func:`jit_threaded` kernels share their rows among (:func:`set_threads`)."""


def set_threads(count: int) -> None:
    """The opt-in threaded mode: the kernels made with :func:`jit_threaded` split their rows among
    ``count`` threads (numba's parallel loops; at most ``numba.config.NUMBA_NUM_THREADS``, the cores by
    default), each row worked out exactly as on one thread, so the results are identical. 1 (the
    default): one thread, the kernels' plain versions. The threaded versions compile on their first
    threaded call (cached like the others)."""
    limit = numba.config.NUMBA_NUM_THREADS
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= limit:
        raise ValueError(f"set_threads: count must be a whole number from 1 to {limit} (the cores numba "
                         f"may use, NUMBA_NUM_THREADS), got {count!r}")
    # OpenMP's idle threads otherwise spin between parallel loops, taking the core the rest of the frame
    # needs: with 2 threads on a busy 2-core machine the steered frame took 45 ms instead of 20
    # (passive: 21). Read when the threads start, so only before the first threaded call.
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    numba.set_num_threads(count)
    _THREADS[0] = count


def threads() -> int:
    """The threads :func:`set_threads` asked for (1: single-threaded)."""
    return _THREADS[0]


THREADED: list[Callable] = []
"""Every :func:`jit_threaded` kernel made so far (``.plain``, and ``.threaded`` once compiled)."""


def jit_threaded(func: Callable) -> Callable:
    """:func:`jit` for a kernel whose outer loop over independent rows is a ``numba.prange``: compiled
    once as a plain loop (one thread, the default) and, on the first call after :func:`set_threads`
    asked for more, once with numba's parallel loops; each call runs the version the setting picks.
    The rows must not depend on each other (each writes only its own outputs), so the results are
    the same on any number of threads. Per-row scratch arrays are made per block of rows
    (:func:`row_blocks`)."""
    plain = _compile(func)
    threaded: list[Callable] = []

    @functools.wraps(func)
    def run(*args):
        if _THREADS[0] == 1 or args[-1] == 1:  # (one block, the last argument: no threads to wake)
            return plain(*args)
        if not threaded:
            threaded.append(_compile(_renamed(func, "_threaded"), parallel=True))
        return threaded[0](*args)

    run.plain, run.threaded = plain, threaded
    THREADED.append(run)
    return run


def row_blocks(rows: int, least: int = 8) -> int:
    """How many blocks of rows a :func:`jit_threaded` kernel's ``prange`` should run over (the caller
    passes it in, as the kernel's last argument: a kernel asking numba for its threads could not be
    cached): a few per thread (crowd rows differ in cost, so one block per thread would leave threads
    idle), each of at least ``least`` rows (waking the threads costs 2-8 us a parallel loop while they
    spin, about 90 us once they sleep under the passive wait :func:`set_threads` asks for: cheap rows
    pass a larger ``least``); 1 single-threaded, and then the plain version runs."""
    return 1 if _THREADS[0] == 1 else max(min(rows // least, 4 * _THREADS[0]), 1)


def _renamed(func: Callable, suffix: str) -> Callable:
    """``func`` as a new function object whose qualified name ends in ``suffix``: numba's disk cache
    files a kernel under its qualified name and signature, not its compile options, so the threaded
    version compiled from the same function took the plain one's place in the cache, and every later
    process ran the plain calls as parallel loops (16 ms of waking threads a call on a busy machine)."""
    twin = types.FunctionType(func.__code__, func.__globals__, func.__name__ + suffix, func.__defaults__,
                              func.__closure__)
    twin.__qualname__, twin.__module__ = func.__qualname__ + suffix, func.__module__
    twin.__annotations__, twin.__doc__ = func.__annotations__, func.__doc__
    return twin


@jit_inline
def block_span(block: int, blocks: int, rows: int) -> tuple[int, int]:
    """The rows ``[start, end)`` of block ``block`` of ``blocks`` over ``rows`` rows."""
    return block * rows // blocks, (block + 1) * rows // blocks


def as_rows(a: Array) -> Array:
    """``a`` as the compiled kernels read it: a C-contiguous float64 array (``a`` itself when it is
    one), typed writable even where ``a`` is a read-only view (the pool's fixed arrays while the level
    of detail narrows it, broadcast views). The kernels only read these; a read-only input would
    otherwise need a second compiled version of the kernel (numba types read-only arrays apart),
    loaded or compiled mid-game the first time it comes."""
    a = np.asarray(a, dtype=np.float64, order="C")
    if a.flags.writeable:
        return a
    alias = a.view()
    try:
        alias.flags.writeable = True
    except ValueError:  # memory read-only at its source
        return a.copy()
    return alias


def flat_rows(*arrays: Array) -> tuple[tuple[int, ...], list[Array]]:
    """The broadcast shape of float ``arrays`` and each of them broadcast to it as one flat,
    contiguous float64 row axis (a view where an array already has the shape)."""
    arrays = [as_rows(a) for a in arrays]
    shape = arrays[0].shape
    if any(a.shape != shape for a in arrays):
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
        arrays = [a if a.shape == shape else np.broadcast_to(a, shape).copy() for a in arrays]
    return shape, [a.reshape(-1) for a in arrays]


def shared_rows(table: Array, trailing: int, shape: tuple[int, ...]) -> tuple[Array, Array]:
    """``table`` ``(..., *trailing axes)``, whose leading axes broadcast to ``shape``, as rows ``(P, ...)``
    and the row each flat entry of ``shape`` reads (empty where entry ``k`` reads row ``k``): a table
    shared by many entries is not copied for each."""
    table = as_rows(table)
    lead = table.shape[:table.ndim - trailing]
    rows = table.reshape(-1, *table.shape[table.ndim - trailing:])
    if lead == shape:
        return rows, SAME_ROW
    return rows, np.broadcast_to(np.arange(rows.shape[0]).reshape(lead), shape).flatten()


SAME_ROW = np.empty(0, dtype=np.intp)
"""The row index array meaning "entry ``k`` reads row ``k``" (see :func:`shared_rows`)."""


def broadcast_rows(arrays: list[tuple[Array, int]]) -> tuple[tuple[int, ...], list[Array]]:
    """The broadcast shape of the leading axes of ``(array, trailing axes)`` pairs, and each array
    broadcast to it as flat rows ``(S, *trailing axes)`` (a view where it already has the shape)."""
    arrays = [(as_rows(a), k) for a, k in arrays]
    leads = [a.shape[:a.ndim - k] for a, k in arrays]
    shape = leads[0] if all(s == leads[0] for s in leads) else np.broadcast_shapes(*leads)
    return shape, [(a if s == shape else np.broadcast_to(a, (*shape, *a.shape[a.ndim - k:])).copy())
                   .reshape(-1, *a.shape[a.ndim - k:]) for (a, k), s in zip(arrays, leads, strict=True)]


@jit_inline
def clip_value(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one value, for compiled loops (NaN stays NaN)."""
    return lo if x < lo else (hi if x > hi else x)


@jit_inline
def wrap_value(angle: float) -> float:
    """``angle`` (radians) wrapped into [-pi, pi), for compiled loops (as ``np.mod(a + pi, 2 pi) - pi``)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
