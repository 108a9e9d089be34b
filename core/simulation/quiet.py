"""Keep native libraries' prints off the terminal.

pybullet and open3d print from C (build banners, warnings) straight to file descriptors 1
and 2, past anything Python does with ``sys.stdout``. A terminal owned by a TUI must never
see those bytes, so :func:`native_output_captured` points both descriptors at a temporary
file for the duration of a block and hands back what was written there, for a log.

The redirection is process-wide (a file descriptor has no notion of threads). Entries nest
and may overlap across threads: the first entry redirects, the last exit restores, and each
block gets the bytes written while it was open.

A TUI draws on fd 2 (Textual's Linux driver writes to ``sys.__stderr__``), so a scoped
capture in a worker thread would swallow its frames. :func:`terminal_reserved` is for the
whole life of such an app: it moves the terminal to fresh descriptors, rebinds the Python
standard streams to them, and keeps fd 1 and 2 pointed at the capture file until it exits.
"""

from __future__ import annotations

import ctypes
import os
import sys
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import IO, TextIO

_STREAMS = (1, 2)


@dataclass
class NativeOutput:
    """What was written to fd 1 and 2 while a capture block was open.

    ``text`` is filled in when the block exits (it is empty inside the block).
    """

    text: str = ""


def _flush_all() -> None:
    """Flush Python's and C's buffered streams so no byte lands on the wrong side."""
    for stream in (sys.stdout, sys.stderr, sys.__stdout__, sys.__stderr__):
        if stream is not None:
            try:
                stream.flush()
            except (OSError, ValueError):
                continue
    ctypes.CDLL(None).fflush(None)


class _Redirector:
    """The process's one redirection of fd 1 and 2: a sink file, the saved descriptors and
    how many blocks are open on it."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._sink: IO[bytes] | None = None
        self._saved: dict[int, int] = {}
        self._depth = 0

    def enter(self) -> int:
        """Open a block; return the sink offset it starts at."""
        with self._lock:
            if self._sink is None:
                _flush_all()
                self._sink = tempfile.TemporaryFile(prefix="heracles-native-")  # noqa: SIM115
                for fd in _STREAMS:
                    self._saved[fd] = os.dup(fd)
                    os.dup2(self._sink.fileno(), fd)
            self._depth += 1
            return os.fstat(self._sink.fileno()).st_size

    def exit(self, start: int) -> bytes:
        """Close a block opened at ``start``; return what was written since."""
        with self._lock:
            if self._sink is None:
                raise RuntimeError("native output capture exited more often than entered")
            _flush_all()
            fileno = self._sink.fileno()
            written = os.pread(fileno, os.fstat(fileno).st_size - start, start)
            self._depth -= 1
            if self._depth == 0:
                for fd, saved in self._saved.items():
                    os.dup2(saved, fd)
                    os.close(saved)
                self._saved.clear()
                self._sink.close()
                self._sink = None
            return written


_REDIRECTOR = _Redirector()


@contextmanager
def native_output_captured() -> Iterator[NativeOutput]:
    """Redirect fd 1 and 2 to a temporary file inside the block; yield what was printed.

    Python-level writes to ``sys.stdout``/``sys.stderr`` inside the block are captured too,
    since they end up on the same descriptors (unless :func:`terminal_reserved` rebound them).
    """
    start = _REDIRECTOR.enter()
    output = NativeOutput()
    try:
        yield output
    finally:
        output.text = _REDIRECTOR.exit(start).decode("utf-8", errors="replace")


def _terminal_stream(fd: int, like: TextIO | None) -> TextIO:
    encoding = like.encoding if like is not None else "utf-8"
    return open(os.dup(fd), "w", encoding=encoding, errors="replace", buffering=1)


def _bind_streams(streams: tuple[TextIO | None, ...]) -> None:
    for name, stream in zip(("stdout", "stderr", "__stdout__", "__stderr__"), streams, strict=True):
        setattr(sys, name, stream)


@contextmanager
def terminal_reserved() -> Iterator[NativeOutput]:
    """Keep the terminal for Python's streams only, for the whole block (a TUI's run).

    ``sys.stdout``, ``sys.stderr``, ``sys.__stdout__`` and ``sys.__stderr__`` write to
    duplicates of the original descriptors; fd 1 and 2 themselves go to the capture file,
    so anything native code prints is kept out of the picture and returned at the end.
    """
    _flush_all()
    originals = (sys.stdout, sys.stderr, sys.__stdout__, sys.__stderr__)
    out = _terminal_stream(1, sys.__stdout__)
    err = _terminal_stream(2, sys.__stderr__)
    try:
        with native_output_captured() as output:
            _bind_streams((out, err, out, err))
            try:
                yield output
            finally:
                out.flush()
                err.flush()
                _bind_streams(originals)
    finally:
        out.close()
        err.close()
