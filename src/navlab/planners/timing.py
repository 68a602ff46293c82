"""One-time work kept out of the planners' times: kernel loads, warm-ups, table builds.

A planner's ``time_ms`` is the time of its own work. The first call of a process also
pays for work done once: numba compiling a kernel or loading it from the disk cache,
the imports and data a family needs on first use (scipy for the validity checker), and
the tables built once per map (the search graph, JPS+'s jump table). That is reported
apart, as ``setup_ms``, and ``compiled`` says whether the call compiled or loaded
kernels (:class:`~navlab.core.result.PlanResult`).

Three pieces, all per thread:

* :func:`one_time` marks a block as one-time work (``with one_time(): build()``): a
  table built once per map, or (``kernels=True``) a warm-up that loads kernels;
* a listener on numba's compiler lock (``numba:compiler_lock``, which every
  compilation and every cache load of a dispatcher holds) marks kernel work the same
  way, wherever it happens, and counts it;
* :func:`work_clock` is :func:`time.perf_counter` that stands still during one-time
  work, and :class:`Stopwatch` reads it: a planner starts one when it is called and
  reads ``time_ms``, ``setup_ms`` and ``compiled`` off it when it answers, so the
  split holds even for a kernel first compiled in the middle of a search.

Kernel work is once per process; a table is once per map, which for a caller that
plans on a new map every time (the simulator re-planning on its changed known map) is
part of every plan: :meth:`Stopwatch.elapsed_ms` can count tables as work
(``tables=True``), and :meth:`Stopwatch.kernel_ms` is the kernel work alone.

:func:`ensure` runs a family's warm-up (the planner on a tiny map) once per process,
before its clock matters, so that the first real query meets loaded kernels; its
seconds are kept (:func:`warmed`) for ``navlab warmup``.

Examples
--------
>>> w = Stopwatch()
>>> with one_time():
...     _ = sum(range(10000))
>>> w.setup_ms() > 0, w.compiled(), w.elapsed_ms() < w.setup_ms() + 1.0
(True, False, True)
"""

from __future__ import annotations

import importlib
import threading
import time
from collections.abc import Callable
from typing import Any

__all__ = ["Stopwatch", "ensure", "one_time", "warmed", "work_clock"]

_perf = time.perf_counter


class _Meter(threading.local):
    """A thread's account of one-time work (class attributes: each thread's defaults)."""

    depth = 0  # open one-time blocks (and compiler-lock holds)
    paused_at = 0.0  # perf_counter when the outermost open block began
    setup = 0.0  # seconds of one-time work done by this thread, closed blocks
    kdepth = 0  # the same three for kernel work alone (compilations, loads, warm-ups)
    kpaused_at = 0.0
    kernel = 0.0
    loads = 0  # compiler-lock acquisitions by this thread: kernels compiled or loaded


_M = _Meter()


def _enter() -> None:
    m = _M
    if m.depth == 0:
        m.paused_at = _perf()
    m.depth += 1


def _exit() -> None:
    m = _M
    if m.depth <= 0:  # an end without its start (a listener installed mid-compile)
        return
    m.depth -= 1
    if m.depth == 0:
        m.setup += _perf() - m.paused_at


def _kenter() -> None:
    m = _M
    if m.kdepth == 0:
        m.kpaused_at = _perf()
    m.kdepth += 1
    _enter()


def _kexit() -> None:
    m = _M
    _exit()
    if m.kdepth <= 0:
        return
    m.kdepth -= 1
    if m.kdepth == 0:
        m.kernel += _perf() - m.kpaused_at


class _OneTime:
    """The context manager of :func:`one_time` (two instances: their state is per thread)."""

    __slots__ = ("kernels",)

    def __init__(self, kernels: bool):
        self.kernels = kernels

    def __enter__(self) -> None:
        if self.kernels:
            _kenter()
        else:
            _enter()

    def __exit__(self, *exc: object) -> None:
        if self.kernels:
            _kexit()
        else:
            _exit()


_ONE_TIME = _OneTime(False)
_KERNEL_WORK = _OneTime(True)


def one_time(kernels: bool = False) -> _OneTime:
    """A block of one-time work: its time counts as set-up, not as the planner's.

    Re-entrant (only the outermost block is timed) and per thread.

    Parameters
    ----------
    kernels : bool
        The block loads or compiles kernels (a warm-up), once per process; otherwise
        it builds something once per map (a table).

    Returns
    -------
    context manager
        Use as ``with one_time(): ...``.
    """
    return _KERNEL_WORK if kernels else _ONE_TIME


def work_clock() -> float:
    """Seconds, as :func:`time.perf_counter`, without this thread's one-time work.

    It stands still inside a :func:`one_time` block or a numba compilation (or cache
    load), so the difference of two readings is the work done between them.

    Returns
    -------
    float
    """
    m = _M
    return (m.paused_at if m.depth else _perf()) - m.setup


class Stopwatch:
    """The times of one call: its own work, and the one-time work it paid for.

    Started when constructed (in the calling thread, whose work it measures).

    Examples
    --------
    >>> w = Stopwatch()
    >>> w.setup_ms(), w.compiled(), w.elapsed_ms() >= 0
    (0.0, False, True)
    """

    __slots__ = ("k0", "l0", "s0", "t0", "tk0")

    def __init__(self) -> None:
        m = _M
        self.s0 = m.setup
        self.k0 = m.kernel
        self.l0 = m.loads
        self.t0 = (m.paused_at if m.depth else _perf()) - m.setup
        self.tk0 = (m.kpaused_at if m.kdepth else _perf()) - m.kernel

    def elapsed_ms(self, *, tables: bool = False) -> float:
        """Milliseconds of work since the start (one-time work left out).

        With ``tables``, only kernel work is left out: the tables built once per map
        count as work.
        """
        if tables:
            m = _M
            return ((m.kpaused_at if m.kdepth else _perf()) - m.kernel - self.tk0) * 1e3
        return (work_clock() - self.t0) * 1e3

    def setup_ms(self) -> float:
        """Milliseconds of one-time work since the start (0.0 when there was none)."""
        d = _M.setup - self.s0
        return d * 1e3 if d > 0 else 0.0

    def kernel_ms(self) -> float:
        """Milliseconds of kernel work (compilations, loads, warm-ups) since the start."""
        d = _M.kernel - self.k0
        return d * 1e3 if d > 0 else 0.0

    def compiled(self) -> bool:
        """Whether numba compiled or loaded a kernel in this thread since the start."""
        return _M.loads != self.l0

    def fields(self) -> dict[str, Any]:
        """``time_ms``, ``setup_ms`` and ``compiled``, as a result's fields."""
        return {"time_ms": self.elapsed_ms(), "setup_ms": self.setup_ms(),
                "compiled": self.compiled()}


_STARTED: set[str] = set()
_TIMES: dict[str, float] = {}
_LOCK = threading.Lock()


def ensure(name: str, warm: Callable[[], object]) -> float:
    """Run the warm-up ``warm`` of kernel set ``name`` once per process, as one-time work.

    The warm-up runs the planner (or whatever uses the kernels) on a tiny problem, so
    that numba compiles its kernels or loads them from the cache now. A warm-up that
    calls back into the planner that asked for it finds the set started and goes on.

    Parameters
    ----------
    name : str
        The kernel set (one name per family or planner).
    warm : callable
        ``warm()``; its result is ignored.

    Returns
    -------
    float
        Seconds the warm-up took: 0.0 when the set was warm already.
    """
    if name in _STARTED:
        return 0.0
    with _LOCK:
        if name in _STARTED:
            return 0.0
        _STARTED.add(name)
    t = _perf()
    try:
        with _KERNEL_WORK:
            warm()
    except BaseException:
        _STARTED.discard(name)
        raise
    dt = _perf() - t
    _TIMES[name] = dt
    return dt


def warmed() -> dict[str, float]:
    """The kernel sets warmed up in this process, with their seconds, in order.

    Returns
    -------
    dict of str to float
    """
    return dict(_TIMES)


def _install_listener() -> None:
    """Count numba's compilations and cache loads as one-time work of their thread.

    Every ``Dispatcher.compile`` (a compilation, or a load from the disk cache) holds
    numba's global compiler lock, whose acquisition and release are broadcast as the
    ``numba:compiler_lock`` event, in the thread that compiles (waiting for another
    thread's compilation counts too: that thread cannot run the kernel before).
    """
    ev: Any = importlib.import_module("numba.core.event")

    class _KernelWork(ev.Listener):
        def on_start(self, event: Any) -> None:
            _M.loads += 1
            _kenter()

        def on_end(self, event: Any) -> None:
            _kexit()

    ev.register("numba:compiler_lock", _KernelWork())


_install_listener()
