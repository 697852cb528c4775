"""Watching the just-in-time compilation of the numerical kernels.

The hot kernels are cached numba functions (:mod:`awdcli.kernels`): the first call of a kernel in a
fresh installation compiles it (about 85 s of CPU time for the whole simulator), later
processes load it from numba's cache (``NUMBA_CACHE_DIR``, default ``__pycache__`` beside the
sources). :class:`CompileWatch` counts the kernels compiled while it is active and the wall
time they took, so that timings can leave the compile out and a display can say what is
happening. Loading from the cache is not compiling and is not counted.
"""

from __future__ import annotations

import threading
import time
from typing import Callable, Optional


class CompileWatch:
    """Context manager: kernels compiled while it is active and the seconds they took.

    Parameters
    ----------
    on_compile : callable(name, count), optional
        Called when a kernel starts compiling, with its qualified name and the number of
        kernels compiled so far (this one included).
    on_idle : callable(), optional
        Called when an outermost compilation has ended (nothing is compiling any more).

    Attributes
    ----------
    count : int
        Kernels (and their specialisations) compiled, nested ones included.
    seconds : float
        Wall time spent compiling [s] (outermost compilations only, so never counted twice).
    """

    def __init__(self, on_compile: Optional[Callable[[str, int], None]] = None,
                 on_idle: Optional[Callable[[], None]] = None):
        self.on_compile = on_compile
        self.on_idle = on_idle
        self.count = 0
        self.seconds = 0.0
        self._depth = 0
        self._t0 = 0.0
        self._thread = threading.get_ident()
        self._listener = None

    def _start(self, name: str) -> None:
        if threading.get_ident() != self._thread:
            return
        if self._depth == 0:
            self._t0 = time.perf_counter()
        self._depth += 1
        self.count += 1
        if self.on_compile is not None:
            self.on_compile(name, self.count)

    def _end(self) -> None:
        if threading.get_ident() != self._thread or self._depth == 0:
            return
        self._depth -= 1
        if self._depth == 0:
            self.seconds += time.perf_counter() - self._t0
            if self.on_idle is not None:
                self.on_idle()

    def __enter__(self) -> "CompileWatch":
        from numba.core import event

        watch = self

        class _Listener(event.Listener):
            def on_start(self, ev):
                fn = getattr(ev.data.get("dispatcher"), "py_func", None)
                name = f"{getattr(fn, '__module__', '?')}.{getattr(fn, '__qualname__', '?')}"
                watch._start(name)

            def on_end(self, ev):
                watch._end()

        self._thread = threading.get_ident()
        self._listener = _Listener()
        event.register("numba:compile", self._listener)
        return self

    def __exit__(self, *exc) -> None:
        from numba.core import event

        if self._listener is not None:
            event.unregister("numba:compile", self._listener)
            self._listener = None
        if self._depth:
            self.seconds += time.perf_counter() - self._t0
            self._depth = 0


__all__ = ["CompileWatch"]
