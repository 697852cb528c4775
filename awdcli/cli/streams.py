"""Standard streams that survive a closed pipe.

``awdcli run ... 2>&1 | head`` closes the pipe after a few lines of progress.  The work must
go on, and its results are files: once a write to stdout or stderr finds the reader gone
(``EPIPE``), that stream is pointed at the null device and later messages are dropped,
instead of a ``BrokenPipeError`` aborting the command.
"""

from __future__ import annotations

import errno
import os
import sys
from contextlib import contextmanager
from typing import Any, Iterator, TextIO


def _closed_pipe(exc: BaseException) -> bool:
    return isinstance(exc, BrokenPipeError) or (isinstance(exc, OSError) and exc.errno == errno.EPIPE)


class PipeSafeStream:
    """A text stream wrapper that drops output once its pipe has no reader."""

    def __init__(self, stream: TextIO):
        self._stream = stream
        self.closed_pipe = False

    def _detach(self) -> None:
        self.closed_pipe = True
        try:  # the interpreter flushes the real stream at exit: give it somewhere to go
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass

    def write(self, text: str) -> int:
        if not self.closed_pipe:
            try:
                return self._stream.write(text)
            except OSError as exc:
                if not _closed_pipe(exc):
                    raise
                self._detach()
        return len(text)

    def flush(self) -> None:
        if not self.closed_pipe:
            try:
                self._stream.flush()
            except OSError as exc:
                if not _closed_pipe(exc):
                    raise
                self._detach()

    def writelines(self, lines) -> None:
        for line in lines:
            self.write(line)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@contextmanager
def pipe_safe_stdio() -> Iterator[None]:
    """Run the block with ``sys.stdout`` and ``sys.stderr`` wrapped in :class:`PipeSafeStream`."""
    saved = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = PipeSafeStream(saved[0]), PipeSafeStream(saved[1])
    try:
        yield
    finally:
        for wrapped in (sys.stdout, sys.stderr):
            if isinstance(wrapped, PipeSafeStream):
                wrapped.flush()
        sys.stdout, sys.stderr = saved
